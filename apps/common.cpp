#include "common.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>

#include "scanfeat/io/config.h"
#include "scanfeat/io/pcd.h"

namespace fs = std::filesystem;

namespace scanfeat {
namespace app {

void ParamOptions::add(CLI::App& cmd) {
  cmd.add_option("--config", config, "YAML configuration file (keys in docs/configuration.md)");
  cmd.add_option("--sigma-range", sigma_range, "range noise standard deviation [m] (default 0.01)");
  cmd.add_option("--sigma-bearing", sigma_bearing, "bearing noise standard deviation [rad] (default 0)");
}

Status ParamOptions::build(LandmarkParams& params) const {
  params = LandmarkParams();
  if (!config.empty()) {
    Status s = io::loadParamsYaml(config, params);
    if (!s.ok()) return Status::error(s.code, config + ": " + s.message);
  }
  if (sigma_range) params.noise.sigma_range = *sigma_range;
  if (sigma_bearing) params.noise.sigma_bearing = *sigma_bearing;
  return params.validate();
}

Status expandInputs(const std::vector<std::string>& inputs, std::vector<std::string>& files) {
  files.clear();
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(in, ec))
        if (e.is_regular_file() && e.path().extension() == ".pcd") found.push_back(e.path().string());
      std::sort(found.begin(), found.end());
      if (found.empty()) reportError(in, "directory contains no .pcd files");
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(in);  // missing files are reported when read, in input order
    }
  }
  return Status::success();
}

Status PcdExtractor::process(const std::string& path, Landmarks& out, double& time_us, int& beams) {
  out.clear();
  time_us = 0;
  Status s = io::readScanPcd(path, *cloud_);
  beams = static_cast<int>(cloud_->size());
  if (!s.ok()) return s;
  const auto t0 = std::chrono::steady_clock::now();
  extractor_.setInputCloud(cloud_);
  const bool ok = extractor_.extract(out);
  time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return ok ? Status::success() : extractor_.lastStatus();
}

void reportError(const std::string& file, const std::string& message) {
  std::cerr << "scanfeat: " << file << ": " << message << "\n";
}

}  // namespace app
}  // namespace scanfeat

#include "common.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "scanfeat/io/config.h"
#include "scanfeat/io/carmen.h"
#include "scanfeat/io/pcd.h"
#include "scanfeat/io/rosbag.h"

namespace fs = std::filesystem;

namespace scanfeat {
namespace app {

void ParamOptions::add(CLI::App& cmd) {
  cmd.add_option("--config", config, "YAML configuration file (keys in docs/configuration.md)");
  cmd.add_option("--sigma-range", sigma_range, "range noise standard deviation [m] (default 0.01)");
  cmd.add_option("--sigma-bearing", sigma_bearing, "bearing noise standard deviation [rad] (default 0)");
  cmd.add_option("--line-fit", line_fit, "line fitter: tls (default), lrm, siadat, svd, qr");
  cmd.add_option("--classifier", classifier, "line/curve classifier: fit (default), curvature, iav");
  cmd.add_option("--circle-fit", circle_fit,
                 "circle fitter: lm (default), gander-algebraic, gander-geometric, vandorpe, guivant, guivant-mean");
}

Status ParamOptions::build(LandmarkParams& params) const {
  params = LandmarkParams();
  if (!config.empty()) {
    Status s = io::loadParamsYaml(config, params);
    if (!s.ok()) return Status::error(s.code, config + ": " + s.message);
  }
  if (sigma_range) params.noise.sigma_range = *sigma_range;
  if (sigma_bearing) params.noise.sigma_bearing = *sigma_bearing;
  // The fitter names are the configuration's (one mapping, one set of messages).
  if (!line_fit.empty()) {
    Status s = io::parseParamsYaml("lines:\n  method: \"" + line_fit + "\"\n", params);
    if (!s.ok()) return Status::error(s.code, "--line-fit: " + s.message);
  }
  if (!classifier.empty()) {
    Status s = io::parseParamsYaml("segmentation:\n  classifier: \"" + classifier + "\"\n", params);
    if (!s.ok()) return Status::error(s.code, "--classifier: " + s.message);
  }
  if (!circle_fit.empty()) {
    Status s = io::parseParamsYaml("circles:\n  method: \"" + circle_fit + "\"\n", params);
    if (!s.ok()) return Status::error(s.code, "--circle-fit: " + s.message);
  }
  return params.validate();
}

Status expandInputs(const std::vector<std::string>& inputs, std::vector<std::string>& files) {
  files.clear();
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(in, ec))
        if (e.is_regular_file() && (e.path().extension() == ".pcd" || e.path().extension() == ".log" ||
                                    e.path().extension() == ".clf" || e.path().extension() == ".bag"))
          found.push_back(e.path().string());
      std::sort(found.begin(), found.end());
      if (found.empty()) reportError(in, "directory contains no .pcd, .log, .clf or .bag files");
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(in);  // missing files are reported when read, in input order
    }
  }
  return Status::success();
}

namespace {
bool isCarmen(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".log" || ext == ".clf") return true;
  if (ext == ".pcd") return false;
  std::ifstream f(path);
  std::string word;
  f >> word;
  return word == "FLASER" || word == "RLASER" || word == "ROBOTLASER1" || word == "PARAM" || word == "ODOM" ||
         word == "#";
}
}  // namespace

bool isRosbag(const std::string& path) {
  if (fs::path(path).extension() == ".bag") return true;
  std::ifstream f(path, std::ios::binary);
  char head[13] = {0};
  f.read(head, 13);
  return f.gcount() == 13 && std::string(head, 13) == "#ROSBAG V2.0\n";
}

int forEachScan(const std::vector<std::string>& files, const std::function<void(const InputScan&)>& fn,
                const std::string& topic) {
  int problems = 0;
  InputScan in;
  in.cloud.reset(new pcl::PointCloud<PointLaser>);
  for (const auto& f : files) {
    in.path = f;
    in.source = fs::path(f).filename().string();
    in.index = 0;
    in.line = 0;
    in.stamp.reset();
    in.pose.reset();
    if (isRosbag(f)) {
      std::map<std::string, int> per_topic;
      const std::string file = in.source;
      Status s = io::readRosbag(
          f, topic,
          [&](const io::LaserScanRecord& rec) {
            io::recordToCloud(rec, *in.cloud);
            in.source = file + ":" + rec.type;
            in.index = per_topic[rec.type]++;
            in.stamp = rec.stamp;
            in.pose.reset();
            fn(in);
          },
          [&](long offset, const std::string& why) {
            reportError(f + " (byte " + std::to_string(offset) + ")", why);
            ++problems;
          });
      if (!s.ok()) {
        reportError(f, s.message);
        ++problems;
      }
      continue;
    }
    if (isCarmen(f)) {
      Status s = io::readCarmenLog(
          f,
          [&](const io::LaserScanRecord& rec) {
            io::recordToCloud(rec, *in.cloud);
            in.line = rec.line;
            in.stamp = rec.stamp;
            in.pose = rec.pose;
            fn(in);
            ++in.index;
          },
          [&](int line, const std::string& why) {
            reportError(f + ":" + std::to_string(line), why);
            ++problems;
          });
      if (!s.ok()) {
        reportError(f, s.message);
        ++problems;
      }
      continue;
    }
    Status s = io::readScanPcd(f, *in.cloud);
    if (!s.ok()) {
      reportError(f, s.message);
      ++problems;
      continue;
    }
    fn(in);
  }
  return problems;
}

bool openOutput(const std::string& path, std::ofstream& file, std::ostream*& out) {
  out = &std::cout;
  if (path.empty()) return true;
  file.open(path);
  if (!file) {
    reportError(path, "cannot open for writing");
    return false;
  }
  out = &file;
  return true;
}

std::string where(const InputScan& in) {
  return in.line > 0 ? in.path + ":" + std::to_string(in.line) : in.path;
}

Status ScanExtractor::process(const InputScan& in, Landmarks& out, double& time_us) {
  out.clear();
  const auto t0 = std::chrono::steady_clock::now();
  extractor_.setInputCloud(in.cloud);
  const bool ok = extractor_.extract(out);
  time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return ok ? Status::success() : extractor_.lastStatus();
}

Status parseSegmenterList(const std::string& text, std::vector<SegmenterParams::Kind>& kinds) {
  kinds.clear();
  if (text == "all") {
    kinds = allSegmenters();
    return Status::success();
  }
  std::stringstream ss(text);
  std::string name;
  while (std::getline(ss, name, ',')) {
    SegmenterParams::Kind k;
    if (!segmenterFromName(name, k)) {
      std::string allowed;
      for (auto a : allSegmenters()) allowed += std::string(allowed.empty() ? "" : ", ") + segmenterName(a);
      return Status::error(StatusCode::invalid_parameter, "unknown segmenter '" + name + "' (known: " + allowed + ", all)");
    }
    kinds.push_back(k);
  }
  if (kinds.empty()) return Status::error(StatusCode::invalid_parameter, "no segmenter given");
  return Status::success();
}

void reportError(const std::string& file, const std::string& message) {
  std::cerr << "scanfeat: " << file << ": " << message << "\n";
}

}  // namespace app
}  // namespace scanfeat

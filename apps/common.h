#pragma once
// Helpers shared by the scanfeat subcommands.
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scanfeat/landmarks/landmark_extractor.h"
#include "scanfeat/point_types.h"

namespace scanfeat {
namespace app {

/// Options that set up the landmark parameters (--config, --sigma-range, --sigma-bearing).
struct ParamOptions {
  std::string config;
  std::optional<double> sigma_range, sigma_bearing;
  void add(CLI::App& cmd);
  /// Defaults, overlaid by the config file, overlaid by the command-line values.
  Status build(LandmarkParams& params) const;
};

/// Expand files and directories (their .pcd files, in name order).
Status expandInputs(const std::vector<std::string>& inputs, std::vector<std::string>& files);

/// Reads PCD scans and runs the extractor; buffers are reused across files.
class PcdExtractor {
 public:
  Status setParams(const LandmarkParams& p) { return extractor_.setParams(p); }
  /// Read and extract; time_us covers the extraction only.
  Status process(const std::string& path, Landmarks& out, double& time_us, int& beams);

 private:
  pcl::PointCloud<PointLaser>::Ptr cloud_{new pcl::PointCloud<PointLaser>};
  LandmarkExtractor<PointLaser> extractor_;
};

/// "scanfeat: <file>: <message>" on stderr.
void reportError(const std::string& file, const std::string& message);

void setupExtract(CLI::App& app);
void setupSimulate(CLI::App& app);
void setupEvaluate(CLI::App& app);

}  // namespace app
}  // namespace scanfeat

#pragma once
// Helpers shared by the scanfeat subcommands.
#include <array>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scanfeat/landmarks/landmark_extractor.h"
#include "scanfeat/point_types.h"

namespace scanfeat {
namespace app {

/// Options that set up the landmark parameters (--config, --sigma-range, --sigma-bearing,
/// --line-fit, --circle-fit).
struct ParamOptions {
  std::string config;
  std::optional<double> sigma_range, sigma_bearing;
  std::string line_fit, circle_fit, classifier;
  void add(CLI::App& cmd);
  /// Defaults, overlaid by the config file, overlaid by the command-line values.
  Status build(LandmarkParams& params) const;
};

/// Expand files and directories (their .pcd, .log and .clf files, in name order).
Status expandInputs(const std::vector<std::string>& inputs, std::vector<std::string>& files);

/// One scan of an input file.
struct InputScan {
  std::string source;  ///< file name without directory
  std::string path;
  int index = 0;       ///< scan index within the file
  int line = 0;        ///< line of the scan in a log file (0 for PCD)
  std::optional<double> stamp;
  std::optional<std::array<double, 3>> pose;
  pcl::PointCloud<PointLaser>::Ptr cloud;
};

/// Every scan of every input in order: PCD files (one scan each), CARMEN logs (.log, .clf,
/// or content starting with a CARMEN message) and ROS bags (.bag; sensor_msgs/LaserScan on
/// `topic`, or on every LaserScan topic if empty, each topic a source "file:topic").
/// Problems are reported on stderr naming the file (and line or byte offset); the other
/// inputs are still read. Returns the number of problems.
int forEachScan(const std::vector<std::string>& files, const std::function<void(const InputScan&)>& fn,
                const std::string& topic = "");

/// Runs the extractor on input scans; buffers are reused across scans.
class ScanExtractor {
 public:
  Status setParams(const LandmarkParams& p) { return extractor_.setParams(p); }
  /// time_us covers the extraction only (cloud to scan conversion and pipeline).
  Status process(const InputScan& in, Landmarks& out, double& time_us);
  const LandmarkExtractor<PointLaser>& extractor() const { return extractor_; }

 private:
  LandmarkExtractor<PointLaser> extractor_;
};

/// The output stream: stdout for an empty path, else the opened file (false if it cannot be
/// opened; the error is reported).
bool openOutput(const std::string& path, std::ofstream& file, std::ostream*& out);

/// "file" or "file:line" of a scan, for messages.
std::string where(const InputScan& in);

/// "scanfeat: <file>: <message>" on stderr.
void reportError(const std::string& file, const std::string& message);

void setupExtract(CLI::App& app);
void setupSimulate(CLI::App& app);
void setupEvaluate(CLI::App& app);
void setupSegment(CLI::App& app);

/// Parse "abd", "kf,ada" or "all" into segmenter kinds.
Status parseSegmenterList(const std::string& text, std::vector<SegmenterParams::Kind>& kinds);

}  // namespace app
}  // namespace scanfeat

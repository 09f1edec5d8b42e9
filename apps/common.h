// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Helpers shared by the scanfeat subcommands.
#include <fstream>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scanfeat/io/scan_reader.h"
#include "scanfeat/landmarks/landmark_pipeline.h"
#include "scanfeat/landmarks/scan_extractor.h"
#include "scanfeat/preprocessing/motion.h"
#include "scanfeat/preprocessing/preprocess.h"
#include "scanfeat/visualization/scan_view.h"

namespace scanfeat {
namespace app {

/// Options that set up the landmark parameters (--config, --sigma-range, --sigma-bearing,
/// --median, --deskew, and for the commands that run the pipeline --segmenter, --line-fit,
/// --circle-fit, --classifier, --ellipses), the same in every command.
struct ParamOptions {
  std::string config;
  std::optional<double> sigma_range, sigma_bearing;
  std::string segmenter, line_fit, circle_fit, classifier;
  bool ellipses = false;
  std::optional<int> median;
  bool deskew = false;
  std::string sensor_pose;          ///< "x,y,theta_deg"
  std::optional<double> cloud_step;  ///< [deg]
  /// `pipeline`: also the pipeline's options (the segment command has its own --segmenter and
  /// runs no fitter, so its help does not list them).
  void add(CLI::App& cmd, bool pipeline = true);
  /// Defaults, overlaid by the config file, overlaid by the command-line values.
  Status build(LandmarkParams& params) const;
};

/// Options that say how inputs are read (--format, --topic, --keep-going).
struct InputOptions {
  std::string format = "auto";
  std::string topic;
  bool keep_going = false;
  void add(CLI::App& cmd);
  Status build(io::ReadOptions& options) const;
};

/// A command's landmark parameters and read options from its options.
Status buildSettings(const ParamOptions& param_options, const InputOptions& input_options,
                     LandmarkParams& params, io::ReadOptions& read);

/// Prints "scanfeat: <reason>" on stderr and returns 2, the exit status of a usage error.
int usageError(const Status& s);

/// Expand files and directories (their scan files in name order). Returns the number of
/// problems reported (directories without scan files).
int expandInputs(const std::vector<std::string>& inputs, std::vector<std::string>& files);

/// Every scan of every file in order. A problem is reported on stderr naming the file and
/// position; a bad scan ends its file unless keep_going (the other files are still read).
/// Returns the number of problems.
/// `stop`, when given, is asked before each scan: true ends the reading (an output that failed,
/// an interrupt).
int forEachScan(const std::vector<std::string>& files, const io::ReadOptions& read, bool keep_going,
                const std::function<void(io::ScanInput&)>& fn,
                const std::function<bool()>& stop = {});

/// The library's extraction path (landmarks/scan_extractor.h) on a scan as read: its record or
/// its cloud. time_us covers building the scan and the pipeline, not reading. A huge input's
/// ranges or points are given back once its scan is built (they are empty afterwards).
Status extractInput(ScanExtractor& extractor, io::ScanInput& in,
                    const std::optional<Twist>& twist, Landmarks& out, double& time_us);
/// Only build the scan of an input (with pre-processing), for the segmenters alone.
Status buildInputScan(ScanExtractor& extractor, const io::ScanInput& in,
                      const std::optional<Twist>& twist);
/// The twist of a read scan for de-skew (MotionTracker of preprocessing/motion.h, per source).
inline std::optional<Twist> inputTwist(MotionTracker& motion, const io::ScanInput& in,
                                       const PreprocessParams& p) {
  return motion.update(in.source, in.record, p);
}

/// A file name for the picture of a scan, "<source>-<scan>.png" with path-unsafe characters
/// replaced; inputs with the same file name in different directories get "-2", "-3", ... in
/// input order (`used` remembers the names given so far).
std::string pictureName(const io::ScanInput& in, std::set<std::string>& used);

/// SIGINT and SIGTERM set a flag instead of killing the process, so that a batch can stop after
/// the last complete scan; a second signal kills as usual.
void installInterruptHandler();
bool interrupted();

/// "scanfeat: <file>: <message>" on stderr.
void reportError(const std::string& file, const std::string& message);

/// A progress line on stderr (scans, rate, ETA from the bytes read), drawn only when stderr
/// is a terminal and at most ten times a second.
class Progress {
 public:
  explicit Progress(const std::vector<std::string>& files);
  void fileStarted(std::size_t file_index);
  void update(long scans, long offset_in_file);
  void finish();

 private:
  bool enabled_ = false;
  std::vector<double> sizes_;
  double done_before_ = 0.0, total_ = 0.0;
  double t0_ = 0.0, last_ = -1.0;
  long scans_ = 0;
};

/// After a usage error: "did you mean ...?" on stderr for an unknown subcommand or option that
/// is close to a known one (a few edits or a prefix).
void suggest(const CLI::App& app, int argc, char** argv);

void setupExtract(CLI::App& app);
void setupSimulate(CLI::App& app);
void setupEvaluate(CLI::App& app);
void setupSegment(CLI::App& app);
void setupRender(CLI::App& app);
void setupReport(CLI::App& app);
void setupRepeatability(CLI::App& app);
void setupSlam(CLI::App& app);

/// Parse "abd", "kf,ada" or "all" into segmenter kinds.
Status parseSegmenterList(const std::string& text, std::vector<SegmenterParams::Kind>& kinds);

}  // namespace app
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#include "common.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "output.h"
#include "scanfeat/io/config.h"
#include "scanfeat/math.h"
#include "scanfeat/number_list.h"

namespace fs = std::filesystem;

namespace scanfeat {
namespace app {

namespace {
// Control characters from inputs (names, quoted content) never reach the terminal raw.
std::string printable(const std::string& s) {
  std::string o;
  for (const char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      o += buf;
    } else {
      o += c;
    }
  }
  return o;
}
}  // namespace

void ParamOptions::add(CLI::App& cmd, bool pipeline) {
  cmd.add_option("--config", config, "YAML configuration file (keys in docs/configuration.md)");
  cmd.add_option("--sigma-range", sigma_range, "range noise standard deviation [m] (default 0.01)");
  cmd.add_option("--sigma-bearing", sigma_bearing,
                 "bearing noise standard deviation [rad] (default 0)");
  cmd.add_option("--median", median,
                 "median filter of the ranges over this many beams (odd >= 3; 0 = off)");
  cmd.add_flag("--deskew", deskew,
               "correct the robot's motion during each scan (log velocities or odometry)");
  cmd.add_option("--sensor-pose", sensor_pose,
                 "clouds: the sensor's pose in the cloud's frame, X,Y,THETA_DEG (m, m, deg), for "
                 "a cloud moved out of the sensor frame (default: the PCD VIEWPOINT)");
  cmd.add_option("--cloud-step", cloud_step,
                 "clouds without their no-return points: the beams' angular step [deg] (default: "
                 "from the points)");
  if (!pipeline) return;
  cmd.add_option("--segmenter", segmenter,
                 "first stage: " + kindNames<SegmenterKind>() + " (default abd, or the config's)");
  cmd.add_flag("--ellipses", ellipses,
               "report a curve segment as an ellipse when an ellipse explains it better");
  cmd.add_option("--line-fit", line_fit,
                 "line fitter: " + kindNames<LineFitter>() + " (default tls, or the config's)");
  cmd.add_option(
      "--classifier", classifier,
      "line/curve classifier: " + kindNames<PieceClassifier>() + " (default fit, or the config's)");
  cmd.add_option("--circle-fit", circle_fit,
                 "circle fitter: " + kindNames<CircleFitter>() + " (default lm, or the config's)");
}

namespace {
// An option naming a kind (kinds.h); empty leaves the value as it is.
template <typename Kind>
Status kindOption(const char* option, const char* key, const std::string& name, Kind& value) {
  if (name.empty() || fromString(name, value)) return Status::success();
  return Status::error(StatusCode::invalid_parameter,
                       std::string(option) + ": unknown " + key + " '" + name +
                           "': must be one of: " + kindNames<Kind>());
}
}  // namespace

Status ParamOptions::build(LandmarkParams& params) const {
  params = LandmarkParams();
  if (!config.empty()) {
    Status s = io::loadParamsYaml(config, params);
    if (!s.ok()) return Status::error(s.code, config + ": " + s.message);
  }
  if (sigma_range) params.noise.sigma_range = *sigma_range;
  if (sigma_bearing) params.noise.sigma_bearing = *sigma_bearing;
  // The names are those of kinds.h, as in the configuration; the values are set in the
  // parameter structs directly.
  Status s = Status::success();
  if (!segmenter.empty() && !fromString(segmenter, params.segmenter.kind))
    s = Status::error(StatusCode::invalid_parameter,
                      "--segmenter: unknown segmenter '" + segmenter +
                          "' (known: " + kindNames<SegmenterKind>() + ")");
  if (ellipses) params.circles.ellipses = true;
  if (s.ok()) s = kindOption("--line-fit", "lines.method", line_fit, params.lines.method);
  if (s.ok())
    s = kindOption("--classifier", "segmentation.classifier", classifier,
                   params.segmentation.classifier);
  if (s.ok()) s = kindOption("--circle-fit", "circles.method", circle_fit, params.circles.method);
  if (!s.ok()) return s;
  if (!sensor_pose.empty()) {
    double v[3];
    if (!parseNumberList(sensor_pose, 3, v))
      return Status::error(StatusCode::invalid_parameter,
                           "--sensor-pose: '" + sensor_pose +
                               "' is not X,Y,THETA_DEG (three numbers, e.g. 0.3,0,180)");
    params.cloud.sensor_pose = std::array<double, 3>{v[0], v[1], deg2rad(v[2])};
  }
  if (cloud_step) params.cloud.angle_increment = deg2rad(*cloud_step);
  if (median) params.preprocess.median_window = *median;
  if (deskew) params.preprocess.deskew = true;
  s = params.validate();
  if (!s.ok() && median && s.message.find("median_window") != std::string::npos)
    return Status::error(s.code, "--median: " + s.message);
  return s;
}

void InputOptions::add(CLI::App& cmd) {
  cmd.add_option(
      "--format", format,
      "input format: auto (default: from extension and content), pcd, carmen, bag, csv, mcap, db3");
  cmd.add_option("--topic", topic,
                 "ROS bags: the sensor_msgs/LaserScan topic (default: every LaserScan topic)");
  cmd.add_flag("--keep-going", keep_going,
               "skip bad scans and read on (default: a bad scan ends its file)");
}

Status buildSettings(const ParamOptions& param_options, const InputOptions& input_options,
                     LandmarkParams& params, io::ReadOptions& read) {
  Status s = param_options.build(params);
  if (s.ok()) s = input_options.build(read);
  return s;
}

int usageError(const Status& s) {
  std::cerr << "scanfeat: " << printable(s.message) << "\n";
  return 2;
}

Status InputOptions::build(io::ReadOptions& o) const {
  o.topic = topic;
  if (!io::formatFromName(format, o.format))
    return Status::error(
        StatusCode::invalid_parameter,
        "--format: unknown format '" + format + "' (auto, pcd, carmen, bag, csv, mcap, db3)");
  return Status::success();
}

int expandInputs(const std::vector<std::string>& inputs, std::vector<std::string>& files) {
  files.clear();
  int problems = 0;
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(in, ec)) {
        // Every extension a format has, but .txt: a directory's notes are often .txt files.
        if (e.is_regular_file() && e.path().extension() != ".txt" &&
            io::formatFromExtension(e.path().string()) != io::InputFormat::automatic)
          found.push_back(e.path().string());
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) {
        reportError(in, "directory contains no .pcd, .log, .clf, .bag, .mcap, .db3 or .csv files");
        ++problems;
      }
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(in);  // missing files are reported when read, in input order
    }
  }
  rememberInputs(files);
  return problems;
}

namespace {
struct StopReading {};  // thrown from the reader's callback when the run is to stop
}  // namespace

int forEachScan(const std::vector<std::string>& files, const io::ReadOptions& read, bool keep_going,
                const std::function<void(io::ScanInput&)>& fn, const std::function<bool()>& stop) {
  int problems = 0;
  io::ReadOptions o = read;
  o.defer_parsing = false;
  if (stop) o.stop = stop;
  auto each = [&](io::ScanInput& in) {
    if (stop && stop()) throw StopReading{};
    fn(in);
  };
  for (const auto& f : files) {
    if (stop && stop()) break;
    bool stopped = false;
    Status s;
    try {
      s = io::readScans(f, o, each, [&](const std::string& pos, const std::string& why) {
        reportError(pos, why);
        ++problems;
        if (!keep_going) {
          reportError(f, "stopped at the first bad scan (--keep-going reads on)");
          stopped = true;
        }
        return keep_going;
      });
    } catch (const StopReading&) {
      break;
    }
    if (!s.ok() && !stopped) {
      reportError(f, s.message);
      ++problems;
    }
  }
  return problems;
}

Status extractInput(ScanExtractor& ex, io::ScanInput& in, const std::optional<Twist>& twist,
                    Landmarks& out, double& time_us) {
  const Status built = buildInputScan(ex, in, twist);
  // A huge input (10^6 beams: 8 MB of ranges, 32 MB of cloud) is not needed once its scan is
  // built: give it back before the pipeline's buffers grow beside it.
  if (in.record.ranges.capacity() > kReuseBeams) std::vector<double>().swap(in.record.ranges);
  if (in.cloud && in.cloud->points.capacity() > kReuseBeams)
    decltype(in.cloud->points)().swap(in.cloud->points);
  const Status s = ex.extractBuilt(built, out);
  time_us = ex.lastTimeUs();
  return s;
}

Status buildInputScan(ScanExtractor& ex, const io::ScanInput& in,
                      const std::optional<Twist>& twist) {
  return in.polar() ? ex.buildScan(in.record, twist) : ex.buildScan(*in.cloud, twist);
}

namespace {
double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

Progress::Progress(const std::vector<std::string>& files) {
  enabled_ = isatty(STDERR_FILENO) != 0;
  for (const auto& f : files) {
    std::error_code ec;
    const auto sz = fs::file_size(f, ec);
    sizes_.push_back(ec ? 0.0 : static_cast<double>(sz));
    total_ += sizes_.back();
  }
  t0_ = nowSeconds();
}

void Progress::fileStarted(std::size_t i) {
  done_before_ = 0.0;
  for (std::size_t k = 0; k < i && k < sizes_.size(); ++k) done_before_ += sizes_[k];
}

void Progress::update(long scans, long offset) {
  scans_ = scans;
  if (!enabled_) return;
  const double t = nowSeconds();
  if (last_ >= 0 && t - last_ < 0.1) return;
  last_ = t;
  const double el = t - t0_,
               frac = total_ > 0 ? std::min(1.0, (done_before_ + offset) / total_) : 0.0;
  const double rate = el > 0 ? scans / el : 0.0;
  if (frac > 0.01)
    std::fprintf(stderr, "\r%ld scans  %.0f scans/s  %3.0f %%  ETA %.0f s   ", scans, rate,
                 100 * frac, el * (1 - frac) / frac);
  else
    std::fprintf(stderr, "\r%ld scans  %.0f scans/s   ", scans, rate);
}

void Progress::finish() {
  if (!enabled_ || last_ < 0) return;
  const double el = nowSeconds() - t0_;
  std::fprintf(stderr, "\r%ld scans in %.1f s (%.0f scans/s)            \n", scans_, el,
               el > 0 ? scans_ / el : 0.0);
}

Status parseSegmenterList(const std::string& text, std::vector<SegmenterParams::Kind>& kinds) {
  kinds.clear();
  if (text == "all") {
    kinds = allKinds<SegmenterKind>();
    return Status::success();
  }
  std::stringstream ss(text);
  std::string name;
  while (std::getline(ss, name, ',')) {
    SegmenterParams::Kind k;
    if (!fromString(name, k)) {
      std::string allowed;
      allowed = kindNames<SegmenterKind>();
      return Status::error(StatusCode::invalid_parameter,
                           "unknown segmenter '" + name + "' (known: " + allowed + ", all)");
    }
    kinds.push_back(k);
  }
  if (kinds.empty()) return Status::error(StatusCode::invalid_parameter, "no segmenter given");
  return Status::success();
}

std::string pictureName(const io::ScanInput& in, std::set<std::string>& used) {
  std::string base = in.source + "-" + std::to_string(in.index);
  for (char& c : base)
    if (c == '/' || c == ':' || c == ' ' || c == '\\' || c == '#' || c == '?' || c == '%') c = '_';
  std::string name = base + ".png";
  for (int k = 2; !used.insert(name).second; ++k) name = base + "-" + std::to_string(k) + ".png";
  return name;
}

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void onInterrupt(int sig) {
  g_interrupted = 1;
  std::signal(sig, SIG_DFL);  // a second signal ends the process at once
}
}  // namespace

void installInterruptHandler() {
  // Without SA_RESTART: a read or an open that blocks (a FIFO without a writer, a slow pipe)
  // returns with EINTR, so the first signal stops the run even when no scan completes.
  struct sigaction sa {};
  sa.sa_handler = onInterrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool interrupted() { return g_interrupted != 0; }

namespace {
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return d[b.size()];
}

// The closest of `names` to `word`, or "" when none is close.
std::string closest(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& n : names) {
    const std::size_t d = n.rfind(word, 0) == 0 && word.size() >= 3 ? 1 : editDistance(word, n);
    if (d < best_d) best_d = d, best = n;
  }
  return best;
}
}  // namespace

void suggest(const CLI::App& app, int argc, char** argv) {
  std::vector<std::string> commands;
  const CLI::App* sub = nullptr;
  for (const CLI::App* c : app.get_subcommands({})) commands.push_back(c->get_name());
  for (int i = 1; i < argc && !sub; ++i)
    for (const CLI::App* c : app.get_subcommands({}))
      if (c->get_name() == argv[i]) sub = c;
  if (!sub) {
    if (argc < 2 || argv[1][0] == '-') return;
    const std::string guess = closest(argv[1], commands);
    std::cerr << "scanfeat: unknown command '" << printable(argv[1]) << "'"
              << (guess.empty() ? "" : "; did you mean '" + guess + "'?") << " (commands: ";
    for (std::size_t k = 0; k < commands.size(); ++k) std::cerr << (k ? ", " : "") << commands[k];
    std::cerr << ")\n";
    return;
  }
  std::vector<std::string> options;
  for (const CLI::Option* o : sub->get_options())
    for (const auto& l : o->get_lnames()) options.push_back("--" + l);
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0) continue;
    a = a.substr(0, a.find('='));
    if (std::find(options.begin(), options.end(), a) != options.end()) continue;
    const std::string guess = closest(a, options);
    if (!guess.empty())
      std::cerr << "scanfeat: " << printable(a) << ": did you mean " << guess << "?\n";
  }
}

void reportError(const std::string& file, const std::string& message) {
  std::cerr << "scanfeat: " << printable(file) << ": " << printable(message) << "\n";
}

}  // namespace app
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/io/carmen.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>

#include "line_reader.h"
#include "stream_readers.h"
#include "scanfeat/math.h"
#include "scanfeat/scan.h"

namespace scanfeat {
namespace io {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Whitespace tokens of a line, as views into it (no copy: parsing is the reader's hot path).
void tokenize(std::string_view line, std::vector<std::string_view>& tok) {
  tok.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i == n) break;
    const std::size_t b = i;
    while (i < n && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    tok.push_back(line.substr(b, i - b));
  }
}

bool number(std::string_view s, double& v) {
  // std::from_chars rejects a leading '+', which some loggers write.
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v);
}

bool count(std::string_view s, std::size_t& n) {
  double v;
  if (!number(s, v) || v < 0 || v > static_cast<double>(kMaxScanBeams) || v != std::floor(v))
    return false;
  n = static_cast<std::size_t>(v);
  return true;
}

bool triple(const std::vector<std::string_view>& t, std::size_t at, std::array<double, 3>& out) {
  for (int k = 0; k < 3; ++k)
    if (!number(t[at + k], out[k])) return false;
  return true;
}

// Ranges t[at .. at+n) into r.ranges; at or beyond max_range, or <= 0, is a no-return.
bool ranges(const std::vector<std::string_view>& t, std::size_t at, std::size_t n, double max_range,
            LaserScanRecord& r, std::string& why) {
  r.ranges.resize(n);
  double v;
  for (std::size_t i = 0; i < n; ++i) {
    if (!number(t[at + i], v)) {
      why = "range " + std::to_string(i) + " is not a number";
      return false;
    }
    r.ranges[i] = (v > 0 && v < max_range) ? v : kNaN;
  }
  return true;
}

// FLASER / RLASER: n r_1..r_n x y theta odom_x odom_y odom_theta timestamp [host logger_ts].
// Bearings start at -90 deg; step 180/n deg, or 180/(n-1) for 181 and 361 beams.
bool parseFlaser(const std::vector<std::string_view>& t, const CarmenOptions& o, LaserScanRecord& r,
                 std::string& why) {
  std::size_t n;
  if (t.size() < 2 || !count(t[1], n) || n == 0) {
    why = "bad beam count";
    return false;
  }
  if (t.size() < 2 + n + 7) {
    why = "line ends before its " + std::to_string(n) + " ranges, poses and time stamp";
    return false;
  }
  if (!ranges(t, 2, n, o.max_range, r, why)) return false;
  std::array<double, 3> pose, odom;
  double ts;
  if (!triple(t, 2 + n, pose)) {
    why = "bad laser pose";
    return false;
  }
  if (!triple(t, 2 + n + 3, odom)) {
    why = "bad odometry pose";
    return false;
  }
  if (!number(t[2 + n + 6], ts)) {
    why = "bad time stamp";
    return false;
  }
  r.pose = pose;
  r.odometry = odom;
  r.velocity.reset();
  r.stamp = ts;
  r.angle_min = -kPi / 2;
  r.angle_increment = (n == 181 || n == 361) ? kPi / (n - 1) : kPi / n;
  r.time_increment = 0.0;
  r.frame_id.clear();
  r.intensities.clear();
  return true;
}

// The header shared by RAWLASERn and ROBOTLASERn: laser_type start_angle fov resolution
// max_range accuracy remission_mode n r_1..r_n m rem_1..rem_m. Returns the index after the
// remissions.
bool parseLaserHeader(const std::vector<std::string_view>& t, LaserScanRecord& r, std::size_t& next,
                      std::string& why) {
  double v[7];
  if (t.size() < 9) {
    why = "line too short";
    return false;
  }
  for (int k = 1; k <= 7; ++k)
    if (!number(t[k], v[k - 1])) {
      why = "bad header field " + std::to_string(k);
      return false;
    }
  const double start = v[1], fov = v[2], res = v[3], max_range = v[4];
  std::size_t n, m;
  if (!count(t[8], n) || n == 0) {
    why = "bad beam count";
    return false;
  }
  if (t.size() < 9 + n + 1) {
    why = "line ends before its " + std::to_string(n) + " ranges";
    return false;
  }
  if (!(max_range > 0)) {
    why = "maximum range must be > 0";
    return false;
  }
  if (!ranges(t, 9, n, max_range, r, why)) return false;
  if (!count(t[9 + n], m)) {
    why = "bad remission count";
    return false;
  }
  next = 9 + n + 1 + m;
  r.angle_min = start;
  r.angle_increment = n > 1 ? (std::fabs(res) > 0 ? res : fov / (n - 1)) : res;
  if (!(r.angle_increment > 0) || r.angle_increment > 2 * kPi) {
    why = "angular resolution must be in (0, 2 pi]";
    return false;
  }
  r.time_increment = 0.0;
  r.frame_id.clear();
  // Remissions, when there is one per beam, are the scan's intensities.
  r.intensities.clear();
  if (m == n && t.size() >= next) {
    r.intensities.resize(m);
    for (std::size_t k = 0; k < m; ++k) {
      double rem = 0.0;
      r.intensities[k] = number(t[9 + n + 1 + k], rem) ? static_cast<float>(rem) : std::nanf("");
    }
  }
  r.pose.reset();
  r.odometry.reset();
  r.velocity.reset();
  return true;
}

// RAWLASERn <header> timestamp host logger_ts.
bool parseRawLaser(const std::vector<std::string_view>& t, LaserScanRecord& r, std::string& why) {
  std::size_t next;
  if (!parseLaserHeader(t, r, next, why)) return false;
  double ts;
  if (t.size() < next + 1 || !number(t[next], ts)) {
    why = "bad or missing time stamp";
    return false;
  }
  r.stamp = ts;
  return true;
}

// ROBOTLASERn <header> laser_pose(3) robot_pose(3) tv rv forward_safety side_safety turn_axis
// timestamp host logger_ts.
bool parseRobotLaser(const std::vector<std::string_view>& t, LaserScanRecord& r, std::string& why) {
  std::size_t base;
  if (!parseLaserHeader(t, r, base, why)) return false;
  if (t.size() < base + 12) {
    why = "line ends before its poses and time stamp";
    return false;
  }
  std::array<double, 3> pose, robot;
  double tv, rv, ts;
  if (!triple(t, base, pose)) {
    why = "bad laser pose";
    return false;
  }
  if (!triple(t, base + 3, robot)) {
    why = "bad robot pose";
    return false;
  }
  if (!number(t[base + 6], tv) || !number(t[base + 7], rv)) {
    why = "bad velocities";
    return false;
  }
  if (!number(t[base + 11], ts)) {
    why = "bad time stamp";
    return false;
  }
  r.pose = pose;
  r.odometry = robot;
  r.velocity = std::array<double, 2>{tv, rv};
  r.stamp = ts;
  return true;
}

enum class Kind { none, flaser, rawlaser, robotlaser };

Kind kindOf(std::string_view w) {
  if (w == "FLASER" || w == "RLASER") return Kind::flaser;
  if (w.size() == 9 && w.substr(0, 8) == "RAWLASER" && w[8] >= '1' && w[8] <= '4')
    return Kind::rawlaser;
  if (w.size() == 11 && w.substr(0, 10) == "ROBOTLASER" && (w[10] == '1' || w[10] == '2'))
    return Kind::robotlaser;
  return Kind::none;
}

}  // namespace

bool isCarmenLaserLine(std::string_view line) {
  std::size_t i = 0;
  while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
  std::size_t e = i;
  while (e < line.size() && line[e] != ' ' && line[e] != '\t' && line[e] != '\r') ++e;
  return kindOf(line.substr(i, e - i)) != Kind::none;
}

namespace {
// Tokens of the line being parsed, reused from line to line; a huge line's (10^6 beams: 16 MB)
// are given back once it is parsed, so that they do not stay beside the scan they made.
struct LineTokens {
  std::vector<std::string_view>& tok;
  ~LineTokens() {
    if (tok.capacity() > kReuseBeams) std::vector<std::string_view>().swap(tok);
  }
};
}  // namespace

CarmenLine parseCarmenLine(std::string_view line, const CarmenOptions& options,
                           LaserScanRecord& rec, std::string& why) {
  thread_local std::vector<std::string_view> tok;
  if (line.empty() || line[0] == '#') return CarmenLine::other;
  const LineTokens keep{tok};
  tokenize(line, tok);
  if (tok.empty()) return CarmenLine::other;
  const Kind kind = kindOf(tok[0]);
  bool ok = false;
  switch (kind) {
    case Kind::none: return CarmenLine::other;
    case Kind::flaser: ok = parseFlaser(tok, options, rec, why); break;
    case Kind::rawlaser: ok = parseRawLaser(tok, rec, why); break;
    case Kind::robotlaser: ok = parseRobotLaser(tok, rec, why); break;
  }
  if (!ok) {
    why = std::string(tok[0]) + ": " + why;
    return CarmenLine::bad;
  }
  rec.type = std::string(tok[0]);
  return CarmenLine::laser;
}

Status readCarmenLog(const std::string& path,
                     const std::function<void(const LaserScanRecord&)>& on_scan,
                     const std::function<bool(int, const std::string&)>& on_error,
                     const CarmenOptions& options) {
  LineReader f;
  if (!f.open(path)) return Status::error(StatusCode::io_error, "cannot open file");
  return readCarmenLines(f, on_scan, on_error, options);
}

Status readCarmenLines(LineReader& f, const std::function<void(const LaserScanRecord&)>& on_scan,
                       const std::function<bool(int, const std::string&)>& on_error,
                       const CarmenOptions& options) {
  std::string why;
  std::string_view line;
  bool too_long;
  int scans = 0, bad = 0;
  LaserScanRecord rec;
  while (f.next(line, too_long)) {
    const CarmenLine kind = too_long ? CarmenLine::bad : parseCarmenLine(line, options, rec, why);
    if (kind == CarmenLine::other) continue;
    if (kind == CarmenLine::bad) {
      ++bad;
      if (too_long) why = tooLongMessage();
      if (!on_error(f.lineNumber(), why)) return Status::success();
      continue;
    }
    rec.line = f.lineNumber();
    rec.offset = f.offset();
    on_scan(rec);
    ++scans;
  }
  if (f.error())
    return Status::error(StatusCode::io_error,
                         "read error after line " + std::to_string(f.lineNumber()));
  if (scans == 0 && bad == 0)
    return Status::error(
        StatusCode::io_error,
        "no laser messages (FLASER, RLASER, RAWLASER1-4, ROBOTLASER1-2) in the log");
  return Status::success();
}

std::string tooLongMessage() {
  return "line longer than " + std::to_string(kMaxLineBytes >> 20) + " MB (not read)";
}

void recordToCloud(const LaserScanRecord& rec, pcl::PointCloud<PointLaser>& cloud) {
  const std::size_t n = rec.ranges.size();
  cloud.resize(n);
  cloud.width = static_cast<std::uint32_t>(n);
  cloud.height = 1;
  cloud.is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    PointLaser& p = cloud[i];
    const double ph = rec.angle_min + rec.angle_increment * static_cast<double>(i),
                 r = rec.ranges[i];
    p.bearing = static_cast<float>(ph);
    p.intensity = 0.f;
    if (std::isfinite(r)) {
      p.x = static_cast<float>(r * std::cos(ph));
      p.y = static_cast<float>(r * std::sin(ph));
      p.z = 0.f;
      p.range = static_cast<float>(r);
    } else {
      p.x = p.y = p.z = p.range = nan;
    }
  }
}

}  // namespace io
}  // namespace scanfeat

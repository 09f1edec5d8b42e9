#include "scanfeat/io/carmen.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "scanfeat/math.h"

namespace scanfeat {
namespace io {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Whitespace tokens of a line, as views into it.
void tokenize(const std::string& line, std::vector<const char*>& tok, std::string& buf) {
  buf = line;
  tok.clear();
  char* p = buf.data();
  while (*p) {
    while (*p == ' ' || *p == '\t' || *p == '\r') *p++ = '\0';
    if (!*p) break;
    tok.push_back(p);
    while (*p && *p != ' ' && *p != '\t' && *p != '\r') ++p;
  }
}

bool number(const char* s, double& v) {
  char* end = nullptr;
  v = std::strtod(s, &end);
  return end != s && *end == '\0' && std::isfinite(v);
}

// FLASER / RLASER: n r_1..r_n x y theta odom_x odom_y odom_theta timestamp host logger_ts.
// Bearings start at -90 deg; step 180/n deg, or 180/(n-1) for 181 and 361 beams.
bool parseFlaser(const std::vector<const char*>& t, const CarmenOptions& o, LaserScanRecord& r, std::string& why) {
  double v;
  if (t.size() < 2 || !number(t[1], v) || v < 1 || v > 100000 || v != std::floor(v)) {
    why = "bad beam count";
    return false;
  }
  const std::size_t n = static_cast<std::size_t>(v);
  if (t.size() < 2 + n + 7) {
    why = "line ends before its " + std::to_string(n) + " ranges, pose and time stamp";
    return false;
  }
  r.ranges.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!number(t[2 + i], v)) {
      why = "range " + std::to_string(i) + " is not a number";
      return false;
    }
    r.ranges[i] = (v > 0 && v < o.max_range) ? v : kNaN;
  }
  double pose[3], ts;
  for (int k = 0; k < 3; ++k)
    if (!number(t[2 + n + k], pose[k])) {
      why = "bad laser pose";
      return false;
    }
  if (!number(t[2 + n + 6], ts)) {
    why = "bad time stamp";
    return false;
  }
  r.pose = std::array<double, 3>{pose[0], pose[1], pose[2]};
  r.stamp = ts;
  r.angle_min = -kPi / 2;
  r.angle_increment = (n == 181 || n == 361) ? kPi / (n - 1) : kPi / n;
  return true;
}

// ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode n r_1..r_n m
// rem_1..rem_m laser_pose(3) robot_pose(3) tv rv fs ss ta timestamp host logger_ts.
bool parseRobotLaser(const std::vector<const char*>& t, LaserScanRecord& r, std::string& why) {
  double v[8];
  if (t.size() < 9) {
    why = "line too short";
    return false;
  }
  for (int k = 1; k <= 8; ++k)
    if (!number(t[k], v[k - 1])) {
      why = "bad header field " + std::to_string(k);
      return false;
    }
  const double start = v[1], fov = v[2], res = v[3], max_range = v[4];
  if (v[7] < 1 || v[7] > 100000 || v[7] != std::floor(v[7])) {
    why = "bad beam count";
    return false;
  }
  const std::size_t n = static_cast<std::size_t>(v[7]);
  if (t.size() < 9 + n + 1) {
    why = "line ends before its " + std::to_string(n) + " ranges";
    return false;
  }
  r.ranges.resize(n);
  double x;
  for (std::size_t i = 0; i < n; ++i) {
    if (!number(t[9 + i], x)) {
      why = "range " + std::to_string(i) + " is not a number";
      return false;
    }
    r.ranges[i] = (x > 0 && x < max_range) ? x : kNaN;
  }
  double m;
  if (!number(t[9 + n], m) || m < 0 || m > 100000) {
    why = "bad remission count";
    return false;
  }
  const std::size_t base = 9 + n + 1 + static_cast<std::size_t>(m);
  if (t.size() < base + 14) {
    why = "line ends before its poses and time stamp";
    return false;
  }
  double pose[3], ts;
  for (int k = 0; k < 3; ++k)
    if (!number(t[base + k], pose[k])) {
      why = "bad laser pose";
      return false;
    }
  if (!number(t[base + 11], ts)) {
    why = "bad time stamp";
    return false;
  }
  r.pose = std::array<double, 3>{pose[0], pose[1], pose[2]};
  r.stamp = ts;
  r.angle_min = start;
  r.angle_increment = n > 1 ? (std::fabs(res) > 0 ? res : fov / (n - 1)) : res;
  if (!(r.angle_increment > 0)) {
    why = "angular resolution must be > 0";
    return false;
  }
  return true;
}

}  // namespace

Status readCarmenLog(const std::string& path, const std::function<void(const LaserScanRecord&)>& on_scan,
                     const std::function<void(int, const std::string&)>& on_error, const CarmenOptions& options) {
  std::ifstream f(path);
  if (!f) return Status::error(StatusCode::io_error, "cannot open file");
  std::string line, buf, why;
  std::vector<const char*> tok;
  int lineno = 0, scans = 0;
  LaserScanRecord rec;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    tokenize(line, tok, buf);
    if (tok.empty()) continue;
    const std::string type = tok[0];
    bool ok = false;
    if (type == "FLASER" || type == "RLASER") ok = parseFlaser(tok, options, rec, why);
    else if (type == "ROBOTLASER1") ok = parseRobotLaser(tok, rec, why);
    else continue;
    if (!ok) {
      on_error(lineno, type + ": " + why);
      continue;
    }
    rec.line = lineno;
    rec.type = type;
    on_scan(rec);
    ++scans;
  }
  if (scans == 0) return Status::error(StatusCode::io_error, "no laser messages (FLASER, RLASER, ROBOTLASER1) in the log");
  return Status::success();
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
    const double ph = rec.angle_min + rec.angle_increment * static_cast<double>(i), r = rec.ranges[i];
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

// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/io/csv.h"

#include <cctype>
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

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool parseDouble(std::string_view s, double& v) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

struct Geometry {
  bool has_min = false, has_inc = false, stamp_first = false;
  double angle_min = 0.0, angle_increment = 0.0;
};

// "# key = value" or "# key: value"; unknown keys are comments.
bool header(std::string_view line, Geometry& g, std::string& why) {
  line = trim(line.substr(1));
  const std::size_t sep = line.find_first_of("=:");
  if (sep == std::string_view::npos) return true;
  const std::string_view key = trim(line.substr(0, sep)), val = trim(line.substr(sep + 1));
  double v = 0.0;
  const bool angle = key == "angle_min" || key == "angle_increment" || key == "angle_min_deg" ||
                     key == "angle_increment_deg";
  if (angle && (!parseDouble(val, v) || !std::isfinite(v))) {
    why = std::string(key) + " is not a number";
    return false;
  }
  if (key == "angle_min" || key == "angle_min_deg") {
    g.angle_min = key == "angle_min" ? v : deg2rad(v);
    g.has_min = true;
  } else if (key == "angle_increment" || key == "angle_increment_deg") {
    g.angle_increment = key == "angle_increment" ? v : deg2rad(v);
    if (!(g.angle_increment > 0) || g.angle_increment > 2 * kPi) {
      why = std::string(key) + " must be in (0, 2 pi]";
      return false;
    }
    g.has_inc = true;
  } else if (key == "stamp") {
    if (val != "first" && val != "none") {
      why = "stamp must be 'first' or 'none'";
      return false;
    }
    g.stamp_first = val == "first";
  }
  return true;
}

}  // namespace

Status readRangeFile(const std::string& path,
                     const std::function<void(const LaserScanRecord&)>& on_scan,
                     const std::function<bool(int, const std::string&)>& on_error) {
  LineReader f;
  if (!f.open(path)) return Status::error(StatusCode::io_error, "cannot open file");
  return readRangeLines(f, on_scan, on_error);
}

Status readRangeLines(LineReader& f, const std::function<void(const LaserScanRecord&)>& on_scan,
                      const std::function<bool(int, const std::string&)>& on_error) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Geometry g;
  LaserScanRecord rec;
  rec.type = "ranges";
  std::string why;
  std::string_view line;
  bool too_long;
  int lineno = 0, scans = 0, bad = 0;
  auto fail = [&](const std::string& reason) {
    ++bad;
    return on_error(lineno, reason);
  };
  while (f.next(line, too_long)) {
    lineno = f.lineNumber();
    if (too_long) {
      if (!fail(tooLongMessage())) return Status::success();
      continue;
    }
    std::string_view s = trim(line);
    if (s.empty()) continue;
    if (s[0] == '#') {
      if (!header(s, g, why) && !fail(why)) return Status::success();
      continue;
    }
    rec.ranges.clear();
    rec.stamp.reset();
    bool ok = true;
    int column = 0;
    while (ok) {
      // A field ends at a comma or at white space; runs of white space are one separator.
      std::size_t e = 0;
      while (e < s.size() && s[e] != ',' && !std::isspace(static_cast<unsigned char>(s[e]))) ++e;
      const std::string_view field = s.substr(0, e);
      ++column;
      double v = nan;
      if (!field.empty() && field != "nan" && field != "NaN" && field != "inf" && field != "-") {
        if (!parseDouble(field, v)) {
          ok = false;
          why = "field " + std::to_string(column) + " ('" + std::string(field.substr(0, 20)) +
                "') is not a number";
          break;
        }
      }
      if (column == 1 && g.stamp_first) {
        if (!std::isfinite(v)) {
          ok = false;
          why = "the time stamp in field 1 is not a number";
          break;
        }
        rec.stamp = v;
      } else {
        if (rec.ranges.size() == kMaxScanBeams) {
          ok = false;
          why = "more ranges than a scan may have (" + std::to_string(kMaxScanBeams) + ")";
          break;
        }
        rec.ranges.push_back(std::isfinite(v) && v > 0 ? v : nan);
      }
      std::size_t p = e;
      while (p < s.size() && std::isspace(static_cast<unsigned char>(s[p]))) ++p;
      if (p < s.size() && s[p] == ',') {
        ++p;
        while (p < s.size() && std::isspace(static_cast<unsigned char>(s[p]))) ++p;
      } else if (p == s.size()) {
        break;
      }
      s.remove_prefix(p);
    }
    if (ok && rec.ranges.empty()) {
      ok = false;
      why = "no ranges";
    }
    if (!ok) {
      if (!fail(why)) return Status::success();
      continue;
    }
    const std::size_t n = rec.ranges.size();
    rec.angle_min = g.has_min ? g.angle_min : -kPi / 2;
    rec.angle_increment =
        g.has_inc ? g.angle_increment : ((n % 2 == 1 && n > 1) ? kPi / (n - 1) : kPi / n);
    rec.line = lineno;
    rec.offset = f.offset();
    rec.frame_id.clear();
    rec.intensities.clear();
    on_scan(rec);
    ++scans;
  }
  if (f.error())
    return Status::error(StatusCode::io_error, "read error after line " + std::to_string(lineno));
  if (scans == 0 && bad == 0)
    return Status::error(StatusCode::io_error, "no scans (no line of ranges)");
  return Status::success();
}

}  // namespace io
}  // namespace scanfeat

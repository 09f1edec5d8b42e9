// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/io/scan_reader.h"

#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <utility>

#include "line_reader.h"
#include "stream_readers.h"
#include "scanfeat/io/csv.h"
#include "scanfeat/io/pcd.h"
#include "scanfeat/io/ros2bag.h"
#include "scanfeat/io/rosbag.h"

namespace fs = std::filesystem;

namespace scanfeat {
namespace io {

bool formatFromName(const std::string& name, InputFormat& f) {
  if (name == "auto")
    f = InputFormat::automatic;
  else if (name == "pcd")
    f = InputFormat::pcd;
  else if (name == "carmen" || name == "log" || name == "clf")
    f = InputFormat::carmen;
  else if (name == "bag" || name == "rosbag")
    f = InputFormat::rosbag;
  else if (name == "csv" || name == "ranges" || name == "txt")
    f = InputFormat::ranges;
  else if (name == "mcap")
    f = InputFormat::mcap;
  else if (name == "db3" || name == "sqlite")
    f = InputFormat::db3;
  else
    return false;
  return true;
}

const char* formatName(InputFormat f) {
  switch (f) {
    case InputFormat::automatic: return "auto";
    case InputFormat::pcd: return "pcd";
    case InputFormat::carmen: return "carmen";
    case InputFormat::rosbag: return "bag";
    case InputFormat::ranges: return "csv";
    case InputFormat::mcap: return "mcap";
    case InputFormat::db3: return "db3";
  }
  return "?";
}

InputFormat formatFromExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".pcd") return InputFormat::pcd;
  if (ext == ".log" || ext == ".clf") return InputFormat::carmen;
  if (ext == ".bag") return InputFormat::rosbag;
  if (ext == ".csv" || ext == ".txt") return InputFormat::ranges;
  if (ext == ".mcap") return InputFormat::mcap;
  if (ext == ".db3") return InputFormat::db3;
  return InputFormat::automatic;
}

namespace {

constexpr std::size_t kHeadBytes = 511;  // what format detection looks at

// The first bytes of a stream, as many as detection looks at (fewer only at its end).
std::string readHead(std::FILE* f) {
  std::string h(kHeadBytes, '\0');
  std::size_t n = 0;
  while (n < h.size()) {
    const std::size_t k = std::fread(&h[n], 1, h.size() - n, f);
    if (k == 0) break;
    n += k;
  }
  h.resize(n);
  return h;
}

Status formatFromHead(const std::string& h, InputFormat& format) {
  format = InputFormat::automatic;
  if (h.compare(0, 13, "#ROSBAG V2.0\n") == 0)
    format = InputFormat::rosbag;
  else if (h.compare(0, 8, "\x89MCAP0\r\n") == 0)
    format = InputFormat::mcap;
  else if (h.compare(0, 16, std::string("SQLite format 3\0", 16)) == 0)
    format = InputFormat::db3;
  else if (h.find("\nVERSION") != std::string::npos || h.compare(0, 7, "VERSION") == 0 ||
           h.compare(0, 5, "# .PC") == 0)
    format = InputFormat::pcd;
  else {
    // The first line that is not a comment decides: a CARMEN keyword or numbers.
    std::size_t p = 0;
    while (p < h.size()) {
      std::size_t e = h.find('\n', p);
      if (e == std::string::npos) e = h.size();
      const std::string line = h.substr(p, e - p);
      p = e + 1;
      std::size_t b = line.find_first_not_of(" \t\r");
      if (b == std::string::npos || line[b] == '#') continue;
      if (std::isupper(static_cast<unsigned char>(line[b])))
        format = InputFormat::carmen;
      else if (std::isdigit(static_cast<unsigned char>(line[b])) || line[b] == '.' ||
               line[b] == '-' || line[b] == '+' || line[b] == 'n' || line[b] == 'i')
        format = InputFormat::ranges;
      break;
    }
    if (format == InputFormat::automatic && h.find_first_not_of(" \t\r\n") == std::string::npos)
      return Status::error(StatusCode::io_error, "empty file");
  }
  if (format == InputFormat::automatic)
    return Status::error(StatusCode::io_error,
                         "unrecognised format (expected PCD, a CARMEN log, a ROS 1 bag, a ROS 2 "
                         "bag (MCAP or .db3) or a range file; see --format)");
  return Status::success();
}

bool isRegularFile(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);  // follows symlinks (/dev/stdin to a pipe is not one)
}

}  // namespace

Status detectFormat(const std::string& path, InputFormat& format) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Status::error(StatusCode::io_error, "no such file");
  if (fs::is_directory(path, ec)) return Status::error(StatusCode::io_error, "is a directory");
  format = formatFromExtension(path);
  if (format != InputFormat::automatic) return Status::success();
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Status::error(StatusCode::io_error, "cannot open file");
  const std::string head = readHead(f);
  std::fclose(f);
  return formatFromHead(head, format);
}

std::string ScanInput::position() const {
  if (line > 0) return path + ":" + std::to_string(line);
  return path;
}

Status completeScan(ScanInput& in, const ReadOptions& o) {
  if (in.raw.empty()) return Status::success();
  std::string why;
  const CarmenLine k = parseCarmenLine(in.raw, o.carmen, in.record, why);
  in.raw.clear();
  if (k != CarmenLine::laser)
    return Status::error(StatusCode::io_error, k == CarmenLine::bad ? why : "not a laser message");
  in.record.line = in.line;
  return Status::success();
}

namespace {

// CARMEN logs with deferral: only the keyword is looked at here, so the reading thread stays
// far ahead of the parsing ones.
Status readCarmenDeferred(
    LineReader& f, const std::string& path, ScanInput& in,
    const std::function<void(ScanInput&)>& on_scan,
    const std::function<bool(const std::string&, const std::string&)>& on_error) {
  std::string_view line;
  bool too_long;
  int scans = 0, bad = 0;
  while (f.next(line, too_long)) {
    if (too_long) {
      ++bad;
      if (!on_error(path + ":" + std::to_string(f.lineNumber()), tooLongMessage()))
        return Status::success();
      continue;
    }
    if (!isCarmenLaserLine(line)) continue;
    in.raw.assign(line.data(), line.size());
    in.line = f.lineNumber();
    in.record.offset = f.offset();
    on_scan(in);
    ++in.index;
    ++scans;
  }
  in.raw.clear();
  if (f.error())
    return Status::error(StatusCode::io_error,
                         "read error after line " + std::to_string(f.lineNumber()));
  if (scans == 0 && bad == 0)
    return Status::error(
        StatusCode::io_error,
        "no laser messages (FLASER, RLASER, RAWLASER1-4, ROBOTLASER1-2) in the log");
  return Status::success();
}

}  // namespace

void takeScan(ScanInput& in, ScanInput& taken) {
  std::swap(taken, in);
  in.path = taken.path;
  in.source = taken.source;
  in.index = taken.index;
  in.cloud.reset();
}

Status readScans(const std::string& path, const ReadOptions& o,
                 const std::function<void(ScanInput&)>& on_scan,
                 const std::function<bool(const std::string&, const std::string&)>& on_error) {
  InputFormat format = o.format;
  // A pipe, a terminal or a device can be read once only: detection peeks at the one open
  // stream, and the text reader that follows gets those bytes back.
  LineReader once;
  bool opened = false;
  {
    std::error_code ec;
    if (!fs::exists(path, ec)) return Status::error(StatusCode::io_error, "no such file");
    if (fs::is_directory(path, ec)) return Status::error(StatusCode::io_error, "is a directory");
  }
  if (format == InputFormat::automatic) format = formatFromExtension(path);
  const bool regular = isRegularFile(path);
  if (format == InputFormat::automatic) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return Status::error(StatusCode::io_error, "cannot open file");
    const std::string head = readHead(f);
    Status s = formatFromHead(head, format);
    if (!s.ok() || regular) {
      std::fclose(f);
      if (!s.ok()) return s;
    } else {
      once.adopt(f, head);
      opened = true;
    }
  }
  const bool bag =
      format == InputFormat::rosbag || format == InputFormat::mcap || format == InputFormat::db3;
  if (!regular && (format == InputFormat::pcd || bag))
    return Status::error(StatusCode::io_error,
                         std::string(format == InputFormat::pcd ? "a PCD file" : "a bag") +
                             " cannot be read from a pipe or a device (it is read in several "
                             "passes): give the file itself");
  if (!opened && (format == InputFormat::carmen || format == InputFormat::ranges)) {
    if (!once.open(path)) return Status::error(StatusCode::io_error, "cannot open file");
  }
  once.setStop(o.stop ? &o.stop : nullptr);
  ScanInput in;
  in.path = path;
  in.source = fs::path(path).filename().string();
  auto line_error = [&](int line, const std::string& why) {
    return on_error(path + ":" + std::to_string(line), why);
  };
  auto polar = [&](const LaserScanRecord& rec) {
    in.record = rec;
    in.line = rec.line;
    on_scan(in);
    ++in.index;
  };
  switch (format) {
    case InputFormat::pcd: {
      in.cloud.reset(new pcl::PointCloud<PointLaser>);
      Status s = readScanPcd(path, *in.cloud);
      if (!s.ok()) return s;
      on_scan(in);
      return Status::success();
    }
    case InputFormat::carmen:
    case InputFormat::ranges: {
      Status s = format == InputFormat::ranges ? readRangeLines(once, polar, line_error)
                 : o.defer_parsing ? readCarmenDeferred(once, path, in, on_scan, on_error)
                                   : readCarmenLines(once, polar, line_error, o.carmen);
      if (once.stopped()) return Status::error(StatusCode::io_error, "interrupted");
      return s;
    }
    case InputFormat::rosbag:
    case InputFormat::mcap:
    case InputFormat::db3: {
      std::map<std::string, int> per_topic;
      const std::string file = in.source;
      auto scan = [&](const LaserScanRecord& rec) {
        in.record = rec;
        in.source = file + ":" + rec.type;
        in.index = per_topic[rec.type]++;
        in.line = 0;
        on_scan(in);
      };
      auto error = [&](const std::string& where, const std::string& why) {
        return on_error(path + " (" + where + ")", why);
      };
      if (format == InputFormat::mcap) return readMcap(path, o.topic, scan, error);
      if (format == InputFormat::db3) return readRosbag2Sqlite(path, o.topic, scan, error);
      return readRosbag(path, o.topic, scan, [&](long offset, const std::string& why) {
        return error("byte " + std::to_string(offset), why);
      });
    }
    case InputFormat::automatic: break;
  }
  return Status::error(StatusCode::io_error, "unrecognised format");
}

}  // namespace io
}  // namespace scanfeat

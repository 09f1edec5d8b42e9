// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/io/rosbag.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <bzlib.h>

#include "decompress.h"
#include "scanfeat/laser_scan.h"
#include "scanfeat/scan.h"

namespace scanfeat {
namespace io {

namespace {

// A record: header fields (name -> bytes) and the data's place in the buffer.
struct Record {
  std::map<std::string, std::string> fields;
  std::size_t data = 0, size = 0;
  bool truncated =
      false;  ///< the header is whole but the data runs past the end (size: what is there)
};

template <typename T>
bool get(const std::string& bytes, T& v) {
  if (bytes.size() != sizeof(T)) return false;
  std::memcpy(&v, bytes.data(), sizeof(T));
  return true;
}

// Parse the record at `pos` in buf[0, end); false (with a reason) if it does not fit.
bool readRecord(const char* buf, std::size_t pos, std::size_t end, Record& r, std::string& why) {
  auto u32 = [&](std::size_t at, std::uint32_t& v) {
    if (at + 4 > end) return false;
    std::memcpy(&v, buf + at, 4);
    return true;
  };
  std::uint32_t hlen, dlen;
  if (!u32(pos, hlen) || pos + 4 + std::size_t(hlen) + 4 > end) {
    why = "record header runs past the end";
    return false;
  }
  r.fields.clear();
  std::size_t p = pos + 4, hend = pos + 4 + hlen;
  while (p < hend) {
    std::uint32_t flen;
    if (!u32(p, flen) || p + 4 + flen > hend) {
      why = "header field runs past the record header";
      return false;
    }
    const char* f = buf + p + 4;
    const char* eq = static_cast<const char*>(std::memchr(f, '=', flen));
    if (!eq) {
      why = "header field without '='";
      return false;
    }
    r.fields.emplace(std::string(f, eq), std::string(eq + 1, f + flen));
    p += 4 + flen;
  }
  r.truncated = false;
  if (!u32(hend, dlen) || hend + 4 + std::size_t(dlen) > end) {
    why = "record data runs past the end";
    if (hend + 4 <= end) {
      r.data = hend + 4;
      r.size = end - r.data;
      r.truncated = true;
    }
    return false;
  }
  r.data = hend + 4;
  r.size = dlen;
  return true;
}

// A compressed chunk's records; `size` is the uncompressed size its header gives.
Status decompressChunk(const std::string& compression, const char* data, std::size_t n,
                       std::uint32_t size, std::vector<char>& out) {
  // Chunks are written at a few hundred kB to a few MB; a header claiming more is not trusted
  // with the memory.
  constexpr std::uint32_t kMaxChunk = 256u << 20;
  if (size > kMaxChunk)
    return Status::error(StatusCode::invalid_input,
                         "compressed chunk of " + std::to_string(size) +
                             " bytes uncompressed, more than a chunk may have (256 MB)");
  out.resize(size);
  std::size_t got = 0;
  if (compression == "bz2") {
    unsigned int len = size;
    const int rc = BZ2_bzBuffToBuffDecompress(out.data(), &len, const_cast<char*>(data),
                                              static_cast<unsigned int>(n), 0, 0);
    if (rc != BZ_OK)
      return Status::error(StatusCode::invalid_input,
                           "bz2 chunk does not decompress (" +
                               std::string(rc == BZ_OUTBUFF_FULL ? "larger than its size field"
                                           : rc == BZ_DATA_ERROR_MAGIC ? "not bz2 data"
                                                                       : "corrupt data") +
                               ")");
    got = len;
  } else if (compression == "lz4") {
    Status s = decompressLz4Frame(data, n, out.data(), out.size(), got);
    if (!s.ok()) return Status::error(s.code, "lz4 chunk " + s.message);
  } else {
    return Status::error(
        StatusCode::invalid_input,
        "chunk compressed with '" + compression + "' (a ROS bag's chunks are none, bz2 or lz4)");
  }
  if (got != size)
    return Status::error(StatusCode::invalid_input, "chunk decompresses to " + std::to_string(got) +
                                                        " bytes, its header says " +
                                                        std::to_string(size));
  return Status::success();
}

// sensor_msgs/LaserScan: Header(seq, stamp, frame_id), 7 float32, ranges[], intensities[].
bool parseLaserScan(const char* d, std::size_t n, LaserScan& msg, std::string& why) {
  std::size_t p = 0;
  auto take = [&](void* out, std::size_t len) {
    if (p + len > n) return false;
    std::memcpy(out, d + p, len);
    p += len;
    return true;
  };
  std::uint32_t seq, sec, nsec, flen;
  if (!take(&seq, 4) || !take(&sec, 4) || !take(&nsec, 4) || !take(&flen, 4) || p + flen > n) {
    why = "truncated LaserScan header";
    return false;
  }
  msg.frame_id.assign(d + p, flen);
  p += flen;
  float f[7];
  if (!take(f, sizeof(f))) {
    why = "truncated LaserScan angles";
    return false;
  }
  auto floats = [&](std::vector<float>& v, const char* what) {
    std::uint32_t count;
    if (!take(&count, 4)) {
      why = std::string("LaserScan ") + what + " run past the message";
      return false;
    }
    if (!laserScanArrayFits(count, n - p, what, why)) return false;
    v.resize(count);
    if (count > 0) std::memcpy(v.data(), d + p, std::size_t(count) * 4);
    p += std::size_t(count) * 4;
    return true;
  };
  if (!floats(msg.ranges, "ranges")) return false;
  // Intensities may be missing from a hand-made message: then there are none.
  if (p == n)
    msg.intensities.clear();
  else if (!floats(msg.intensities, "intensities"))
    return false;
  msg.stamp = sec + 1e-9 * nsec;
  setLaserScanFloats(msg, f);
  return true;
}

}  // namespace

Status readRosbag(const std::string& path, const std::string& topic,
                  const std::function<void(const LaserScanRecord&)>& on_scan,
                  const std::function<bool(long, const std::string&)>& on_error) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) return Status::error(StatusCode::io_error, "cannot open file");
  const std::streamoff size = f.tellg();
  if (size < 13) return Status::error(StatusCode::io_error, "not a ROS bag (file too short)");
  // The whole file is read once; the bags this reads are scan logs of a few MB to a few GB.
  std::vector<char> buf(static_cast<std::size_t>(size));
  f.seekg(0);
  if (!f.read(buf.data(), size)) return Status::error(StatusCode::io_error, "read error");
  if (std::memcmp(buf.data(), "#ROSBAG V2.0\n", 13) != 0)
    return Status::error(StatusCode::io_error, "not a ROS bag 2.0 (no '#ROSBAG V2.0' line)");
  std::map<std::uint32_t, std::pair<std::string, bool>> conns;  // id -> (topic, is LaserScan)
  int scans = 0;
  LaserScan msg;
  LaserScanRecord rec;
  std::string why;
  bool stopped = false;
  std::vector<char> inflated;  // the chunk being read, decompressed
  auto report = [&](std::size_t pos, const std::string& reason) {
    if (!on_error(static_cast<long>(pos), reason)) stopped = true;
  };
  // Records of one level: the file, or the inside of a chunk. A bag's chunks hold messages and
  // connections, never chunks: one inside a chunk is an error, so the depth the input can make
  // this go to is one. `at` is the chunk's file offset inside a compressed chunk (offsets
  // there are not the file's), else npos.
  constexpr std::size_t npos = static_cast<std::size_t>(-1);
  std::function<bool(const char*, std::size_t, std::size_t, bool, std::size_t)> walk =
      [&](const char* b, std::size_t pos, std::size_t end, bool in_chunk, std::size_t at) {
        auto where = [&](std::size_t p) { return at == npos ? p : at; };
        Record r;
        while (pos < end && !stopped) {
          if (!readRecord(b, pos, end, r, why)) {
            // A chunk cut short (a truncated file) still holds the complete messages before
            // the cut.
            std::uint8_t cut_op = 0;
            if (r.truncated && !in_chunk && get(r.fields["op"], cut_op) && cut_op == 0x05) {
              if (r.fields["compression"] == "none") walk(b, r.data, r.data + r.size, true, npos);
              if (!stopped) report(pos, "chunk runs past the end of the file (truncated bag)");
              return false;
            }
            report(where(pos), why);
            return false;
          }
          std::uint8_t op = 0;
          if (!get(r.fields["op"], op)) {
            report(where(pos), "record without an op code");
            return false;
          }
          if (op == 0x05) {  // chunk
            const std::string comp = r.fields["compression"];
            std::uint32_t size = 0;
            if (in_chunk) {
              report(where(pos), "chunk inside a chunk (not a valid ROS bag)");
              return false;
            }
            if (comp == "none") {
              walk(b, r.data, r.data + r.size, true, npos);
            } else if (!get(r.fields["size"], size)) {
              report(pos, "compressed chunk without its size");
            } else if (Status d = decompressChunk(comp, b + r.data, r.size, size, inflated);
                       !d.ok()) {
              report(pos, d.message);
            } else {
              walk(inflated.data(), 0, inflated.size(), true, pos);
            }
          } else if (op == 0x07) {  // connection: data is the connection header
            std::uint32_t id;
            Record c;
            if (!get(r.fields["conn"], id)) {
              report(where(pos), "connection record without an id");
            } else {
              // Re-read the data as header fields (type, md5sum, ...).
              std::vector<char> tmp(4 + r.size + 4, 0);
              const std::uint32_t len = static_cast<std::uint32_t>(r.size);
              std::memcpy(tmp.data(), &len, 4);
              std::memcpy(tmp.data() + 4, b + r.data, r.size);
              std::string w;
              const bool ok = readRecord(tmp.data(), 0, tmp.size(), c, w);
              const bool laser = ok && c.fields["type"] == "sensor_msgs/LaserScan";
              conns[id] = {r.fields["topic"], laser};
            }
          } else if (op == 0x02) {  // message data
            std::uint32_t id;
            if (get(r.fields["conn"], id)) {
              auto it = conns.find(id);
              if (it != conns.end() && it->second.second &&
                  (topic.empty() || topic == it->second.first)) {
                Status ok = parseLaserScan(b + r.data, r.size, msg, why)
                                ? laserScanToRecord(msg, rec)
                                : Status::error(StatusCode::invalid_input, why);
                if (ok.ok()) {
                  rec.type = it->second.first;
                  rec.line = 0;
                  rec.offset = static_cast<long>(where(pos));
                  on_scan(rec);
                  ++scans;
                } else {
                  report(where(pos), it->second.first + ": " + ok.message);
                }
              }
            }
          }
          pos = r.data + r.size;
        }
        return true;
      };
  walk(buf.data(), 13, buf.size(), false, npos);
  if (scans == 0 && !stopped) {
    if (topic.empty())
      return Status::error(StatusCode::io_error, "no sensor_msgs/LaserScan messages in the bag");
    // Say which topics the bag does have, so that a wrong --topic can be corrected.
    std::set<std::string> lasers;
    for (const auto& c : conns)
      if (c.second.second) lasers.insert(c.second.first);
    std::string list;
    for (const auto& t : lasers) list += (list.empty() ? "" : ", ") + t;
    return Status::error(StatusCode::io_error,
                         "no sensor_msgs/LaserScan messages on topic " + topic +
                             (list.empty() ? std::string(" (the bag has no LaserScan topic)")
                                           : " (the bag's LaserScan topics: " + list + ")"));
  }
  return Status::success();
}

}  // namespace io
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/io/ros2bag.h"

#include <sqlite3.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include "decompress.h"
#include "scanfeat/scan.h"

namespace scanfeat {
namespace io {

namespace {

constexpr const char* kLaserScan2 = "sensor_msgs/msg/LaserScan";

// Reads little-endian (or, for CDR, either-endian) values from a byte range; every read is
// checked, and a failed one leaves the cursor failed.
struct Cursor {
  const unsigned char* p;
  std::size_t n, at = 0;
  bool big_endian = false;
  bool ok = true;

  bool need(std::size_t k) {
    if (!ok || k > n - at) ok = false;
    return ok;
  }
  template <typename T>
  T get() {
    T v{};
    if (!need(sizeof(T))) return v;
    unsigned char b[sizeof(T)];
    std::memcpy(b, p + at, sizeof(T));
    if (big_endian)
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    std::memcpy(&v, b, sizeof(T));
    at += sizeof(T);
    return v;
  }
  // CDR aligns a value of size k to a multiple of k from the start of the payload (`origin`).
  void align(std::size_t k, std::size_t origin) {
    const std::size_t rel = at - origin, pad = (k - rel % k) % k;
    if (need(pad)) at += pad;
  }
  std::string str(std::size_t len) {
    if (!need(len)) return {};
    std::string s(reinterpret_cast<const char*>(p + at), len);
    at += len;
    return s;
  }
};

// The LaserScans of a bag's topics, and the topic list for a message on a wrong --topic.
struct TopicFilter {
  const std::string& wanted;
  std::set<std::string> lasers;
  bool accepts(const std::string& topic) const { return wanted.empty() || wanted == topic; }
  Status none() const {
    if (wanted.empty() || lasers.empty())
      return Status::error(StatusCode::io_error,
                           "no sensor_msgs/msg/LaserScan messages in the bag");
    std::string list;
    for (const auto& t : lasers) list += (list.empty() ? "" : ", ") + t;
    return Status::error(StatusCode::io_error, "no sensor_msgs/msg/LaserScan messages on topic " +
                                                   wanted +
                                                   " (the bag's LaserScan topics: " + list + ")");
  }
};

}  // namespace

bool parseLaserScanCdr(const unsigned char* data, std::size_t n, LaserScan& msg, std::string& why) {
  if (n < 4) {
    why = "message shorter than its CDR header";
    return false;
  }
  // Encapsulation: 0x00 0x00 big-endian CDR, 0x00 0x01 little-endian CDR.
  if (data[0] != 0 || data[1] > 1) {
    why = "not plain CDR (encapsulation " + std::to_string(data[0]) + "," +
          std::to_string(data[1]) + ")";
    return false;
  }
  Cursor c{data, n, 4};
  c.big_endian = data[1] == 0;
  const std::size_t origin = 4;
  const std::int32_t sec = c.get<std::int32_t>();
  const std::uint32_t nsec = c.get<std::uint32_t>();
  const std::uint32_t flen = c.get<std::uint32_t>();
  std::string frame = c.str(flen);
  if (!c.ok) {
    why = "truncated LaserScan header";
    return false;
  }
  if (!frame.empty() && frame.back() == '\0') frame.pop_back();  // CDR strings end in a NUL
  msg.frame_id = frame;
  c.align(4, origin);
  float f[7];
  for (float& v : f) v = c.get<float>();
  if (!c.ok) {
    why = "truncated LaserScan angles";
    return false;
  }
  auto floats = [&](std::vector<float>& v, const char* what) {
    c.align(4, origin);
    const std::uint32_t count = c.get<std::uint32_t>();
    if (!c.ok) {
      why = std::string("LaserScan ") + what + " run past the message";
      return false;
    }
    if (!laserScanArrayFits(count, c.n - c.at, what, why)) return false;
    v.resize(count);
    for (std::uint32_t i = 0; i < count; ++i) v[i] = c.get<float>();
    return true;
  };
  if (!floats(msg.ranges, "ranges")) return false;
  if (c.at == c.n)
    msg.intensities.clear();
  else if (!floats(msg.intensities, "intensities"))
    return false;
  msg.stamp = sec + 1e-9 * nsec;
  setLaserScanFloats(msg, f);
  return true;
}

namespace {

// The records of an MCAP file or of one of its chunks.
class McapReader {
 public:
  McapReader(const std::string& topic, const std::function<void(const LaserScanRecord&)>& on_scan,
             const BagErrorHandler& on_error)
      : filter_{topic, {}}, on_scan_(on_scan), on_error_(on_error) {}

  // Records in [begin, begin + n); `chunk_at`: the file offset of the enclosing chunk (offsets
  // inside a compressed chunk are not the file's), or npos at the top level. False once reading
  // has to stop.
  bool walk(const unsigned char* b, std::size_t n, std::size_t file_offset, std::size_t chunk_at) {
    Cursor c{b, n};
    while (c.at < n && !stopped_) {
      const std::size_t start = c.at;
      const std::size_t where = chunk_at == npos ? file_offset + start : chunk_at;
      const std::uint8_t op = c.get<std::uint8_t>();
      const std::uint64_t len = c.get<std::uint64_t>();
      if (!c.ok || len > n - c.at) {
        report(where, "record runs past the end" + std::string(chunk_at == npos
                                                                   ? " of the file (truncated MCAP)"
                                                                   : " of its chunk"));
        return false;
      }
      Cursor r{b + c.at, static_cast<std::size_t>(len)};
      const std::size_t body = file_offset + c.at;
      c.at += static_cast<std::size_t>(len);
      if (op == 0x0F || op == 0x02) return true;  // data end, footer: the summary follows
      if (!record(op, r, where, body, chunk_at)) return false;
    }
    return !stopped_;
  }

  int scans() const { return scans_; }
  bool stopped() const { return stopped_; }
  const TopicFilter& filter() const { return filter_; }

 private:
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  void report(std::size_t at, const std::string& why) {
    if (!on_error_("byte " + std::to_string(at), why)) stopped_ = true;
  }

  bool record(std::uint8_t op, Cursor& r, std::size_t where, std::size_t body,
              std::size_t chunk_at) {
    auto string = [&r]() { return r.str(r.get<std::uint32_t>()); };
    if (op == 0x03) {  // schema
      const std::uint16_t id = r.get<std::uint16_t>();
      const std::string name = string();
      if (!r.ok) return bad(where, "truncated schema record");
      schemas_[id] = name;
    } else if (op == 0x04) {  // channel
      const std::uint16_t id = r.get<std::uint16_t>(), schema = r.get<std::uint16_t>();
      const std::string topic = string(), encoding = string();
      if (!r.ok) return bad(where, "truncated channel record");
      auto s = schemas_.find(schema);
      const bool laser = s != schemas_.end() && s->second == kLaserScan2 && encoding == "cdr";
      channels_[id] = {topic, laser};
      if (laser) filter_.lasers.insert(topic);
    } else if (op == 0x05) {  // message
      const std::uint16_t channel = r.get<std::uint16_t>();
      r.get<std::uint32_t>();  // sequence
      r.get<std::uint64_t>();  // log time
      r.get<std::uint64_t>();  // publish time
      if (!r.ok) return bad(where, "truncated message record");
      auto ch = channels_.find(channel);
      if (ch != channels_.end() && ch->second.second && filter_.accepts(ch->second.first))
        message(r.p + r.at, r.n - r.at, ch->second.first, where);
    } else if (op == 0x06) {  // chunk
      if (chunk_at != npos) return bad(where, "chunk inside a chunk (not a valid MCAP file)");
      chunk(r, where, body);
    }
    return !stopped_;
  }

  bool bad(std::size_t where, const std::string& why) {
    report(where, why);
    return false;
  }

  void message(const unsigned char* d, std::size_t n, const std::string& topic, std::size_t where) {
    std::string why;
    Status s = parseLaserScanCdr(d, n, msg_, why) ? laserScanToRecord(msg_, rec_)
                                                  : Status::error(StatusCode::invalid_input, why);
    if (!s.ok()) {
      report(where, topic + ": " + s.message);
      return;
    }
    rec_.type = topic;
    rec_.line = 0;
    rec_.offset = static_cast<long>(where);
    on_scan_(rec_);
    ++scans_;
  }

  void chunk(Cursor& r, std::size_t where, std::size_t body) {
    r.get<std::uint64_t>();  // message start time
    r.get<std::uint64_t>();  // message end time
    const std::uint64_t size = r.get<std::uint64_t>();
    const std::uint32_t crc = r.get<std::uint32_t>();  // of the uncompressed records; 0 = none
    const std::string compression = r.str(r.get<std::uint32_t>());
    const std::uint64_t len = r.get<std::uint64_t>();
    if (!r.ok || len > r.n - r.at) {
      report(where, "truncated chunk record");
      return;
    }
    const unsigned char* data = r.p + r.at;
    const std::size_t n = static_cast<std::size_t>(len);
    auto crcMatches = [crc](const unsigned char* d, std::size_t k) {
      return crc == 0 || crc32(0, d, static_cast<uInt>(k)) == crc;
    };
    if (compression.empty()) {
      if (!crcMatches(data, n)) {
        report(where, "chunk fails its CRC (damaged)");
        return;
      }
      walk(data, n, body + r.at, npos);
      return;
    }
    constexpr std::uint64_t kMaxChunk = 256u << 20;  // as for ROS 1 chunks (rosbag.cpp)
    if (size > kMaxChunk) {
      report(where, "chunk of " + std::to_string(size) +
                        " bytes uncompressed, more than a chunk may have (256 MB)");
      return;
    }
    inflated_.resize(static_cast<std::size_t>(size));
    std::size_t got = 0;
    const char* src = reinterpret_cast<const char*>(data);
    char* dst = reinterpret_cast<char*>(inflated_.data());
    Status s = compression == "lz4" ? decompressLz4Frame(src, n, dst, inflated_.size(), got)
               : compression == "zstd"
                   ? decompressZstd(src, n, dst, inflated_.size(), got)
                   : Status::error(StatusCode::invalid_input, "compressed with '" + compression +
                                                                  "' (MCAP chunks are read "
                                                                  "uncompressed, lz4 or zstd)");
    if (s.ok() && got != size)
      s = Status::error(StatusCode::invalid_input, "decompresses to " + std::to_string(got) +
                                                       " bytes, its header says " +
                                                       std::to_string(size));
    if (s.ok() && !crcMatches(inflated_.data(), got))
      s = Status::error(StatusCode::invalid_input, "fails its CRC (damaged)");
    if (!s.ok()) {
      report(where, "chunk " + s.message);
      return;
    }
    // A chunk inside is refused before it is inflated, so inflated_ stays as it is here.
    walk(inflated_.data(), got, 0, where);
  }

  TopicFilter filter_;
  const std::function<void(const LaserScanRecord&)>& on_scan_;
  const BagErrorHandler& on_error_;
  std::map<std::uint16_t, std::string> schemas_;
  std::map<std::uint16_t, std::pair<std::string, bool>> channels_;  // id -> (topic, LaserScan)
  std::vector<unsigned char> inflated_;
  LaserScan msg_;
  LaserScanRecord rec_;
  int scans_ = 0;
  bool stopped_ = false;
};

}  // namespace

Status readMcap(const std::string& path, const std::string& topic,
                const std::function<void(const LaserScanRecord&)>& on_scan,
                const BagErrorHandler& on_error) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) return Status::error(StatusCode::io_error, "cannot open file");
  const std::streamoff size = f.tellg();
  static const unsigned char kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  if (size < 8) return Status::error(StatusCode::io_error, "not an MCAP file (file too short)");
  // The whole file is read once, as for ROS 1 bags.
  std::vector<unsigned char> buf(static_cast<std::size_t>(size));
  f.seekg(0);
  if (!f.read(reinterpret_cast<char*>(buf.data()), size))
    return Status::error(StatusCode::io_error, "read error");
  if (std::memcmp(buf.data(), kMagic, 8) != 0)
    return Status::error(StatusCode::io_error, "not an MCAP file (no MCAP magic)");
  McapReader reader(topic, on_scan, on_error);
  reader.walk(buf.data() + 8, buf.size() - 8, 8, static_cast<std::size_t>(-1));
  if (reader.scans() == 0 && !reader.stopped()) return reader.filter().none();
  return Status::success();
}

Status readRosbag2Sqlite(const std::string& path, const std::string& topic,
                         const std::function<void(const LaserScanRecord&)>& on_scan,
                         const BagErrorHandler& on_error) {
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
  std::unique_ptr<sqlite3, decltype(&sqlite3_close)> db(raw, &sqlite3_close);
  if (rc != SQLITE_OK)
    return Status::error(StatusCode::io_error,
                         std::string("cannot open as SQLite: ") + sqlite3_errstr(rc));
  auto prepare = [&](const char* sql, sqlite3_stmt** st) {
    return sqlite3_prepare_v2(db.get(), sql, -1, st, nullptr) == SQLITE_OK;
  };
  auto sqlError = [&](const std::string& what) {
    return Status::error(StatusCode::io_error,
                         "not a rosbag2 database (" + what + ": " + sqlite3_errmsg(db.get()) + ")");
  };
  using Statement = std::unique_ptr<sqlite3_stmt, decltype(&sqlite3_finalize)>;
  sqlite3_stmt* st = nullptr;
  if (!prepare("SELECT id, name, type, serialization_format FROM topics", &st))
    return sqlError("topics");
  Statement topics(st, &sqlite3_finalize);
  TopicFilter filter{topic, {}};
  std::map<std::int64_t, std::string> wanted;  // topic id -> name
  int step;
  while ((step = sqlite3_step(topics.get())) == SQLITE_ROW) {
    auto text = [&](int col) {
      const unsigned char* t = sqlite3_column_text(topics.get(), col);
      return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
    };
    const std::string name = text(1);
    if (text(2) != kLaserScan2 || text(3) != "cdr") continue;
    filter.lasers.insert(name);
    if (filter.accepts(name)) wanted[sqlite3_column_int64(topics.get(), 0)] = name;
  }
  if (step != SQLITE_DONE) return sqlError("topics");
  if (wanted.empty()) return filter.none();
  if (!prepare("SELECT id, topic_id, data FROM messages ORDER BY timestamp, id", &st))
    return sqlError("messages");
  Statement messages(st, &sqlite3_finalize);
  LaserScan msg;
  LaserScanRecord rec;
  int scans = 0;
  while ((step = sqlite3_step(messages.get())) == SQLITE_ROW) {
    auto t = wanted.find(sqlite3_column_int64(messages.get(), 1));
    if (t == wanted.end()) continue;
    const std::int64_t id = sqlite3_column_int64(messages.get(), 0);
    const auto* data = static_cast<const unsigned char*>(sqlite3_column_blob(messages.get(), 2));
    const std::size_t n = static_cast<std::size_t>(sqlite3_column_bytes(messages.get(), 2));
    std::string why;
    Status s = data && parseLaserScanCdr(data, n, msg, why)
                   ? laserScanToRecord(msg, rec)
                   : Status::error(StatusCode::invalid_input, data ? why : "empty message");
    if (!s.ok()) {
      if (!on_error("message id " + std::to_string(id), t->second + ": " + s.message))
        return Status::success();
      continue;
    }
    rec.type = t->second;
    rec.line = 0;
    rec.offset = static_cast<long>(id);
    on_scan(rec);
    ++scans;
  }
  if (step != SQLITE_DONE) return sqlError("messages");
  if (scans == 0)
    return Status::error(StatusCode::io_error,
                         "no sensor_msgs/msg/LaserScan messages on " +
                             (topic.empty() ? std::string("its LaserScan topics") : topic));
  return Status::success();
}

}  // namespace io
}  // namespace scanfeat

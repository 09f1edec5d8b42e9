// SPDX-License-Identifier: BSD-3-Clause
// Writes a small ROS 1 bag (format 2.0, one uncompressed chunk) for the tests: 5
// sensor_msgs/LaserScan messages on /front_scan (a wall at 2 m, 181 beams over 180 deg, one
// no-return beam) and 2 messages of another type on /odom. With --nested N the chunk is
// wrapped in N further chunks (a hostile bag: chunks never hold chunks).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace {
using Bytes = std::string;
void u32(Bytes& b, std::uint32_t v) { b.append(reinterpret_cast<const char*>(&v), 4); }
void f32(Bytes& b, float v) { b.append(reinterpret_cast<const char*>(&v), 4); }
Bytes field(const std::string& name, const Bytes& value) {
  Bytes f;
  u32(f, static_cast<std::uint32_t>(name.size() + 1 + value.size()));
  return f + name + "=" + value;
}
Bytes le32(std::uint32_t v) {
  Bytes b;
  u32(b, v);
  return b;
}
Bytes record(const Bytes& header, const Bytes& data) {
  Bytes r;
  u32(r, static_cast<std::uint32_t>(header.size()));
  r += header;
  u32(r, static_cast<std::uint32_t>(data.size()));
  return r + data;
}
Bytes connection(std::uint32_t id, const std::string& topic, const std::string& type) {
  const Bytes h = field("op", Bytes(1, '\x07')) + field("conn", le32(id)) + field("topic", topic);
  const Bytes d = field("topic", topic) + field("type", type) + field("md5sum", "0") +
                  field("message_definition", "");
  return record(h, d);
}
Bytes laserScan(std::uint32_t seq) {
  Bytes m;
  u32(m, seq);
  u32(m, 1000 + seq);  // stamp sec
  u32(m, 500000000);   // stamp nsec
  u32(m, 5);
  m += "laser";
  const int n = 181;
  const float amin = -1.5707963f, inc = 3.14159265f / (n - 1);
  for (float v : {amin, -amin, inc, 0.0f, 0.1f, 0.05f, 8.0f}) f32(m, v);
  u32(m, n);
  for (int i = 0; i < n; ++i) {
    const double ph = amin + inc * i, c = std::cos(ph);
    f32(m, i == 90    ? 0.0f
           : c > 0.25 ? static_cast<float>(2.0 / c)
                      : 100.0f);  // 0 and 100: no return
  }
  u32(m, 0);  // no intensities
  return m;
}
Bytes message(std::uint32_t conn, std::uint32_t sec, const Bytes& data) {
  const Bytes h = field("op", Bytes(1, '\x02')) + field("conn", le32(conn)) +
                  field("time", le32(sec) + le32(0));
  return record(h, data);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: write_test_bag OUT.bag [--nested N]\n";
    return 2;
  }
  const int nested = argc >= 4 && std::string(argv[2]) == "--nested" ? std::stoi(argv[3]) : 0;
  Bytes chunk = connection(0, "/front_scan", "sensor_msgs/LaserScan") +
                connection(1, "/odom", "nav_msgs/Odometry");
  for (std::uint32_t k = 0; k < 5; ++k) {
    chunk += message(0, 1000 + k, laserScan(k));
    if (k < 2) chunk += message(1, 1000 + k, Bytes(16, '\0'));
  }
  const Bytes bag_header = record(
      field("op", Bytes(1, '\x03')) + field("conn_count", le32(2)) + field("chunk_count", le32(1)),
      Bytes(100, ' '));
  auto chunkRecord = [](const Bytes& data) {
    return record(field("op", Bytes(1, '\x05')) + field("compression", "none") +
                      field("size", le32(static_cast<std::uint32_t>(data.size()))),
                  data);
  };
  Bytes chunk_rec = chunkRecord(chunk);
  for (int k = 0; k < nested; ++k) chunk_rec = chunkRecord(chunk_rec);
  std::ofstream f(argv[1], std::ios::binary);
  f << "#ROSBAG V2.0\n"
    << bag_header << chunk_rec << connection(0, "/front_scan", "sensor_msgs/LaserScan");
  return f ? 0 : 1;
}

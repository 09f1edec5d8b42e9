// SPDX-License-Identifier: BSD-3-Clause
// Input formats: CARMEN message types, range files, format detection, ROS 1 and ROS 2 bags.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <algorithm>

#include <gtest/gtest.h>

#include "scanfeat/io/carmen.h"
#include "scanfeat/io/csv.h"
#include "scanfeat/io/scan_reader.h"
#include "scanfeat/laser_scan.h"
#include "scanfeat/math.h"

namespace scanfeat {
namespace {

namespace fs = std::filesystem;

std::string writeFile(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("scanfeat_readers_" + name);
  std::ofstream(p) << text;
  return p.string();
}

TEST(Carmen, ParsesEveryLaserMessageType) {
  io::CarmenOptions o;
  io::LaserScanRecord r;
  std::string why;
  // Old format: FLASER with laser and odometry poses; 81.83 is the no-return code.
  ASSERT_EQ(
      io::parseCarmenLine("FLASER 3 1.0 81.83 2.5 1 2 0.5 1.1 2.1 0.6 12.5 host 12.6", o, r, why),
      io::CarmenLine::laser)
      << why;
  EXPECT_EQ(r.ranges.size(), 3u);
  EXPECT_TRUE(std::isnan(r.ranges[1]));
  EXPECT_DOUBLE_EQ((*r.pose)[2], 0.5);
  EXPECT_DOUBLE_EQ((*r.odometry)[0], 1.1);
  EXPECT_DOUBLE_EQ(*r.stamp, 12.5);
  EXPECT_NEAR(r.angle_increment, kPi / 3, 1e-12);
  // New format: RAWLASER3 (no pose) and ROBOTLASER2 (poses and velocities).
  ASSERT_EQ(
      io::parseCarmenLine(
          "RAWLASER3 0 -1.5708 3.14159 0.0174533 30 0.01 0 2 1.5 40 0 7.25 host 7.3", o, r, why),
      io::CarmenLine::laser)
      << why;
  EXPECT_EQ(r.type, "RAWLASER3");
  EXPECT_FALSE(r.pose.has_value());
  EXPECT_TRUE(std::isnan(r.ranges[1]));  // beyond its own 30 m maximum
  EXPECT_NEAR(r.angle_increment, 0.0174533, 1e-9);
  ASSERT_EQ(io::parseCarmenLine("ROBOTLASER2 0 -1.5708 3.14159 0.0174533 81.9 0.01 0 2 1.5 2.5 0 "
                                "1 2 0.1 0.9 2 0.1 0.4 -0.2 0.5 0.3 0.2 99.5 host 99.6",
                                o, r, why),
            io::CarmenLine::laser)
      << why;
  EXPECT_DOUBLE_EQ((*r.velocity)[0], 0.4);
  EXPECT_DOUBLE_EQ((*r.velocity)[1], -0.2);
  EXPECT_DOUBLE_EQ(*r.stamp, 99.5);
  EXPECT_EQ(io::parseCarmenLine("ODOM 1 2 3 0 0 0 1.0 host 1.0", o, r, why), io::CarmenLine::other);
  EXPECT_EQ(io::parseCarmenLine("# comment", o, r, why), io::CarmenLine::other);
  EXPECT_EQ(io::parseCarmenLine("FLASER 3 1.0 2.0", o, r, why), io::CarmenLine::bad);
  EXPECT_NE(why.find("FLASER: line ends before"), std::string::npos);
  EXPECT_EQ(io::parseCarmenLine("FLASER 2 1.0 abc 1 2 0.5 1.1 2.1 0.6 12.5", o, r, why),
            io::CarmenLine::bad);
  EXPECT_NE(why.find("range 1 is not a number"), std::string::npos);
  ASSERT_EQ(io::parseCarmenLine("RAWLASER1 0 -1.5 3.1 0 30 0.01 0 2 1.5 2.5 0 5.0", o, r, why),
            io::CarmenLine::laser);
  EXPECT_NEAR(r.angle_increment, 3.1, 1e-12);  // no resolution given: the field of view over n - 1
  EXPECT_EQ(io::parseCarmenLine("RAWLASER1 0 -1.5 3.1 -1 30 0.01 0 2 1.5 2 0 5.0", o, r, why),
            io::CarmenLine::bad);
  EXPECT_NE(why.find("angular resolution"), std::string::npos);
}

TEST(RangeFile, HeaderStampsAndNoReturns) {
  const std::string path =
      writeFile("a.csv",
                "# angle_min_deg = -45\n# angle_increment_deg: 45\n# stamp = first\n"
                "10.5, 1.0, nan, 2.0\n"
                "11.5 1.5  0  3.0\n"
                "12.5, 1.0, x, 2.0\n");
  std::vector<io::LaserScanRecord> got;
  std::vector<std::string> errors;
  Status s = io::readRangeFile(
      path, [&](const io::LaserScanRecord& r) { got.push_back(r); },
      [&](int line, const std::string& why) {
        errors.push_back(std::to_string(line) + ": " + why);
        return true;
      });
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(got.size(), 2u);
  EXPECT_DOUBLE_EQ(*got[0].stamp, 10.5);
  ASSERT_EQ(got[0].ranges.size(), 3u);
  EXPECT_TRUE(std::isnan(got[0].ranges[1]));
  EXPECT_TRUE(std::isnan(got[1].ranges[1]));  // 0 = no return
  EXPECT_NEAR(got[0].angle_min, -kPi / 4, 1e-12);
  EXPECT_NEAR(got[0].angle_increment, kPi / 4, 1e-12);
  EXPECT_EQ(got[1].line, 5);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "6: field 3 ('x') is not a number");
  // Without a header: 180 degrees from -90, like FLASER.
  const std::string plain = writeFile("b.txt", "1 2 3 4 5\n");
  got.clear();
  ASSERT_TRUE(io::readRangeFile(
                  plain, [&](const io::LaserScanRecord& r) { got.push_back(r); },
                  [](int, const std::string&) { return true; })
                  .ok());
  EXPECT_NEAR(got[0].angle_min, -kPi / 2, 1e-12);
  EXPECT_NEAR(got[0].angle_increment, kPi / 4, 1e-12);
  const std::string bad = writeFile("c.csv", "# angle_increment = -1\n1 2\n");
  errors.clear();
  io::readRangeFile(
      bad, [](const io::LaserScanRecord&) {},
      [&](int line, const std::string& why) {
        errors.push_back(std::to_string(line) + ": " + why);
        return false;
      });
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("1: angle_increment must be in (0, 2 pi]"), std::string::npos);
}

TEST(ScanReader, RecognisesFormatsByExtensionAndContent) {
  io::InputFormat f;
  ASSERT_TRUE(
      io::detectFormat(writeFile("noext1", "# CARMEN log\nFLASER 1 1.0 0 0 0 0 0 0 1.0\n"), f)
          .ok());
  EXPECT_EQ(f, io::InputFormat::carmen);
  ASSERT_TRUE(io::detectFormat(writeFile("noext2", "1.0, 2.0, 3.0\n"), f).ok());
  EXPECT_EQ(f, io::InputFormat::ranges);
  ASSERT_TRUE(io::detectFormat(writeFile("noext3", "#ROSBAG V2.0\nxxxx"), f).ok());
  EXPECT_EQ(f, io::InputFormat::rosbag);
  ASSERT_TRUE(io::detectFormat(writeFile("noext4", "# .PCD v0.7\nVERSION 0.7\n"), f).ok());
  EXPECT_EQ(f, io::InputFormat::pcd);
  ASSERT_TRUE(io::detectFormat(writeFile("x.clf", "anything"), f).ok());
  EXPECT_EQ(f, io::InputFormat::carmen);
  EXPECT_NE(io::detectFormat(writeFile("noext5", "\x01\x02\x03 binary"), f)
                .message.find("unrecognised format"),
            std::string::npos);
  EXPECT_NE(io::detectFormat(writeFile("noext6", ""), f).message.find("empty file"),
            std::string::npos);
  EXPECT_NE(io::detectFormat("/nonexistent/scan", f).message.find("no such file"),
            std::string::npos);
}

TEST(ScanReader, DeferredCarmenScansMatchParsedOnes) {
  const std::string path = writeFile(
      "d.log",
      "PARAM robot x\nFLASER 3 1 2 3 0 0 0 0 0 0 1.0 h 1.0\n"
      "ODOM 0 0 0 0 0 0 1.5 h 1.5\nFLASER 3 4 5 6 0 0 0 0 0 0 2.0 h 2.0");  // no final newline
  io::ReadOptions o;
  std::vector<io::ScanInput> direct, deferred;
  auto fail = [](const std::string&, const std::string&) { return true; };
  ASSERT_TRUE(io::readScans(
                  path, o, [&](io::ScanInput& s) { direct.push_back(s); }, fail)
                  .ok());
  o.defer_parsing = true;
  ASSERT_TRUE(io::readScans(
                  path, o, [&](io::ScanInput& s) { deferred.push_back(s); }, fail)
                  .ok());
  ASSERT_EQ(direct.size(), 2u);
  ASSERT_EQ(deferred.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_FALSE(deferred[i].raw.empty());
    ASSERT_TRUE(io::completeScan(deferred[i], o).ok());
    EXPECT_EQ(deferred[i].record.ranges, direct[i].record.ranges);
    EXPECT_EQ(deferred[i].line, direct[i].line);
    EXPECT_EQ(deferred[i].record.offset, direct[i].record.offset);
    EXPECT_EQ(deferred[i].index, static_cast<int>(i));
  }
  EXPECT_EQ(direct[1].line, 4);
  EXPECT_EQ(direct[1].position(), path + ":4");
}

// The bags of test/data/bags were written by independent implementations
// (scripts/bag-fixtures/make_fixtures.mjs: @mcap/core, @foxglove/rosmsg*-serialization, sql.js,
// compressjs, lz4js, wasm-zstd) from the scans of scans.csv: each reads back scan for scan.
std::vector<io::ScanInput> readAll(const std::string& path, const std::string& topic = "") {
  io::ReadOptions o;
  o.topic = topic;
  std::vector<io::ScanInput> all;
  const Status s = io::readScans(
      path, o, [&](io::ScanInput& in) { all.push_back(in); },
      [&](const std::string& where, const std::string& why) {
        ADD_FAILURE() << where << ": " << why;
        return true;
      });
  EXPECT_TRUE(s.ok()) << path << ": " << s.message;
  return all;
}

const std::string kBags = std::string(SCANFEAT_SOURCE_DIR) + "/test/data/bags/";

TEST(Bags, EveryBagReadsAsItsRangeFile) {
  const auto csv = readAll(kBags + "scans.csv");
  ASSERT_EQ(csv.size(), 6u);
  for (const char* name : {"scans-bz2.bag", "scans-lz4.bag", "scans.mcap", "scans-lz4.mcap",
                           "scans-zstd.mcap", "scans.db3"}) {
    SCOPED_TRACE(name);
    const auto bag = readAll(kBags + name);
    ASSERT_EQ(bag.size(), csv.size());
    for (std::size_t k = 0; k < bag.size(); ++k) {
      const LaserScanRecord &a = bag[k].record, &b = csv[k].record;
      EXPECT_EQ(bag[k].source, std::string(name) + ":/scan");
      EXPECT_EQ(bag[k].index, static_cast<int>(k));
      ASSERT_EQ(a.ranges.size(), b.ranges.size());
      for (std::size_t i = 0; i < a.ranges.size(); ++i) {
        if (std::isnan(b.ranges[i]))
          EXPECT_TRUE(std::isnan(a.ranges[i])) << "scan " << k << " beam " << i;
        else
          EXPECT_EQ(a.ranges[i], b.ranges[i]) << "scan " << k << " beam " << i;
      }
      EXPECT_EQ(a.angle_min, b.angle_min);
      EXPECT_EQ(a.angle_increment, b.angle_increment);
      ASSERT_TRUE(a.stamp && b.stamp);
      EXPECT_NEAR(*a.stamp, *b.stamp, 1e-6);
      EXPECT_EQ(a.frame_id, "base_laser");
      EXPECT_EQ(a.intensities.size(), a.ranges.size());
      EXPECT_NEAR(a.time_increment, 1.0 / 75 / 360, 1e-9);
    }
  }
}

TEST(Bags, AWrongTopicListsTheBagsLaserScanTopics) {
  for (const char* name : {"scans-lz4.bag", "scans-zstd.mcap", "scans.db3"}) {
    SCOPED_TRACE(name);
    io::ReadOptions o;
    o.topic = "/laser";
    const Status s = io::readScans(
        kBags + name, o, [](io::ScanInput&) { FAIL(); },
        [](const std::string&, const std::string&) { return true; });
    EXPECT_FALSE(s.ok());
    EXPECT_NE(s.message.find("/scan"), std::string::npos) << s.message;
    EXPECT_EQ(readAll(kBags + name, "/scan").size(), 6u);
  }
}

// Corrupt compressed chunks and cut files are reported (never a crash or a silent success).
TEST(Bags, DamagedBagsAreReportedWithTheirPlace) {
  for (const char* name : {"scans-bz2.bag", "scans-lz4.bag", "scans-lz4.mcap", "scans-zstd.mcap"}) {
    SCOPED_TRACE(name);
    std::ifstream in(kBags + name, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Flip bytes in the middle of the first chunk's data; and cut the file in half.
    std::string flipped = bytes;
    const std::size_t at = std::string(name).find(".bag") != std::string::npos ? 4300 : 700;
    for (std::size_t i = at; i < at + 64; ++i) flipped[i] = static_cast<char>(~flipped[i]);
    for (const std::string& damaged : {flipped, bytes.substr(0, bytes.size() / 2)}) {
      const std::string path = writeFile(std::string("damaged_") + name, damaged);
      int errors = 0, scans = 0;
      io::ReadOptions o;
      io::readScans(
          path, o, [&](io::ScanInput&) { ++scans; },
          [&](const std::string& where, const std::string&) {
            EXPECT_NE(where.find("(byte "), std::string::npos) << where;
            ++errors;
            return true;
          });
      EXPECT_GE(errors, 1);
      EXPECT_LT(scans, 6);
    }
  }
}

// ROS semantics (laser_scan.h): limits, infinities, and a negative increment taken by reversing.
TEST(LaserScanMessage, RangeLimitsInfinitiesAndReversedBeams) {
  LaserScan m;
  m.angle_min = 0.5;
  m.angle_increment = -0.01;
  m.time_increment = 1e-4;
  m.range_min = 0.2;
  m.range_max = 10.0;
  m.frame_id = "laser_upside_down";
  const float inf = std::numeric_limits<float>::infinity(), nan = std::nanf("");
  m.ranges = {1.0f, 0.1f, 11.0f, inf, -inf, nan, 0.2f, 10.0f};
  m.intensities = {1, 2, 3, 4, 5, 6, 7, 8};
  LaserScanRecord r;
  ASSERT_TRUE(laserScanToRecord(m, r).ok());
  ASSERT_EQ(r.ranges.size(), 8u);
  // Reversed: record beam j is message beam 7 - j, bearings increasing.
  EXPECT_DOUBLE_EQ(r.angle_min, 0.5 - 0.07);
  EXPECT_DOUBLE_EQ(r.angle_increment, 0.01);
  EXPECT_DOUBLE_EQ(r.time_increment, -1e-4);
  EXPECT_EQ(r.ranges[7], 1.0);
  EXPECT_EQ(r.ranges[0], 10.0f);  // range_max itself is a return
  EXPECT_EQ(r.ranges[1], 0.2f);   // and so is range_min
  for (int j : {2, 3, 4, 5, 6}) EXPECT_TRUE(std::isnan(r.ranges[j])) << j;
  EXPECT_EQ(r.intensities, (std::vector<float>{8, 7, 6, 5, 4, 3, 2, 1}));
  EXPECT_EQ(r.frame_id, "laser_upside_down");
  // The same scan the right way up gives the same readings at the same bearings.
  LaserScan up = m;
  up.angle_min = 0.5 - 0.07;
  up.angle_increment = 0.01;
  std::reverse(up.ranges.begin(), up.ranges.end());
  std::reverse(up.intensities.begin(), up.intensities.end());
  LaserScanRecord u;
  ASSERT_TRUE(laserScanToRecord(up, u).ok());
  for (std::size_t j = 0; j < 8; ++j)
    EXPECT_TRUE(u.ranges[j] == r.ranges[j] || (std::isnan(u.ranges[j]) && std::isnan(r.ranges[j])));
  EXPECT_DOUBLE_EQ(u.time_increment, 1e-4);
  // Intensities that do not follow the ranges are dropped; a zero increment is refused.
  m.intensities = {1, 2};
  ASSERT_TRUE(laserScanToRecord(m, r).ok());
  EXPECT_TRUE(r.intensities.empty());
  m.angle_increment = 0;
  EXPECT_FALSE(laserScanToRecord(m, r).ok());
}

}  // namespace
}  // namespace scanfeat

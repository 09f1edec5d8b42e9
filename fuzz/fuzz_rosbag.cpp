// SPDX-License-Identifier: BSD-3-Clause
// ROS 1 bag reader (records, chunks, connections, LaserScan messages) and the pipeline.
#include "fuzz_common.h"
#include "scanfeat/io/rosbag.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace scanfeat;
  const std::string path = fuzz::asFile(data, size, ".bag");
  io::readRosbag(
      path, "",
      [](const io::LaserScanRecord& r) { fuzz::extract(r.ranges, r.angle_min, r.angle_increment); },
      [](long, const std::string&) { return true; });
  return 0;
}

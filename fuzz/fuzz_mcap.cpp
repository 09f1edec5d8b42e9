// SPDX-License-Identifier: BSD-3-Clause
// MCAP reader (records, chunks uncompressed / lz4 / zstd, CRCs, CDR LaserScans) and the
// pipeline.
#include "fuzz_common.h"
#include "scanfeat/io/ros2bag.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace scanfeat;
  const std::string path = fuzz::asFile(data, size, ".mcap");
  io::readMcap(
      path, "",
      [](const LaserScanRecord& r) { fuzz::extract(r.ranges, r.angle_min, r.angle_increment); },
      [](const std::string&, const std::string&) { return true; });
  return 0;
}

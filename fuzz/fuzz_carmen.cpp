// SPDX-License-Identifier: BSD-3-Clause
// CARMEN log reader (every message type), both reading modes, and the pipeline on what it reads.
#include "fuzz_common.h"
#include "scanfeat/io/carmen.h"
#include "scanfeat/io/scan_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace scanfeat;
  const std::string path = fuzz::asFile(data, size, ".log");
  io::readCarmenLog(
      path,
      [](const io::LaserScanRecord& r) { fuzz::extract(r.ranges, r.angle_min, r.angle_increment); },
      [](int, const std::string&) { return true; });
  io::ReadOptions o;
  o.defer_parsing = true;
  io::readScans(
      path, o, [&](io::ScanInput& in) { io::completeScan(in, o); },
      [](const std::string&, const std::string&) { return true; });
  return 0;
}

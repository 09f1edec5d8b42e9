// SPDX-License-Identifier: BSD-3-Clause
// Range-file reader (header keys, separators, no-returns) and the pipeline.
#include "fuzz_common.h"
#include "scanfeat/io/csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace scanfeat;
  const std::string path = fuzz::asFile(data, size, ".csv");
  io::readRangeFile(
      path,
      [](const io::LaserScanRecord& r) { fuzz::extract(r.ranges, r.angle_min, r.angle_increment); },
      [](int, const std::string&) { return true; });
  return 0;
}

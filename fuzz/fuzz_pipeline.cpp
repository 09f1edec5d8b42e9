// SPDX-License-Identifier: BSD-3-Clause
// The pipeline, every segmenter and the pre-processing on arbitrary range arrays: the first
// bytes choose the geometry and the value coding, the rest are ranges (raw doubles with NaN,
// +-inf, negative, huge and denormal values, or small integers for constant and alternating
// patterns).
#include <cstring>

#include "fuzz_common.h"
#include "scanfeat/math.h"
#include "scanfeat/preprocessing/preprocess.h"
#include "scanfeat/segmentation/segmenters.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace scanfeat;
  if (size < 4) return 0;
  const std::uint8_t mode = data[0], geo = data[1], pre = data[2], seg = data[3];
  data += 4;
  size -= 4;
  std::vector<double> r;
  if (mode & 1) {
    for (std::size_t i = 0; i + 8 <= size && r.size() < 5000; i += 8) {
      double v;
      std::memcpy(&v, data + i, 8);
      r.push_back(v);
    }
  } else {
    // One byte per beam: 0 no-return, 255 infinity, else a range in [0.05, 12.7] m.
    for (std::size_t i = 0; i < size && r.size() < 5000; ++i)
      r.push_back(data[i] == 0 ? std::nan("") : data[i] == 255 ? INFINITY : data[i] * 0.05);
  }
  if (r.empty()) return 0;
  const double incs[4] = {deg2rad(0.25), deg2rad(0.5), deg2rad(1.0), deg2rad(5.0)};
  const double inc = incs[geo & 3], amin = -0.5 * inc * r.size() + ((geo >> 2) & 7) * 0.3;
  Scan scan;
  if (!scanFromRanges(r, amin, inc, scan).ok()) return 0;
  LandmarkParams params;
  params.circles.ellipses = (geo & 0x80) != 0;
  params.segmenter.kind = allKinds<SegmenterKind>()[seg % allKinds<SegmenterKind>().size()];
  if (pre & 1) params.preprocess.median_window = 3 + 2 * ((pre >> 1) & 3);
  if (pre & 8) params.preprocess.range_bias = {0.01 * ((pre >> 4) & 3), -0.001};
  params.preprocess.deskew = (pre & 0x40) != 0;
  if (!params.validate().ok()) __builtin_trap();
  const Scan* use = &scan;
  Scan pre_scan;
  if (params.preprocess.enabled()) {
    const Twist t{1.5, 0.2, (pre & 0x80) ? 2.0 : -0.5};
    if (!preprocessScan(params.preprocess, scan, t, 1e-4, pre_scan).ok()) return 0;
    use = &pre_scan;
  }
  LandmarkPipeline pipeline;
  if (!pipeline.setParams(params).ok()) return 0;
  Landmarks lm;
  if (pipeline.run(*use, lm).ok()) fuzz::checkLandmarks(lm);
  BreakpointSegmentation out;
  SegmenterParams sp = params.segmenter;
  if (sp.validate(use->angle_increment).ok()) {
    runSegmenter(*use, sp, params.noise, out);
    for (const auto& c : out.clusters)
      if (c.first < 0 || c.last < c.first || c.last >= static_cast<int>(use->readings()))
        __builtin_trap();
  }
  return 0;
}

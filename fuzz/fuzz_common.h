// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Shared by the fuzz targets: the input as a file (the readers' entry points take paths), and
// checks that whatever the pipeline returns is well-formed.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "scanfeat/landmarks/landmark_pipeline.h"

namespace scanfeat {
namespace fuzz {

/// Write the input to a file of this process (extension as given) and return its path.
inline std::string asFile(const std::uint8_t* data, std::size_t size, const char* ext) {
  static const std::string path = "/tmp/scanfeat_fuzz_" + std::to_string(getpid()) + ext;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

/// A finding when a reported landmark has a non-finite parameter or covariance entry, or a
/// covariance that is not symmetric: the pipeline must fail cleanly instead.
inline void checkLandmarks(const Landmarks& lm) {
  auto cov = [](const auto& c) {
    if (!c.allFinite() ||
        (c - c.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1 + c.cwiseAbs().maxCoeff()))
      __builtin_trap();
  };
  for (const auto& l : lm.lines) {
    if (!std::isfinite(l.theta) || !std::isfinite(l.d) || l.d < 0 || !l.p0.allFinite() ||
        !l.p1.allFinite())
      __builtin_trap();
    cov(l.cov);
  }
  for (const auto& c : lm.circles) {
    if (!std::isfinite(c.xc) || !std::isfinite(c.yc) || !(c.rho > 0)) __builtin_trap();
    cov(c.cov);
  }
  for (const auto& e : lm.ellipses) {
    if (!std::isfinite(e.xc) || !std::isfinite(e.yc) || !(e.a > 0) || !(e.b > 0)) __builtin_trap();
    cov(e.cov);
  }
  for (const auto& c : lm.corners) {
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.alpha)) __builtin_trap();
    cov(c.cov);
  }
  for (const auto& e : lm.edges) {
    if (!std::isfinite(e.x) || !std::isfinite(e.y) || !std::isfinite(e.alpha)) __builtin_trap();
    cov(e.cov);
  }
}

/// Run the pipeline on polar readings; scans larger than `max_beams` are skipped (the readers
/// bound them; the fuzzer's time is better spent elsewhere).
inline void extract(const std::vector<double>& ranges, double angle_min, double inc,
                    std::size_t max_beams = 20000) {
  if (ranges.size() > max_beams) return;
  static LandmarkPipeline pipeline;
  Scan scan;
  if (!scanFromRanges(ranges, angle_min, inc, scan).ok()) return;
  Landmarks lm;
  if (pipeline.run(scan, lm).ok()) checkLandmarks(lm);
}

}  // namespace fuzz
}  // namespace scanfeat

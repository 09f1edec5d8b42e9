// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Internal: the loop shared by the distance-based segmenters.
#include "scanfeat/segmentation/adaptive_breakpoint.h"

namespace scanfeat {
namespace detail {

/// Clusters from a test on consecutive readings. split(j, k, beams_apart) decides whether readings
/// j and k = j + 1 (compact indices) lie across a discontinuity; gaps of more than max_gap_beams
/// no-returns always split.
template <typename Split>
void segmentByPairs(const Scan& scan, const BreakpointParams& common, Split split,
                    BreakpointSegmentation& out) {
  out.clear();
  const int m = static_cast<int>(scan.readings());
  if (m == 0) return;
  int start = 0;
  auto close = [&](int last) {
    if (last - start + 1 >= common.min_cluster_points) out.clusters.push_back({start, last});
  };
  for (int k = 1; k < m; ++k) {
    const int apart = scan.beam[k] - scan.beam[k - 1];
    if (apart - 1 > common.max_gap_beams || split(k - 1, k, apart)) {
      Breakpoint bp;
      bp.left = k - 1;
      bp.gap_beams = apart - 1;
      bp.nearer = scan.r[k - 1] < scan.r[k] ? Breakpoint::Nearer::left : Breakpoint::Nearer::right;
      out.breakpoints.push_back(bp);
      close(k - 1);
      start = k;
    }
  }
  close(m - 1);
}

inline double gap2(const Scan& s, int j, int k) {
  const double dx = s.x[k] - s.x[j], dy = s.y[k] - s.y[j];
  return dx * dx + dy * dy;
}

}  // namespace detail
}  // namespace scanfeat

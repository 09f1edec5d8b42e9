// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/visualization/scan_view.h"

namespace scanfeat {

void makeScanView(const Scan& scan, const BreakpointSegmentation& seg, const Landmarks& lm,
                  ScanView& view) {
  const std::size_t m = scan.readings();
  view.points.resize(m);
  view.segment.assign(m, -1);
  for (std::size_t k = 0; k < m; ++k) view.points[k] = Eigen::Vector2d(scan.x[k], scan.y[k]);
  for (std::size_t c = 0; c < seg.clusters.size(); ++c)
    for (int k = seg.clusters[c].first; k <= seg.clusters[c].last && k < static_cast<int>(m); ++k)
      view.segment[k] = static_cast<int>(c);
  view.landmarks = lm;
}

}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/segmentation/adaptive_breakpoint.h"

#include <cmath>
#include <sstream>

#include "scanfeat/math.h"
#include "pair_segmentation.h"

namespace scanfeat {

Status BreakpointParams::validate(double angle_increment) const {
  const double max_bridge = angle_increment * (max_gap_beams + 1);
  if (!(lambda > max_bridge) || !(lambda < kPi / 2)) {
    std::ostringstream os;
    os << "breakpoints.lambda must lie in (" << rad2deg(max_bridge)
       << ", 90) deg: above the angular separation the detector bridges (angular step x "
          "(max_gap_beams + 1)); got "
       << rad2deg(lambda) << " deg";
    return Status::error(StatusCode::invalid_parameter, os.str());
  }
  return validateShared();
}

Status BreakpointParams::validateShared() const {
  if (min_cluster_points < 1)
    return Status::error(StatusCode::invalid_parameter,
                         "breakpoints.min_cluster_points must be >= 1");
  if (max_gap_beams < 0 || max_gap_beams > 10)
    return Status::error(StatusCode::invalid_parameter,
                         "breakpoints.max_gap_beams must lie in [0, 10]");
  return Status::success();
}

double adaptiveBreakpointThreshold(double r_prev, double dphi, double lambda, double sigma_range) {
  return r_prev * std::sin(dphi) / std::sin(lambda - dphi) + 3.0 * sigma_range;
}

void segmentAdaptiveBreakpoints(const Scan& scan, const BreakpointParams& params,
                                const NoiseModel& noise, BreakpointSegmentation& out) {
  // Threshold factor per bridged gap: sin(k dphi) / sin(lambda - k dphi), k = 1..max_gap+1.
  double factor[12];
  for (int k = 1; k <= params.max_gap_beams + 1; ++k) {
    const double a = k * scan.angle_increment;
    factor[k] = std::sin(a) / std::sin(params.lambda - a);
  }
  const double noise_term = 3.0 * noise.sigma_range;
  detail::segmentByPairs(
      scan, params,
      [&](int j, int k, int apart) {
        const double dmax = scan.r[j] * factor[apart] + noise_term;
        return detail::gap2(scan, j, k) > dmax * dmax;
      },
      out);
}

}  // namespace scanfeat

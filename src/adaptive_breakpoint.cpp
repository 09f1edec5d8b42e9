#include "scanfeat/segmentation/adaptive_breakpoint.h"

#include <cmath>
#include <sstream>

#include "scanfeat/math.h"

namespace scanfeat {

Status BreakpointParams::validate(double angle_increment) const {
  const double max_bridge = angle_increment * (max_gap_beams + 1);
  if (!(lambda > max_bridge) || !(lambda < kPi / 2)) {
    std::ostringstream os;
    os << "breakpoints.lambda must lie in (" << rad2deg(max_bridge)
       << ", 90) deg: above the angular separation the detector bridges (angular step x (max_gap_beams + 1)); got "
       << rad2deg(lambda) << " deg";
    return Status::error(StatusCode::invalid_parameter, os.str());
  }
  if (min_cluster_points < 1)
    return Status::error(StatusCode::invalid_parameter, "breakpoints.min_cluster_points must be >= 1");
  if (max_gap_beams < 0 || max_gap_beams > 10)
    return Status::error(StatusCode::invalid_parameter, "breakpoints.max_gap_beams must lie in [0, 10]");
  return Status::success();
}

double adaptiveBreakpointThreshold(double r_prev, double dphi, double lambda, double sigma_range) {
  return r_prev * std::sin(dphi) / std::sin(lambda - dphi) + 3.0 * sigma_range;
}

void segmentAdaptiveBreakpoints(const Scan& scan, const BreakpointParams& params,
                                const NoiseModel& noise, BreakpointSegmentation& out) {
  out.clear();
  const int m = static_cast<int>(scan.readings());
  if (m == 0) return;
  // Threshold factor per bridged gap: sin(k dphi) / sin(lambda - k dphi), k = 1..max_gap+1.
  double factor[12];
  for (int k = 1; k <= params.max_gap_beams + 1; ++k) {
    const double a = k * scan.angle_increment;
    factor[k] = std::sin(a) / std::sin(params.lambda - a);
  }
  const double noise_term = 3.0 * noise.sigma_range;
  int start = 0;
  auto close = [&](int last) {
    if (last - start + 1 >= params.min_cluster_points) out.clusters.push_back({start, last});
  };
  for (int k = 1; k < m; ++k) {
    const int beams_apart = scan.beam[k] - scan.beam[k - 1];
    const int gap = beams_apart - 1;
    bool split = gap > params.max_gap_beams;
    if (!split) {
      const double dx = scan.x[k] - scan.x[k - 1], dy = scan.y[k] - scan.y[k - 1];
      const double dmax = scan.r[k - 1] * factor[beams_apart] + noise_term;
      split = dx * dx + dy * dy > dmax * dmax;
    }
    if (split) {
      Breakpoint bp;
      bp.left = k - 1;
      bp.gap_beams = gap;
      bp.nearer = scan.r[k - 1] < scan.r[k] ? Breakpoint::Nearer::left : Breakpoint::Nearer::right;
      out.breakpoints.push_back(bp);
      close(k - 1);
      start = k;
    }
  }
  close(m - 1);
}

}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file adaptive_breakpoint.h
/// Adaptive Breakpoint Detector (Borges & Aldon 2004) on a Scan: clusters and breakpoints.
#include <vector>

#include "scanfeat/scan.h"

namespace scanfeat {

struct BreakpointParams {
  double lambda =
      0.17453292519943295;     ///< [rad] smallest surface/ray angle still continuous (10 deg)
  int min_cluster_points = 3;  ///< clusters with fewer readings are rejected (isolated readings)
  int max_gap_beams = 1;  ///< no-return beams a cluster may bridge (the test uses the true angle)
  Status validate(double angle_increment) const;
  /// The checks every segmenter needs (min_cluster_points, max_gap_beams), without lambda.
  Status validateShared() const;
};

/// A run of consecutive valid readings [first, last] (indices into Scan's compact arrays).
struct Cluster {
  int first = 0;
  int last = 0;
  int size() const { return last - first + 1; }
};

/// A discontinuity between reading `left` and reading `left + 1` (compact indices).
struct Breakpoint {
  enum class Nearer { left, right, unknown };
  int left = 0;                     ///< compact index of the reading before the discontinuity
  int gap_beams = 0;                ///< no-return beams between the two readings
  Nearer nearer = Nearer::unknown;  ///< which side is nearer to the sensor
};

/// Output of the breakpoint segmentation.
struct BreakpointSegmentation {
  std::vector<Cluster> clusters;        ///< accepted clusters in scan order
  std::vector<Breakpoint> breakpoints;  ///< every discontinuity between consecutive readings
  void clear() {
    clusters.clear();
    breakpoints.clear();
  }
};

/// ABD threshold for a reading at range r_prev and an angular separation dphi:
/// r_prev sin(dphi) / sin(lambda - dphi) + 3 sigma_r.
double adaptiveBreakpointThreshold(double r_prev, double dphi, double lambda, double sigma_range);

/// Run the detector. A gap of more than max_gap_beams no-returns always splits; a shorter gap
/// is tested with its true angular separation.
void segmentAdaptiveBreakpoints(const Scan& scan, const BreakpointParams& params,
                                const NoiseModel& noise, BreakpointSegmentation& out);

}  // namespace scanfeat

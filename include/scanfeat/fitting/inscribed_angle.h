// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file inscribed_angle.h
/// Inscribed Angle Variance (Xavier et al. 2005): the angles at each interior point of a
/// segment subtended by its two end-points are constant on a circular arc (pi - half the arc's
/// central angle) and close to pi on a line.
#include "scanfeat/status.h"

namespace scanfeat {

struct InscribedAngleParams {
  double arc_mean_min = 1.5707963267948966;   ///< [rad] 90 deg
  double arc_mean_max = 2.356194490192345;    ///< [rad] 135 deg
  double arc_std_max = 0.15;                  ///< [rad] 8.6 deg
  double line_mean_min = 2.9670597283903604;  ///< [rad] 170 deg: a line's angles approach 180 deg
  double line_std_max = 0.15;                 ///< [rad]
};

struct InscribedAngleResult {
  enum class Shape { line, arc, other };
  Status status;
  double mean = 0.0;  ///< [rad] mean inscribed angle
  double std = 0.0;   ///< [rad] its standard deviation
  Shape shape = Shape::other;
  /// For an arc: the radius implied by the chord and the mean angle, |P_n - P_1| / (2 sin mean).
  double radius = 0.0;
};

/// Needs n >= 4 points and distinct end-points.
InscribedAngleResult inscribedAngleVariance(const double* x, const double* y, int n,
                                            const InscribedAngleParams& params = {});

}  // namespace scanfeat

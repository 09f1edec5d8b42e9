// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/fitting/inscribed_angle.h"

#include <cmath>

namespace scanfeat {

InscribedAngleResult inscribedAngleVariance(const double* x, const double* y, int n,
                                            const InscribedAngleParams& p) {
  InscribedAngleResult r;
  if (n < 4) {
    r.status = Status::error(StatusCode::too_few_points,
                             "the inscribed-angle test needs at least 4 points");
    return r;
  }
  const double chord = std::hypot(x[n - 1] - x[0], y[n - 1] - y[0]);
  if (!(chord > 0)) {
    r.status = Status::error(StatusCode::degenerate, "the end-points coincide");
    return r;
  }
  double sum = 0, sum2 = 0;
  int m = 0;
  for (int j = 1; j < n - 1; ++j) {
    const double ax = x[0] - x[j], ay = y[0] - y[j], bx = x[n - 1] - x[j], by = y[n - 1] - y[j];
    const double na = std::hypot(ax, ay), nb = std::hypot(bx, by);
    if (!(na > 0 && nb > 0)) continue;  // a point on an end-point: no angle
    // atan2 of the cross and dot products: accurate near 180 deg, where acos is not.
    const double beta = std::atan2(std::fabs(ax * by - ay * bx), ax * bx + ay * by);
    sum += beta;
    sum2 += beta * beta;
    ++m;
  }
  if (m < 2) {
    r.status = Status::error(StatusCode::degenerate,
                             "fewer than two interior points away from the end-points");
    return r;
  }
  r.mean = sum / m;
  r.std = std::sqrt(std::max(0.0, (sum2 - m * r.mean * r.mean) / (m - 1)));
  if (r.mean >= p.arc_mean_min && r.mean <= p.arc_mean_max && r.std < p.arc_std_max) {
    r.shape = InscribedAngleResult::Shape::arc;
    r.radius = chord / (2 * std::sin(r.mean));
  } else if (r.mean >= p.line_mean_min && r.std < p.line_std_max) {
    r.shape = InscribedAngleResult::Shape::line;
  }
  return r;
}

}  // namespace scanfeat

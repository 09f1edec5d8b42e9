// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/landmarks/line_quality.h"

#include <algorithm>
#include <cmath>

namespace scanfeat {

// Fitted by scripts/fit-stability.py on intel-corrected and aces-corrected (every line of a
// scan with a next scan, labelled by the --rule all test); csail, orebro and mit are held out.
const std::array<double, 4> kLineStabilityWeights = {-0.8192, 0.1542, 1.0976, -0.3087};

std::array<double, 3> lineStabilityInputs(const LineQuality& q) {
  // Floors keep the logarithms finite on exact (noise-free) lines.
  return {std::log(std::max(q.readings, 1)), std::log(std::max(q.extent, 1e-3)),
          std::log(std::max(q.residual, 1e-4))};
}

namespace {
double stabilityScore(const LineQuality& q) {
  const std::array<double, 3> x = lineStabilityInputs(q);
  double z = kLineStabilityWeights[0];
  for (std::size_t k = 0; k < x.size(); ++k) z += kLineStabilityWeights[k + 1] * x[k];
  return 1.0 / (1.0 + std::exp(-z));
}
// The figures the score reads.
LineQuality scoredFigures(const LineSegment& l) {
  LineQuality q;
  q.readings = l.n;
  q.extent = l.length();
  q.residual = l.rms;
  return q;
}
}  // namespace

double lineStability(const LineSegment& l) { return stabilityScore(scoredFigures(l)); }

LineQuality lineQuality(const LineSegment& l) {
  LineQuality q = scoredFigures(l);
  q.sigma_theta = std::sqrt(std::max(l.cov(0, 0), 0.0));
  // Offset at the midpoint m: d - n(theta) . m, whose gradient over (theta, d) is
  // (-n'(theta) . m, 1) with n' = (-sin, cos).
  const Eigen::Vector2d m = l.midpoint();
  const Eigen::Vector2d g(std::sin(l.theta) * m.x() - std::cos(l.theta) * m.y(), 1.0);
  q.sigma_offset = std::sqrt(std::max(g.dot(l.cov * g), 0.0));
  q.range = m.norm();
  const Eigen::Vector2d n(std::cos(l.theta), std::sin(l.theta));
  q.incidence = q.range > 0 ? std::acos(std::min(1.0, std::fabs(n.dot(m)) / q.range)) : 0.0;
  q.stability = stabilityScore(q);
  return q;
}

}  // namespace scanfeat

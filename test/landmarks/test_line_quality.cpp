// SPDX-License-Identifier: BSD-3-Clause
// The line quality figure: its geometry from the line and its covariance, and the stability
// model's direction (longer, better supported, tighter lines score higher).
#include <cmath>

#include <gtest/gtest.h>

#include "scanfeat/landmarks/line_quality.h"

namespace scanfeat {
namespace {

LineSegment wall(double x0, double x1, double y, int n, double rms) {
  // The line y = `y` (theta = pi/2, d = y) seen from x0 to x1.
  LineSegment l;
  l.theta = std::acos(-1.0) / 2;
  l.d = y;
  l.p0 = Eigen::Vector2d(x0, y);
  l.p1 = Eigen::Vector2d(x1, y);
  l.cov << 1e-4, 2e-5, 2e-5, 4e-4;
  l.n = n;
  l.rms = rms;
  return l;
}

TEST(LineQuality, GeometryFromTheLineAndItsCovariance) {
  const LineQuality q = lineQuality(wall(2, 4, 2, 40, 0.01));
  EXPECT_EQ(q.readings, 40);
  EXPECT_DOUBLE_EQ(q.extent, 2.0);
  EXPECT_DOUBLE_EQ(q.residual, 0.01);
  EXPECT_NEAR(q.sigma_theta, 0.01, 1e-15);
  // Offset at the midpoint (3, 2): d - n(theta) . m, gradient (3, 1) over (theta, d).
  EXPECT_NEAR(q.sigma_offset, std::sqrt(9 * 1e-4 + 2 * 3 * 2e-5 + 4e-4), 1e-12);
  EXPECT_NEAR(q.range, std::sqrt(13.0), 1e-12);
  EXPECT_NEAR(q.incidence, std::acos(2 / std::sqrt(13.0)), 1e-12);
  // Seen head-on at its middle: no incidence, the offset's variance is d's.
  const LineQuality h = lineQuality(wall(-1, 1, 2, 40, 0.01));
  EXPECT_NEAR(h.incidence, 0.0, 1e-7);
  EXPECT_NEAR(h.sigma_offset, 0.02, 1e-12);
}

TEST(LineQuality, StabilityIsTheLogisticModelOfItsInputs) {
  const LineQuality q = lineQuality(wall(2, 4, 2, 40, 0.01));
  const auto x = lineStabilityInputs(q);
  double z = kLineStabilityWeights[0];
  for (std::size_t k = 0; k < x.size(); ++k) z += kLineStabilityWeights[k + 1] * x[k];
  EXPECT_NEAR(q.stability, 1 / (1 + std::exp(-z)), 1e-15);
  EXPECT_GT(q.stability, 0.0);
  EXPECT_LT(q.stability, 1.0);
  // What the fit on the real logs found: extent and support raise it, residual lowers it.
  EXPECT_GT(lineQuality(wall(0, 4, 2, 40, 0.01)).stability, q.stability);
  EXPECT_GT(lineQuality(wall(2, 4, 2, 80, 0.01)).stability, q.stability);
  EXPECT_LT(lineQuality(wall(2, 4, 2, 40, 0.03)).stability, q.stability);
  // Exact lines (zero residual and covariance) stay finite.
  LineSegment exact = wall(2, 4, 2, 40, 0.0);
  exact.cov.setZero();
  const LineQuality e = lineQuality(exact);
  EXPECT_TRUE(std::isfinite(e.stability));
  EXPECT_EQ(e.sigma_offset, 0.0);
}

TEST(LineQuality, TheScoreAloneIsTheFiguresScore) {
  for (const LineSegment& l : {wall(2, 4, 2, 40, 0.01), wall(0, 9, 1, 300, 0.004),
                               wall(1, 1.3, 5, 6, 0.02), wall(2, 4, 2, 40, 0.0)})
    EXPECT_EQ(lineStability(l), lineQuality(l).stability);
}

}  // namespace
}  // namespace scanfeat

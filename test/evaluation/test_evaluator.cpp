// SPDX-License-Identifier: BSD-3-Clause
// The evaluation's matching rule for lines: the angle and the offset at the true segment's
// midpoint, with their predicted uncertainty for observability.
#include <cmath>

#include <gtest/gtest.h>

#include "scanfeat/evaluation/evaluator.h"
#include "scanfeat/math.h"
#include "test_helpers.h"

namespace scanfeat {
namespace {

using testing::segment;

// The same segment turned by `deg` about its midpoint and moved `shift` along its normal.
LineSegment moved(const LineSegment& g, double deg, double shift) {
  const Eigen::Vector2d mid = 0.5 * (g.p0 + g.p1), n(std::cos(g.theta), std::sin(g.theta));
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(deg2rad(deg)).toRotationMatrix();
  return segment(mid + shift * n + R * (g.p0 - mid), mid + shift * n + R * (g.p1 - mid));
}

TEST(Evaluator, LinesMatchByTheOffsetAtTheTrueSegmentsMidpoint) {
  // A 0.6 m wall 6 m along itself from its normal's foot point: a 1 deg turn about its midpoint
  // moves d by about 10 cm, but the segment stays within 5 mm of the truth.
  const LineSegment truth = segment({1.0, 5.7}, {1.0, 6.3});
  const eval::Tolerances tol;
  const LineSegment turned = moved(truth, 1.0, 0.0);
  EXPECT_GT(std::fabs(turned.d - truth.d), 0.09);
  EXPECT_NEAR(eval::offsetAtMidpoint(truth, turned), 0.0, 1e-12);
  EXPECT_TRUE(eval::withinTolerance(truth, turned, tol));
  EXPECT_TRUE(eval::withinTolerance(truth, moved(truth, 0.0, 0.045), tol));
  // Moved 4.5 cm away from the sensor: the true midpoint lies 4.5 cm on its near side.
  EXPECT_NEAR(eval::offsetAtMidpoint(truth, moved(truth, 0.0, 0.045)), -0.045, 1e-12);
  EXPECT_FALSE(eval::withinTolerance(truth, moved(truth, 0.0, 0.055), tol));
  EXPECT_FALSE(eval::withinTolerance(truth, moved(truth, 3.5, 0.0), tol));
}

TEST(Evaluator, ALineIsObservableByTheUncertaintyOfItsMidpointOffset) {
  // theta known to 0.3 deg, d to 10 cm but correlated with theta as for a segment far from
  // its foot point: the offset at the midpoint is certain to 1 cm, so the line is observable.
  LineSegment g = segment({1.0, 5.7}, {1.0, 6.3});
  const double st = deg2rad(0.3), t = 6.0;  // t: the midpoint's coordinate along the line
  const Eigen::Vector2d j(t, -1.0);         // gradient of the midpoint offset in (theta, d)
  // C = st^2 v v^T + so^2 w w^T with v along the direction that leaves the offset unchanged.
  const Eigen::Vector2d v(1.0, t), w(0.0, 1.0);
  const double so = 0.01;
  g.cov = st * st * v * v.transpose() + so * so * w * w.transpose();
  EXPECT_NEAR(j.dot(g.cov * j), so * so, 1e-15);
  EXPECT_GT(std::sqrt(g.cov(1, 1)), 0.03);  // d alone would not be observable within 5 cm / 3
  Landmarks det;
  det.lines = {moved(g, 0.2, 0.01)};
  det.lines[0].cov = g.cov;
  sim::GroundTruth truth;
  truth.visible.lines = {g};
  eval::Evaluation e;
  e.add(truth, det);
  EXPECT_EQ(e.stats(eval::kLine).observable, 1);
  EXPECT_EQ(e.stats(eval::kLine).detected_observable, 1);
}

}  // namespace
}  // namespace scanfeat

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

TEST(Evaluator, CornersMatchByPositionAndOrientation) {
  // A detection at the true corner's position whose bisector points a quarter turn away is
  // another corner (of another pair of walls nearby, or the other side of a segment's middle),
  // unless the true corner's own orientation is that uncertain.
  Corner truth;
  truth.type = CornerType::virtual_corner;
  truth.x = 2.0;
  truth.y = 1.0;
  truth.alpha = 0.3;
  truth.cov = Eigen::Matrix3d::Identity() * 1e-4;
  const eval::Tolerances tol;
  Corner near = truth, turned = truth, other_kind = truth;
  near.x += 0.15;
  near.alpha += deg2rad(40.0);
  turned.alpha += kPi / 2;
  other_kind.type = CornerType::real;
  EXPECT_TRUE(eval::withinTolerance(truth, near, tol));
  EXPECT_FALSE(eval::withinTolerance(truth, turned, tol));
  EXPECT_FALSE(eval::withinTolerance(truth, other_kind, tol));
  Corner ambiguous = truth;
  ambiguous.cov(2, 2) = 0.6;  // a quarter turn's spread, as at a segment's middle
  EXPECT_TRUE(eval::withinTolerance(ambiguous, turned, tol));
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

TEST(Evaluator, TheAttainableRobustnessIsTheChanceThatThePredictedErrorMatches) {
  // A circle of 0.15 m: centre within 10 cm, radius within 5 cm. Centre errors of 5 cm per
  // axis and radius errors of 2.5 cm, independent: the centre's distance is Rayleigh, so
  // P = (1 - exp(-0.1^2 / (2 0.05^2))) erf(0.05 / (0.025 sqrt 2)) = 0.8647 * 0.9545.
  CircleSegment c;
  c.xc = 3.0, c.yc = 1.0, c.rho = 0.15;
  c.cov.diagonal() << 0.05 * 0.05, 0.05 * 0.05, 0.025 * 0.025;
  // A wall known exactly, and one whose angle error is 3 deg (the tolerance) per sigma.
  LineSegment sure = segment({2.0, -1.0}, {2.0, 1.0}), vague = segment({4.0, -1.0}, {4.0, 1.0});
  vague.cov(0, 0) = std::pow(deg2rad(3.0), 2);
  sim::GroundTruth truth;
  truth.visible.circles = {c};
  truth.visible.lines = {sure, vague};
  eval::Evaluation e;
  e.add(truth, Landmarks());  // detections do not enter it
  const double expected = (1.0 - std::exp(-2.0)) * std::erf(2.0 / std::sqrt(2.0));
  // 4096 draws: a standard error of 0.006.
  EXPECT_NEAR(e.attainableRobustness(eval::kCircle), expected, 0.02);
  EXPECT_EQ(e.robustness(eval::kCircle), 0.0);
  // (1 + P(|z| <= 1)) / 2 = (1 + 0.6827) / 2: the offset at the midpoint (d's foot point is
  // the midpoint here) has no spread.
  EXPECT_NEAR(e.attainableRobustness(eval::kLine), 0.5 * (1.0 + 0.6827), 0.02);
  // Fixed samples: the same figure every time.
  eval::Evaluation again;
  again.add(truth, Landmarks());
  EXPECT_EQ(again.attainableRobustness(eval::kCircle), e.attainableRobustness(eval::kCircle));
}

TEST(Evaluator, ARangeBandKeepsTheLandmarksWhosePointLiesInIt) {
  sim::GroundTruth t;
  for (double r : {5.0, 12.0, 24.0, 26.0}) {
    CircleSegment c;
    c.xc = 0.6 * r, c.yc = -0.8 * r, c.rho = 0.25;
    t.visible.circles.push_back(c);
    Edge e;
    e.x = r, e.y = 0.0;
    t.visible.edges.push_back(e);
    t.marginal_edges.push_back(r > 20 ? 1 : 0);
    t.acceptable.corners.push_back(Corner());
    t.acceptable.corners.back().x = r;
  }
  t.visible.lines = {segment({9.0, -3.0}, {9.0, 3.0}), segment({30.0, -3.0}, {30.0, 3.0})};
  eval::keepWithinRange(t, 10.0, 25.0);
  ASSERT_EQ(t.visible.circles.size(), 2u);
  EXPECT_DOUBLE_EQ(std::hypot(t.visible.circles[0].xc, t.visible.circles[0].yc), 12.0);
  EXPECT_DOUBLE_EQ(std::hypot(t.visible.circles[1].xc, t.visible.circles[1].yc), 24.0);
  ASSERT_EQ(t.visible.edges.size(), 2u);
  EXPECT_EQ(t.marginal_edges, (std::vector<std::uint8_t>{0, 1}));  // they follow their edges
  EXPECT_EQ(t.acceptable.corners.size(), 2u);
  // A line by its midpoint: (9, 0) is out, though its ends are 9.5 m away.
  EXPECT_TRUE(t.visible.lines.empty());
}

}  // namespace
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "scanfeat/landmarks/corners.h"
#include "scanfeat/math.h"

using namespace scanfeat;

namespace {
LineSegment line(double theta, double d, Eigen::Vector2d p0, Eigen::Vector2d p1) {
  LineSegment l;
  l.theta = theta;
  l.d = d;
  l.p0 = p0;
  l.p1 = p1;
  l.cov << 1e-4, 2e-5, 2e-5, 4e-4;
  return l;
}
}  // namespace

TEST(Corners, IntersectionAndJacobianMatchFiniteDifferences) {
  Eigen::Vector2d p;
  Eigen::Matrix<double, 2, 4> J;
  const double t1 = 0.3, d1 = 2.0, t2 = 1.7, d2 = 1.5;
  ASSERT_TRUE(intersectLines(t1, d1, t2, d2, p, &J));
  EXPECT_NEAR(p.x() * std::cos(t1) + p.y() * std::sin(t1), d1, 1e-12);
  EXPECT_NEAR(p.x() * std::cos(t2) + p.y() * std::sin(t2), d2, 1e-12);
  const double h = 1e-7;
  double v[4] = {t1, d1, t2, d2};
  for (int k = 0; k < 4; ++k) {
    double a[4], b[4];
    std::copy(v, v + 4, a);
    std::copy(v, v + 4, b);
    a[k] += h;
    b[k] -= h;
    Eigen::Vector2d pa, pb;
    intersectLines(a[0], a[1], a[2], a[3], pa, nullptr);
    intersectLines(b[0], b[1], b[2], b[3], pb, nullptr);
    EXPECT_TRUE(((pa - pb) / (2 * h)).isApprox(J.col(k), 1e-6)) << k;
  }
  EXPECT_FALSE(intersectLines(0.2, 1, 0.2, 2, p));
}

TEST(Corners, RealCornerPositionOrientationAndCovariance) {
  // Walls x = 3 (theta 0) and y = 1 (theta 90 deg) meeting at (3, 1); segments extend
  // towards -y and -x from the corner, so the bisector points to (-1, -1).
  const LineSegment a = line(0.0, 3.0, {3, -2}, {3, 0.9});
  const LineSegment b = line(kPi / 2, 1.0, {2.9, 1}, {0.5, 1});
  Corner c;
  ASSERT_TRUE(cornerFromLines(a, b, CornerType::real, c));
  EXPECT_NEAR(c.x, 3.0, 1e-12);
  EXPECT_NEAR(c.y, 1.0, 1e-12);
  EXPECT_NEAR(c.alpha, std::atan2(-1, -1), 1e-12);
  // Orientation variance = (var theta_a + var theta_b) / 4; position from the Jacobian.
  EXPECT_NEAR(c.cov(2, 2), (a.cov(0, 0) + b.cov(0, 0)) / 4, 1e-15);
  Eigen::Vector2d p;
  Eigen::Matrix<double, 2, 4> J;
  intersectLines(a.theta, a.d, b.theta, b.d, p, &J);
  Eigen::Matrix4d C = Eigen::Matrix4d::Zero();
  C.topLeftCorner<2, 2>() = a.cov;
  C.bottomRightCorner<2, 2>() = b.cov;
  EXPECT_TRUE((c.cov.topLeftCorner<2, 2>().isApprox(J * C * J.transpose(), 1e-12)));
  EXPECT_TRUE(c.cov.isApprox(c.cov.transpose(), 1e-15));
}

TEST(Corners, AVirtualCornerAtASegmentsMiddleHoldsBothOrientations) {
  // Wall x = 3 (theta 0) from y = -2 to 0.9, and wall y = 1 seen from x = 2.5 to 3.5: the first
  // line's extension meets the second in the middle of its segment. Noise in the corner's
  // position along the second line puts it on either side of that middle, and the bisector
  // then points a quarter turn away: alpha's variance becomes its mean squared error about the
  // reported bisector, the flip's probability (1/2 here, the corner exactly at the middle)
  // times a quarter turn squared. The position, and a corner away from any segment's middle,
  // keep the first-order covariance.
  const LineSegment a = line(0.0, 3.0, {3, -2}, {3, 0.9});
  const LineSegment middle = line(kPi / 2, 1.0, {2.5, 1}, {3.5, 1});
  const LineSegment end = line(kPi / 2, 1.0, {2.9, 1}, {0.5, 1});
  Corner t, c;
  ASSERT_TRUE(cornerFromLines(a, middle, CornerType::virtual_corner, t));
  ASSERT_TRUE(cornerFromLines(a, end, CornerType::virtual_corner, c));
  const double first_order = (a.cov(0, 0) + middle.cov(0, 0)) / 4, quarter = kPi * kPi / 4;
  EXPECT_NEAR(c.cov(2, 2), first_order, 1e-15);
  EXPECT_NEAR(t.cov(2, 2), first_order + 0.5 * quarter, 1e-9);
  EXPECT_TRUE((t.cov.topLeftCorner<2, 3>().isApprox(c.cov.topLeftCorner<2, 3>(), 1e-12)));
  // Moved along the second wall until its middle is 5 standard deviations of the corner's
  // position along it away: nothing is added.
  const double sd = std::sqrt(t.cov(0, 0));
  const LineSegment off = line(kPi / 2, 1.0, {2.5 + 5 * sd, 1}, {3.5 + 5 * sd, 1});
  Corner o;
  ASSERT_TRUE(cornerFromLines(a, off, CornerType::virtual_corner, o));
  EXPECT_NEAR(o.cov(2, 2), first_order, 1e-15);
}

TEST(Corners, EdgeCovarianceIsEquation15) {
  NoiseModel n;
  n.sigma_range = 0.02;
  n.sigma_bearing = 0.01;
  const LineSegment l = line(0.2, 2, {0, 0}, {1, 1});
  const Edge e = edgeAtReading(2.0, 0.5, l, n);
  EXPECT_NEAR(e.x, 2 * std::cos(0.5), 1e-12);
  EXPECT_NEAR(e.alpha, 0.2, 1e-15);
  EXPECT_TRUE((e.cov.topLeftCorner<2, 2>().isApprox(n.pointCovariance(2.0, 0.5))));
  EXPECT_EQ(e.cov(0, 2), 0.0);
  EXPECT_EQ(e.cov(2, 2), l.cov(0, 0));
}

TEST(Corners, PositionSigmaIsTheLargerSemiAxis) {
  Corner c;
  c.cov.setZero();
  c.cov.topLeftCorner<2, 2>() << 4e-4, 1.5e-4, 1.5e-4, 1e-4;
  const double largest =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(c.cov.topLeftCorner<2, 2>()).eigenvalues()(1);
  EXPECT_NEAR(positionSigma(c), std::sqrt(largest), 1e-15);
  c.cov.topLeftCorner<2, 2>() << 9e-4, 0, 0, 1e-4;  // axis-aligned: the larger deviation
  EXPECT_NEAR(positionSigma(c), 0.03, 1e-15);
}

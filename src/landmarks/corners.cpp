// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/landmarks/corners.h"

#include <algorithm>
#include <cmath>

#include "scanfeat/math.h"

namespace scanfeat {

bool intersectLines(double t1, double d1, double t2, double d2, Eigen::Vector2d& p,
                    Eigen::Matrix<double, 2, 4>* J) {
  const double s = std::sin(t2 - t1), c = std::cos(t2 - t1);
  if (std::fabs(s) < 1e-9) return false;
  const double s1 = std::sin(t1), c1 = std::cos(t1), s2 = std::sin(t2), c2 = std::cos(t2);
  const double x = (d1 * s2 - d2 * s1) / s;  // eq. 14
  const double y = (d2 * c1 - d1 * c2) / s;
  p << x, y;
  if (J) {
    // Columns: theta1, d1, theta2, d2.
    (*J)(0, 0) = (-d2 * c1 + x * c) / s;
    (*J)(0, 1) = s2 / s;
    (*J)(0, 2) = (d1 * c2 - x * c) / s;
    (*J)(0, 3) = -s1 / s;
    (*J)(1, 0) = (-d2 * s1 + y * c) / s;
    (*J)(1, 1) = -c2 / s;
    (*J)(1, 2) = (d1 * s2 - y * c) / s;
    (*J)(1, 3) = c1 / s;
  }
  return true;
}

bool cornerFromLines(const LineSegment& a, const LineSegment& b, CornerType type, Corner& out) {
  Eigen::Vector2d p;
  Eigen::Matrix<double, 2, 4> Jp;
  if (!intersectLines(a.theta, a.d, b.theta, b.d, p, &Jp)) return false;
  Eigen::Matrix<double, 3, 4> J = Eigen::Matrix<double, 3, 4>::Zero();
  J.topRows<2>() = Jp;
  J(2, 0) = 0.5;
  J(2, 2) = 0.5;
  Eigen::Matrix4d C = Eigen::Matrix4d::Zero();
  C.topLeftCorner<2, 2>() = a.cov;
  C.bottomRightCorner<2, 2>() = b.cov;
  out.cov = J * C * J.transpose();
  // Direction along each line, pointing from the corner towards the segment's middle; the
  // bisector of the two is the corner orientation. Each direction angle is theta_k +- pi/2,
  // so d(alpha)/d(theta_k) = 1/2 wherever the bisector is defined. Where the corner lies near
  // a segment's middle (a line's extension meeting the middle of another), noise in the
  // corner's position along that line may put it on the middle's other side, and the bisector
  // turns by 90 deg. alpha's variance becomes its mean squared error about the reported
  // bisector over both cases: the probability w of the flip (from the position's sigma along
  // the line) times a quarter turn squared, as the circles' mixed rims are weighed.
  const Eigen::Matrix2d Cp = out.cov.topLeftCorner<2, 2>();
  auto dir = [&](const LineSegment& l, double& w) {
    Eigen::Vector2d t(-std::sin(l.theta), std::cos(l.theta));
    const double along = t.dot(l.midpoint() - p), sd = std::sqrt(t.dot(Cp * t));
    w = sd > 0 ? 0.5 * std::erfc(std::fabs(along) / (sd * std::sqrt(2.0))) : 0.0;
    return along >= 0 ? t : Eigen::Vector2d(-t);
  };
  double wa, wb;
  const Eigen::Vector2d u = dir(a, wa) + dir(b, wb);
  if (!(u.norm() > 1e-9)) return false;
  // Below this (4.75 sigma) the flip is negligible, and the covariance is left as it is.
  constexpr double kNegligibleFlip = 1e-6;
  if (wa > kNegligibleFlip || wb > kNegligibleFlip) {
    const double q = 0.25 * kPi * kPi;  // a quarter turn, squared
    out.cov(2, 2) += q * (wa * (1 - wb) + wb * (1 - wa)) + 4.0 * q * wa * wb;
  }
  out.type = type;
  out.x = p.x();
  out.y = p.y();
  out.alpha = std::atan2(u.y(), u.x());
  return true;
}

Edge edgeAtReading(double r, double phi, const LineSegment& line, const NoiseModel& noise) {
  Edge e;
  const double c = std::cos(phi), s = std::sin(phi);  // once, for the point and its covariance
  e.x = r * c;
  e.y = r * s;
  e.alpha = line.theta;
  e.cov.setZero();
  e.cov.topLeftCorner<2, 2>() = noise.pointCovarianceCS(r, c, s);
  e.cov(2, 2) = line.cov(0, 0);
  return e;
}

double largestSigma(const Eigen::Matrix2d& cov) {
  const double a = cov(0, 0), b = cov(0, 1), d = cov(1, 1);
  const double half = 0.5 * (a - d);
  return std::sqrt(std::max(0.0, 0.5 * (a + d) + std::sqrt(half * half + b * b)));
}

}  // namespace scanfeat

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
  // Direction along each line, pointing from the corner towards the segment's middle; the
  // bisector of the two is the corner orientation. Each direction angle is theta_k +- pi/2,
  // so d(alpha)/d(theta_k) = 1/2 wherever the bisector is defined.
  auto dir = [&](const LineSegment& l) {
    Eigen::Vector2d t(-std::sin(l.theta), std::cos(l.theta));
    const Eigen::Vector2d mid = l.midpoint();
    return t.dot(mid - p) >= 0 ? t : Eigen::Vector2d(-t);
  };
  const Eigen::Vector2d u = dir(a) + dir(b);
  if (!(u.norm() > 1e-9)) return false;
  Eigen::Matrix<double, 3, 4> J = Eigen::Matrix<double, 3, 4>::Zero();
  J.topRows<2>() = Jp;
  J(2, 0) = 0.5;
  J(2, 2) = 0.5;
  Eigen::Matrix4d C = Eigen::Matrix4d::Zero();
  C.topLeftCorner<2, 2>() = a.cov;
  C.bottomRightCorner<2, 2>() = b.cov;
  out.type = type;
  out.x = p.x();
  out.y = p.y();
  out.alpha = std::atan2(u.y(), u.x());
  out.cov = J * C * J.transpose();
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

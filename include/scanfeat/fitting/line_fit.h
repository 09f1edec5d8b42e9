// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file line_fit.h
/// Total-least-squares line fit in normal form x cos(theta) + y sin(theta) = d (Nunez eq. 5)
/// with the first-order covariance of (theta, d) from range and bearing noise.
#include <Eigen/Core>

#include "scanfeat/math.h"
#include "scanfeat/scan.h"
#include "scanfeat/status.h"

namespace scanfeat {

/// A line fit without covariance, from moments (O(1) on a Scan's prefix sums).
struct LineEstimate {
  double theta = 0.0;  ///< [rad] normal angle, (-pi, pi]
  double d = 0.0;      ///< [m] distance to the origin, >= 0
  double rss = 0.0;    ///< [m^2] sum of squared orthogonal residuals
  int n = 0;
  bool ok = false;  ///< false if fewer than 2 points or all points coincide
};

struct LineFit {
  Status status;
  double theta = 0.0;                             ///< [rad] normal angle, (-pi, pi]
  double d = 0.0;                                 ///< [m] >= 0
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();  ///< over (theta, d)
  Eigen::Vector2d p0 = Eigen::Vector2d::Zero();   ///< projection of the first point
  Eigen::Vector2d p1 = Eigen::Vector2d::Zero();   ///< projection of the last point
  double rms = 0.0;                               ///< [m] RMS orthogonal residual
  int n = 0;
  double length() const { return (p1 - p0).norm(); }
};

/// Line from the sums of x, y, x^2, xy, y^2 over n points.
LineEstimate lineFromMoments(double n, double sx, double sy, double sxx, double sxy, double syy);
/// Line through the Scan's readings [first, last] (compact indices), O(1).
LineEstimate lineFromScan(const Scan& scan, int first, int last);

/// Residual sum of squares of the best line through [first, last] and the products of the
/// normal's components (cos^2, sin cos, sin^2 of theta), O(1) and without trigonometry.
struct LineResidual {
  double rss = 0.0;
  double cc = 0.0, cs = 0.0, ss = 0.0;
  bool ok = false;
};
LineResidual lineResidualFromScan(const Scan& scan, int first, int last);

/// Fit n points given in Cartesian and polar form (the range and bearing give each point's
/// covariance; the bearing's cosine and sine are taken as x / r and y / r, so the two forms
/// must describe the same points). Needs n >= 2 distinct points.
LineFit fitLineTLS(const double* x, const double* y, const double* r, const double* phi, int n,
                   const NoiseModel& noise);
/// Same over the Scan's readings [first, last].
LineFit fitLineTLS(const Scan& scan, int first, int last, const NoiseModel& noise);

/// Bring (theta, d) to the normal form with d >= 0 (flipping the normal if needed); returns
/// whether it flipped.
inline bool toNormalForm(double& theta, double& d) {
  if (d >= 0) return false;
  d = -d;
  theta = wrapAngle(theta + kPi);
  return true;
}

/// Orthogonal projection of (px, py) onto the line.
Eigen::Vector2d projectOntoLine(double theta, double d, double px, double py);

}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file landmarks.h
/// Landmark types, all in the sensor frame of the scan, each with its covariance.
#include <vector>

#include <Eigen/Core>

namespace scanfeat {

/// Line segment: normal form x cos(theta) + y sin(theta) = d, d >= 0.
struct LineSegment {
  double theta = 0.0, d = 0.0;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();                               ///< over (theta, d)
  Eigen::Vector2d p0 = Eigen::Vector2d::Zero(), p1 = Eigen::Vector2d::Zero();  ///< end-points
  int first = 0, last = 0;  ///< first and last beam index of the readings
  int n = 0;                ///< readings used in the fit
  double rms = 0.0;         ///< [m] RMS orthogonal residual
  double length() const { return (p1 - p0).norm(); }
  Eigen::Vector2d midpoint() const { return 0.5 * (p0 + p1); }
};

/// Curve segment: circle (xc, yc, rho).
struct CircleSegment {
  double xc = 0.0, yc = 0.0, rho = 0.0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();  ///< over (xc, yc, rho)
  int first = 0, last = 0;
  int n = 0;
  double rms = 0.0;
};

/// Curve segment reported as an ellipse (with --ellipses): centre, semi-axes a >= b, major
/// axis orientation phi in (-pi/2, pi/2].
struct EllipseSegment {
  double xc = 0.0, yc = 0.0, a = 0.0, b = 0.0, phi = 0.0;
  Eigen::Matrix<double, 5, 5> cov =
      Eigen::Matrix<double, 5, 5>::Zero();  ///< over (xc, yc, a, b, phi)
  int first = 0, last = 0;
  int n = 0;
  double rms = 0.0;
};

enum class CornerType { real, virtual_corner };

/// Corner at the intersection of two lines. alpha is the direction of the bisector
/// pointing from the corner into the angle spanned by the two segments.
struct Corner {
  CornerType type = CornerType::real;
  double x = 0.0, y = 0.0, alpha = 0.0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();  ///< over (x, y, alpha)
  int line_a = -1, line_b = -1;                   ///< indices into Landmarks::lines
};

/// Edge: the end reading of a line segment at an occluding discontinuity (eq. 15).
/// alpha is the normal angle theta of the surface's line.
struct Edge {
  double x = 0.0, y = 0.0, alpha = 0.0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();  ///< over (x, y, alpha)
  int index = 0;                                  ///< beam index of the reading
  int line = -1;                                  ///< index into Landmarks::lines
};

struct Landmarks {
  std::vector<LineSegment> lines;
  std::vector<CircleSegment> circles;
  std::vector<EllipseSegment> ellipses;
  std::vector<Corner> corners;
  std::vector<Edge> edges;
  void clear() {
    lines.clear();
    circles.clear();
    ellipses.clear();
    corners.clear();
    edges.clear();
  }
  std::size_t size() const {
    return lines.size() + circles.size() + ellipses.size() + corners.size() + edges.size();
  }
};

}  // namespace scanfeat

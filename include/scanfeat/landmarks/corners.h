// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file corners.h
/// Corners (eq. 13-14) and edges (eq. 15) with first-order covariances.
#include <Eigen/Core>

#include "scanfeat/landmarks/landmarks.h"
#include "scanfeat/scan.h"

namespace scanfeat {

/// Intersection of lines (theta1, d1) and (theta2, d2); J (if given) receives
/// d(x, y) / d(theta1, d1, theta2, d2). Returns false for (nearly) parallel lines.
bool intersectLines(double theta1, double d1, double theta2, double d2, Eigen::Vector2d& p,
                    Eigen::Matrix<double, 2, 4>* J = nullptr);

/// Corner of two line segments: intersection, bisector orientation (pointing into the angle
/// spanned by the segments) and the 3x3 covariance from both lines' covariances. Where the
/// intersection lies so near a segment's middle that it may be on either side of it, the
/// orientation's variance also holds the quarter turn it would make on the other side.
bool cornerFromLines(const LineSegment& a, const LineSegment& b, CornerType type, Corner& out);

/// Largest standard deviation of a 2 x 2 covariance: the larger semi-axis of its 1-sigma
/// ellipse (closed form).
double largestSigma(const Eigen::Matrix2d& cov);

/// largestSigma of a corner's position, the (x, y) block of its covariance.
inline double positionSigma(const Corner& c) { return largestSigma(c.cov.topLeftCorner<2, 2>()); }

/// Edge at the reading (r, phi) that ends `line`.
Edge edgeAtReading(double r, double phi, const LineSegment& line, const NoiseModel& noise);

}  // namespace scanfeat

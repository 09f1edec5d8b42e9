// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file pose.h
/// Planar poses (x, y, theta) and their composition, the way every part of the SLAM module
/// writes them: a pose maps its own frame into the frame it is expressed in.
#include <Eigen/Core>

#include "scanfeat/math.h"

namespace scanfeat {
namespace slam {

using Pose = Eigen::Vector3d;  ///< (x [m], y [m], theta [rad])

/// a (+) b: the pose b, given in a's frame, expressed in a's parent frame.
inline Pose compose(const Pose& a, const Pose& b) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  return Pose(a.x() + c * b.x() - s * b.y(), a.y() + s * b.x() + c * b.y(),
              wrapAngle(a.z() + b.z()));
}

/// a (+) b with its Jacobians with respect to a and to b.
inline Pose compose(const Pose& a, const Pose& b, Eigen::Matrix3d* d_a, Eigen::Matrix3d* d_b) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  if (d_a) *d_a << 1, 0, -s * b.x() - c * b.y(), 0, 1, c * b.x() - s * b.y(), 0, 0, 1;
  if (d_b) *d_b << c, -s, 0, s, c, 0, 0, 0, 1;
  return compose(a, b);
}

/// (-) a: the parent frame seen from a.
inline Pose inverse(const Pose& a) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  return Pose(-c * a.x() - s * a.y(), s * a.x() - c * a.y(), wrapAngle(-a.z()));
}

/// b relative to a: (-) a (+) b.
inline Pose between(const Pose& a, const Pose& b) { return compose(inverse(a), b); }

/// A point of a pose's frame in the parent frame.
inline Eigen::Vector2d toParent(const Pose& a, const Eigen::Vector2d& p) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  return Eigen::Vector2d(a.x() + c * p.x() - s * p.y(), a.y() + s * p.x() + c * p.y());
}

/// A point of the parent frame in the pose's frame.
inline Eigen::Vector2d toLocal(const Pose& a, const Eigen::Vector2d& p) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  const Eigen::Vector2d q = p - a.head<2>();
  return Eigen::Vector2d(c * q.x() + s * q.y(), -s * q.x() + c * q.y());
}

}  // namespace slam
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file observation.h
/// A scan's landmarks as SLAM observations, and the measurement model of each landmark class:
/// the observation a pose predicts of a landmark held in the world frame, and a new landmark
/// from an observation, each with its Jacobians.
///
/// World landmarks: a line as (theta, d) of x cos(theta) + y sin(theta) = d; a point (real
/// corner, virtual corner, edge) as (x, y); a circle as (x, y, rho).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scanfeat/landmarks/landmarks.h"
#include "scanfeat/slam/pose.h"
#include "scanfeat/status.h"

namespace scanfeat {
namespace slam {

enum class LandmarkClass { line, real_corner, virtual_corner, edge, circle };
constexpr int kLandmarkClasses = 5;
const char* toString(LandmarkClass c);
/// Parameters of a landmark of the class: 2, or 3 for a circle.
inline int dimension(LandmarkClass c) { return c == LandmarkClass::circle ? 3 : 2; }

/// One landmark of a scan, in the sensor frame.
struct Observation {
  LandmarkClass cls = LandmarkClass::line;
  Eigen::Vector3d z = Eigen::Vector3d::Zero();  ///< first dimension(cls) entries are used
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();  ///< its covariance (same block)
  Eigen::Vector2d p0 = Eigen::Vector2d::Zero(), p1 = Eigen::Vector2d::Zero();  ///< line ends
  double direction = 0.0;  ///< corners: bisector; edges: the wall's normal angle
  int source = -1;         ///< index into the landmark list of its type in Landmarks
  int dim() const { return dimension(cls); }
};

/// Which landmarks of a scan are used, and the least a line must be to count.
struct ObservationOptions {
  bool lines = true, corners = true, virtual_corners = true, circles = true;
  /// An edge is the last reading on a surface: where the surface really ends differs from one
  /// viewpoint to the next by up to a reading spacing, so it is no fixed point of the world (on
  /// the floor scene edges raise the pose NEES/dof from 1.2 to 26). Off by default.
  bool edges = false;
  int line_min_points = 6;
  double line_min_length = 0.3;  ///< [m]
  /// Lines whose stability score (line_quality.h: the predicted chance that the next scan finds
  /// the wall again) is below this are left out; 0 = every line.
  double line_min_stability = 0.0;
  /// Landmarks whose covariance is not positive definite (or has a variance above this) are
  /// left out: they cannot be gated.
  double max_variance = 1.0;
  /// Model error added to every observation's covariance (real walls are not straight to the
  /// millimetre, corners not sharp, posts not round); 0 = the extractor's covariance as it is.
  double model_sigma_theta = 0.0;  ///< [rad] lines
  double model_sigma_d = 0.0;      ///< [m] lines
  double model_sigma_point = 0.0;  ///< [m] corners, edges and circle centres (and radii)
  /// Lines of one scan whose (theta, d) agree by a chi-square gate of this probability are one
  /// observation (pieces of one wall): one wall, one landmark.
  bool merge_collinear = true;
  double merge_gate_probability = 0.999;
};

/// Observe the landmark types named (lines, corners, virtual-corners, edges, circles) and no
/// others; an unknown name is an error naming it (the options are then unchanged).
Status setObservedTypes(const std::vector<std::string>& names, ObservationOptions& options);

/// The observations of a scan's landmarks. Collinear lines are merged (merge_collinear). A corner
/// one of whose lines is an observation is left out: it is a function of its lines, and beside them
/// it would count their information twice (the estimate would be overconfident).
void makeObservations(const Landmarks& landmarks, const ObservationOptions& options,
                      std::vector<Observation>& out);

/// The observation `pose` predicts of the world landmark `l` of class `cls` (first dimension(cls)
/// entries of h), with its Jacobians with respect to the pose (dim x 3) and to the landmark
/// (dim x dim) when asked. A line whose predicted d is negative is reported with d >= 0 (theta
/// turned by pi), as the extractor reports lines. A line may be held relative to an `anchor`
/// point: n(theta) . (p - anchor) = d (the world form has the anchor at the origin).
void predictObservation(LandmarkClass cls, const Pose& pose, const Eigen::Vector3d& l,
                        Eigen::Vector3d& h, Eigen::Matrix3d* d_pose = nullptr,
                        Eigen::Matrix3d* d_landmark = nullptr,
                        const Eigen::Vector2d& anchor = Eigen::Vector2d::Zero());

/// z - h for the class (angles wrapped).
Eigen::Vector3d innovation(LandmarkClass cls, const Eigen::Vector3d& z, const Eigen::Vector3d& h);

/// The world landmark an observation from `pose` gives, with Jacobians with respect to the
/// pose (dim x 3) and to the observation (dim x dim) when asked.
void landmarkFromObservation(LandmarkClass cls, const Pose& pose, const Eigen::Vector3d& z,
                             Eigen::Vector3d& l, Eigen::Matrix3d* d_pose = nullptr,
                             Eigen::Matrix3d* d_z = nullptr);

/// The world landmark an observation from `pose` gives (in `l` when asked) and its covariance
/// when the pose's is `pose_cov`, the two independent: Gx pose_cov Gx^T + Gz R Gz^T.
Eigen::Matrix3d sightingCovariance(const Observation& obs, const Pose& pose,
                                   const Eigen::Matrix3d& pose_cov, Eigen::Vector3d* l = nullptr);

/// The squared Mahalanobis distance below which a chi-square variable with `dof` degrees of
/// freedom falls with `probability` (the gates' threshold).
inline double gateThreshold(int dof, double probability) {
  return chiSquareQuantile(dof, 1.0 - probability);
}

/// The foot point of `p` on the world line (theta, d) of `line`.
inline Eigen::Vector2d footOnLine(const Eigen::Vector3d& line, const Eigen::Vector2d& p) {
  const Eigen::Vector2d n(std::cos(line.x()), std::sin(line.x()));
  return p - (n.dot(p) - line.y()) * n;
}

/// The gap between segments a0-a1 and b0-b1 along the direction of a line with normal angle
/// `theta` (negative where they overlap).
inline double segmentGap(double theta, const Eigen::Vector2d& a0, const Eigen::Vector2d& a1,
                         const Eigen::Vector2d& b0, const Eigen::Vector2d& b1) {
  const Eigen::Vector2d u(-std::sin(theta), std::cos(theta));
  const double a = u.dot(a0), b = u.dot(a1), c = u.dot(b0), d = u.dot(b1);
  return std::max(std::min(a, b) - std::max(c, d), std::min(c, d) - std::max(a, b));
}

/// A line (theta, d) with d >= 0; `flipped` says whether theta was turned by pi.
Eigen::Vector3d normaliseLine(const Eigen::Vector3d& l, bool* flipped = nullptr);

}  // namespace slam
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file trajectory_error.h
/// How far an estimated trajectory is from a reference: the absolute trajectory error (RMSE of
/// position and of heading, pose by pose; both trajectories start at the same pose; also after
/// the best rigid alignment) and the relative pose error over pose pairs a fixed number of scans
/// apart (the relation metric of Kuemmerle et al., Autonomous Robots 27(4), 2009), and the pose
/// NEES where the estimate has covariances.
#include <vector>

#include <Eigen/Core>

#include "scanfeat/slam/pose.h"

namespace scanfeat {
namespace slam {

struct RelativeError {
  int delta = 1;  ///< scans between the poses of a pair
  long pairs = 0;
  double trans_mean = 0.0, trans_std = 0.0;  ///< [m]
  double rot_mean = 0.0, rot_std = 0.0;      ///< [rad]
};

struct TrajectoryError {
  long poses = 0;
  double ate_position = 0.0;  ///< [m] RMSE
  double ate_heading = 0.0;   ///< [rad] RMSE
  /// [m] RMSE of position after the rigid motion that best aligns the estimate with the
  /// reference (Horn's closed form, as in Sturm et al.'s TUM benchmark): a map that is right but
  /// turned as a whole by an early heading error scores well here and badly above.
  double ate_position_aligned = 0.0;
  std::vector<RelativeError> relative;
};

/// Errors of `estimate` against `reference` (same length; extra poses of either are ignored).
TrajectoryError trajectoryError(const std::vector<Pose>& estimate,
                                const std::vector<Pose>& reference,
                                const std::vector<int>& deltas = {1, 5, 10});

/// Mean pose NEES divided by 3 (its degrees of freedom): 1 for a consistent estimator.
/// Poses whose covariance is not positive definite are skipped.
double poseNees(const std::vector<Pose>& estimate, const std::vector<Eigen::Matrix3d>& cov,
                const std::vector<Pose>& reference);

}  // namespace slam
}  // namespace scanfeat

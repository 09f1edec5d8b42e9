// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file scan_matched_odometry.h
/// Scan matching as a second motion sensor. The step a scan matcher found between two scans
/// (IcpOdometry) is fused with odometry's where the two agree within their noise; where they
/// disagree (a match that slid along a corridor or locked onto the wrong wall) odometry's step
/// is kept. A matched step's error is modelled in (x, y, theta) of the previous pose's frame,
/// not by the odometry model's three motions: a scan match knows the heading change well and
/// the direction of travel no better than the position.
#include <string>

#include <Eigen/Core>

#include "scanfeat/slam/icp_odometry.h"
#include "scanfeat/slam/odometry.h"
#include "scanfeat/slam/pose.h"
#include "scanfeat/status.h"

namespace scanfeat {
namespace slam {

/// Standard deviations of a matched step: sqrt(floor^2 + (per * motion)^2) for the position
/// (each axis; motion = the step's length) and for the heading (motion = its turn). The
/// defaults keep the EKF consistent on the simulated floor (pose NEES/dof 1.41 on seed 1, 5.5
/// with a 1 cm floor; docs/slam.md) and are of the size of IcpOdometry's step errors on the
/// shared SICK logs (its relative pose error over one scan, 3.5-5.6 cm mean distance); their
/// tails are heavier, which the gates are for.
struct ScanMatchNoise {
  double xy_floor = 0.04;                  ///< [m]
  double xy_per_m = 0.03;                  ///< [m per m travelled]
  double theta_floor = 0.5 * kPi / 180.0;  ///< [rad]
  double theta_per_rad = 0.03;             ///< [rad per rad turned]
  Status validate() const;
  /// The (x, y, theta) covariance of the step `delta`.
  Eigen::Matrix3d covariance(const Pose& delta) const;
};

/// "XY_M,XY_PER_M,THETA_DEG,THETA_PER_RAD".
Status parseScanMatchNoise(const std::string& text, ScanMatchNoise& out);

struct ScanMatchParams {
  ScanMatchNoise noise;
  /// A match is used when the squared Mahalanobis distance between it and odometry's step
  /// (by the sum of both covariances) is within the chi-square gate of this probability (3 dof).
  double gate_probability = 0.999;
  /// A match is used only when at least this share of the scan's points lie near the previous
  /// scan's after it (IcpOdometry::lastInlierShare): a match onto the wrong walls leaves many
  /// points without a partner.
  double min_inlier_share = 0.6;
  Status validate() const;
};

/// What a scan matcher found for one step.
struct ScanMatch {
  Pose delta = Pose::Zero();  ///< the new pose in the previous one's frame
  bool converged = false;
  double inlier_share = 0.0;
};

/// The last step `icp` found (IcpOdometry::next), as a match.
ScanMatch lastMatch(const IcpOdometry& icp);

/// The step the estimator is given: the new pose in the previous one's frame and its (x, y,
/// theta) covariance.
struct MotionEstimate {
  Pose delta = Pose::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  bool scan_matched = false;  ///< the match passed the gate and is fused in
};

/// Odometry's step (`odometry_delta` under `odometry_noise`), fused with the match where that
/// converged, has the inliers and passes the gate.
MotionEstimate scanMatchedStep(const Pose& odometry_delta, const OdometryNoise& odometry_noise,
                               const ScanMatch& match, const ScanMatchParams& params);

}  // namespace slam
}  // namespace scanfeat

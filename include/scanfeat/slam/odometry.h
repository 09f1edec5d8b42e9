// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file odometry.h
/// The odometry motion model (rotation, translation, rotation; Thrun, Burgard and Fox,
/// Probabilistic Robotics, sec. 5.4): the motion between two poses as (rot1, trans, rot2), its
/// noise, and odometry synthesised from a reference trajectory with a fixed seed.
#include <random>
#include <vector>

#include <Eigen/Core>

#include "scanfeat/slam/pose.h"
#include "scanfeat/status.h"

namespace scanfeat {
namespace slam {

/// Noise of the motion model: the variance of each rotation is a1 rot^2 + a2 trans^2, that of
/// the translation a3 trans^2 + a4 (rot1^2 + rot2^2) (rad^2, m^2).
struct OdometryNoise {
  double a1 = 0.01, a2 = 0.001, a3 = 0.01, a4 = 0.001;
  /// Variances added to every step (rot, trans), so that a robot that stands still is not
  /// certain to have stood still.
  double min_rot_var = 1e-8, min_trans_var = 1e-8;
  /// All four coefficients finite and >= 0.
  Status validate() const;
};

/// "A1,A2,A3,A4".
Status parseOdometryNoise(const std::string& text, OdometryNoise& out);

struct OdometryStep {
  double rot1 = 0.0, trans = 0.0, rot2 = 0.0;
};

/// The step that takes `from` to `to`. A step shorter than 1 mm has rot1 = 0 (its heading is
/// undefined), so that turning on the spot is one rotation.
OdometryStep odometryStep(const Pose& from, const Pose& to);

/// `from` moved by `step`; with Jacobians with respect to the pose and to (rot1, trans, rot2)
/// when asked.
Pose applyStep(const Pose& from, const OdometryStep& step, Eigen::Matrix3d* d_pose = nullptr,
               Eigen::Matrix3d* d_step = nullptr);

/// Covariance of (rot1, trans, rot2) for a step under `noise` (diagonal).
Eigen::Matrix3d stepCovariance(const OdometryStep& step, const OdometryNoise& noise);

/// Covariance of the relative pose between(from, applyStep(from, step)) in from's frame.
Eigen::Matrix3d relativePoseCovariance(const OdometryStep& step, const OdometryNoise& noise);

/// Odometry synthesised from a reference trajectory: each step between consecutive reference
/// poses is perturbed by the noise model (Gaussian, seeded) and integrated from the first pose.
class OdometrySynthesizer {
 public:
  OdometrySynthesizer(const OdometryNoise& noise, unsigned seed);
  /// The odometry pose for the next reference pose (the first is returned as it is).
  Pose next(const Pose& reference);
  void reset();

 private:
  OdometryNoise noise_;
  unsigned seed_;
  std::mt19937_64 rng_;
  bool started_ = false;
  Pose last_reference_ = Pose::Zero(), odometry_ = Pose::Zero();
};

}  // namespace slam
}  // namespace scanfeat

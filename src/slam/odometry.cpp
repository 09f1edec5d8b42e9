// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/slam/odometry.h"

#include <cmath>

#include "scanfeat/number_list.h"

namespace scanfeat {
namespace slam {

Status OdometryNoise::validate() const {
  for (double a : {a1, a2, a3, a4, min_rot_var, min_trans_var})
    if (!(std::isfinite(a) && a >= 0.0 && a < 1e6))
      return Status::error(StatusCode::invalid_parameter,
                           "odometry noise coefficients must be finite and >= 0");
  return Status::success();
}

Status parseOdometryNoise(const std::string& text, OdometryNoise& out) {
  double v[4];
  if (!parseNumberList(text, 4, v))
    return Status::error(StatusCode::invalid_parameter,
                         "--odometry-noise wants four numbers A1,A2,A3,A4, got '" + text + "'");
  OdometryNoise n = out;
  n.a1 = v[0], n.a2 = v[1], n.a3 = v[2], n.a4 = v[3];
  Status s = n.validate();
  if (s.ok()) out = n;
  return s;
}

OdometryStep odometryStep(const Pose& from, const Pose& to) {
  OdometryStep s;
  const double dx = to.x() - from.x(), dy = to.y() - from.y();
  s.trans = std::hypot(dx, dy);
  if (s.trans < 1e-3) {
    s.rot1 = 0.0;
  } else {
    s.rot1 = wrapAngle(std::atan2(dy, dx) - from.z());
    // Driving backwards is a short translation, not two half-turns (whose noise, growing with
    // the rotation, would swamp the step).
    if (std::abs(s.rot1) > kPi / 2) {
      s.rot1 = wrapAngle(s.rot1 + kPi);
      s.trans = -s.trans;
    }
  }
  s.rot2 = wrapAngle(to.z() - from.z() - s.rot1);
  return s;
}

Pose applyStep(const Pose& from, const OdometryStep& step, Eigen::Matrix3d* d_pose,
               Eigen::Matrix3d* d_step) {
  const double h = from.z() + step.rot1, c = std::cos(h), s = std::sin(h);
  if (d_pose) *d_pose << 1, 0, -step.trans * s, 0, 1, step.trans * c, 0, 0, 1;
  if (d_step) *d_step << -step.trans * s, c, 0, step.trans * c, s, 0, 1, 0, 1;
  return Pose(from.x() + step.trans * c, from.y() + step.trans * s,
              wrapAngle(from.z() + step.rot1 + step.rot2));
}

Eigen::Matrix3d stepCovariance(const OdometryStep& step, const OdometryNoise& n) {
  const double r1 = step.rot1 * step.rot1, r2 = step.rot2 * step.rot2, t = step.trans * step.trans;
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  q(0, 0) = n.a1 * r1 + n.a2 * t + n.min_rot_var;
  q(1, 1) = n.a3 * t + n.a4 * (r1 + r2) + n.min_trans_var;
  q(2, 2) = n.a1 * r2 + n.a2 * t + n.min_rot_var;
  return q;
}

Eigen::Matrix3d relativePoseCovariance(const OdometryStep& step, const OdometryNoise& noise) {
  Eigen::Matrix3d j;
  applyStep(Pose::Zero(), step, nullptr, &j);
  return j * stepCovariance(step, noise) * j.transpose();
}

OdometrySynthesizer::OdometrySynthesizer(const OdometryNoise& noise, unsigned seed)
    : noise_(noise), seed_(seed), rng_(seed) {}

void OdometrySynthesizer::reset() {
  rng_.seed(seed_);
  started_ = false;
}

Pose OdometrySynthesizer::next(const Pose& reference) {
  if (!started_) {
    started_ = true;
    last_reference_ = odometry_ = reference;
    return odometry_;
  }
  OdometryStep step = odometryStep(last_reference_, reference);
  OdometryNoise sampled = noise_;
  sampled.min_rot_var = sampled.min_trans_var =
      0.0;  // the floor is the estimator's, not the robot's
  const Eigen::Matrix3d q = stepCovariance(step, sampled);
  std::normal_distribution<double> g(0.0, 1.0);
  step.rot1 += std::sqrt(q(0, 0)) * g(rng_);
  step.trans += std::sqrt(q(1, 1)) * g(rng_);
  step.rot2 += std::sqrt(q(2, 2)) * g(rng_);
  odometry_ = applyStep(odometry_, step);
  last_reference_ = reference;
  return odometry_;
}

}  // namespace slam
}  // namespace scanfeat

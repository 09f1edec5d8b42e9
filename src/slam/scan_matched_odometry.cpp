// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/slam/scan_matched_odometry.h"

#include <cmath>

#include <Eigen/LU>

#include "scanfeat/slam/observation.h"
#include "scanfeat/number_list.h"

namespace scanfeat {
namespace slam {

Status ScanMatchNoise::validate() const {
  for (double a : {xy_floor, xy_per_m, theta_floor, theta_per_rad})
    if (!(std::isfinite(a) && a >= 0.0 && a < 1e3))
      return Status::error(StatusCode::invalid_parameter,
                           "scan match noise terms must be finite and >= 0");
  if (!(xy_floor > 0.0 && theta_floor > 0.0))
    return Status::error(StatusCode::invalid_parameter,
                         "scan match noise floors must be > 0 (a match is never exact)");
  return Status::success();
}

Eigen::Matrix3d ScanMatchNoise::covariance(const Pose& delta) const {
  const double t = delta.head<2>().norm(), r = std::abs(delta.z());
  const double vxy = xy_floor * xy_floor + xy_per_m * xy_per_m * t * t;
  const double vth = theta_floor * theta_floor + theta_per_rad * theta_per_rad * r * r;
  return Eigen::Vector3d(vxy, vxy, vth).asDiagonal();
}

Status parseScanMatchNoise(const std::string& text, ScanMatchNoise& out) {
  double v[4];
  if (!parseNumberList(text, 4, v))
    return Status::error(
        StatusCode::invalid_parameter,
        "--scan-match-noise wants four numbers XY_M,XY_PER_M,THETA_DEG,THETA_PER_RAD, got '" +
            text + "'");
  ScanMatchNoise n;
  n.xy_floor = v[0], n.xy_per_m = v[1], n.theta_floor = deg2rad(v[2]), n.theta_per_rad = v[3];
  const Status s = n.validate();
  if (s.ok()) out = n;
  return s;
}

Status ScanMatchParams::validate() const {
  Status s = noise.validate();
  if (s.ok() && !(gate_probability > 0.0 && gate_probability < 1.0))
    s = Status::error(StatusCode::invalid_parameter,
                      "scan match gate probability must lie in (0, 1)");
  if (s.ok() && !(min_inlier_share >= 0.0 && min_inlier_share <= 1.0))
    s = Status::error(StatusCode::invalid_parameter,
                      "scan match minimum inlier share must lie in [0, 1]");
  return s;
}

ScanMatch lastMatch(const IcpOdometry& icp) {
  ScanMatch m;
  m.delta = icp.lastStep();
  m.converged = icp.lastMatched();
  m.inlier_share = icp.lastInlierShare();
  return m;
}

MotionEstimate scanMatchedStep(const Pose& odometry_delta, const OdometryNoise& odometry_noise,
                               const ScanMatch& match, const ScanMatchParams& p) {
  MotionEstimate out;
  out.delta = odometry_delta;
  out.cov = relativePoseCovariance(odometryStep(Pose::Zero(), odometry_delta), odometry_noise);
  const Pose& matched_delta = match.delta;
  if (!match.converged || !matched_delta.allFinite() || !(match.inlier_share >= p.min_inlier_share))
    return out;
  const Eigen::Matrix3d r = p.noise.covariance(matched_delta);
  // The update of odometry's step by the match, in gain form: odometry's covariance is
  // singular across a step too short to have a direction, the sum never is (r is full rank).
  const Eigen::Matrix3d s = out.cov + r;
  Eigen::Vector3d e = matched_delta - odometry_delta;
  e.z() = wrapAngle(e.z());
  const Eigen::Matrix3d s_inv = s.inverse();
  if (!s_inv.allFinite() || !(e.dot(s_inv * e) <= gateThreshold(3, p.gate_probability))) return out;
  const Eigen::Matrix3d k = out.cov * s_inv;
  out.delta = odometry_delta + k * e;
  out.delta.z() = wrapAngle(out.delta.z());
  const Eigen::Matrix3d i_k = Eigen::Matrix3d::Identity() - k;
  // Joseph form: symmetric and positive definite whatever the rounding.
  out.cov = i_k * out.cov * i_k.transpose() + k * r * k.transpose();
  out.scan_matched = true;
  return out;
}

}  // namespace slam
}  // namespace scanfeat

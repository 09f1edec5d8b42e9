// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ekf_slam.h
/// EKF-SLAM over the current pose and every landmark of the map, with Joseph-form updates and
/// each landmark's own covariance as its measurement noise. Landmarks and covariances are
/// handed out in the world form of observation.h (lines as world (theta, d)).
#include <vector>

#include <Eigen/Core>

#include "scanfeat/slam/backend.h"

namespace scanfeat {
namespace slam {

class EkfBackend : public Backend {
 public:
  /// `first_estimates`: Jacobians at the first estimates (Huang, Mourikis and Roumeliotis,
  /// "Analysis and improvement of the consistency of extended Kalman filter based SLAM", ICRA
  /// 2008): the motion's at the predicted poses, each landmark's observation at the landmark's
  /// first estimate. The standard EKF's Jacobians at the latest estimates make heading look
  /// observable, and the filter grows overconfident in it over a long run.
  explicit EkfBackend(bool first_estimates = true);
  void start(const Pose& pose, const Eigen::Matrix3d& cov) override;
  void predict(const OdometryStep& step, const Eigen::Matrix3d& step_cov) override;
  void predictRelative(const Pose& delta, const Eigen::Matrix3d& delta_cov) override;
  Pose pose() const override { return x_.head<3>(); }
  Eigen::Matrix3d poseCovariance() const override { return block(0, 0, 3); }
  Eigen::MatrixXd jointCovariance(const std::vector<int>& ids) const override;
  Eigen::Vector3d landmark(int id) const override;
  Eigen::MatrixXd landmarkCovariance(int id) const override;
  int landmarks() const override { return static_cast<int>(cls_.size()); }
  void update(const std::vector<Observation>& obs, const std::vector<int>& ids) override;
  int add(const Observation& obs) override;
  bool mergesLandmarks() const override { return true; }
  bool merge(int keep, int drop) override;
  double landmarkDistance(int a, int b) const override;
  std::vector<Pose> trajectory() const override { return trajectory_; }
  /// Size of the state (3 + the landmarks' parameters).
  int stateSize() const { return n_; }

 private:
  /// The pose moved to `next` with motion Jacobian `fx` and motion noise `noise` (x, y, theta
  /// in the world frame).
  void propagate(const Pose& next, Eigen::Matrix3d fx, const Eigen::Matrix3d& noise);
  /// The covariance in use: the top-left n x n block of a buffer that grows by doubling. Only
  /// its lower triangle is kept (the update, which dominates a scan, then costs half); read it
  /// through cov(), block() and columns().
  Eigen::Block<Eigen::MatrixXd> P() { return buf_.topLeftCorner(n_, n_); }
  Eigen::Block<const Eigen::MatrixXd> P() const { return buf_.topLeftCorner(n_, n_); }
  double cov(int i, int j) const { return i >= j ? buf_(i, j) : buf_(j, i); }
  /// The dim x dim block at rows r, columns c of the covariance, for blocks that are diagonal
  /// or do not overlap the diagonal (the pose's and the landmarks').
  Eigen::MatrixXd block(int r, int c, int dim) const;
  /// Columns [c, c + dim) of the covariance, every row; c and dim those of the pose or of a
  /// landmark.
  Eigen::MatrixXd columns(int c, int dim) const;
  void reserve(int n);
  Eigen::VectorXd x_;
  Eigen::MatrixXd buf_;
  int n_ = 3;
  std::vector<LandmarkClass> cls_;
  std::vector<int> offset_;
  std::vector<Pose> trajectory_;
  bool first_estimates_ = true;
  Pose predicted_ = Pose::Zero();       ///< the current pose as predicted, before its update
  std::vector<Eigen::Vector3d> first_;  ///< each landmark's first estimate
  /// Lines are held relative to an anchor, the foot point of their first segment's middle:
  /// held in the world form, a short line's d far from the origin is a lever arm times an
  /// uncertain angle, too curved for the filter's linearisation. Zero for other classes.
  std::vector<Eigen::Vector2d> anchor_;
  /// The world form (theta, d >= 0) of a landmark and the Jacobian from its state to it.
  Eigen::Vector3d worldForm(int id, Eigen::Matrix2d* jacobian = nullptr) const;
  /// The Joseph-form update by innovation v with P H^T and S = H P H^T + R; false (nothing
  /// changed) when S is not positive definite.
  bool applyUpdate(const Eigen::VectorXd& v, const Eigen::MatrixXd& PHt, const Eigen::MatrixXd& S);
  /// The constraint world(drop) - world(keep) = 0: its innovation, its Jacobians on the two
  /// landmarks' states, and H P H^T.
  void differenceModel(int keep, int drop, Eigen::VectorXd& v, Eigen::MatrixXd& jk,
                       Eigen::MatrixXd& jd, Eigen::MatrixXd& S) const;
};

}  // namespace slam
}  // namespace scanfeat

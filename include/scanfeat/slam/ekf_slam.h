// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ekf_slam.h
/// EKF-SLAM over the current pose and every landmark of the map, with Joseph-form updates and
/// each landmark's own covariance as its measurement noise.
#include <vector>

#include <Eigen/Core>

#include "scanfeat/slam/backend.h"

namespace scanfeat {
namespace slam {

class EkfBackend : public Backend {
 public:
  EkfBackend();
  void start(const Pose& pose, const Eigen::Matrix3d& cov) override;
  void predict(const OdometryStep& step, const Eigen::Matrix3d& step_cov) override;
  Pose pose() const override { return x_.head<3>(); }
  Eigen::Matrix3d poseCovariance() const override { return P().topLeftCorner<3, 3>(); }
  Eigen::MatrixXd jointCovariance(const std::vector<int>& ids) const override;
  Eigen::Vector3d landmark(int id) const override;
  Eigen::MatrixXd landmarkCovariance(int id) const override;
  int landmarks() const override { return static_cast<int>(cls_.size()); }
  void update(const std::vector<Observation>& obs, const std::vector<int>& ids) override;
  int add(const Observation& obs) override;
  std::vector<Pose> trajectory() const override { return trajectory_; }
  /// Size of the state (3 + the landmarks' parameters).
  int stateSize() const { return n_; }

 private:
  /// The covariance in use: the top-left n x n block of a buffer that grows by doubling.
  Eigen::Block<Eigen::MatrixXd> P() { return buf_.topLeftCorner(n_, n_); }
  Eigen::Block<const Eigen::MatrixXd> P() const { return buf_.topLeftCorner(n_, n_); }
  void reserve(int n);
  Eigen::VectorXd x_;
  Eigen::MatrixXd buf_;
  int n_ = 3;
  std::vector<LandmarkClass> cls_;
  std::vector<int> offset_;
  std::vector<Pose> trajectory_;
};

}  // namespace slam
}  // namespace scanfeat

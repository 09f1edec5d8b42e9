// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file graph_slam.h
/// Poses and landmarks as a sparse nonlinear least-squares problem solved with Ceres: odometry
/// between consecutive poses, every associated observation between its pose and landmark,
/// re-solved every few scans (all poses, or a window of the latest), with a robust loss option.
/// Between solves the latest pose follows odometry and is corrected by its observations with
/// the map held fixed; that pose covariance and one per landmark (fused from its observations)
/// are what association gates with.
#include <memory>
#include <string>
#include <vector>

#include "scanfeat/slam/backend.h"
#include "scanfeat/status.h"

namespace scanfeat {
namespace slam {

struct GraphParams {
  int optimise_every = 10;     ///< scans between solves
  int window = 0;              ///< poses a solve moves (the latest ones); 0 = all
  std::string loss = "huber";  ///< "none", "huber" or "cauchy", on whitened residuals
  double loss_scale = 3.0;     ///< [sigma] where the robust loss departs from the square
  int max_iterations = 10;     ///< per solve (the last solve: 5 times as many)
  Status validate() const;
};

class GraphBackend : public Backend {
 public:
  explicit GraphBackend(const GraphParams& params = GraphParams());
  ~GraphBackend() override;
  void start(const Pose& pose, const Eigen::Matrix3d& cov) override;
  void predict(const OdometryStep& step, const Eigen::Matrix3d& step_cov) override;
  void predictRelative(const Pose& delta, const Eigen::Matrix3d& delta_cov) override;
  Pose pose() const override;
  Eigen::Matrix3d poseCovariance() const override;
  Eigen::MatrixXd jointCovariance(const std::vector<int>& ids) const override;
  Eigen::Vector3d landmark(int id) const override;
  Eigen::MatrixXd landmarkCovariance(int id) const override;
  int landmarks() const override;
  void update(const std::vector<Observation>& obs, const std::vector<int>& ids) override;
  int add(const Observation& obs) override;
  bool revisesObservations() const override;
  bool endScan() override;
  void finish() override;
  std::vector<Pose> trajectory() const override;
  /// Solves so far, and the final cost of the last one.
  int solves() const;
  double lastCost() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slam
}  // namespace scanfeat

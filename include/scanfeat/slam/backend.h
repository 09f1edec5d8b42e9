// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file backend.h
/// What the SLAM front end (LandmarkSlam) asks of an estimator: the pose and landmark
/// estimates with their covariances, a prediction by odometry, an update by associated
/// observations and new landmarks. EkfBackend and GraphBackend implement it.
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scanfeat/slam/observation.h"
#include "scanfeat/slam/odometry.h"
#include "scanfeat/slam/pose.h"

namespace scanfeat {
namespace slam {

enum class BackendKind { ekf, graph };
/// "ekf", "graph".
bool backendFromName(const std::string& name, BackendKind& out);
const char* toString(BackendKind k);

class Backend {
 public:
  virtual ~Backend() = default;
  /// The first pose, with its covariance.
  virtual void start(const Pose& pose, const Eigen::Matrix3d& cov) = 0;
  /// A new pose: the last one moved by `step`, whose (rot1, trans, rot2) covariance is
  /// `step_cov`.
  virtual void predict(const OdometryStep& step, const Eigen::Matrix3d& step_cov) = 0;
  /// A new pose: the last one composed with `delta` (the new pose in the last one's frame),
  /// whose (x, y, theta) covariance is `delta_cov` (a scan-matched step, whose error is not
  /// that of the odometry model's three motions).
  virtual void predictRelative(const Pose& delta, const Eigen::Matrix3d& delta_cov) = 0;
  /// The current pose and its covariance.
  virtual Pose pose() const = 0;
  virtual Eigen::Matrix3d poseCovariance() const = 0;
  /// The joint covariance of the current pose and landmarks `ids` (association.h).
  virtual Eigen::MatrixXd jointCovariance(const std::vector<int>& ids) const = 0;
  virtual Eigen::Vector3d landmark(int id) const = 0;
  virtual Eigen::MatrixXd landmarkCovariance(int id) const = 0;
  virtual int landmarks() const = 0;
  /// Observations of the current pose paired with the landmarks `ids`.
  virtual void update(const std::vector<Observation>& obs, const std::vector<int>& ids) = 0;
  /// A new landmark from an observation of the current pose; returns its id (0, 1, ...).
  virtual int add(const Observation& obs) = 0;
  /// Whether the estimator can merge two landmarks found to be one (merge, landmarkDistance).
  virtual bool mergesLandmarks() const { return false; }
  /// Make landmark `drop` one with `keep` (the constraint that their world forms agree) and
  /// use `keep` for it from now on; false when the estimator does not merge landmarks.
  virtual bool merge(int keep, int drop) {
    (void)keep, (void)drop;
    return false;
  }
  /// The squared Mahalanobis distance between landmarks a and b of one class by their joint
  /// covariance (infinite where the estimator has none).
  virtual double landmarkDistance(int a, int b) const {
    (void)a, (void)b;
    return std::numeric_limits<double>::infinity();
  }
  /// Whether the estimator re-solves from every observation with a robust loss (a graph), so
  /// that what it was given can still be outweighed; an EKF's update is final.
  virtual bool revisesObservations() const { return false; }
  /// The scan is done. Returns true when the estimates moved by more than an update does (a
  /// graph optimised), so that the map's search index is rebuilt.
  virtual bool endScan() { return false; }
  /// The run is done (a graph's last optimisation).
  virtual void finish() {}
  /// The estimated pose of every scan so far (filtered for the EKF, smoothed for the graph).
  virtual std::vector<Pose> trajectory() const = 0;
};

}  // namespace slam
}  // namespace scanfeat

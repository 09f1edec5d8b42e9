// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file landmark_slam.h
/// Landmark SLAM: per scan, odometry predicts the pose, the scan's landmarks are associated
/// with the map (association.h), the back end (EKF or graph) is updated, and observations
/// that matched nothing are held as tentative landmarks until they are seen again, so that
/// clutter seen once does not enter the map.
#include <memory>
#include <utility>
#include <vector>

#include "scanfeat/landmarks/landmarks.h"
#include "scanfeat/slam/association.h"
#include "scanfeat/slam/backend.h"
#include "scanfeat/slam/graph_slam.h"
#include "scanfeat/slam/odometry.h"
#include "scanfeat/slam/trajectory_smoother.h"

namespace scanfeat {
namespace slam {

struct SlamParams {
  BackendKind backend = BackendKind::ekf;
  AssociationParams association;
  ObservationOptions observations;
  GraphParams graph;
  /// The odometry noise the estimator assumes.
  OdometryNoise odometry;
  int confirm_sightings = 2;  ///< a tentative landmark enters the map on its n-th sighting
  int tentative_scans = 3;    ///< and is forgotten after this many scans without one
  /// Keep every step and observation given to the estimator, so that smooth() can re-estimate
  /// the trajectory after the run (trajectory_smoother.h). Meant for the EKF, whose poses are
  /// filtered; the graph's are smoothed already.
  bool smooth = false;
  SmootherParams smoother;
  Status validate() const;
};

/// What one scan did.
struct ScanUpdate {
  int observations = 0;  ///< usable landmarks of the scan
  int matched = 0;       ///< associated with the map
  int added = 0;         ///< entered the map (tentatives seen again)
  int tentative = 0;     ///< held as tentative
  Pose pose = Pose::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  AssociationResult association;
};

/// A landmark of the final map.
struct MapEntry {
  MapLandmark landmark;
  Eigen::MatrixXd cov;
};

class LandmarkSlam {
 public:
  /// Throws std::invalid_argument (naming the parameter) when `params` do not validate.
  explicit LandmarkSlam(const SlamParams& params = SlamParams());
  ~LandmarkSlam();
  const SlamParams& params() const { return params_; }
  /// The first scan's pose (and its covariance); then its landmarks go in with a zero step.
  void start(const Pose& pose, const Eigen::Matrix3d& cov = Eigen::Matrix3d::Zero());
  bool started() const { return started_; }
  /// The next scan: the odometry step since the previous scan and the scan's landmarks. A scan
  /// with no landmarks is a prediction.
  void addScan(const OdometryStep& odometry, const Landmarks& landmarks, ScanUpdate& out);
  /// The same with the step given as the new pose in the previous one's frame and its (x, y,
  /// theta) covariance (a scan-matched step, scan_matched_odometry.h).
  void addScan(const Pose& delta, const Eigen::Matrix3d& delta_cov, const Landmarks& landmarks,
               ScanUpdate& out);
  /// After the last scan (the graph's final solve).
  void finish();
  std::vector<Pose> trajectory() const { return backend_->trajectory(); }
  /// With params().smooth, after finish(): the pose of every scan re-estimated from all the
  /// steps and observations, started from trajectory() and the final map; empty without it.
  const std::vector<Pose>& smooth();
  std::vector<MapEntry> map() const;
  const Backend& backend() const { return *backend_; }
  int mapSize() const { return backend_->landmarks(); }

 private:
  struct Tentative {
    Observation obs;       ///< its latest sighting
    Eigen::Vector3d mean;  ///< world frame
    Eigen::Matrix3d cov;
    MapLandmark shape;
    int sightings = 0, last_scan = 0;
    /// The sightings before the latest, with their scans (kept for the smoother only).
    std::vector<std::pair<int, Observation>> earlier;
  };
  /// The scan's landmarks after the prediction: association, update, tentatives.
  void observe(const Landmarks& landmarks, ScanUpdate& out);
  /// Take a landmark's estimate from the back end (a line's extent onto the moved line).
  void refresh(int id);
  void refreshAll();
  void extend(MapLandmark& m, const Observation& o, const Pose& pose) const;
  void handleUnmatched(const std::vector<Observation>& obs, const std::vector<int>& match,
                       ScanUpdate& out);
  int mapDuplicate(const Tentative& tv, const Pose& pose) const;
  void mergeDuplicates(const std::vector<int>& observed);
  SlamParams params_;
  std::unique_ptr<Backend> backend_;
  std::vector<MapLandmark> map_;
  LandmarkIndex index_;
  std::vector<Tentative> tentative_;
  std::vector<Observation> obs_;
  /// Buffers of the map's duplicate searches (mapDuplicate, mergeDuplicates).
  mutable std::vector<Eigen::Vector2d> search_points_;
  mutable std::vector<int> candidates_;
  TrajectorySmoother smoother_;
  std::vector<Pose> smoothed_;
  bool started_ = false;
  int scan_ = 0;
};

}  // namespace slam
}  // namespace scanfeat

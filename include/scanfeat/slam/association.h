// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file association.h
/// Data association of a scan's observations with a map of landmarks: candidates from a k-d
/// tree over the map in the world frame (FLANN), individual compatibility by a chi-square gate
/// on the innovation, and either the nearest compatible landmark per observation or Joint
/// Compatibility Branch and Bound (Neira and Tardos, IEEE Trans. Robotics and Automation
/// 17(6), 2001).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scanfeat/slam/observation.h"
#include "scanfeat/status.h"

namespace scanfeat {
namespace slam {

/// A landmark of the map, as association sees it.
struct MapLandmark {
  LandmarkClass cls = LandmarkClass::line;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  ///< world frame
  /// Lines: the extent seen so far (world points on the line); points: e0 = e1 = the point.
  Eigen::Vector2d e0 = Eigen::Vector2d::Zero(), e1 = Eigen::Vector2d::Zero();
  double direction = 0.0;  ///< corners and edges: as in Observation, in the world frame
  int seen = 0;            ///< scans that observed it
  /// Folded into another landmark (LandmarkSlam's map merge): no longer searched or reported.
  bool merged = false;
};

enum class AssociationStrategy { nearest_neighbour, jcbb };
/// "nn", "jcbb".
bool strategyFromName(const std::string& name, AssociationStrategy& out);
const char* toString(AssociationStrategy s);

struct AssociationParams {
  AssociationStrategy strategy = AssociationStrategy::jcbb;
  double gate_probability = 0.999;   ///< of the chi-square gates (individual and joint)
  double search_radius = 1.0;        ///< [m] beyond the pose's 3-sigma position uncertainty
  double line_sample_spacing = 0.5;  ///< [m] lines enter the k-d tree as points this far apart
  /// [m] a line's segment must come this close to the map line's extent (collinear wall pieces
  /// either side of a door are one line)
  double line_overlap_margin = 2.0;
  double max_direction_difference = deg2rad(45.0);  ///< corners and edges
  long jcbb_max_nodes = 20000;  ///< search budget per scan; the best hypothesis so far is kept
  Status validate() const;
};

/// The covariance of (pose, the landmarks `ids` in that order) as one matrix: 3 + the sum of
/// their dimensions square.
using JointCovariance = std::function<Eigen::MatrixXd(const std::vector<int>& ids)>;

/// Candidate search: a k-d tree over points of the map's landmarks in the world frame (the
/// landmark's point, or points along a line's extent). Points are added as landmarks appear or
/// grow; rebuild() after the map has moved (a loop closure).
class LandmarkIndex {
 public:
  explicit LandmarkIndex(double line_sample_spacing = 0.5);
  ~LandmarkIndex();
  LandmarkIndex(LandmarkIndex&&) noexcept;
  LandmarkIndex& operator=(LandmarkIndex&&) noexcept;
  /// Index the landmark `id` (again, after its extent grew: only the new part is added).
  void update(int id, const MapLandmark& landmark);
  void rebuild(const std::vector<MapLandmark>& map);
  /// Landmarks with an indexed point within `radius` of any of `points` (sorted, unique).
  void query(const std::vector<Eigen::Vector2d>& points, double radius,
             std::vector<int>& ids) const;
  std::size_t points() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Points of an observation in the world frame for candidate search.
void observationSearchPoints(const Observation& obs, const Pose& pose, double line_spacing,
                             std::vector<Eigen::Vector2d>& out);
/// Points of a map landmark for candidate search (a line's extent every line_spacing).
void landmarkSearchPoints(const MapLandmark& landmark, double line_spacing,
                          std::vector<Eigen::Vector2d>& out);

struct AssociationResult {
  std::vector<int> match;  ///< per observation: map id, or -1
  double joint_d2 = 0.0;   ///< Mahalanobis distance of the chosen pairings together
  long candidates = 0;     ///< pairs tested for individual compatibility
  long nodes = 0;          ///< JCBB: hypotheses visited
  int pairings() const;
};

/// Associate `obs` (sensor frame of `pose`) with `map`. `cov` gives the joint covariance of the
/// pose and the candidate landmarks.
void associate(const std::vector<Observation>& obs, const Pose& pose,
               const Eigen::Matrix3d& pose_cov, const std::vector<MapLandmark>& map,
               const LandmarkIndex& index, const JointCovariance& cov,
               const AssociationParams& params, AssociationResult& out);

/// Tests that need no covariance: a line's segment must come within line_overlap_margin of the
/// map line's extent (collinear walls far apart are different landmarks); corners and edges
/// must face alike (max_direction_difference); the classes must be equal.
bool shapeCompatible(const Observation& obs, const Pose& pose, const MapLandmark& landmark,
                     const AssociationParams& params);

/// Individual compatibility: is observation `o` compatible with the landmark whose
/// covariance with the pose is `C` ((3 + dim) square, pose first)? Returns the squared
/// Mahalanobis distance (infinite when S is not positive definite).
double individualDistance(const Observation& o, const Pose& pose, const MapLandmark& l,
                          const Eigen::MatrixXd& C);

/// Joint Mahalanobis distance of pairings (obs[i], map[ids[i]]) given the joint covariance `C`
/// of (pose, distinct landmarks in `order`); `order` lists each landmark once.
double jointDistance(const std::vector<Observation>& obs, const std::vector<int>& obs_index,
                     const std::vector<int>& ids, const Pose& pose,
                     const std::vector<MapLandmark>& map, const std::vector<int>& order,
                     const Eigen::MatrixXd& C);

}  // namespace slam
}  // namespace scanfeat

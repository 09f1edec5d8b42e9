// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file trajectory_smoother.h
/// The trajectory of a filtered run, re-estimated once the run is over from everything the
/// filter was given: each motion step between consecutive poses and each observation paired
/// with its landmark, as one least-squares problem over every pose and landmark (Ceres), started
/// from the filter's poses and final map. A filter's pose is its estimate given the scans so
/// far; it jumps where a loop closes and moves with each scan's correction. The smoothed pose is
/// the estimate given every scan, which is what the relative pose error asks of a trajectory.
/// The association stays the filter's.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scanfeat/slam/observation.h"
#include "scanfeat/slam/pose.h"
#include "scanfeat/status.h"

namespace scanfeat {
namespace slam {

/// The filter's associations include some wrong ones, which an EKF cannot undo and a least-squares
/// problem without a robust loss follows. Measured on the five shared logs (seeds 1-3, docs/
/// slam.md), a Cauchy loss at 1 sigma meets the relative-error target on more runs than at 2 or
/// 3 sigma or than a Huber loss at 3, and costs little on the simulated floor (ATE 7-9 mm against
/// 6-8 at 2 or 3 sigma, seeds 1-4).
struct SmootherParams {
  std::string loss = "cauchy";  ///< "none", "huber" or "cauchy", on whitened observation residuals
  double loss_scale = 1.0;      ///< [sigma] where the robust loss departs from the square
  /// The filter's poses are far from the smoothed ones where a loop closed late: on the shared
  /// logs and the simulated floor the solve converges in 22-130 iterations.
  int max_iterations = 500;
  Status validate() const;
};

class TrajectorySmoother {
 public:
  /// Throws std::invalid_argument (naming the parameter) when `params` do not validate.
  explicit TrajectorySmoother(const SmootherParams& params = SmootherParams());
  /// Forget everything; the first pose is the map's frame (held fixed).
  void start();
  /// A new pose: `delta` (the new pose in the last one's frame) with (x, y, theta) covariance
  /// `delta_cov`.
  void addMotion(const Pose& delta, const Eigen::Matrix3d& delta_cov);
  /// An observation of landmark `landmark` from pose `pose` (0, 1, ...; -1: the latest). A
  /// landmark's sightings before it entered the filter's map (as a tentative) count too.
  void addObservation(const Observation& obs, int landmark, int pose = -1);
  /// Landmark `drop` is `keep` (merged by the filter): its observations are `keep`'s.
  void mergeLandmarks(int keep, int drop);
  int poses() const { return static_cast<int>(motion_.size()) + 1; }
  /// The smoothed poses, from `initial` (one per pose, the first held) and the landmarks'
  /// world forms `landmarks` (observation.h; indexed by landmark id). Poses beyond `initial`
  /// and observations of landmarks beyond `landmarks` are not used.
  std::vector<Pose> solve(const std::vector<Pose>& initial,
                          const std::vector<Eigen::Vector3d>& landmarks,
                          const std::vector<LandmarkClass>& classes) const;

 private:
  struct Motion {
    Pose delta;
    Eigen::Matrix3d cov;
  };
  struct Sighting {
    int pose, landmark;
    Observation obs;
  };
  int resolve(int id) const;
  SmootherParams params_;
  std::vector<Motion> motion_;
  std::vector<Sighting> sightings_;
  std::vector<int> alias_;  ///< alias_[id] = the landmark id stands for (itself unless merged)
};

}  // namespace slam
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file icp_odometry.h
/// The scan matcher a PCL user would write, as a baseline: pcl::IterativeClosestPoint of each
/// scan against the previous one (x, y and heading only), seeded by odometry, and the poses
/// it chains. Each step, with the share of points it brings next to the previous scan's, is
/// also the motion input of scan-matched SLAM (scan_matched_odometry.h).
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "scanfeat/slam/pose.h"

namespace scanfeat {
namespace slam {

struct IcpParams {
  double max_correspondence_distance = 0.5;  ///< [m]
  int max_iterations = 50;
  double transformation_epsilon = 1e-8;
  double max_range = 30.0;       ///< [m] readings beyond are left out (far, sparse, noisy)
  double inlier_distance = 0.1;  ///< [m] lastInlierShare()
};

class IcpOdometry {
 public:
  explicit IcpOdometry(const IcpParams& params = IcpParams());
  ~IcpOdometry();
  /// The first scan's points (sensor frame) and pose.
  void start(const std::vector<Eigen::Vector2d>& points, const Pose& pose);
  /// The next scan: its points and the odometry step since the previous scan, as a relative
  /// pose in the previous sensor frame. Returns the chained pose; where ICP does not converge
  /// (or a scan has too few points) the odometry step is taken.
  Pose next(const std::vector<Eigen::Vector2d>& points, const Pose& odometry_delta);
  long failures() const;
  /// The last call's step (this scan in the previous sensor frame), whether ICP found it
  /// (false where odometry's step was taken), and the share of this scan's points that lie
  /// within `inlier_distance` of the previous scan's after it.
  const Pose& lastStep() const;
  bool lastMatched() const;
  double lastInlierShare() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slam
}  // namespace scanfeat

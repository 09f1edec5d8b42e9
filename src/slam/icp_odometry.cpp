// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/slam/icp_odometry.h"

#include <cmath>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>

namespace scanfeat {
namespace slam {

struct IcpOdometry::Impl {
  IcpParams p;
  pcl::PointCloud<pcl::PointXYZ>::Ptr previous{new pcl::PointCloud<pcl::PointXYZ>};
  Pose pose = Pose::Zero(), step = Pose::Zero();
  long failures = 0;
  bool matched = false;
  // The last match's aligned points and the scan they were matched to, for the inlier share,
  // which is computed when asked for (the baseline never asks).
  pcl::PointCloud<pcl::PointXYZ> aligned;
  pcl::PointCloud<pcl::PointXYZ>::Ptr target;
  double inliers = -1.0;  // not computed yet
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;

  // The share of `aligned` within the inlier distance of the target's points.
  double inlierShare() {
    if (!matched || aligned.empty()) return 0.0;
    tree.setInputCloud(target);
    pcl::Indices k(1);
    std::vector<float> d2(1);
    const float r2 = static_cast<float>(p.inlier_distance * p.inlier_distance);
    long in = 0;
    for (const auto& q : aligned.points) in += tree.nearestKSearch(q, 1, k, d2) == 1 && d2[0] <= r2;
    return static_cast<double>(in) / static_cast<double>(aligned.size());
  }
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;

  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(const std::vector<Eigen::Vector2d>& pts) const {
    pcl::PointCloud<pcl::PointXYZ>::Ptr c(new pcl::PointCloud<pcl::PointXYZ>);
    c->reserve(pts.size());
    for (const auto& q : pts)
      if (q.allFinite() && q.norm() <= p.max_range)
        c->push_back(pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()), 0.0f));
    return c;
  }
};

IcpOdometry::IcpOdometry(const IcpParams& params) : impl_(new Impl) {
  impl_->p = params;
  auto& icp = impl_->icp;
  icp.setMaxCorrespondenceDistance(params.max_correspondence_distance);
  icp.setMaximumIterations(params.max_iterations);
  icp.setTransformationEpsilon(params.transformation_epsilon);
  // The planar estimate (x, y, yaw): points all at z = 0 leave the full 3D one ill-posed.
  icp.setTransformationEstimation(
      pcl::make_shared<
          pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ>>());
}

IcpOdometry::~IcpOdometry() = default;

long IcpOdometry::failures() const { return impl_->failures; }
const Pose& IcpOdometry::lastStep() const { return impl_->step; }
bool IcpOdometry::lastMatched() const { return impl_->matched; }
double IcpOdometry::lastInlierShare() const {
  if (impl_->inliers < 0.0) impl_->inliers = impl_->inlierShare();
  return impl_->inliers;
}

void IcpOdometry::start(const std::vector<Eigen::Vector2d>& points, const Pose& pose) {
  impl_->previous = impl_->cloud(points);
  impl_->pose = pose;
  impl_->failures = 0;
  impl_->step = Pose::Zero();
  impl_->matched = false;
  impl_->inliers = 0.0;
  impl_->aligned.clear();
  impl_->target.reset();
}

Pose IcpOdometry::next(const std::vector<Eigen::Vector2d>& points, const Pose& delta) {
  Impl& im = *impl_;
  auto current = im.cloud(points);
  Pose step = delta;
  im.matched = false;
  im.inliers = 0.0;
  im.aligned.clear();
  im.target.reset();
  if (current->size() >= 10 && im.previous->size() >= 10) {
    // Source = this scan, target = the previous one: the transform is this scan's pose in the
    // previous sensor frame, which odometry predicts.
    Eigen::Matrix4f guess = Eigen::Matrix4f::Identity();
    const float c = static_cast<float>(std::cos(delta.z())),
                s = static_cast<float>(std::sin(delta.z()));
    guess(0, 0) = c, guess(0, 1) = -s, guess(1, 0) = s, guess(1, 1) = c;
    guess(0, 3) = static_cast<float>(delta.x()), guess(1, 3) = static_cast<float>(delta.y());
    im.icp.setInputSource(current);
    im.icp.setInputTarget(im.previous);
    im.icp.align(im.aligned, guess);
    if (im.icp.hasConverged()) {
      const Eigen::Matrix4f t = im.icp.getFinalTransformation();
      step = Pose(t(0, 3), t(1, 3), std::atan2(t(1, 0), t(0, 0)));
      im.matched = true;
      im.target = im.previous;
      im.inliers = -1.0;
    } else {
      ++im.failures;
    }
  } else {
    ++im.failures;
  }
  im.step = step;
  im.pose = compose(im.pose, step);
  im.previous = current;
  return im.pose;
}

}  // namespace slam
}  // namespace scanfeat

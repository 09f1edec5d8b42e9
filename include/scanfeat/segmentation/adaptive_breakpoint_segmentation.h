// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file adaptive_breakpoint_segmentation.h
/// PCL-style Adaptive Breakpoint Detector.
#include "scanfeat/segmentation/adaptive_breakpoint.h"
#include "scanfeat/segmentation/scan_segmentation.h"

namespace scanfeat {

/// Adaptive Breakpoint Detector (Borges & Aldon 2004) as a ScanSegmentation.
/// \code
///   AdaptiveBreakpointSegmentation<pcl::PointXYZ> abd;
///   abd.setInputCloud(cloud);
///   std::vector<pcl::PointIndices> clusters;
///   abd.segment(clusters);
/// \endcode
template <typename PointT>
class AdaptiveBreakpointSegmentation : public ScanSegmentation<PointT> {
 public:
  using Ptr = std::shared_ptr<AdaptiveBreakpointSegmentation<PointT>>;
  using ConstPtr = std::shared_ptr<const AdaptiveBreakpointSegmentation<PointT>>;

  explicit AdaptiveBreakpointSegmentation(const BreakpointParams& params = {}) : params_(params) {}

  void setParams(const BreakpointParams& params) { params_ = params; }
  const BreakpointParams& getParams() const { return params_; }
  void setLambda(double lambda) { params_.lambda = lambda; }
  void setMinClusterPoints(int n) { params_.min_cluster_points = n; }

  /// Breakpoints of the last segment() call (compact reading indices of its scan).
  const BreakpointSegmentation& getResult() const { return result_; }

 protected:
  Status segmentScan(const Scan& scan, std::vector<std::pair<int, int>>& ranges) override;

  BreakpointParams params_;
  BreakpointSegmentation result_;
  using ScanSegmentation<PointT>::noise_;
};

}  // namespace scanfeat

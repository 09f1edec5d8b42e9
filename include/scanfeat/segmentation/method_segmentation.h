// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file method_segmentation.h
/// PCL front ends of the segmenters in segmenters.h, as ScanSegmentation subclasses:
/// DietmayerSegmentation, SantosSegmentation, LeeSegmentation, KalmanBreakpointSegmentation,
/// SegmentsSegmentation and AdaSegmentation (AdaptiveBreakpointSegmentation has its own header).
/// \code
///   scanfeat::KalmanBreakpointSegmentation<pcl::PointXYZ> kf;
///   kf.setInputCloud(cloud);
///   std::vector<pcl::PointIndices> clusters;
///   kf.segment(clusters);
/// \endcode
#include "scanfeat/segmentation/scan_segmentation.h"
#include "scanfeat/segmentation/segmenters.h"

namespace scanfeat {

/// A segmenter defined by its parameter struct (one of segmenters.h's).
template <typename PointT, typename Params>
class MethodSegmentation : public ScanSegmentation<PointT> {
 public:
  using Ptr = std::shared_ptr<MethodSegmentation<PointT, Params>>;
  using ConstPtr = std::shared_ptr<const MethodSegmentation<PointT, Params>>;

  explicit MethodSegmentation(const Params& params = {}) : params_(params) {}
  void setParams(const Params& p) { params_ = p; }
  const Params& getParams() const { return params_; }
  /// Cluster size and gap bridging (shared with the ABD).
  void setCommonParams(const BreakpointParams& p) { common_ = p; }
  const BreakpointParams& getCommonParams() const { return common_; }
  /// Breakpoints of the last segment() call (compact reading indices of its scan).
  const BreakpointSegmentation& getResult() const { return result_; }

 protected:
  Status segmentScan(const Scan& scan, std::vector<std::pair<int, int>>& ranges) override;

  Params params_;
  BreakpointParams common_;
  BreakpointSegmentation result_;
  using ScanSegmentation<PointT>::noise_;
};

template <typename PointT>
using DietmayerSegmentation = MethodSegmentation<PointT, DietmayerParams>;
template <typename PointT>
using SantosSegmentation = MethodSegmentation<PointT, SantosParams>;
template <typename PointT>
using LeeSegmentation = MethodSegmentation<PointT, LeeParams>;
template <typename PointT>
using KalmanBreakpointSegmentation = MethodSegmentation<PointT, KalmanBreakpointParams>;
template <typename PointT>
using SegmentsSegmentation = MethodSegmentation<PointT, SegmentsParams>;
template <typename PointT>
using AdaSegmentation = MethodSegmentation<PointT, AdaParams>;

}  // namespace scanfeat

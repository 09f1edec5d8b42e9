// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file scan_segmentation.h
/// Base class of the scan segmenters: pcl::PCLBase in, clusters as pcl::PointIndices out.
#include <memory>
#include <vector>

#include <pcl/PointIndices.h>
#include <pcl/pcl_base.h>

#include "scanfeat/scan.h"
#include "scanfeat/status.h"

namespace scanfeat {

/// A segmenter of an organised 1xN scan cloud in beam order. The indices (setIndices) select
/// the beams that count as readings; other beams are treated as no-returns.
template <typename PointT>
class ScanSegmentation : public pcl::PCLBase<PointT> {
 public:
  using Ptr = std::shared_ptr<ScanSegmentation<PointT>>;
  using ConstPtr = std::shared_ptr<const ScanSegmentation<PointT>>;

  ~ScanSegmentation() override = default;

  void setNoiseModel(const NoiseModel& noise) { noise_ = noise; }
  const NoiseModel& getNoiseModel() const { return noise_; }

  /// Segment the input cloud; clusters hold cloud indices of the valid beams, in beam order.
  /// Returns false (and leaves clusters empty) when the input is unusable; see lastStatus().
  bool segment(std::vector<pcl::PointIndices>& clusters);
  const Status& lastStatus() const { return status_; }

 protected:
  /// Cluster the scan; results as ranges of compact reading indices.
  virtual Status segmentScan(const Scan& scan, std::vector<std::pair<int, int>>& ranges) = 0;

  NoiseModel noise_;
  Scan scan_;
  Status status_;
  std::vector<std::pair<int, int>> ranges_;
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;
  using pcl::PCLBase<PointT>::use_indices_;
  using pcl::PCLBase<PointT>::fake_indices_;
};

}  // namespace scanfeat

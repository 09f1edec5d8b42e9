// SPDX-License-Identifier: BSD-3-Clause
#pragma once
#include "scanfeat/impl/scan.hpp"
#include "scanfeat/segmentation/adaptive_breakpoint_segmentation.h"
#include "scanfeat/segmentation/method_segmentation.h"
#include "scanfeat/segmentation/scan_segmentation.h"

namespace scanfeat {

template <typename PointT>
bool ScanSegmentation<PointT>::segment(std::vector<pcl::PointIndices>& clusters) {
  clusters.clear();
  if (!this->initCompute()) {
    status_ = Status::error(StatusCode::invalid_input, "no input cloud");
    return false;
  }
  const pcl::Indices* idx = (use_indices_ && !fake_indices_) ? indices_.get() : nullptr;
  status_ = scanFromCloud(*input_, scan_, idx);
  if (status_.ok()) status_ = segmentScan(scan_, ranges_);
  if (status_.ok()) {
    clusters.resize(ranges_.size());
    for (std::size_t c = 0; c < ranges_.size(); ++c) {
      auto& pi = clusters[c];
      pi.header = input_->header;
      pi.indices.clear();
      for (int k = ranges_[c].first; k <= ranges_[c].second; ++k)
        pi.indices.push_back(scan_.beam[k]);
    }
  }
  this->deinitCompute();
  return status_.ok();
}

template <typename PointT>
Status AdaptiveBreakpointSegmentation<PointT>::segmentScan(
    const Scan& scan, std::vector<std::pair<int, int>>& ranges) {
  Status s = params_.validate(scan.angle_increment);
  if (!s.ok()) return s;
  s = noise_.validate();
  if (!s.ok()) return s;
  segmentAdaptiveBreakpoints(scan, params_, noise_, result_);
  ranges.clear();
  for (const auto& c : result_.clusters) ranges.emplace_back(c.first, c.last);
  return Status::success();
}

template <typename PointT, typename Params>
Status MethodSegmentation<PointT, Params>::segmentScan(const Scan& scan,
                                                       std::vector<std::pair<int, int>>& ranges) {
  Status s = noise_.validate();
  if (s.ok()) s = params_.validate(scan.angle_increment);
  if (s.ok()) s = common_.validateShared();
  if (!s.ok()) return s;
  params_.segment(scan, common_, noise_, result_);
  ranges.clear();
  for (const auto& c : result_.clusters) ranges.emplace_back(c.first, c.last);
  return Status::success();
}

}  // namespace scanfeat

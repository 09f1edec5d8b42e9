// SPDX-License-Identifier: BSD-3-Clause
#pragma once
#include <cmath>
#include <limits>

#include "scanfeat/features/adaptive_curvature.h"
#include "scanfeat/impl/scan.hpp"

namespace scanfeat {

template <typename PointT>
bool AdaptiveCurvatureEstimation<PointT>::compute(CurvatureFeatures& output) {
  output.curvature.clear();
  output.kf.clear();
  output.kb.clear();
  if (!this->initCompute()) {
    status_ = Status::error(StatusCode::invalid_input, "no input cloud");
    return false;
  }
  status_ = params_.validate();
  if (status_.ok()) status_ = noise_.validate();
  const pcl::Indices* idx = (use_indices_ && !fake_indices_) ? indices_.get() : nullptr;
  if (status_.ok()) status_ = scanFromCloud(*input_, scan_, idx);
  if (status_.ok()) status_ = breakpoint_params_.validate(scan_.angle_increment);
  if (status_.ok()) computeFeature(output);
  this->deinitCompute();
  return status_.ok();
}

template <typename PointT>
void AdaptiveCurvatureEstimation<PointT>::computeFeature(CurvatureFeatures& output) {
  segmentAdaptiveBreakpoints(scan_, breakpoint_params_, noise_, segmentation_);
  computeAdaptiveCurvature(scan_, segmentation_.clusters, params_, profile_);
  const std::size_t n = scan_.beams();
  output.curvature.assign(n, std::numeric_limits<float>::quiet_NaN());
  output.kf.assign(n, 0);
  output.kb.assign(n, 0);
  for (const auto& c : segmentation_.clusters)
    for (int k = c.first; k <= c.last; ++k) {
      const int b = scan_.beam[k];
      output.curvature[b] = static_cast<float>(profile_.kappa[k]);
      output.kf[b] = profile_.kf[k];
      output.kb[b] = profile_.kb[k];
    }
}

}  // namespace scanfeat

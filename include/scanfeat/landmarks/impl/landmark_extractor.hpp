// SPDX-License-Identifier: BSD-3-Clause
#pragma once
#include "scanfeat/impl/scan.hpp"
#include "scanfeat/landmarks/impl/scan_extractor.hpp"
#include "scanfeat/landmarks/landmark_extractor.h"

namespace scanfeat {

template <typename PointT>
bool LandmarkExtractor<PointT>::extract(Landmarks& out) {
  out.clear();
  if (!this->initCompute()) {
    status_ = Status::error(StatusCode::invalid_input, "no input cloud");
    return false;
  }
  const pcl::Indices* idx = (use_indices_ && !fake_indices_) ? indices_.get() : nullptr;
  status_ = extractor_.extract(*input_, std::nullopt, out, idx);
  this->deinitCompute();
  return status_.ok();
}

}  // namespace scanfeat

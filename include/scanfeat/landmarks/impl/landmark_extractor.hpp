// SPDX-License-Identifier: BSD-3-Clause
#pragma once
#include "scanfeat/impl/scan.hpp"
#include "scanfeat/landmarks/landmark_extractor.h"

namespace scanfeat {

template <typename PointT>
bool LandmarkExtractor<PointT>::extract(Landmarks& out) {
  out.clear();
  if (!this->initCompute()) {
    status_ = Status::error(StatusCode::invalid_input, "no input cloud");
    return false;
  }
  const std::vector<int>* idx = (use_indices_ && !fake_indices_) ? indices_.get() : nullptr;
  status_ = scanFromCloud(*input_, scan_, idx);
  if (status_.ok()) status_ = pipeline_.run(scan_, out);
  this->deinitCompute();
  return status_.ok();
}

}  // namespace scanfeat

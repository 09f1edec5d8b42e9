// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file landmark_extractor.h
/// LandmarkExtractor<PointT>: the whole pipeline on an organised PCL scan cloud.
#include <memory>

#include <pcl/pcl_base.h>

#include "scanfeat/landmarks/landmark_pipeline.h"
#include "scanfeat/landmarks/scan_extractor.h"
#include "scanfeat/point_types.h"
#include "scanfeat/scan.h"

namespace scanfeat {

/// \code
///   scanfeat::LandmarkExtractor<pcl::PointXYZ> extractor;   // default parameters
///   extractor.setInputCloud(cloud);                          // 1xN, beam order, NaN = no return
///   scanfeat::Landmarks landmarks;
///   if (!extractor.extract(landmarks)) std::cerr << extractor.lastStatus().message;
/// \endcode
/// Indices (setIndices) select the beams that count as readings; the others are no-returns.
/// The cloud goes through ScanExtractor: the parameters' pre-processing applies (without a
/// twist, so no de-skew).
template <typename PointT>
class LandmarkExtractor : public pcl::PCLBase<PointT> {
 public:
  using Ptr = std::shared_ptr<LandmarkExtractor<PointT>>;
  using ConstPtr = std::shared_ptr<const LandmarkExtractor<PointT>>;

  LandmarkExtractor() = default;
  /// Throws std::invalid_argument, naming the bad key, when `params` do not validate.
  explicit LandmarkExtractor(const LandmarkParams& params) : extractor_(params) {}

  /// Returns the validation status; invalid parameters are not applied.
  Status setParams(const LandmarkParams& params) { return extractor_.setParams(params); }
  const LandmarkParams& getParams() const { return extractor_.params(); }

  bool extract(Landmarks& out);
  const Status& lastStatus() const { return status_; }

  /// The scan and intermediate results of the last extract().
  const Scan& scan() const { return extractor_.scan(); }
  const LandmarkPipeline& pipeline() const { return extractor_.pipeline(); }

 private:
  ScanExtractor extractor_;
  Status status_;
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;
  using pcl::PCLBase<PointT>::use_indices_;
  using pcl::PCLBase<PointT>::fake_indices_;
};

}  // namespace scanfeat

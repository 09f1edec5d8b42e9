// SPDX-License-Identifier: BSD-3-Clause
#pragma once
#include "scanfeat/impl/scan.hpp"
#include "scanfeat/landmarks/scan_extractor.h"

namespace scanfeat {

namespace detail {
double steadyMicroseconds();
}  // namespace detail

template <typename PointT>
Status ScanExtractor::buildScan(const pcl::PointCloud<PointT>& cloud,
                                const std::optional<Twist>& twist, const pcl::Indices* indices) {
  build_t0_ = detail::steadyMicroseconds();
  return preprocess(scanFromCloud(cloud, raw_, indices, &params_.cloud), 0.0, twist);
}

template <typename PointT>
Status ScanExtractor::extract(const pcl::PointCloud<PointT>& cloud,
                              const std::optional<Twist>& twist, Landmarks& out,
                              const pcl::Indices* indices) {
  return extractBuilt(buildScan(cloud, twist, indices), out);
}

}  // namespace scanfeat

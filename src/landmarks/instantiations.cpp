// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations of the landmark extractor for the supported point types (compiled once).
#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

#include "scanfeat/landmarks/impl/landmark_extractor.hpp"
#include "scanfeat/landmarks/impl/scan_extractor.hpp"
#include "scanfeat/point_types.h"

#define PCL_INSTANTIATE_LandmarkExtractor(T)                                                  \
  template class scanfeat::LandmarkExtractor<T>;                                              \
  template scanfeat::Status scanfeat::ScanExtractor::extract<T>(                              \
      const pcl::PointCloud<T>&, const std::optional<scanfeat::Twist>&, scanfeat::Landmarks&, \
      const pcl::Indices*);                                                                   \
  template scanfeat::Status scanfeat::ScanExtractor::buildScan<T>(                            \
      const pcl::PointCloud<T>&, const std::optional<scanfeat::Twist>&, const pcl::Indices*);
PCL_INSTANTIATE(LandmarkExtractor, SCANFEAT_POINT_TYPES)

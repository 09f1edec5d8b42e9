// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations of the segmenters for the supported point types (compiled once).
#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

#include "scanfeat/point_types.h"
#include "scanfeat/segmentation/impl/scan_segmentation.hpp"

#define PCL_INSTANTIATE_ScanSegmentation(T)                                         \
  template class scanfeat::ScanSegmentation<T>;                                     \
  template class scanfeat::AdaptiveBreakpointSegmentation<T>;                       \
  template class scanfeat::MethodSegmentation<T, scanfeat::DietmayerParams>;        \
  template class scanfeat::MethodSegmentation<T, scanfeat::SantosParams>;           \
  template class scanfeat::MethodSegmentation<T, scanfeat::LeeParams>;              \
  template class scanfeat::MethodSegmentation<T, scanfeat::KalmanBreakpointParams>; \
  template class scanfeat::MethodSegmentation<T, scanfeat::SegmentsParams>;         \
  template class scanfeat::MethodSegmentation<T, scanfeat::AdaParams>;
PCL_INSTANTIATE(ScanSegmentation, SCANFEAT_POINT_TYPES)

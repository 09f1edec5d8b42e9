// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations of the segmenters for the supported point types (compiled once).
#include <boost/preprocessor/seq/for_each.hpp>
#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

#include "scanfeat/point_types.h"
#include "scanfeat/segmentation/impl/scan_segmentation.hpp"

#define PCL_INSTANTIATE_ScanSegmentation(T)     \
  template class scanfeat::ScanSegmentation<T>; \
  template class scanfeat::AdaptiveBreakpointSegmentation<T>;
PCL_INSTANTIATE(ScanSegmentation, SCANFEAT_POINT_TYPES)

// Every registered segmenter (kinds.h) as a PCL class for each point type.
#define SCANFEAT_METHOD_FOR_POINT(r, Params, T) \
  template class scanfeat::MethodSegmentation<T, scanfeat::Params>;
#define SCANFEAT_METHOD_SEGMENTATION(id, Params) \
  BOOST_PP_SEQ_FOR_EACH(SCANFEAT_METHOD_FOR_POINT, Params, SCANFEAT_POINT_TYPES)
SCANFEAT_SEGMENTERS(SCANFEAT_METHOD_SEGMENTATION)

// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations of the curvature estimator for the supported point types (compiled once).
#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

#include "scanfeat/features/impl/adaptive_curvature.hpp"
#include "scanfeat/point_types.h"

#define PCL_INSTANTIATE_AdaptiveCurvatureEstimation(T) \
  template class scanfeat::AdaptiveCurvatureEstimation<T>;
PCL_INSTANTIATE(AdaptiveCurvatureEstimation, SCANFEAT_POINT_TYPES)

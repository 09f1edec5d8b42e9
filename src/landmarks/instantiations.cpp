// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations of the landmark extractor for the supported point types (compiled once).
#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

#include "scanfeat/landmarks/impl/landmark_extractor.hpp"
#include "scanfeat/point_types.h"

#define PCL_INSTANTIATE_LandmarkExtractor(T) template class scanfeat::LandmarkExtractor<T>;
PCL_INSTANTIATE(LandmarkExtractor, SCANFEAT_POINT_TYPES)

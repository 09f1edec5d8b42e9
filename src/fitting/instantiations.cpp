// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations of the sample consensus models for the supported point types (compiled
// once).
#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/impl/lmeds.hpp>
#include <pcl/sample_consensus/impl/ransac.hpp>

#include "scanfeat/fitting/impl/sac_models.hpp"
#include "scanfeat/point_types.h"

#define PCL_INSTANTIATE_SampleConsensusModels2D(T)                                                 \
  template class scanfeat::SampleConsensusModelScan2D<T, scanfeat::SampleConsensusModelLine2D<T>>; \
  template class scanfeat::SampleConsensusModelScan2D<T,                                           \
                                                      scanfeat::SampleConsensusModelCircleLM<T>>;  \
  template class scanfeat::SampleConsensusModelScan2D<T,                                           \
                                                      scanfeat::SampleConsensusModelEllipse2D<T>>; \
  template class scanfeat::SampleConsensusModelLine2D<T>;                                          \
  template class scanfeat::SampleConsensusModelCircleLM<T>;                                        \
  template class scanfeat::SampleConsensusModelEllipse2D<T>;
PCL_INSTANTIATE(SampleConsensusModels2D, SCANFEAT_POINT_TYPES)

// PCL ships its sample consensus estimators compiled for its own point types only.
template class pcl::RandomSampleConsensus<scanfeat::PointLaser>;
template class pcl::LeastMedianSquares<scanfeat::PointLaser>;

// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations of every template for the supported point types, compiled once here.
#include <pcl/impl/pcl_base.hpp>
#include <pcl/point_types.h>

#include <pcl/sample_consensus/impl/lmeds.hpp>
#include <pcl/sample_consensus/impl/ransac.hpp>

#include "scanfeat/features/impl/adaptive_curvature.hpp"
#include "scanfeat/fitting/impl/sac_models.hpp"
#include "scanfeat/impl/scan.hpp"
#include "scanfeat/landmarks/impl/landmark_extractor.hpp"
#include "scanfeat/point_types.h"
#include "scanfeat/segmentation/impl/scan_segmentation.hpp"

#define SCANFEAT_INSTANTIATE(T)                                                              \
  template scanfeat::Status scanfeat::scanFromCloud<T>(const pcl::PointCloud<T>&, Scan&,     \
                                                       const std::vector<int>*);             \
  template class scanfeat::ScanSegmentation<T>;                                              \
  template class scanfeat::AdaptiveBreakpointSegmentation<T>;                                \
  template class scanfeat::MethodSegmentation<T, scanfeat::DietmayerParams>;                 \
  template class scanfeat::MethodSegmentation<T, scanfeat::SantosParams>;                    \
  template class scanfeat::MethodSegmentation<T, scanfeat::LeeParams>;                       \
  template class scanfeat::MethodSegmentation<T, scanfeat::KalmanBreakpointParams>;          \
  template class scanfeat::MethodSegmentation<T, scanfeat::SegmentsParams>;                  \
  template class scanfeat::MethodSegmentation<T, scanfeat::AdaParams>;                       \
  template class scanfeat::AdaptiveCurvatureEstimation<T>;                                   \
  template class scanfeat::LandmarkExtractor<T>;                                              \
  template class scanfeat::SampleConsensusModelScan2D<T, scanfeat::SampleConsensusModelLine2D<T>>;   \
  template class scanfeat::SampleConsensusModelScan2D<T, scanfeat::SampleConsensusModelCircleLM<T>>; \
  template class scanfeat::SampleConsensusModelLine2D<T>;                                     \
  template class scanfeat::SampleConsensusModelCircleLM<T>;                                   \
  template class scanfeat::SampleConsensusModelScan2D<T, scanfeat::SampleConsensusModelEllipse2D<T>>; \
  template class scanfeat::SampleConsensusModelEllipse2D<T>;

// PCL ships PCLBase compiled for its own point types only.
template class pcl::PCLBase<scanfeat::PointLaser>;
// ... and its sample consensus estimators only for its own point types.
template class pcl::RandomSampleConsensus<scanfeat::PointLaser>;
template class pcl::LeastMedianSquares<scanfeat::PointLaser>;

SCANFEAT_INSTANTIATE(pcl::PointXYZ)
SCANFEAT_INSTANTIATE(pcl::PointXYZI)
SCANFEAT_INSTANTIATE(scanfeat::PointLaser)

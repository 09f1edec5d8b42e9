// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations of the core templates for the supported point types (compiled once).
#include <pcl/impl/instantiate.hpp>
#include <pcl/impl/pcl_base.hpp>
#include <pcl/point_types.h>

#include "scanfeat/impl/scan.hpp"
#include "scanfeat/point_types.h"

#define PCL_INSTANTIATE_scanFromCloud(T)                                                 \
  template scanfeat::Status scanfeat::scanFromCloud<T>(const pcl::PointCloud<T>&, Scan&, \
                                                       const pcl::Indices*, const CloudOptions*);
PCL_INSTANTIATE(scanFromCloud, SCANFEAT_POINT_TYPES)

// PCL ships PCLBase compiled for its own point types only.
template class pcl::PCLBase<scanfeat::PointLaser>;

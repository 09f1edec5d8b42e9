// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file point_types.h
/// The laser point type: Cartesian position plus the raw polar reading.
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

namespace scanfeat {

/// One laser reading. x, y in the sensor frame (x forward, y left), z = 0;
/// range in metres and bearing in radians (counter-clockwise from x). A beam without a
/// return has NaN x, y, z and NaN range, but keeps its bearing.
struct EIGEN_ALIGN16 PointLaser {
  PCL_ADD_POINT4D;
  float range;
  float bearing;
  float intensity;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

}  // namespace scanfeat

/// The point types every template is compiled for, as a Boost.Preprocessor sequence for
/// PCL_INSTANTIATE (each module's src/<module>/instantiations.cpp). Other types: include the
/// impl/*.hpp headers (see docs/user-guide.md).
#define SCANFEAT_POINT_TYPES (pcl::PointXYZ)(pcl::PointXYZI)(scanfeat::PointLaser)

POINT_CLOUD_REGISTER_POINT_STRUCT(scanfeat::PointLaser,
                                  (float, x, x)(float, y, y)(float, z, z)(float, range, range)(
                                      float, bearing, bearing)(float, intensity, intensity))

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file pcd.h
/// Reading and writing scan clouds as PCD files.
#include <cstdint>
#include <string>

#include <pcl/point_cloud.h>

#include "scanfeat/point_types.h"
#include "scanfeat/scan.h"
#include "scanfeat/status.h"

namespace scanfeat {
namespace io {

/// The most points a scan file may hold (a 0.01 degree scanner over 360 degrees has 36 000;
/// the bound keeps a corrupt header from asking for gigabytes).
constexpr std::uint64_t kMaxScanPoints = kMaxScanBeams;

/// Read any PCD with at least x and y fields (float or double) in beam order, NaN = no
/// return. range, bearing and intensity are taken when present (bearing NaN otherwise).
/// Errors name the problem; the caller adds the file name.
Status readScanPcd(const std::string& path, pcl::PointCloud<PointLaser>& cloud);

/// Write a scan cloud (binary PCD by default).
Status writeScanPcd(const std::string& path, const pcl::PointCloud<PointLaser>& cloud,
                    bool binary = true);

}  // namespace io
}  // namespace scanfeat

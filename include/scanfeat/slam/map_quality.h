// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file map_quality.h
/// How clean a SLAM map is: landmarks that duplicate another one.
#include <vector>

#include "scanfeat/slam/association.h"
#include "scanfeat/slam/landmark_slam.h"

namespace scanfeat {
namespace slam {

/// Landmarks of `map` that duplicate an earlier one: the same class, parameters compatible by
/// the chi-square gate of `params` on their difference (with the sum of their covariances),
/// and, for lines, extents that overlap (collinear pieces apart are separate segments of one
/// line, not duplicates); points within search_radius.
int countDuplicates(const std::vector<MapEntry>& map, const AssociationParams& params);

}  // namespace slam
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file map_quality.h
/// How clean a SLAM map is: landmarks that duplicate another one.
#include <vector>

#include "scanfeat/slam/association.h"
#include "scanfeat/slam/landmark_slam.h"

namespace scanfeat {
namespace slam {

/// Whether landmarks a and b could be one landmark by their shapes: the same class and, for
/// lines, extents that overlap (collinear pieces apart are separate segments of one line, not
/// duplicates), points within search_radius.
bool sameShape(const MapLandmark& a, const MapLandmark& b, const AssociationParams& params);

/// Squared Mahalanobis distance between landmarks a and b (covariances ca and cb summed) when
/// sameShape says they could be one, infinity otherwise. Below gateThreshold(dim,
/// params.gate_probability), b duplicates a.
double duplicateDistance(const MapLandmark& a, const Eigen::MatrixXd& ca, const MapLandmark& b,
                         const Eigen::MatrixXd& cb, const AssociationParams& params);

/// Landmarks of `map` that duplicate an earlier one (duplicateDistance within the gate).
int countDuplicates(const std::vector<MapEntry>& map, const AssociationParams& params);

/// The map against true landmarks (world frame; lines with their segment as e0, e1): each map
/// landmark is matched to the true one of its class nearest by Mahalanobis distance (lines:
/// parallel within 10 deg, the map segment's middle within `max_distance` of the true line and
/// the segments overlapping; points: within `max_distance`). Per class, the matched count, the mean
/// absolute error of each parameter and the NEES divided by the dimension.
struct MapError {
  struct PerClass {
    int landmarks = 0, matched = 0;
    Eigen::Vector3d mean_abs_error = Eigen::Vector3d::Zero();  ///< first dimension(cls) used
    double nees = 0.0;                                         ///< mean, divided by dim
  };
  PerClass per_class[kLandmarkClasses];
};
MapError mapError(const std::vector<MapEntry>& map, const std::vector<MapLandmark>& truth,
                  double max_distance = 0.3);

}  // namespace slam
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file scan_view.h
/// What a picture of one scan shows: its readings coloured by segment and its landmarks.
/// Plain data, so that it can be filled on any thread and drawn later.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scanfeat/landmarks/landmarks.h"
#include "scanfeat/scan.h"
#include "scanfeat/segmentation/adaptive_breakpoint.h"

namespace scanfeat {

struct ScanView {
  std::vector<Eigen::Vector2d> points;  ///< valid readings in beam order, sensor frame [m]
  std::vector<int> segment;             ///< per point: its segment (cluster) index, or -1
  Landmarks landmarks;
  /// Landmarks drawn as thin black outlines only, e.g. those of the previous scan that were
  /// not found again (repeatability failures).
  Landmarks ghosts;
  std::string ghost_label = "not found again";
  std::string points_label = "readings, a colour per segment";  ///< the legend's name for points
  std::string title;  ///< e.g. "intel.log scan 12"
};

/// Fill `view` from a scan, its segmentation (clusters in compact reading indices) and the
/// landmarks extracted from it.
void makeScanView(const Scan& scan, const BreakpointSegmentation& segmentation,
                  const Landmarks& landmarks, ScanView& view);

}  // namespace scanfeat

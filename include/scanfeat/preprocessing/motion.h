// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file motion.h
/// The sensor's twist during a scan, for de-skew: from a record's own velocities (ROBOTLASER
/// tv, rv, moved to the sensor mount the record implies) or from consecutive odometry poses.
#include <array>
#include <optional>
#include <string>

#include "scanfeat/laser_scan_record.h"
#include "scanfeat/preprocessing/preprocess.h"

namespace scanfeat {

/// The twist given by a record's own velocities, if it has them. ROBOTLASER records give the
/// laser and robot poses in one frame: their difference is the sensor mount.
std::optional<Twist> velocityTwist(const LaserScanRecord& record);

/// Follows the records of a sequence (one source) and gives each its twist as the parameters
/// ask: none without de-skew, the record's velocities, or the difference of its odometry from
/// the previous record's.
class MotionTracker {
 public:
  /// `source` names the sequence: a record of another source starts afresh.
  std::optional<Twist> update(const std::string& source, const LaserScanRecord& record,
                              const PreprocessParams& params);

 private:
  std::string source_;
  std::optional<std::array<double, 3>> odom_;
  double stamp_ = 0.0;
};

}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file laser_scan.h
/// A scan as a ROS `sensor_msgs/LaserScan` message holds it, and its conversion to the
/// LaserScanRecord every reader produces, with the message's semantics:
/// - the bearing of beam i is angle_min + i angle_increment; a negative increment (a scanner
///   mounted upside down, or turning clockwise) is taken by reversing the beams, so that the
///   record's bearings increase: the record's beam j is the message's beam n - 1 - j, and its
///   time_increment is negated (the beams were taken last to first);
/// - a range is a return only if it is finite and lies in [range_min, range_max] (REP 117:
///   NaN is "no return", +inf "nothing within range_max", -inf "too close"); everything else
///   is a no-return (NaN in the record);
/// - intensities, when there are as many as ranges, follow their beams; otherwise they are
///   dropped (a message may leave them empty);
/// - angle_max is not used: the bearings follow from angle_min and the increment (drivers round
///   angle_max).
#include <cstdint>
#include <string>
#include <vector>

#include "scanfeat/laser_scan_record.h"
#include "scanfeat/status.h"

namespace scanfeat {

struct LaserScan {
  double stamp = 0.0;                                              ///< [s] header.stamp
  std::string frame_id;                                            ///< header.frame_id
  double angle_min = 0.0, angle_max = 0.0, angle_increment = 0.0;  ///< [rad]
  double time_increment = 0.0;              ///< [s] between beams (0 = unknown)
  double scan_time = 0.0;                   ///< [s] between scans (0 = unknown)
  double range_min = 0.0, range_max = 0.0;  ///< [m]
  std::vector<float> ranges;                ///< [m]
  std::vector<float> intensities;           ///< device units; empty or one per range
};

/// The message's seven float32 fields, in its order: angle_min, angle_max, angle_increment,
/// time_increment, scan_time, range_min, range_max (what the bag readers decode).
void setLaserScanFloats(LaserScan& msg, const float f[7]);

/// Whether a message array of `count` float32 values fits in the `bytes_left` of the message and
/// in a scan (kMaxScanBeams); false with the reason, naming the array (`what`), otherwise.
bool laserScanArrayFits(std::uint64_t count, std::size_t bytes_left, const char* what,
                        std::string& why);

/// The record of a message (see the file's comment); an error (the record unchanged but for its
/// buffers) if the angles cannot describe a scan or there are more ranges than a scan may have.
/// `rec.type`, `line` and `offset` are left to the reader.
Status laserScanToRecord(const LaserScan& msg, LaserScanRecord& rec);

}  // namespace scanfeat

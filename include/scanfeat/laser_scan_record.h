// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file laser_scan_record.h
/// One polar laser scan as a log or a bag stores it: what every reader produces and what
/// ScanExtractor (landmarks/scan_extractor.h) takes.
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace scanfeat {

struct LaserScanRecord {
  std::vector<double> ranges;  ///< NaN = no return (max-range and no-return codes included)
  double angle_min = 0.0, angle_increment = 0.0;
  double time_increment = 0.0;                    ///< [s] between beams; 0 = unknown
  std::optional<double> stamp;                    ///< [s]
  std::optional<std::array<double, 3>> pose;      ///< laser pose (x, y, theta) if the log has one
  std::optional<std::array<double, 3>> odometry;  ///< raw odometry pose of the robot, if logged
  std::optional<std::array<double, 2>>
      velocity;                    ///< (tv [m/s], rv [rad/s]) of the robot, if logged
  int line = 0;                    ///< line number in the file (0 for binary formats)
  long offset = 0;                 ///< byte offset of the message in the file
  std::string type;                ///< message type (FLASER, ROBOTLASER1, ...) or bag topic
  std::string frame_id;            ///< the sensor's frame (ROS header.frame_id), if known
  std::vector<float> intensities;  ///< one per beam (with `ranges`), or empty
};

}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file preprocess.h
/// Optional stages applied to a scan before segmentation, all off by default: a median filter
/// of the ranges, a systematic range-bias correction and motion de-skew.
#include <array>
#include <optional>
#include <vector>

#include "scanfeat/scan.h"
#include "scanfeat/status.h"

namespace scanfeat {

struct PreprocessParams {
  /// Median filter of the ranges over this many beams (odd, >= 3; 0 = off). The window
  /// never reaches across a no-return: near a gap it shrinks to the contiguous readings.
  int median_window = 0;
  /// Systematic range error as a polynomial of the range, bias(r) = c0 + c1 r + c2 r^2 + ...
  /// (Borges & Aldon's calibration); the corrected range is r - bias(r). Empty = off.
  std::vector<double> range_bias;

  /// Motion de-skew: each beam is moved into the sensor frame at the reference beam's time,
  /// assuming a constant body twist over the sweep.
  bool deskew = false;
  enum class Motion { automatic, velocity, odometry };
  /// Where the twist comes from: the log's velocities (ROBOTLASER tv, rv), the difference of
  /// consecutive odometry poses, or the first of these the input has (automatic).
  Motion motion = Motion::automatic;
  /// [s] time between beams; 0 = the input's (ROS time_increment; negative where the beams were
  /// taken last to first), else from rotation_period.
  double beam_time = 0.0;
  /// [s] time of one mirror revolution, for inputs without beam timing (SICK LMS: 1/75 s).
  double rotation_period = 1.0 / 75.0;
  enum class Reference { first, middle, last };
  /// The beam whose time the scan's stamp and pose refer to (ROS: the first).
  Reference reference = Reference::first;

  bool enabled() const { return median_window > 0 || !range_bias.empty() || deskew; }
  Status validate() const;
};

/// The sensor's planar velocity in its own frame during a scan.
struct Twist {
  double vx = 0.0, vy = 0.0;  ///< [m/s]
  double omega = 0.0;         ///< [rad/s]
};

/// The robot's twist from its forward and rotational speeds (tv, rv), moved to a sensor
/// mounted at `mount` = (x, y, theta) in the robot frame.
Twist sensorTwist(double tv, double rv, const std::array<double, 3>& mount = {0.0, 0.0, 0.0});

/// The twist between two odometry poses (x, y, theta) dt seconds apart, in the frame of the
/// later pose's robot (a backward difference).
std::optional<Twist> twistFromOdometry(const std::array<double, 3>& previous,
                                       const std::array<double, 3>& current, double dt);

/// Pose (x, y, theta) reached after moving with a constant twist for dt seconds.
std::array<double, 3> integrateTwist(const Twist& twist, double dt);

/// Apply the enabled stages to `in`, writing `out` (which must not be `in`). `twist` and
/// `beam_time` are needed only for de-skew; without a twist de-skew leaves the geometry as it
/// is. Readings whose corrected range is not positive become no-returns.
Status preprocessScan(const PreprocessParams& params, const Scan& in,
                      const std::optional<Twist>& twist, double beam_time, Scan& out);

}  // namespace scanfeat

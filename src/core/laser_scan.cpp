// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/laser_scan.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scanfeat/scan.h"

namespace scanfeat {

void setLaserScanFloats(LaserScan& msg, const float f[7]) {
  msg.angle_min = f[0];
  msg.angle_max = f[1];
  msg.angle_increment = f[2];
  msg.time_increment = f[3];
  msg.scan_time = f[4];
  msg.range_min = f[5];
  msg.range_max = f[6];
}

bool laserScanArrayFits(std::uint64_t count, std::size_t bytes_left, const char* what,
                        std::string& why) {
  if (count > bytes_left / 4) {
    why = std::string("LaserScan ") + what + " run past the message";
    return false;
  }
  if (count > kMaxScanBeams) {
    why = "LaserScan of " + std::to_string(count) + " " + what + ", more than a scan may have (" +
          std::to_string(kMaxScanBeams) + ")";
    return false;
  }
  return true;
}

Status laserScanToRecord(const LaserScan& msg, LaserScanRecord& rec) {
  const std::size_t n = msg.ranges.size();
  if (!std::isfinite(msg.angle_min) || !std::isfinite(msg.angle_increment) ||
      msg.angle_increment == 0.0)
    return Status::error(StatusCode::invalid_input,
                         "LaserScan angle_min / angle_increment unusable (angle_increment must "
                         "be finite and not 0)");
  if (n > kMaxScanBeams)
    return Status::error(StatusCode::invalid_input, "LaserScan of " + std::to_string(n) +
                                                        " ranges, more than a scan may have (" +
                                                        std::to_string(kMaxScanBeams) + ")");
  const bool reversed = msg.angle_increment < 0;
  // The limits are applied as given; a message whose limits are not numbers has no return.
  const double lo = msg.range_min, hi = msg.range_max;
  rec.ranges.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = msg.ranges[reversed ? n - 1 - i : i];
    rec.ranges[i] = (std::isfinite(r) && r >= lo && r <= hi && r > 0)
                        ? r
                        : std::numeric_limits<double>::quiet_NaN();
  }
  rec.intensities.clear();
  if (msg.intensities.size() == n) {
    rec.intensities = msg.intensities;
    if (reversed) std::reverse(rec.intensities.begin(), rec.intensities.end());
  }
  // The time between beams is a duration: its direction is the increment's.
  const double ti =
      std::isfinite(msg.time_increment) && msg.time_increment > 0 ? msg.time_increment : 0.0;
  if (reversed) {
    rec.angle_min = msg.angle_min + msg.angle_increment * static_cast<double>(n ? n - 1 : 0);
    rec.angle_increment = -msg.angle_increment;
    rec.time_increment = -ti;
  } else {
    rec.angle_min = msg.angle_min;
    rec.angle_increment = msg.angle_increment;
    rec.time_increment = ti;
  }
  rec.stamp = msg.stamp;
  rec.frame_id = msg.frame_id;
  rec.pose.reset();
  rec.odometry.reset();
  rec.velocity.reset();
  return Status::success();
}

}  // namespace scanfeat

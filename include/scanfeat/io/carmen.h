#pragma once
/// \file carmen.h
/// CARMEN log reader (FLASER, RLASER, ROBOTLASER1).
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>

#include "scanfeat/point_types.h"
#include "scanfeat/status.h"

namespace scanfeat {
namespace io {

struct LaserScanRecord {
  std::vector<double> ranges;  ///< NaN = no return
  double angle_min = 0.0, angle_increment = 0.0;
  std::optional<double> stamp;                 ///< [s]
  std::optional<std::array<double, 3>> pose;   ///< laser pose (x, y, theta) if the log has one
  int line = 0;                                ///< line number in the file
  std::string type;                            ///< message type (FLASER, ROBOTLASER1, ...)
};

struct CarmenOptions {
  /// FLASER / RLASER readings at or beyond this are no-returns (the logs use 81.83 and 81.91);
  /// ROBOTLASER1 messages carry their own maximum range.
  double max_range = 50.0;
};

/// Read every laser message of a CARMEN log in order. Malformed laser lines are reported to
/// `on_error` (line number and reason) and skipped; other message types are ignored.
/// Returns an error only if the file cannot be read or holds no laser message.
Status readCarmenLog(const std::string& path, const std::function<void(const LaserScanRecord&)>& on_scan,
                     const std::function<void(int line, const std::string& reason)>& on_error,
                     const CarmenOptions& options = {});

/// A laser record as an organised PointLaser cloud (bearing kept for no-return beams).
void recordToCloud(const LaserScanRecord& rec, pcl::PointCloud<PointLaser>& cloud);

}  // namespace io
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file carmen.h
/// CARMEN log reader: FLASER, RLASER (old format), RAWLASER1-4, ROBOTLASER1-2 (new format).
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <pcl/point_cloud.h>

#include "scanfeat/laser_scan_record.h"
#include "scanfeat/point_types.h"
#include "scanfeat/status.h"

namespace scanfeat {
namespace io {

/// The readers' record type (laser_scan_record.h).
using LaserScanRecord = scanfeat::LaserScanRecord;

struct CarmenOptions {
  /// FLASER / RLASER readings at or beyond this are no-returns (the logs use 81.83 and 81.91);
  /// RAWLASER and ROBOTLASER messages carry their own maximum range.
  double max_range = 50.0;
};

/// What a log line holds.
enum class CarmenLine { laser, other, bad };

/// True if the line starts with a laser message keyword (a cheap test, no parsing).
bool isCarmenLaserLine(std::string_view line);

/// Parse one log line. Laser lines fill `rec` (except `line`); malformed laser lines give
/// `bad` with the reason in `why`; comments and other messages give `other`.
CarmenLine parseCarmenLine(std::string_view line, const CarmenOptions& options,
                           LaserScanRecord& rec, std::string& why);

/// Read every laser message of a CARMEN log in order. A malformed laser line is reported to
/// `on_error` (line number and reason); reading goes on if `on_error` returns true and stops
/// otherwise. Other message types are ignored. Returns an error only if the file cannot be
/// read or holds no laser message.
Status readCarmenLog(const std::string& path,
                     const std::function<void(const LaserScanRecord&)>& on_scan,
                     const std::function<bool(int line, const std::string& reason)>& on_error,
                     const CarmenOptions& options = {});

/// The reason given for a text line longer than the readers accept (16 MB).
std::string tooLongMessage();

/// A laser record as an organised PointLaser cloud (bearing kept for no-return beams).
void recordToCloud(const LaserScanRecord& rec, pcl::PointCloud<PointLaser>& cloud);

}  // namespace io
}  // namespace scanfeat

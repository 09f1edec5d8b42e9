// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file rosbag.h
/// A compact reader of ROS 1 bags (format 2.0, uncompressed chunks) for sensor_msgs/LaserScan;
/// no ROS installation needed.
#include <functional>
#include <string>

#include "scanfeat/io/carmen.h"

namespace scanfeat {
namespace io {

/// Read every sensor_msgs/LaserScan message of the bag, in file order. `topic` selects one
/// topic (empty: all LaserScan topics). The record's `type` holds the topic. Ranges outside
/// [range_min, range_max] or not finite become NaN. Corrupt records are reported to `on_error`
/// (byte offset and reason), and reading stops unless it returns true; a bag that cannot be read at
/// all, is compressed (bz2/lz4), or has no LaserScan message is an error.
Status readRosbag(const std::string& path, const std::string& topic,
                  const std::function<void(const LaserScanRecord&)>& on_scan,
                  const std::function<bool(long offset, const std::string& reason)>& on_error);

}  // namespace io
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file rosbag.h
/// A compact reader of ROS 1 bags (format 2.0; chunks uncompressed, bz2 or lz4) for
/// sensor_msgs/LaserScan, with the message semantics of laser_scan.h; no ROS installation needed.
#include <functional>
#include <string>

#include "scanfeat/io/carmen.h"

namespace scanfeat {
namespace io {

/// Read every sensor_msgs/LaserScan message of the bag, in file order. `topic` selects one
/// topic (empty: all LaserScan topics). The record's `type` holds the topic. Corrupt records and
/// chunks that do not decompress are reported to `on_error` (byte offset, that of the chunk
/// inside a compressed one, and reason), and reading stops unless it returns true; a bag that
/// cannot be read at all or has no LaserScan message is an error.
Status readRosbag(const std::string& path, const std::string& topic,
                  const std::function<void(const LaserScanRecord&)>& on_scan,
                  const std::function<bool(long offset, const std::string& reason)>& on_error);

}  // namespace io
}  // namespace scanfeat

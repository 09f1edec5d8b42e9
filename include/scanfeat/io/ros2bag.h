// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ros2bag.h
/// Readers of ROS 2 bags for `sensor_msgs/msg/LaserScan` (CDR encoded), with no ROS
/// installation: MCAP files (the ROS 2 default; chunks uncompressed, lz4 or zstd) and rosbag2
/// SQLite files (`.db3`). Messages become records with the semantics of laser_scan.h.
#include <functional>
#include <string>

#include "scanfeat/laser_scan.h"
#include "scanfeat/laser_scan_record.h"
#include "scanfeat/status.h"

namespace scanfeat {
namespace io {

/// A CDR-encoded sensor_msgs/msg/LaserScan (with its 4-byte encapsulation header, little- or
/// big-endian); false with a reason if it is cut short or not CDR.
bool parseLaserScanCdr(const unsigned char* data, std::size_t n, LaserScan& msg, std::string& why);

/// Called for a bad message or record: where ("byte N" of the file, "message id N" of a
/// database) and why; reading goes on if it returns true.
using BagErrorHandler = std::function<bool(const std::string& where, const std::string& reason)>;

/// Every LaserScan message of an MCAP file, in file order (the record's `type` holds the
/// topic). `topic` selects one topic (empty: every LaserScan topic). An error if the file
/// cannot be read, is not MCAP, or has no LaserScan message (on a wrong topic, the message
/// lists the file's LaserScan topics).
Status readMcap(const std::string& path, const std::string& topic,
                const std::function<void(const LaserScanRecord&)>& on_scan,
                const BagErrorHandler& on_error);

/// Every LaserScan message of a rosbag2 SQLite file, in time-stamp order; as readMcap.
Status readRosbag2Sqlite(const std::string& path, const std::string& topic,
                         const std::function<void(const LaserScanRecord&)>& on_scan,
                         const BagErrorHandler& on_error);

}  // namespace io
}  // namespace scanfeat

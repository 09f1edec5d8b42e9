// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file scan_reader.h
/// One entry point for every scan file format: PCD, CARMEN logs, ROS 1 bags and plain range
/// files, recognised from the extension and the content.
#include <functional>
#include <string>

#include <pcl/point_cloud.h>

#include "scanfeat/io/carmen.h"
#include "scanfeat/point_types.h"
#include "scanfeat/status.h"

namespace scanfeat {
namespace io {

enum class InputFormat { automatic, pcd, carmen, rosbag, ranges, mcap, db3 };

/// "auto", "pcd", "carmen", "bag", "csv", "mcap", "db3" (also "ranges", "txt", "sqlite").
bool formatFromName(const std::string& name, InputFormat& format);
const char* formatName(InputFormat format);
/// The format a file name's extension names (case-insensitive), `automatic` for none.
InputFormat formatFromExtension(const std::string& path);

/// The format of a file: by extension (.pcd; .log, .clf; .bag; .csv, .txt; .mcap; .db3), else
/// by its first bytes (a PCD header, the ROS bag magic line, the MCAP magic, the SQLite header,
/// a CARMEN message keyword, a line of numbers).
Status detectFormat(const std::string& path, InputFormat& format);

/// One scan of an input file.
struct ScanInput {
  std::string path;    ///< as given
  std::string source;  ///< file name without directory; "file:topic" for bags (ROS 1 and 2)
  int index = 0;       ///< scan index within the source, from 0
  int line = 0;        ///< text formats: line of the scan (0 otherwise)
  /// The scan in polar form (every format but PCD), with stamp, poses and velocities.
  LaserScanRecord record;
  /// PCD input: the cloud as read (null for the polar formats).
  pcl::PointCloud<PointLaser>::Ptr cloud;
  /// With ReadOptions::defer_parsing: the unparsed CARMEN line (empty once parsed).
  std::string raw;
  bool polar() const { return !cloud; }
  /// "file:line", "file (byte N)" or "file", for messages.
  std::string position() const;
};

struct ReadOptions {
  InputFormat format = InputFormat::automatic;
  std::string topic;  ///< bags: one sensor_msgs/LaserScan topic (empty: every one)
  CarmenOptions carmen;
  /// CARMEN logs: hand laser lines over unparsed (ScanInput::raw), so that parsing can run on
  /// worker threads (completeScan). Other formats are parsed as they are read.
  bool defer_parsing = false;
  /// Asked while text inputs are read (once a megabyte): true ends the reading of the file
  /// ("interrupted"), so that a signal stops a run even inside an endless or slow input.
  std::function<bool()> stop;
};

/// Take the scan a reader handed to its callback in `in`, swapping buffers with `taken` (the
/// reader then refills `taken`'s old ones instead of allocating), while `in` keeps naming the
/// file, source and index for the reader's next scan and holds no cloud (a log scan after a PCD
/// scan would otherwise be taken for that cloud).
void takeScan(ScanInput& in, ScanInput& taken);

/// Every scan of one file, in order. Problems go to `on_error` as (position, reason):
/// reading goes on if it returns true and stops otherwise. Returns an error when the file
/// cannot be read at all (missing, unknown format, no scan).
Status readScans(
    const std::string& path, const ReadOptions& options,
    const std::function<void(ScanInput&)>& on_scan,
    const std::function<bool(const std::string& position, const std::string& reason)>& on_error);

/// Parse a deferred scan (no-op if `raw` is empty).
Status completeScan(ScanInput& scan, const ReadOptions& options);

}  // namespace io
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file csv.h
/// Plain range files: one scan per line, ranges separated by commas and/or white space.
///
/// Header lines start with '#' and may set, as `key = value` or `key: value`, the geometry of
/// the scans that follow: `angle_min`, `angle_increment` [rad] (or `angle_min_deg`,
/// `angle_increment_deg`), and `stamp = first` when the first column is a time stamp [s].
/// Without them a scan spans 180 degrees from -90 degrees (the CARMEN FLASER convention).
/// `nan`, `inf`, empty fields and ranges <= 0 are no-returns.
#include <functional>
#include <string>

#include "scanfeat/io/carmen.h"

namespace scanfeat {
namespace io {

/// Read every scan of a range file in order. A malformed line (position and reason) goes to
/// `on_error`; reading goes on if it returns true. An error only if the file cannot be read
/// or holds no scan.
Status readRangeFile(const std::string& path,
                     const std::function<void(const LaserScanRecord&)>& on_scan,
                     const std::function<bool(int line, const std::string& reason)>& on_error);

}  // namespace io
}  // namespace scanfeat

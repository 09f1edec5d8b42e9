// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The text readers over an already open LineReader (internal to the readers): an input that can
// be read only once, such as a pipe, is opened a single time, its first bytes looked at to
// recognise the format, and handed to these with those bytes put back.
#include <functional>
#include <string>

#include "line_reader.h"
#include "scanfeat/io/carmen.h"
#include "scanfeat/status.h"

namespace scanfeat {
namespace io {

Status readCarmenLines(LineReader& f, const std::function<void(const LaserScanRecord&)>& on_scan,
                       const std::function<bool(int, const std::string&)>& on_error,
                       const CarmenOptions& options);
Status readRangeLines(LineReader& f, const std::function<void(const LaserScanRecord&)>& on_scan,
                      const std::function<bool(int, const std::string&)>& on_error);

}  // namespace io
}  // namespace scanfeat

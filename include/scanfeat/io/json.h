// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file json.h
/// Landmarks as JSON Lines (schema in docs/schema.md).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "scanfeat/landmarks/landmarks.h"
#include "scanfeat/status.h"

namespace scanfeat {
namespace io {

/// Version of the JSON Lines records (the "schema" field of each; docs/schema.md). 2 added the
/// field itself, the reading counts and residuals of lines and circles, a corner's two lines and
/// an edge's line.
constexpr int kJsonSchemaVersion = 2;

/// The per-scan header fields of an output record.
struct ScanRecord {
  std::string source;           ///< input file name
  int scan = 0;                 ///< index within the source, from 0
  std::optional<double> stamp;  ///< [s] or null
  std::optional<std::array<double, 3>>
      pose;  ///< (x, y, theta) of the sensor, when the input has one
  int beams = 0;
  std::string frame_id;  ///< the sensor's frame (ROS header.frame_id); written when not empty
  /// The input's intensities per beam (ROS intensities, CARMEN remissions), or null: lines,
  /// circles, ellipses and edges then get the mean intensity of their beams ("intensity").
  const std::vector<float>* intensities = nullptr;
  double time_us = 0.0;  ///< extraction time of this scan
  bool timing = true;    ///< write time_us (off: the same input gives the same bytes)
  /// Give each line its quality figure (line_quality.h) as "quality": extent, incidence, range,
  /// sigma_offset, sigma_theta and stability.
  bool line_quality = false;
};

/// `text` as valid UTF-8: valid sequences unchanged, every byte that is not part of one taken as
/// the Latin-1 character of that value (U+0080 to U+00FF), so that file names and topics that are
/// not UTF-8 reach JSON escaped and still tell apart.
std::string toValidUtf8(const std::string& text);

/// One JSON object on one line (no trailing newline), appended to `out`.
void appendJsonLine(const ScanRecord& record, const Landmarks& landmarks, std::string& out);
/// One JSON object on one line (no trailing newline).
std::string toJsonLine(const ScanRecord& record, const Landmarks& landmarks);

/// The landmark arrays alone, as one JSON object {"lines": ..., "circles": ..., ...}.
std::string landmarksToJson(const Landmarks& landmarks);

/// Parse a line written by toJsonLine.
Status fromJsonLine(const std::string& line, ScanRecord& record, Landmarks& landmarks);
/// Parse an object written by landmarksToJson (or any record with landmark arrays).
Status landmarksFromJson(const std::string& text, Landmarks& landmarks);

}  // namespace io
}  // namespace scanfeat

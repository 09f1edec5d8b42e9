// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/landmarks/landmark_params.h"

#include <cmath>

namespace scanfeat {

namespace {
Status bad(const char* msg) { return Status::error(StatusCode::invalid_parameter, msg); }
bool finitePos(double v) { return std::isfinite(v) && v > 0; }
}  // namespace

Status LandmarkParams::validate() const {
  Status s = noise.validate();
  if (!s.ok()) return s;
  if (!(s = preprocess.validate()).ok()) return s;
  if (!(s = cloud.validate()).ok()) return s;
  const BreakpointParams& breakpoints = segmenter.breakpoints;
  if (!(breakpoints.lambda > 0 && breakpoints.lambda < kPi / 2))
    return bad("breakpoints.lambda must lie in (0, 90) deg");
  // The remaining checks of the segmenter need the scan's angular step (validate(step) on run);
  // those that do not are made here with a step of 0.
  if (segmenter.kind != SegmenterParams::Kind::abd && !(s = segmenter.validate(0.0)).ok()) return s;
  if (!(s = breakpoints.validateShared()).ok()) return s;
  if (!(s = curvature.validate()).ok()) return s;
  if (!(s = segmentation.validate()).ok()) return s;
  if (lines.min_points < 2) return bad("lines.min_points must be >= 2");
  if (!(lines.min_length >= 0) || !std::isfinite(lines.min_length))
    return bad("lines.min_length must be >= 0 (m)");
  if (!(lines.model_sigma >= 0) || !std::isfinite(lines.model_sigma))
    return bad("lines.model_sigma must be >= 0 (m)");
  if (!(lines.significance > 0 && lines.significance < 0.5))
    return bad("lines.significance must lie in (0, 0.5)");
  if (lines.corner_margin < 0 || lines.corner_margin > 10)
    return bad("lines.corner_margin must lie in [0, 10]");
  if (lines.refine_radius < 0 || lines.refine_radius > 50)
    return bad("lines.refine_radius must lie in [0, 50]");
  if (lines.max_split_depth < 0 || lines.max_split_depth > 30)
    return bad("lines.max_split_depth must lie in [0, 30]");
  if (lines.max_end_outliers < 0 || lines.max_end_outliers > 5)
    return bad("lines.max_end_outliers must lie in [0, 5]");
  if (circles.min_points < 3) return bad("circles.min_points must be >= 3");
  if (!finitePos(circles.min_radius)) return bad("circles.min_radius must be > 0 (m)");
  if (!(circles.max_radius > circles.min_radius) || !std::isfinite(circles.max_radius))
    return bad("circles.max_radius must be finite and > circles.min_radius");
  if (circles.fit.max_iterations < 1) return bad("circles.max_iterations must be >= 1");
  if (!(circles.min_facing_cosine >= -1.0 && circles.min_facing_cosine <= 1.0))
    return bad("circles.min_facing_cosine must lie in [-1, 1]");
  if (!(corners.min_angle > 0 && corners.min_angle < corners.max_angle && corners.max_angle < kPi))
    return bad("corners.min_angle and corners.max_angle must satisfy 0 < min < max < 180 deg");
  if (!finitePos(corners.real_max_distance))
    return bad("corners.real_max_distance must be > 0 (m)");
  if (!finitePos(corners.virtual_max_distance))
    return bad("corners.virtual_max_distance must be > 0 (m)");
  if (!(corners.virtual_max_sigma >= 0) || !std::isfinite(corners.virtual_max_sigma))
    return bad("corners.virtual_max_sigma must be >= 0 (m; 0 = no limit)");
  if (!(corners.dedup_distance >= 0) || !std::isfinite(corners.dedup_distance))
    return bad("corners.dedup_distance must be >= 0 (m)");
  if (!(edges.same_line_distance >= 0) || !std::isfinite(edges.same_line_distance))
    return bad("edges.same_line_distance must be >= 0 (m)");
  return Status::success();
}

}  // namespace scanfeat

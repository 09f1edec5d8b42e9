// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file segmentation_evaluator.h
/// Scan segmenters against ground-truth segments: share recovered exactly, over- and
/// under-segmentation, breakpoint precision and recall, time per scan.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "scanfeat/scan.h"
#include "scanfeat/segmentation/adaptive_breakpoint.h"

namespace scanfeat {
namespace eval {

class SegmentationEvaluation {
 public:
  /// min_points: ground-truth segments with fewer readings are not scored (the segmenters
  /// reject such clusters as isolated readings); max_gap_beams: breakpoints across longer
  /// no-return gaps are not scored (every method splits there).
  /// far_range: segments whose median range is at least this far are also scored apart
  /// (beams 13 cm apart and more at 0.5 deg: what sparse sampling costs each method).
  explicit SegmentationEvaluation(int min_points = 3, int max_gap_beams = 1,
                                  double far_range = 15.0)
      : min_points_(min_points), max_gap_(max_gap_beams), far_range_(far_range) {}

  /// One scan: ground-truth segments as inclusive beam ranges, the segmenter's result on
  /// `scan` (compact reading indices) and its time.
  void add(const Scan& scan, const std::vector<std::pair<int, int>>& truth,
           const BreakpointSegmentation& det, double time_us);

  long scans() const { return scans_; }
  long truthSegments() const { return gt_; }
  double recovered() const { return gt_ ? double(recovered_) / gt_ : 0.0; }
  /// Share recovered among the segments nearer than far_range, and among the others (NaN if none).
  double recoveredNear() const {
    return gt_ - gt_far_ ? double(recovered_ - recovered_far_) / (gt_ - gt_far_) : NAN;
  }
  double recoveredFar() const { return gt_far_ ? double(recovered_far_) / gt_far_ : NAN; }
  long truthSegmentsFar() const { return gt_far_; }
  double farRange() const { return far_range_; }
  double overSegmented() const { return gt_ ? double(over_) / gt_ : 0.0; }
  double underSegmented() const { return gt_ ? double(under_) / gt_ : 0.0; }
  double breakpointPrecision() const { return det_bp_ ? double(hit_det_bp_) / det_bp_ : 1.0; }
  double breakpointRecall() const { return gt_bp_ ? double(hit_gt_bp_) / gt_bp_ : 1.0; }
  double segmentsPerScan() const { return scans_ ? double(detected_) / scans_ : 0.0; }
  double medianTimeUs() const;

 private:
  int min_points_, max_gap_;
  double far_range_;
  long scans_ = 0, gt_ = 0, recovered_ = 0, over_ = 0, under_ = 0, detected_ = 0;
  long gt_far_ = 0, recovered_far_ = 0;
  long gt_bp_ = 0, det_bp_ = 0, hit_gt_bp_ = 0, hit_det_bp_ = 0;
  std::vector<double> times_;
  std::vector<int> gt_label_, det_label_;
  std::vector<double> ranges_;
};

}  // namespace eval
}  // namespace scanfeat

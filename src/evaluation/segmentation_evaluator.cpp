// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/evaluation/segmentation_evaluator.h"

#include <algorithm>
#include <cstdlib>
#include <map>

namespace scanfeat {
namespace eval {

void SegmentationEvaluation::add(const Scan& scan, const std::vector<std::pair<int, int>>& truth,
                                 const BreakpointSegmentation& det, double time_us) {
  ++scans_;
  times_.push_back(time_us);
  detected_ += static_cast<long>(det.clusters.size());
  const int n = static_cast<int>(scan.beams());
  // Label every valid beam with its ground-truth segment and its detected cluster.
  gt_label_.assign(n, -1);
  det_label_.assign(n, -1);
  for (std::size_t g = 0; g < truth.size(); ++g)
    for (int b = std::max(0, truth[g].first); b <= std::min(n - 1, truth[g].second); ++b)
      if (scan.valid[b]) gt_label_[b] = static_cast<int>(g);
  std::vector<int> det_size(det.clusters.size(), 0), gt_size(truth.size(), 0);
  // Median range of each ground-truth segment's readings.
  std::vector<double> median_range(truth.size(), 0.0);
  {
    std::vector<int> reading(n, -1);
    for (std::size_t k = 0; k < scan.readings(); ++k) reading[scan.beam[k]] = static_cast<int>(k);
    for (std::size_t g = 0; g < truth.size(); ++g) {
      ranges_.clear();
      for (int b = std::max(0, truth[g].first); b <= std::min(n - 1, truth[g].second); ++b)
        if (reading[b] >= 0) ranges_.push_back(scan.r[reading[b]]);
      if (ranges_.empty()) continue;
      auto mid = ranges_.begin() + static_cast<std::ptrdiff_t>(ranges_.size() / 2);
      std::nth_element(ranges_.begin(), mid, ranges_.end());
      median_range[g] = *mid;
    }
  }
  for (std::size_t d = 0; d < det.clusters.size(); ++d)
    for (int k = det.clusters[d].first; k <= det.clusters[d].last; ++k) {
      det_label_[scan.beam[k]] = static_cast<int>(d);
      ++det_size[d];
    }
  for (int b = 0; b < n; ++b)
    if (gt_label_[b] >= 0) ++gt_size[gt_label_[b]];
  // Overlaps (in readings) between ground-truth segments and detected clusters.
  std::map<std::pair<int, int>, int> overlap;
  for (int b = 0; b < n; ++b)
    if (gt_label_[b] >= 0 && det_label_[b] >= 0) ++overlap[{gt_label_[b], det_label_[b]}];
  std::vector<std::vector<std::pair<int, int>>> by_gt(truth.size()), by_det(det.clusters.size());
  for (const auto& [key, c] : overlap) {
    by_gt[key.first].emplace_back(key.second, c);
    by_det[key.second].emplace_back(key.first, c);
  }
  std::vector<std::uint8_t> under(truth.size(), 0);
  for (std::size_t d = 0; d < by_det.size(); ++d) {
    // A cluster that takes a substantial part of two or more segments merges them.
    std::vector<int> taken;
    for (const auto& [g, c] : by_det[d])
      if (gt_size[g] >= min_points_ &&
          c >= std::max(std::min(min_points_, gt_size[g]), (gt_size[g] + 1) / 2))
        taken.push_back(g);
    if (taken.size() >= 2)
      for (int g : taken) under[g] = 1;
  }
  for (std::size_t g = 0; g < truth.size(); ++g) {
    if (gt_size[g] < min_points_) continue;
    ++gt_;
    bool exact = false;
    int inside = 0;
    for (const auto& [d, c] : by_gt[g]) {
      exact = exact || (c >= 0.9 * gt_size[g] && c >= 0.9 * det_size[d]);
      inside += 2 * c >= det_size[d];
    }
    recovered_ += exact;
    if (median_range[g] >= far_range_) {
      ++gt_far_;
      recovered_far_ += exact;
    }
    over_ += inside >= 2;
    under_ += under[g];
  }
  // Breakpoints between readings (no longer no-return gap), matched one to one within a beam.
  std::vector<int> gt_bp, det_bp;
  std::vector<std::pair<int, int>> sorted = truth;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t g = 1; g < sorted.size(); ++g) {
    int gap = 0;
    for (int b = sorted[g - 1].second + 1; b < sorted[g].first; ++b) gap += !scan.valid[b];
    if (gap <= max_gap_) gt_bp.push_back(sorted[g].first);
  }
  for (const Breakpoint& bp : det.breakpoints)
    if (bp.gap_beams <= max_gap_) det_bp.push_back(scan.beam[bp.left + 1]);
  gt_bp_ += static_cast<long>(gt_bp.size());
  det_bp_ += static_cast<long>(det_bp.size());
  std::vector<std::uint8_t> used(det_bp.size(), 0);
  for (int g : gt_bp) {
    for (std::size_t d = 0; d < det_bp.size(); ++d)
      if (!used[d] && std::abs(det_bp[d] - g) <= 1) {
        used[d] = 1;
        ++hit_gt_bp_;
        ++hit_det_bp_;
        break;
      }
  }
}

double SegmentationEvaluation::medianTimeUs() const {
  if (times_.empty()) return 0.0;
  std::vector<double> t = times_;
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

}  // namespace eval
}  // namespace scanfeat

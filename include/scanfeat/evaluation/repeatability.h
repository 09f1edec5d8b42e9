// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file repeatability.h
/// Repeatability on real logs with corrected poses: how often a landmark of a scan is found
/// again in the next scan after moving it by the two sensor poses.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "scanfeat/evaluation/evaluator.h"
#include "scanfeat/landmarks/landmarks.h"
#include "scanfeat/scan.h"

namespace scanfeat {
namespace eval {

using Pose = std::array<double, 3>;  ///< (x, y, theta) of the sensor in the world

/// The landmarks of a scan taken at pose `from`, expressed in the frame of pose `to`
/// (parameters, end-points and orientations; covariances rotated).
Landmarks transformLandmarks(const Landmarks& in, const Pose& from, const Pose& to);

/// Tolerances for consecutive real scans: the evaluation's, widened for the corrected poses'
/// own error (a few centimetres) and for lines seen over different extents.
Tolerances repeatabilityTolerances();

struct RepeatabilityStats {
  std::array<long, kTypes> seen{};   ///< landmarks of scan k (that had a next scan)
  std::array<long, kTypes> again{};  ///< of those, found in scan k+1
  /// Landmarks of scan k that scan k+1 samples at all (see countRepeated), and how many of
  /// those were found again: repeatability of the extractor rather than of the view.
  std::array<long, kTypes> sampled{};
  std::array<long, kTypes> sampled_again{};
  /// Why sampled real corners were not found again: a wall of the corner was not found again
  /// (walls_missed), both were but the corner was called virtual (their ends stop short of
  /// it), or neither of these (other).
  long corner_walls_missed = 0, corner_called_virtual = 0, corner_other = 0;
  long pairs = 0;
  double share(int type) const {
    return seen[type] ? static_cast<double>(again[type]) / seen[type] : 0.0;
  }
  double sampledShare(int type) const {
    return sampled[type] ? static_cast<double>(sampled_again[type]) / sampled[type] : 0.0;
  }
};

/// What "scan k+1 samples a landmark" means, so that the extractor could find it again by its
/// own rules: lines and circles have at least `min_points` readings of scan k+1 within
/// `distance` of them (lines: within their extent); corners have line_min_points readings on
/// each of their two walls within `line_reach` of the corner (a real corner also a reading at
/// it); edges a reading at them and line_min_points on their wall within `line_reach`.
struct SamplingRule {
  int line_min_points = 6;
  int circle_min_points = 5;
  double distance = 0.05;   ///< [m]
  double line_reach = 1.0;  ///< [m]
};

/// The rule that counts every line, with no sampling condition: a line of scan k, moved into
/// scan k+1's frame, is found again when a line of scan k+1 lies within `angle` of it and passes
/// within `distance` of its segment's midpoint.
struct LineRule {
  double angle = deg2rad(3.0);  ///< [rad]
  double distance = 0.10;       ///< [m]
};
bool lineFoundAgain(const LineSegment& previous_moved, const std::vector<LineSegment>& next,
                    const LineRule& rule = {});

/// Why a line of scan k is not found again by LineRule, judged at its segment's midpoint moved
/// into scan k+1's frame and the beam of scan k+1 nearest to it; the first that applies.
enum class LineLoss {
  found,        ///< found again
  out_of_view,  ///< the midpoint lies outside scan k+1's field of view
  no_return,    ///< that beam returned nothing
  occluded,     ///< its reading is nearer than the midpoint by more than the rule's distance
  gone,         ///< ... farther: the surface is not there (it moved, or the line was clutter)
  other_angle,  ///< a line of scan k+1 passes within the distance of the midpoint, at another angle
  no_line,      ///< the surface is there, and no line of scan k+1 passes by it
};
constexpr int kLineLosses = 7;
const char* toString(LineLoss loss);
LineLoss lineLoss(const LineSegment& previous_moved, const std::vector<LineSegment>& next,
                  const Scan& next_scan, const LineRule& rule = {});

/// Lines of scan k counted by LineRule over a log: found again or not, per scan pair.
struct LineRuleStats {
  long pairs = 0, found = 0, not_found = 0;
  std::array<long, kLineLosses> by_loss{};  ///< lines by LineLoss (found ones included)
  double share() const {
    return found + not_found ? static_cast<double>(found) / (found + not_found) : 0.0;
  }
  double foundPerScan() const { return pairs ? static_cast<double>(found) / pairs : 0.0; }
  double notFoundPerScan() const { return pairs ? static_cast<double>(not_found) / pairs : 0.0; }
};
/// Count every line of `previous` (already in the frame of `next`, whose scan is `next_scan`) by
/// the rule, with the reason of each loss; `losses`, if given, receives each line's.
void countLinesByRule(const Landmarks& previous, const Landmarks& next, const Scan& next_scan,
                      const LineRule& rule, LineRuleStats& stats,
                      std::vector<LineLoss>* losses = nullptr);

/// How well a score predicts that a line is found again (LineQuality::stability against the
/// rule above).
class StabilityStats {
 public:
  static constexpr int kBands = 5;  ///< score bands [0, 0.2), ..., [0.8, 1]
  void add(double score, bool found);
  long lines() const { return static_cast<long>(scored_.size()); }
  long bandLines(int band) const { return band_lines_[band]; }
  double bandShare(int band) const {
    return band_lines_[band] ? static_cast<double>(band_found_[band]) / band_lines_[band] : 0.0;
  }
  double bandMeanScore(int band) const {
    return band_lines_[band] ? band_score_[band] / band_lines_[band] : 0.0;
  }
  /// The area under the ROC curve: the probability that a line found again scores above one
  /// that is not (ties count half); 0.5 is no prediction.
  double auc() const;
  /// Of the lines, the share found again among the `fraction` with the highest scores.
  double topShare(double fraction) const;

 private:
  std::vector<std::pair<double, bool>> scored_;
  std::array<long, kBands> band_lines_{}, band_found_{};
  std::array<double, kBands> band_score_{};
};

/// Count the landmarks of `previous` (already in the frame of `next`) found again in `next`,
/// whose readings are `next_points`; the ones that are not found again although scan k+1
/// samples them are appended to `missed` if it is non-null.
void countRepeated(const Landmarks& previous, const Landmarks& next,
                   const std::vector<Eigen::Vector2d>& next_points, const Tolerances& tol,
                   RepeatabilityStats& stats, Landmarks* missed = nullptr,
                   const SamplingRule& rule = {});

}  // namespace eval
}  // namespace scanfeat

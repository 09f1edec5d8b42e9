// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file evaluator.h
/// Matching of detected landmarks to ground truth and the statistics of the paper's Table I:
/// robustness r = detected / visible, landmarks per scan k, multiple detections per scan k_m,
/// false-positive share, parameter RMSE and NEES.
#include <array>
#include <string>
#include <vector>

#include "scanfeat/landmarks/landmarks.h"
#include "scanfeat/math.h"
#include "scanfeat/simulation/simulator.h"

namespace scanfeat {
namespace eval {

struct Tolerances {
  double line_angle = deg2rad(3.0);
  double line_distance = 0.05;
  double line_overlap = 0.5;        ///< of the shorter of the two extents
  double circle_centre_min = 0.10;  ///< centre within max(this, factor * rho)
  double circle_centre_factor = 0.5;
  double circle_radius_min = 0.05;  ///< |drho| within max(this, factor * rho)
  double circle_radius_factor = 0.3;
  double real_corner = 0.10;
  double virtual_corner = 0.20;
  /// A corner's orientation within this, or 3 predicted standard deviations of the true one:
  /// a corner of another pair of walls nearby, or one whose bisector points a quarter turn
  /// away, is another landmark.
  double corner_angle = deg2rad(45.0);
  double edge = 0.10;
  /// A detection is a false positive only if it matches no true landmark even with each
  /// tolerance widened to this many predicted standard deviations of that landmark: a true
  /// landmark measured less precisely than the tolerance is a miss, not a false positive.
  double false_positive_sigmas = 4.0;
};

/// Signed offset of line b at the midpoint of segment a (b's x cos(theta) + y sin(theta) - d
/// there): how far b passes from a where a was seen. Lines are compared by it rather than by
/// the difference of d, which is the angle's error times the lever arm from the normal's foot
/// point to the segment.
double offsetAtMidpoint(const LineSegment& a, const LineSegment& b);

/// The matching rule of the evaluation: do two landmarks of one type agree within the
/// tolerances (lines: angle, offset at a's midpoint and overlap; circles: centre and radius;
/// corners: position and orientation; edges: position)? Corners must also be of one kind. `a`
/// is the reference (the truth).
bool withinTolerance(const LineSegment& a, const LineSegment& b, const Tolerances& t);
bool withinTolerance(const CircleSegment& a, const CircleSegment& b, const Tolerances& t);
bool withinTolerance(const Corner& a, const Corner& b, const Tolerances& t);
bool withinTolerance(const Edge& a, const Edge& b, const Tolerances& t);

/// Keep the landmarks whose point (a circle's or ellipse's centre, a corner, an edge, a line's
/// midpoint) lies `min_range` to `max_range` from the sensor; a ground truth's marginal-edge
/// flags follow its visible edges. Cross-references (a corner's lines, an edge's line) are not
/// kept valid: for evaluating one range band.
void keepWithinRange(Landmarks& landmarks, double min_range, double max_range);
void keepWithinRange(sim::GroundTruth& truth, double min_range, double max_range);

enum Type { kLine = 0, kCircle, kRealCorner, kVirtualCorner, kEdge, kTypes };
const char* typeName(int type);

struct TypeStats {
  long visible = 0;   ///< visible ground-truth landmarks
  long detected = 0;  ///< visible ones matched by at least one detection
  /// Visible landmarks whose predicted 3-sigma uncertainty (the ground truth's covariance)
  /// lies within the matching tolerance, and how many of those were detected.
  long observable = 0;
  long detected_observable = 0;
  /// Sum over the visible landmarks of the probability that an unbiased estimate with the
  /// predicted covariance matches within the tolerances (a Monte Carlo figure, fixed seed).
  double attainable = 0;
  long detections = 0;                        ///< all detections of the type
  long false_positives = 0;                   ///< detections matching no true landmark
  long multiple = 0;                          ///< extra detections of an already matched landmark
  std::array<double, 3> sq_error{{0, 0, 0}};  ///< sum of squared parameter errors (best match)
  long matched = 0;
  double nees = 0;  ///< sum of NEES / dof over the NEES samples
  long nees_count = 0;
};

class Evaluation {
 public:
  explicit Evaluation(const Tolerances& tol = {}) : tol_(tol) {}
  void add(const sim::GroundTruth& truth, const Landmarks& detected);
  const TypeStats& stats(int type) const { return stats_[type]; }
  long scans() const { return scans_; }

  double robustness(int type) const;
  /// Robustness over the observable landmarks only.
  double observableRobustness(int type) const;
  /// The robustness an unbiased estimator whose errors follow the predicted covariance would
  /// reach if it detected every visible landmark: what the noise allows within the tolerances.
  double attainableRobustness(int type) const;
  double perScan(double count) const { return scans_ ? count / scans_ : 0.0; }
  double falsePositiveShare(int type) const;
  double rmse(int type, int param) const;
  double meanNees(int type) const;
  /// Names of the RMSE columns of a type (e.g. theta [deg], d [m]).
  static std::vector<std::string> parameterNames(int type);

  /// Record a line per missed visible landmark and per false positive (see log()).
  void setLogging(bool on) { logging_ = on; }
  const std::vector<std::string>& log() const { return log_; }

  /// Markdown table of all statistics.
  std::string table() const;
  /// The same numbers as a JSON object.
  std::string json() const;

 private:
  Tolerances tol_;
  std::array<TypeStats, kTypes> stats_{};
  long scans_ = 0;
  long landmarks_ = 0;
  bool logging_ = false;
  std::vector<std::string> log_;
};

}  // namespace eval
}  // namespace scanfeat

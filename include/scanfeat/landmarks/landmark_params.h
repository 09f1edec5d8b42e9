// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file landmark_params.h
/// All parameters of the landmark pipeline in one struct (maps 1:1 onto the YAML config).
#include "scanfeat/features/adaptive_curvature.h"
#include "scanfeat/fitting/circle_fit.h"
#include "scanfeat/kinds.h"
#include "scanfeat/math.h"
#include "scanfeat/preprocessing/preprocess.h"
#include "scanfeat/scan.h"
#include "scanfeat/segmentation/adaptive_breakpoint.h"
#include "scanfeat/features/curvature_segmentation.h"
#include "scanfeat/segmentation/segmenters.h"

namespace scanfeat {

struct LineRules {
  /// The line fitter: total least squares in polar form (default, closed-form covariance) or
  /// one of line_fitters.h (covariance by first-order propagation through that fitter).
  using Method = LineFitter;  ///< names in kinds.h
  Method method = Method::tls;
  int min_points = 6;        ///< readings a line needs
  double min_length = 0.25;  ///< [m] length a line needs
  /// [m] model error added to the sensor noise in the acceptance tests only (surface
  /// roughness, quantisation); the covariances use the sensor noise alone.
  double model_sigma = 0.005;
  double significance = 1e-3;  ///< false-rejection rate of the chi-square line / circle tests
  int corner_margin = 1;       ///< readings left out on each side of a corner when fitting
  int refine_radius = 3;       ///< the split between two lines moves by at most this much
  int max_split_depth = 8;     ///< recursion limit of the end-point-fit fallback
  int max_end_outliers = 2;    ///< stray readings a piece may leave out at each end
  /// Grow a line at its cluster's end over the sparse readings of a wall seen at grazing
  /// incidence (docs/method.md). Off by default: on the shared logs it did not make landmark
  /// SLAM better, and one EKF run lost its heading with it (docs/evaluation.md).
  bool extend_grazing = false;
};

/// The angle between a beam and a wall below which extend_grazing takes the reading: the
/// breakpoint test's lambda (its incidence limit) plus 5 deg. The simulator's ground truth
/// joins the same readings.
inline double grazingLimit(double lambda) { return lambda + deg2rad(5.0); }

struct CircleRules {
  /// The circle fitter of reported curve segments: the Levenberg-Marquardt fit (default) or one
  /// of circle_fitters.h (covariance by first-order propagation through that fitter).
  using Method = CircleFitter;  ///< names in kinds.h
  Method method = Method::lm;
  int min_points = 5;
  /// Report a curve segment as an ellipse when an ellipse (Halir-Flusser) explains its readings
  /// better than the circle by the BIC (two more parameters); needs >= 6 readings.
  bool ellipses = false;
  /// The ellipse fitter: Halir-Flusser's direct fit (one eigenproblem) or Gander's geometric
  /// fit started from it (iterative; unbiased on arcs shorter than half the ellipse).
  using EllipseMethod = EllipseFitter;
  EllipseMethod ellipse_method = EllipseMethod::halir_flusser;
  double min_radius = 0.05;  ///< [m]
  double max_radius = 1.5;   ///< [m]
  /// A small object in front of what is beside it (a whole cluster, the readings on either side
  /// farther or missing) is a circle when the circle fits and explains its readings better than
  /// a line by more than the 0.99 quantile of chi-square with 1 dof (6.63 variances, the circle's
  /// one more parameter): a post seen far away by a few readings, whose shallow arc passes the
  /// line test too. Readings spanning less than lines.min_length, for which no line would be
  /// reported, are a circle by more than the 0.95 quantile (3.84). At the edge of the field of
  /// view the other side must be in front, and the cluster must hold at least 2
  /// lines.min_points readings.
  bool small_objects = true;
  /// A circle candidate at its cluster's end, in front of what lies beyond, is not a circle where
  /// its end reading and the three beyond lie on one face that steps away at grazing incidence
  /// (chi-square, 2 dof, 1 %, along the face's normal) and whose readings lie across breakpoints
  /// from each other: the corner of a box whose side is too sparse for a line (a car 24 m away).
  bool skip_grazing_faces = true;
  /// A solid round object is seen on its near half only: from each reading, the direction away
  /// from the centre points towards the sensor (a positive cosine with the direction to the
  /// sensor; 0 at the silhouette). A circle with the sensor outside it is kept only when this
  /// cosine is at least min_facing_cosine at every reading; below 0, the slack for a noisy short
  /// arc's centre. -1 = no test.
  double min_facing_cosine = -0.5;
  /// A reported circle's covariance (from the Levenberg-Marquardt fit, method lm) to second
  /// order in its own uncertainty (circleCovarianceOverItsUncertainty): a small circle seen at
  /// 2 cm noise has a first-order covariance that is optimistic when its fit is too small.
  /// Only the covariance changes, not which circles are found.
  bool second_order_covariance = true;
  /// The circle-or-two-lines test (classifier fit) compares the algebraic circle, which is
  /// biased small on a short noisy arc and overstates its residual. Where that circle passes
  /// the circle's test but loses to two lines, readings in front of the readings beside them
  /// (or of no return, as a convex object stands before its background) are compared again with
  /// the fitted circle's residual: a post at 10-20 m seen by 9-12 readings at 2 cm noise.
  bool fitted_selection = true;
  CircleFitOptions fit;
};

struct CornerRules {
  double min_angle = deg2rad(30.0);  ///< direction change a corner needs
  double max_angle = deg2rad(150.0);
  double real_max_distance = 0.2;  ///< [m] real corner: intersection to the junction reading
  bool virtual_corners = true;
  double virtual_max_distance =
      2.0;  ///< [m] virtual corner: intersection to an end-point of each line
  /// [m] corners closer than this to an earlier one are dropped (as are those the same point as
  /// it by their position covariances, chi-square 2 dof at 0.99)
  double dedup_distance = 0.1;
  /// [m] virtual corner: largest standard deviation of its position (the larger axis of its
  /// ellipse). Two lines that meet at a shallow angle or far beyond their ends fix their
  /// intersection poorly; 0 = no limit.
  double virtual_max_sigma = 0.1;
};

struct EdgeRules {
  bool enabled = true;
  double same_line_distance = 0.05;  ///< [m] the other side this close to the line: no edge
  /// At a line's end across a breakpoint from a farther reading, an end reading that is more
  /// likely a mixed pixel than the wall's (NoiseModel::mixed_pixel_probability, its residual
  /// against the line through the others) stays in the line, and the edge is the reading before
  /// it: the wall's last. Without mixed pixels (a prior of 0) nothing changes.
  bool skip_mixed_end = true;
  /// At a line's end across a breakpoint from farther readings, no edge where the end reading
  /// and the next three lie on one face that turns away at a convex corner, seen at grazing
  /// incidence (a door recess's side): the breakpoint is that face's spacing, not an occlusion.
  bool skip_grazing_faces = true;
};

struct LandmarkParams {
  NoiseModel noise;
  /// Clouds as PCL pipelines leave them: moved out of the sensor frame, no-returns removed.
  CloudOptions cloud;
  /// Stages before segmentation (median filter, range bias, de-skew), applied by the
  /// command-line tools and by whoever builds the Scan; off by default.
  PreprocessParams preprocess;
  /// The first stage: which segmenter (default the adaptive breakpoint detector) and every
  /// segmenter's parameters; segmenter.breakpoints holds the ABD's and the shared ones.
  SegmenterParams segmenter;
  CurvatureParams curvature;
  CurvatureSegmentationParams segmentation;
  LineRules lines;
  CircleRules circles;
  CornerRules corners;
  EdgeRules edges;

  /// Checks every field; the message names the first bad one. The breakpoint lambda is
  /// checked against the scan's angular step when a scan is processed.
  Status validate() const;
};

}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file line_fitters.h
/// The line fitters of the comparative study (Premebida & Nunes §3.2) besides the polar
/// total-least-squares fit of line_fit.h: linear regression (Vandorpe, Siadat), least squares
/// on Bu = 0 (by SVD and by QR), and the recursive iterative end-point fit (IEPF) with
/// split-and-merge. Results in normal form x cos(theta) + y sin(theta) = d, d >= 0.
#include <utility>
#include <vector>

#include "scanfeat/fitting/line_fit.h"

namespace scanfeat {

/// Vandorpe's linear regression (eq. 19-20): y = m x + q, or x = s y + t when the points spread
/// more along y (the regression of x on y for near-vertical lines). No covariance (status only).
LineFit fitLineLRM(const double* x, const double* y, int n);

/// Siadat's closed form (eq. 21): a = Sx Syy - Sy Sxy, b = Sy Sxx - Sx Sxy, c = Sxy^2 - Sxx Syy.
/// It fits a x + b y + c = 0 with the scale fixed away from the origin: degenerate for a line
/// through the sensor.
LineFit fitLineSiadat(const double* x, const double* y, int n);

/// Least squares on B u = 0, B = [x y 1], ||u|| = 1 (eq. 22): the right singular vector of B
/// for its smallest singular value. Not invariant to translation (the constraint includes c).
LineFit fitLineSVD(const double* x, const double* y, int n);

/// Least squares on B u = 0 by Householder QR of [x 1] against y (or [y 1] against x for
/// near-vertical lines), as the paper's LSM-QR: the same line as the regression.
LineFit fitLineQR(const double* x, const double* y, int n);

struct SplitMergeParams {
  double split_distance =
      0.03;                  ///< [m] IEPF splits while a point is farther than this from the chord
  int min_points = 6;        ///< segments with fewer points are dropped
  bool merge = true;         ///< merge adjacent collinear segments (chi-square test)
  double merge_chi2 = 9.21;  ///< chi^2_{2, 0.99} on (dtheta, dd) under C1 + C2
  double max_gap = 0.4;      ///< [m] largest gap between merged segments
};

/// Recursive end-point fit (IEPF, eq. 23) followed by an optional merge of adjacent segments
/// whose lines are compatible (Mahalanobis distance of (dtheta, dd) under C1 + C2 below
/// merge_chi2, by default chi2(2, 0.99) = 9.21), or whose union is one line under the noise model
/// (chi-square test of the residuals), most compatible pair first. Segments are ranges [first,
/// last] of the input points; each line is the total-least-squares fit of its range with its
/// covariance.
void splitAndMerge(const double* x, const double* y, const double* r, const double* phi, int n,
                   const NoiseModel& noise, const SplitMergeParams& params,
                   std::vector<std::pair<int, int>>& segments, std::vector<LineFit>& lines);

}  // namespace scanfeat

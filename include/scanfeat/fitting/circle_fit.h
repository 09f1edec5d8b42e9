// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file circle_fit.h
/// Circle fit by Levenberg-Marquardt (Nunez eq. 8-12) with a first-order covariance of
/// (xc, yc, rho) propagated from the per-reading polar noise.
#include <Eigen/Core>

#include "scanfeat/scan.h"
#include "scanfeat/status.h"

namespace scanfeat {

struct CircleFit {
  Status status;
  double xc = 0.0, yc = 0.0;                      ///< [m] centre
  double rho = 0.0;                               ///< [m] radius
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();  ///< over (xc, yc, rho)
  /// J^T J of the residuals at the fit (fitCircleLM's propagated covariance is
  /// jtj^-1 B jtj^-1): what leaving one reading out changes follows from it.
  Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
  double rms = 0.0;  ///< [m] RMS geometric residual | |p - c| - rho |
  int n = 0;
  int iterations = 0;
};

/// Cosine of the incidence (between beam and circle normal) below which the range residual
/// gives way to the geometric distance over this cosine: d(range)/d(radius) = 1 / cos grows
/// without bound towards the circle's rim, where the range residual turns strongly non-linear
/// and a mixed pixel pulls hardest. 0.5 (60 deg) measured best: with 0.25, NEES/dof 1.85
/// instead of 1.27 on 480 readings of a half circle at 2 cm, and 20 instead of 7.6 for the
/// corridor's circles with mixed pixels; with 0.7 the orthogonal bias returns (1.63 instead of
/// 1.00 on a 90 deg arc).
constexpr double kRangeResidualMinCos = 0.5;

struct CircleFitOptions {
  /// Residual minimised. range (default): the reading's range minus the range at which its
  /// beam meets the circle, the maximum-likelihood fit under range noise; where the beam meets
  /// the circle at an incidence whose cosine is below kRangeResidualMinCos (or misses it), the
  /// geometric distance over that cosine, what the range residual tends to there.
  /// geometric: |p - c| - rho, the orthogonal distance: under noise along the beams it is biased
  /// by order sigma^2 / rho, amplified on partial arcs (-21 mm on a 90 deg arc of 0.3 m at
  /// sigma = 2 cm, docs/fitting.md). algebraic: the paper's eq. 8 residual |p - c|^2 - rho^2,
  /// which shrinks the radius on short arcs.
  enum class Residual { range, geometric, algebraic };
  Residual residual = Residual::range;
  /// Covariance: propagated (first-order, from the noise model through the fit) or
  /// three_point (the paper's appendix: the three initial points propagated through eq. 11).
  enum class Covariance { propagated, three_point };
  Covariance covariance = Covariance::propagated;
  /// Initial guess: the algebraic circle of all points (default: closer, so fewer iterations
  /// to the same minimum) or the circle through the first, middle and last points (eq. 11,
  /// the paper's choice).
  enum class Initial { three_point, algebraic };
  Initial initial = Initial::algebraic;
  int max_iterations = 50;
  /// Relative step size that stops the iteration: 1e-7 of (1 + |centre, radius|) is well under a
  /// micrometre at scan ranges, a thousandth of the noise, and saves a pass over the points.
  double tolerance = 1e-7;
};

/// Circle through three points (eq. 11-12). Returns false if they are (nearly) collinear.
bool circleThroughThreePoints(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                              const Eigen::Vector2d& p3, double& xc, double& yc, double& rho);

/// Algebraic (Kasa) circle from moments in O(1): minimises sum (x^2 + y^2 + D x + E y + F)^2.
/// Returns false if the moments do not determine a circle. rss_geometric approximates the
/// geometric residual sum of squares as the algebraic one over (2 rho)^2.
bool circleFromMoments(double n, double sx, double sy, double sxx, double sxy, double syy,
                       double sz, double szx, double szy, double szz, double& xc, double& yc,
                       double& rho, double& rss_geometric);
/// Same over the Scan's readings [first, last].
bool circleFromScan(const Scan& scan, int first, int last, double& xc, double& yc, double& rho,
                    double& rss_geometric);

/// Fit n >= 3 points (Cartesian and polar form) from the chosen initial guess; the
/// three-point guess falls back to the algebraic circle if those points are collinear.
CircleFit fitCircleLM(const double* x, const double* y, const double* r, const double* phi, int n,
                      const NoiseModel& noise, const CircleFitOptions& options = {});
CircleFit fitCircleLM(const Scan& scan, int first, int last, const NoiseModel& noise,
                      const CircleFitOptions& options = {});
/// Same from the given circle (xc, yc, rho) instead of options.initial, when one close to the
/// fit is known: the fit of nearly the same points converges in fewer iterations.
CircleFit fitCircleLMFrom(const double* x, const double* y, const double* r, const double* phi,
                          int n, const NoiseModel& noise, const CircleFitOptions& options,
                          const Eigen::Vector3d* start);
/// Relative standard deviation of the radius below which circleCovarianceOverItsUncertainty
/// leaves a covariance as it is: there the correction moves no scene's circle NEES/dof by more
/// than 0.01 (docs/evaluation.md), and a well-seen circle is spared its seven passes.
constexpr double kSecondOrderMinRelativeSigma = 0.02;

/// The covariance cov of a fit of the n readings at circle (xc, yc, rho) to second order in the
/// circle's uncertainty: cov plus how much the first-order covariance grows on average over the
/// circle's own uncertainty (the mean of its values at the unscented transform's six sigma
/// points of cov, less its value at the circle). Where the fit's covariance changes fast with the
/// circle, first order is optimistic exactly when the fit is off: a circle fitted too small
/// meets its rim beams at more grazing incidence, where the range residual's slope 1 / cos is
/// largest, and its first-order covariance is the smaller the smaller the fit (docs/evaluation.md).
/// cov may hold more than the first-order term (the rims' mixed-pixel weighing); it is returned
/// unchanged where sqrt(cov(2, 2)) < kSecondOrderMinRelativeSigma rho, where a sigma point fixes
/// no circle, or where the sum is not positive definite.
Eigen::Matrix3d circleCovarianceOverItsUncertainty(const double* x, const double* y,
                                                   const double* r, int n, const NoiseModel& noise,
                                                   const CircleFitOptions& options,
                                                   const Eigen::Vector3d& circle,
                                                   const Eigen::Matrix3d& cov);
/// The range residual that fitCircleLM minimises (CircleFitOptions::Residual::range) for one
/// reading at (x, y), range r, against the circle (xc, yc, rho), with its gradient with respect
/// to (xc, yc, rho).
double circleRangeResidual(double x, double y, double r, const Eigen::Vector3d& circle,
                           Eigen::Vector3d& gradient);

}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ellipse_fit.h
/// Direct least-squares ellipse fit (Fitzgibbon et al.) in the numerically stable form of
/// Halir & Flusser, and the conversion of a conic to centre, semi-axes and orientation.
#include <Eigen/Core>

#include "scanfeat/scan.h"
#include "scanfeat/status.h"

namespace scanfeat {

struct EllipseFit {
  Status status;
  double xc = 0.0, yc = 0.0;  ///< [m] centre
  double a = 0.0, b = 0.0;    ///< [m] semi-axes, a >= b
  double phi = 0.0;           ///< [rad] orientation of the major axis, (-pi/2, pi/2]
  Eigen::Matrix<double, 5, 5> cov =
      Eigen::Matrix<double, 5, 5>::Zero();  ///< over (xc, yc, a, b, phi)
  double rms = 0.0;                         ///< [m] RMS Sampson (first-order geometric) distance
  int n = 0;
};

/// Conic A x^2 + B x y + C y^2 + D x + E y + F = 0 to an ellipse; works for either overall sign
/// of the conic. Fails (status) if the conic is not a real ellipse.
EllipseFit ellipseFromConic(const Eigen::Matrix<double, 6, 1>& conic);

/// Halir-Flusser fit of n >= 6 points (data centred and scaled for conditioning). Fails with
/// "not an ellipse" if no eigenvector satisfies the ellipse constraint 4AC - B^2 > 0.
EllipseFit fitEllipseHalirFlusser(const double* x, const double* y, int n);

/// Sums of the monomials x^a y^b (a + b <= 4) of a point set about an origin: all the
/// Halir-Flusser fit needs. Differences of prefix sums give the fit of any run in O(1).
struct ConicMoments {
  double m[5][5] = {};  ///< m[a][b] = sum x^a y^b, a + b <= 4 (m[0][0] = count)
  void add(double x, double y);
  ConicMoments operator-(const ConicMoments& o) const;
};

/// The Halir-Flusser ellipse of the points whose moments about (ox, oy) are `moments`, in
/// O(1). The same fit as from the points up to round-off (the moments are shifted to the
/// centroid, which loses digits when the points lie far from the origin of the sums). Its rms
/// is Taubin's estimate, sqrt(sum Q^2 / sum |grad Q|^2), which equals the RMS Sampson distance
/// when the gradient is the same at every point and is close to it on an arc.
EllipseFit fitEllipseHalirFlusser(const ConicMoments& moments, double ox, double oy);

/// The same fit plus its mean squared error matrix over (xc, yc, a, b, phi) given the readings:
/// the range-residual fit's covariance plus d d^T, d the difference between the two fits. The
/// direct fit shrinks arcs short of half the ellipse, so the covariance of its noise alone would
/// not be honest there. Fails (status) where the range-residual fit fails or is not determined,
/// as then no honest covariance exists.
EllipseFit fitEllipseHalirFlusser(const double* x, const double* y, const double* r,
                                  const double* phi, int n, const NoiseModel& noise);

/// Gander, Golub & Strebel's geometric (parametric) fit: minimises the sum of squared
/// orthogonal distances over the ellipse and one parameter angle per point, by Levenberg-
/// Marquardt with the point angles eliminated (Schur complement, O(n) per step), started from
/// the Halir-Flusser fit. Unbiased where the direct fit shrinks short arcs. Fails if the start
/// fails or the iteration does not converge to a proper ellipse.
EllipseFit fitEllipseGanderGeometric(const double* x, const double* y, int n,
                                     int max_iterations = 50);

/// Largest relative standard deviation of a semi-axis for which an ellipse's covariance is
/// offered. On shorter arcs the ellipse is not determined and a first-order covariance is far
/// from honest (Monte Carlo NEES/dof 5 on 120 deg of a 0.5 x 0.3 m ellipse at 5 mm, 56 on 90 deg;
/// docs/fitting.md); from 150 deg on it holds. Between, the test passes the fits that came out
/// small (their estimated spread shrinks with the axes), whose covariance is optimistic:
/// NEES/dof 1.4-1.5 over the third of 135 deg arcs that pass at 4 %; at 5 % two of 400 120 deg
/// arcs passed the range-residual fit's test, with NEES/dof 31-42.
constexpr double kEllipseMaxAxisSigma = 0.04;

/// The same fit plus the first-order (sandwich) covariance of (xc, yc, a, b, phi) from the
/// readings' polar noise along the ellipse normals, in O(n). Rejected (status) when a semi-axis'
/// standard deviation exceeds kEllipseMaxAxisSigma of it.
EllipseFit fitEllipseGanderGeometric(const double* x, const double* y, const double* r,
                                     const double* phi, int n, const NoiseModel& noise);

/// Ellipse fit on range residuals: the readings' ranges minus the ranges at which their beams
/// meet the ellipse, the maximum-likelihood fit under range noise (Gander's geometric fit
/// minimises orthogonal distances, biased under noise along the beams), by Levenberg-Marquardt
/// on (xc, yc, a, b, phi) from the Halir-Flusser fit, O(n) per step; as for circles
/// (kRangeResidualMinCos), beams grazing the ellipse or missing it count by their Sampson
/// distance. With the first-order (sandwich) covariance; rejected (status) when a semi-axis'
/// standard deviation exceeds kEllipseMaxAxisSigma of it.
EllipseFit fitEllipseRange(const double* x, const double* y, const double* r, const double* phi,
                           int n, const NoiseModel& noise, int max_iterations = 50);
/// The same fit without its covariance (never rejected as not determined).
EllipseFit fitEllipseRange(const double* x, const double* y, const double* r, const double* phi,
                           int n, int max_iterations = 50);

}  // namespace scanfeat

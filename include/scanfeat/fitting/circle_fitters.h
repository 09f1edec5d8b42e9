// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file circle_fitters.h
/// The circle fitters of the comparative study (Premebida & Nunes §3.3) besides the
/// Levenberg-Marquardt fit of circle_fit.h: Vandorpe's centroid estimate, Gander's algebraic
/// fit (||u|| = 1), Gander's geometric fit, and Guivant's two approximations from the range
/// readings. Covariances only where a fit defines one (the geometric fit); fit_by_method.h gives
/// every fitter an honest one.
#include "scanfeat/fitting/circle_fit.h"

namespace scanfeat {

/// Vandorpe (eq. 26): centre = centroid of the points, radius = sqrt(rho_x^2 + rho_y^2) with
/// rho^2 = sum (x - xc)^2 / (n - 1). A fast approximation: the centroid of an arc lies inside
/// the circle, so it is exact only for evenly sampled full circles (and then up to n / (n - 1)).
CircleFit fitCircleVandorpe(const double* x, const double* y, int n);

/// Gander et al. algebraic fit (eq. 27-30): a (x^2 + y^2) + b1 x + b2 y + c = 0 minimising
/// ||B u|| with ||u|| = 1, u the right singular vector of B for its smallest singular value.
/// Biased towards small radii on short arcs. Degenerate if the points are collinear.
CircleFit fitCircleGanderAlgebraic(const double* x, const double* y, int n);

/// Gander et al. geometric fit: minimises the orthogonal distances (Levenberg-Marquardt from
/// the algebraic circle), with the propagated covariance of its noise (which leaves out its
/// bias under range noise: fitCircleWithCovariance offers its mean squared error instead).
CircleFit fitCircleGanderGeometric(const double* x, const double* y, const double* r,
                                   const double* phi, int n, const NoiseModel& noise);

/// Guivant et al. (eq. 31-33), from the readings' ranges and bearings: diameter = angular width
/// of the segment times its mean range; centre on the bearing of the nearest reading at
/// r_min + rho (`nearest`, eq. 32) or on the mean bearing at r_mean + rho / 2 (eq. 33).
enum class GuivantCentre { nearest, mean };
CircleFit fitCircleGuivant(const double* r, const double* phi, int n, GuivantCentre centre);
/// The two registered forms of Guivant's fit (kinds.h: guivant, guivant-mean), in the
/// registry's argument list (the points are not used: the fit works on ranges and bearings).
inline CircleFit fitCircleGuivantNearest(const double*, const double*, const double* r,
                                         const double* phi, int n) {
  return fitCircleGuivant(r, phi, n, GuivantCentre::nearest);
}
inline CircleFit fitCircleGuivantMean(const double*, const double*, const double* r,
                                      const double* phi, int n) {
  return fitCircleGuivant(r, phi, n, GuivantCentre::mean);
}

}  // namespace scanfeat

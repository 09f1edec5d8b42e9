// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/fitting/fit_by_method.h"

#include "scanfeat/fitting/circle_fitters.h"
#include "scanfeat/fitting/line_fitters.h"
#include "scanfeat/fitting/propagation.h"
#include "scanfeat/math.h"

namespace scanfeat {

LineFit fitLineBy(LineFitter m, const double* x, const double* y, const double* r,
                  const double* phi, int n, const NoiseModel& noise) {
  switch (m) {
    case LineFitter::tls: return fitLineTLS(x, y, r, phi, n, noise);
    case LineFitter::lrm: return fitLineLRM(x, y, n);
    case LineFitter::siadat: return fitLineSiadat(x, y, n);
    case LineFitter::svd: return fitLineSVD(x, y, n);
    case LineFitter::qr: return fitLineQR(x, y, n);
  }
  return {};
}

CircleFit fitCircleBy(CircleFitter m, const double* x, const double* y, const double* r,
                      const double* phi, int n, const NoiseModel& noise,
                      const CircleFitOptions& o) {
  switch (m) {
    case CircleFitter::lm: return fitCircleLM(x, y, r, phi, n, noise, o);
    case CircleFitter::gander_algebraic: return fitCircleGanderAlgebraic(x, y, n);
    case CircleFitter::gander_geometric: return fitCircleGanderGeometric(x, y, r, phi, n, noise);
    case CircleFitter::vandorpe: return fitCircleVandorpe(x, y, n);
    case CircleFitter::guivant: return fitCircleGuivant(r, phi, n, GuivantCentre::nearest);
    case CircleFitter::guivant_mean: return fitCircleGuivant(r, phi, n, GuivantCentre::mean);
  }
  return {};
}

LineFit fitLineWithCovariance(LineFitter m, const double* x, const double* y, const double* r,
                              const double* phi, int n, const NoiseModel& noise) {
  LineFit f = fitLineBy(m, x, y, r, phi, n, noise);
  if (!f.status.ok() || m == LineFitter::tls) return f;
  // Theta is differenced about the fit, so that it does not wrap.
  const double theta0 = f.theta;
  Eigen::Matrix2d C;
  const bool ok = propagateCovariance<2>(
      x, y, r, phi, n, noise,
      [&](const double* a, const double* b, const double* c, const double* d, int k,
          Eigen::Vector2d& out) {
        const LineFit g = fitLineBy(m, a, b, c, d, k, noise);
        out << theta0 + wrapAngle(g.theta - theta0), g.d;
        return g.status.ok();
      },
      C);
  if (!ok)
    f.status = Status::error(StatusCode::degenerate, "covariance propagation failed");
  else
    f.cov = C;
  return f;
}

CircleFit fitCircleWithCovariance(CircleFitter m, const double* x, const double* y, const double* r,
                                  const double* phi, int n, const NoiseModel& noise,
                                  const CircleFitOptions& o) {
  CircleFit f = fitCircleBy(m, x, y, r, phi, n, noise, o);
  if (!f.status.ok() || m == CircleFitter::lm) return f;
  // The other fitters are biased: Vandorpe, Guivant and the algebraic fit shrink arcs or
  // assume the whole silhouette, and the orthogonal-distance (Gander geometric) fit is biased
  // by order sigma^2 / rho under noise along the beams. So the covariance of their noise alone
  // is not honest. Their mean squared error given the readings is: the range-residual LM fit g
  // (maximum likelihood under range noise) is first-order unbiased with covariance C_g, so
  // f - truth = (f - g) + (g - truth) has second moment C_g + d d^T, d = f - g.
  CircleFitOptions ref = o;
  ref.residual = CircleFitOptions::Residual::range;
  const CircleFit g = fitCircleLM(x, y, r, phi, n, noise, ref);
  if (!g.status.ok()) {
    f.status = Status::error(g.status.code, "no covariance: " + g.status.message);
    return f;
  }
  const Eigen::Vector3d d(f.xc - g.xc, f.yc - g.yc, f.rho - g.rho);
  f.cov = g.cov + d * d.transpose();
  return f;
}

EllipseFit fitEllipseBy(EllipseFitter m, const double* x, const double* y, const double* r,
                        const double* phi, int n) {
  switch (m) {
    case EllipseFitter::halir_flusser: return fitEllipseHalirFlusser(x, y, n);
    case EllipseFitter::gander_geometric: return fitEllipseGanderGeometric(x, y, n);
    case EllipseFitter::range: return fitEllipseRange(x, y, r, phi, n);
  }
  return {};
}

EllipseFit fitEllipseWithCovariance(EllipseFitter m, const double* x, const double* y,
                                    const double* r, const double* phi, int n,
                                    const NoiseModel& noise) {
  switch (m) {
    case EllipseFitter::halir_flusser: return fitEllipseHalirFlusser(x, y, r, phi, n, noise);
    case EllipseFitter::gander_geometric: return fitEllipseGanderGeometric(x, y, r, phi, n, noise);
    case EllipseFitter::range: return fitEllipseRange(x, y, r, phi, n, noise);
  }
  return {};
}

}  // namespace scanfeat

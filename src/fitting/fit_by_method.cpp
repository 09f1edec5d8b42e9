// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/fitting/fit_by_method.h"

#include <type_traits>
#include <utility>

#include "scanfeat/fitting/circle_fitters.h"
#include "scanfeat/fitting/line_fitters.h"
#include "scanfeat/fitting/propagation.h"
#include "scanfeat/math.h"

namespace scanfeat {

namespace {

// A registered fitter's name as a callable object, so that the argument lists it accepts can be
// asked for (an overloaded function's name is not a value).
#define SCANFEAT_CALLABLE(f)                                        \
  [](auto&&... a) -> decltype(f(std::forward<decltype(a)>(a)...)) { \
    return f(std::forward<decltype(a)>(a)...);                      \
  }

struct FitArgs {
  const double *x, *y, *r, *phi;
  int n;
  const NoiseModel& noise;
};

// The registry's rule (kinds.h): the richest argument list the fitter accepts.
template <typename F, typename... Extra>
auto callRichest(F f, const FitArgs& a, const Extra&... extra) {
  if constexpr (std::is_invocable_v<F, const double*, const double*, const double*, const double*,
                                    int, const NoiseModel&, const Extra&...>)
    return f(a.x, a.y, a.r, a.phi, a.n, a.noise, extra...);
  else if constexpr (std::is_invocable_v<F, const double*, const double*, const double*,
                                         const double*, int, const NoiseModel&>)
    return f(a.x, a.y, a.r, a.phi, a.n, a.noise);
  else if constexpr (std::is_invocable_v<F, const double*, const double*, const double*,
                                         const double*, int>)
    return f(a.x, a.y, a.r, a.phi, a.n);
  else
    return f(a.x, a.y, a.n);
}

// Ellipses without covariance: the plainest argument list.
template <typename F>
auto callPlainest(F f, const FitArgs& a) {
  if constexpr (std::is_invocable_v<F, const double*, const double*, int>)
    return f(a.x, a.y, a.n);
  else
    return f(a.x, a.y, a.r, a.phi, a.n);
}

}  // namespace

LineFit fitLineBy(LineFitter m, const double* x, const double* y, const double* r,
                  const double* phi, int n, const NoiseModel& noise) {
  const FitArgs a{x, y, r, phi, n, noise};
  switch (m) {
#define SCANFEAT_LINE_CASE(id, name, function) \
  case LineFitter::id: return callRichest(SCANFEAT_CALLABLE(function), a);
    SCANFEAT_LINE_FITTERS(SCANFEAT_LINE_CASE)
#undef SCANFEAT_LINE_CASE
  }
  return {};
}

CircleFit fitCircleBy(CircleFitter m, const double* x, const double* y, const double* r,
                      const double* phi, int n, const NoiseModel& noise,
                      const CircleFitOptions& o) {
  const FitArgs a{x, y, r, phi, n, noise};
  switch (m) {
#define SCANFEAT_CIRCLE_CASE(id, name, function) \
  case CircleFitter::id: return callRichest(SCANFEAT_CALLABLE(function), a, o);
    SCANFEAT_CIRCLE_FITTERS(SCANFEAT_CIRCLE_CASE)
#undef SCANFEAT_CIRCLE_CASE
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
  const NoiseModel unused;
  const FitArgs a{x, y, r, phi, n, unused};
  switch (m) {
#define SCANFEAT_ELLIPSE_CASE(id, name, function) \
  case EllipseFitter::id: return callPlainest(SCANFEAT_CALLABLE(function), a);
    SCANFEAT_ELLIPSE_FITTERS(SCANFEAT_ELLIPSE_CASE)
#undef SCANFEAT_ELLIPSE_CASE
  }
  return {};
}

EllipseFit fitEllipseWithCovariance(EllipseFitter m, const double* x, const double* y,
                                    const double* r, const double* phi, int n,
                                    const NoiseModel& noise) {
  switch (m) {
#define SCANFEAT_ELLIPSE_CASE(id, name, function) \
  case EllipseFitter::id: return function(x, y, r, phi, n, noise);
    SCANFEAT_ELLIPSE_FITTERS(SCANFEAT_ELLIPSE_CASE)
#undef SCANFEAT_ELLIPSE_CASE
  }
  return {};
}

}  // namespace scanfeat

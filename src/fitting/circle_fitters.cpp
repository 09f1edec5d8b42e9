// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/fitting/circle_fitters.h"

#include <cmath>

#include <Eigen/Dense>

namespace scanfeat {

namespace {

CircleFit make(double xc, double yc, double rho, const double* x, const double* y, int n) {
  CircleFit f;
  f.n = n;
  if (!std::isfinite(xc) || !std::isfinite(yc) || !(rho > 0) || !std::isfinite(rho)) {
    f.status = Status::error(StatusCode::degenerate, "the points do not determine a circle");
    return f;
  }
  f.xc = xc;
  f.yc = yc;
  f.rho = rho;
  if (x && y) {
    double rss = 0;
    for (int i = 0; i < n; ++i) {
      const double e = std::hypot(x[i] - xc, y[i] - yc) - rho;
      rss += e * e;
    }
    f.rms = std::sqrt(rss / n);
  }
  return f;
}

CircleFit tooFew(int n, int need) {
  CircleFit f;
  f.n = n;
  f.status = Status::error(StatusCode::too_few_points,
                           "this circle fit needs at least " + std::to_string(need) + " points");
  return f;
}

}  // namespace

CircleFit fitCircleVandorpe(const double* x, const double* y, int n) {
  if (n < 3) return tooFew(n, 3);
  double sx = 0, sy = 0;
  for (int i = 0; i < n; ++i) sx += x[i], sy += y[i];
  const double xc = sx / n, yc = sy / n;
  double vx = 0, vy = 0;
  for (int i = 0; i < n; ++i) vx += (x[i] - xc) * (x[i] - xc), vy += (y[i] - yc) * (y[i] - yc);
  return make(xc, yc, std::sqrt(vx / (n - 1) + vy / (n - 1)), x, y, n);
}

CircleFit fitCircleGanderAlgebraic(const double* x, const double* y, int n) {
  if (n < 3) return tooFew(n, 3);
  // The right singular vectors of B = [x^2 + y^2, x, y, 1] are the eigenvectors of the 4 x 4
  // matrix B^T B; the one of the smallest eigenvalue minimises ||B u|| with ||u|| = 1.
  Eigen::Matrix4d BtB = Eigen::Matrix4d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector4d b(x[i] * x[i] + y[i] * y[i], x[i], y[i], 1.0);
    BtB.noalias() += b * b.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(BtB);
  if (es.info() != Eigen::Success) {
    CircleFit f;
    f.n = n;
    f.status = Status::error(StatusCode::degenerate, "eigen decomposition failed");
    return f;
  }
  const Eigen::Vector4d u = es.eigenvectors().col(0);
  const double a = u[0];
  const double scale = u.cwiseAbs().maxCoeff();
  if (!(std::fabs(a) > 1e-12 * scale)) {
    CircleFit f;
    f.n = n;
    f.status = Status::error(StatusCode::degenerate, "the points are collinear (a = 0: a line)");
    return f;
  }
  const double xc = -u[1] / (2 * a), yc = -u[2] / (2 * a);
  const double r2 = (u[1] * u[1] + u[2] * u[2]) / (4 * a * a) - u[3] / a;
  return make(xc, yc, r2 > 0 ? std::sqrt(r2) : -1.0, x, y, n);
}

CircleFit fitCircleGanderGeometric(const double* x, const double* y, const double* r,
                                   const double* phi, int n, const NoiseModel& noise) {
  CircleFitOptions o;
  o.residual = CircleFitOptions::Residual::geometric;
  return fitCircleLM(x, y, r, phi, n, noise, o);
}

CircleFit fitCircleGuivant(const double* r, const double* phi, int n, GuivantCentre centre) {
  if (n < 2) return tooFew(n, 2);
  double sr = 0, sp = 0, rmin = r[0], pmin = phi[0];
  for (int i = 0; i < n; ++i) {
    sr += r[i];
    sp += phi[i];
    if (r[i] < rmin) {
      rmin = r[i];
      pmin = phi[i];
    }
  }
  const double rmean = sr / n, pmean = sp / n;
  const double rho =
      0.5 * std::fabs(phi[n - 1] - phi[0]) * rmean;  // eq. 31: 2 rho = width x mean range
  const double dist = centre == GuivantCentre::nearest ? rmin + rho : rmean + rho / 2;
  const double bearing = centre == GuivantCentre::nearest ? pmin : pmean;
  CircleFit f = make(dist * std::cos(bearing), dist * std::sin(bearing), rho, nullptr, nullptr, n);
  if (f.status.ok()) {
    double rss = 0;
    for (int i = 0; i < n; ++i) {
      const double e =
          std::hypot(r[i] * std::cos(phi[i]) - f.xc, r[i] * std::sin(phi[i]) - f.yc) - rho;
      rss += e * e;
    }
    f.rms = std::sqrt(rss / n);
  }
  return f;
}

}  // namespace scanfeat

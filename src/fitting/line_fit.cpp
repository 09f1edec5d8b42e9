// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/fitting/line_fit.h"

#include <cmath>

#include "scanfeat/math.h"

namespace scanfeat {

LineEstimate lineFromMoments(double n, double sx, double sy, double sxx, double sxy, double syy) {
  LineEstimate e;
  e.n = static_cast<int>(n);
  if (n < 2) return e;
  const double mx = sx / n, my = sy / n;
  const double cxx = sxx - n * mx * mx, cxy = sxy - n * mx * my, cyy = syy - n * my * my;
  // Eq. 5: theta = 1/2 atan2(N, D) with N = -2 Sxy, D = Syy - Sxx (centred sums).
  const double N = -2.0 * cxy, D = cyy - cxx;
  const double M = std::sqrt(N * N + D * D);
  if (!(cxx + cyy > 0.0)) return e;
  double theta = 0.5 * std::atan2(N, D);
  double d = mx * std::cos(theta) + my * std::sin(theta);
  toNormalForm(theta, d);
  e.theta = theta;
  e.d = d;
  e.rss = std::max(0.0, 0.5 * (cxx + cyy - M));  // smallest eigenvalue of the scatter matrix
  e.ok = true;
  return e;
}

LineEstimate lineFromScan(const Scan& scan, int first, int last) {
  const int a = first, b = last + 1;
  return lineFromMoments(b - a, scan.sx[b] - scan.sx[a], scan.sy[b] - scan.sy[a],
                         scan.sxx[b] - scan.sxx[a], scan.sxy[b] - scan.sxy[a],
                         scan.syy[b] - scan.syy[a]);
}

LineResidual lineResidualFromScan(const Scan& s, int first, int last) {
  LineResidual o;
  const int a = first, b = last + 1;
  const double n = b - a;
  if (n < 2) return o;
  const double sx = s.sx[b] - s.sx[a], sy = s.sy[b] - s.sy[a];
  const double cxx = s.sxx[b] - s.sxx[a] - sx * sx / n;
  const double cxy = s.sxy[b] - s.sxy[a] - sx * sy / n;
  const double cyy = s.syy[b] - s.syy[a] - sy * sy / n;
  if (!(cxx + cyy > 0.0)) return o;
  // 2 theta = atan2(N, D): cos 2theta = D / M, sin 2theta = N / M.
  const double N = -2.0 * cxy, D = cyy - cxx, M = std::sqrt(N * N + D * D);
  o.rss = std::max(0.0, 0.5 * (cxx + cyy - M));
  if (M > 0) {
    o.cc = 0.5 * (1 + D / M);
    o.ss = 0.5 * (1 - D / M);
    o.cs = 0.5 * N / M;
  } else {
    o.cc = 1;  // isotropic scatter: any normal
  }
  o.ok = true;
  return o;
}

Eigen::Vector2d projectOntoLine(double theta, double d, double px, double py) {
  const double c = std::cos(theta), s = std::sin(theta);
  const double off = px * c + py * s - d;
  return {px - off * c, py - off * s};
}

LineFit fitLineTLS(const double* x, const double* y, const double* r,
                   [[maybe_unused]] const double* phi, int n, const NoiseModel& noise) {
  LineFit f;
  f.n = n;
  if (n < 2) {
    f.status = Status::error(StatusCode::too_few_points, "a line needs at least 2 points");
    return f;
  }
  double sx = 0, sy = 0;
  for (int i = 0; i < n; ++i) {
    sx += x[i];
    sy += y[i];
  }
  const double mx = sx / n, my = sy / n;
  double cxx = 0, cxy = 0, cyy = 0;  // centred sums (better conditioned than raw moments)
  for (int i = 0; i < n; ++i) {
    const double dx = x[i] - mx, dy = y[i] - my;
    cxx += dx * dx;
    cxy += dx * dy;
    cyy += dy * dy;
  }
  const double N = -2.0 * cxy, D = cyy - cxx;
  const double M2 = N * N + D * D;
  if (!(M2 > 0.0) || !(cxx + cyy > 0.0)) {
    f.status = Status::error(StatusCode::degenerate, "points do not define a line direction");
    return f;
  }
  double theta = 0.5 * std::atan2(N, D);
  double d = mx * std::cos(theta) + my * std::sin(theta);
  toNormalForm(theta, d);
  f.theta = theta;
  f.d = d;
  // First-order covariance: C = sum_i J_i Sigma_p,i J_i^T with J_i = d(theta, d)/d(x_i, y_i).
  // The derivatives of theta do not change under the d < 0 flip; those of d are taken at the
  // flipped theta, where cos, sin and the lever arm already carry the sign change.
  const double ct = std::cos(theta), st = std::sin(theta);
  const double lever = my * ct - mx * st;  // d(d)/d(theta) at the fitted line
  double c00 = 0, c01 = 0, c11 = 0, rss = 0;
  const double inv_n = 1.0 / n;
  for (int i = 0; i < n; ++i) {
    const double dx = x[i] - mx, dy = y[i] - my;
    const double dtx = (N * dx - D * dy) / M2;
    const double dty = -(D * dx + N * dy) / M2;
    const double ddx = inv_n * ct + lever * dtx;
    const double ddy = inv_n * st + lever * dty;
    const Eigen::Matrix2d P = noise.pointCovarianceCS(r[i], x[i] / r[i], y[i] / r[i]);
    const double a0 = P(0, 0) * dtx + P(0, 1) * dty, a1 = P(1, 0) * dtx + P(1, 1) * dty;
    const double b0 = P(0, 0) * ddx + P(0, 1) * ddy, b1 = P(1, 0) * ddx + P(1, 1) * ddy;
    c00 += dtx * a0 + dty * a1;
    c01 += ddx * a0 + ddy * a1;
    c11 += ddx * b0 + ddy * b1;
    const double res = x[i] * ct + y[i] * st - d;
    rss += res * res;
  }
  f.cov << c00, c01, c01, c11;
  f.rms = std::sqrt(rss / n);
  f.p0 = projectOntoLine(theta, d, x[0], y[0]);
  f.p1 = projectOntoLine(theta, d, x[n - 1], y[n - 1]);
  return f;
}

LineFit fitLineTLS(const Scan& scan, int first, int last, const NoiseModel& noise) {
  const int n = last - first + 1;
  return fitLineTLS(scan.x.data() + first, scan.y.data() + first, scan.r.data() + first,
                    scan.phi.data() + first, n, noise);
}

}  // namespace scanfeat

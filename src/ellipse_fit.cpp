#include "scanfeat/fitting/ellipse_fit.h"

#include <cmath>

#include <Eigen/Dense>

#include "scanfeat/fitting/propagation.h"
#include "scanfeat/math.h"

namespace scanfeat {

namespace {
EllipseFit failure(StatusCode c, const char* why, int n) {
  EllipseFit f;
  f.n = n;
  f.status = Status::error(c, why);
  return f;
}
}  // namespace

EllipseFit ellipseFromConic(const Eigen::Matrix<double, 6, 1>& q) {
  const double A = q[0], B = q[1], C = q[2], D = q[3], E = q[4], F = q[5];
  if (!(4 * A * C - B * B > 0)) return failure(StatusCode::degenerate, "not an ellipse", 0);
  Eigen::Matrix2d Mq;
  Mq << A, B / 2, B / 2, C;
  const Eigen::Vector2d c = (2 * Mq).ldlt().solve(Eigen::Vector2d(-D, -E));
  const double F0 = A * c.x() * c.x() + B * c.x() * c.y() + C * c.y() * c.y() + D * c.x() + E * c.y() + F;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(Mq);
  const Eigen::Vector2d lam = es.eigenvalues();
  // Semi-axes sqrt(-F0 / lambda_k): real for both iff the conic is a real ellipse, whatever its sign.
  const double s0 = -F0 / lam[0], s1 = -F0 / lam[1];
  if (!(s0 > 0 && s1 > 0) || !std::isfinite(s0) || !std::isfinite(s1))
    return failure(StatusCode::degenerate, "not a real ellipse (imaginary axes)", 0);
  EllipseFit f;
  const double a0 = std::sqrt(s0), a1 = std::sqrt(s1);
  const int major = a0 >= a1 ? 0 : 1;
  f.xc = c.x();
  f.yc = c.y();
  f.a = std::max(a0, a1);
  f.b = std::min(a0, a1);
  const Eigen::Vector2d v = es.eigenvectors().col(major);
  double ang = std::atan2(v.y(), v.x());
  if (ang <= -kPi / 2) ang += kPi;
  if (ang > kPi / 2) ang -= kPi;
  f.phi = ang;
  return f;
}

EllipseFit fitEllipseHalirFlusser(const double* x, const double* y, int n) {
  if (n < 6) return failure(StatusCode::too_few_points, "an ellipse needs at least 6 points", n);
  // Centre and scale the data (conditioning); the fit is then mapped back.
  double mx = 0, my = 0;
  for (int i = 0; i < n; ++i) mx += x[i] / n, my += y[i] / n;
  double vx = 0, vy = 0;
  for (int i = 0; i < n; ++i) vx += (x[i] - mx) * (x[i] - mx) / n, vy += (y[i] - my) * (y[i] - my) / n;
  const double s = std::sqrt(std::max(vx, vy));
  if (!(s > 0)) return failure(StatusCode::degenerate, "the points coincide", n);
  Eigen::Matrix3d S1 = Eigen::Matrix3d::Zero(), S2 = Eigen::Matrix3d::Zero(), S3 = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const double u = (x[i] - mx) / s, w = (y[i] - my) / s;
    const Eigen::Vector3d d1(u * u, u * w, w * w), d2(u, w, 1.0);
    S1.noalias() += d1 * d1.transpose();
    S2.noalias() += d1 * d2.transpose();
    S3.noalias() += d2 * d2.transpose();
  }
  // S3 = sum of (u, w, 1)(u, w, 1)^T: singular exactly when the points are collinear.
  const double det3 = S3.determinant();
  if (!(std::fabs(det3) > 1e-12 * std::pow(S3.diagonal().maxCoeff(), 3)))
    return failure(StatusCode::degenerate, "the points are collinear", n);
  const Eigen::Matrix3d T = -S3.inverse() * S2.transpose();
  const Eigen::Matrix3d M0 = S1 + S2 * T;
  Eigen::Matrix3d M;  // C1^-1 M0 with C1 = [[0, 0, 2], [0, -1, 0], [2, 0, 0]]
  M.row(0) = M0.row(2) / 2;
  M.row(1) = -M0.row(1);
  M.row(2) = M0.row(0) / 2;
  Eigen::EigenSolver<Eigen::Matrix3d> es(M);
  if (es.info() != Eigen::Success) return failure(StatusCode::degenerate, "eigen decomposition failed", n);
  int pick = -1;
  double best = 0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d v = es.eigenvectors().col(k).real();
    const double cond = 4 * v[0] * v[2] - v[1] * v[1];
    if (cond > best) {
      best = cond;
      pick = k;
    }
  }
  if (pick < 0) return failure(StatusCode::degenerate, "not an ellipse", n);
  const Eigen::Vector3d a1 = es.eigenvectors().col(pick).real();
  const Eigen::Vector3d a2 = T * a1;
  Eigen::Matrix<double, 6, 1> conic;
  conic << a1, a2;
  EllipseFit f = ellipseFromConic(conic);
  f.n = n;
  if (!f.status.ok()) return f;
  // Back to the data's coordinates.
  f.xc = mx + s * f.xc;
  f.yc = my + s * f.yc;
  f.a *= s;
  f.b *= s;
  // RMS Sampson distance |Q(p)| / |grad Q(p)| in normalised coordinates, scaled back.
  double rss = 0;
  for (int i = 0; i < n; ++i) {
    const double u = (x[i] - mx) / s, w = (y[i] - my) / s;
    const double Q = conic[0] * u * u + conic[1] * u * w + conic[2] * w * w + conic[3] * u + conic[4] * w + conic[5];
    const double gx = 2 * conic[0] * u + conic[1] * w + conic[3], gy = conic[1] * u + 2 * conic[2] * w + conic[4];
    const double g2 = gx * gx + gy * gy;
    if (g2 > 0) rss += Q * Q / g2;
  }
  f.rms = s * std::sqrt(rss / n);
  return f;
}

EllipseFit fitEllipseHalirFlusser(const double* x, const double* y, const double* r, const double* phi, int n,
                                  const NoiseModel& noise) {
  EllipseFit f = fitEllipseHalirFlusser(x, y, n);
  if (!f.status.ok()) return f;
  const double phi0 = f.phi;
  Eigen::Matrix<double, 5, 5> C;
  const bool ok = propagateCovariance<5>(
      x, y, r, phi, n, noise,
      [&](const double* px, const double* py, const double*, const double*, int m, Eigen::Matrix<double, 5, 1>& out) {
        const EllipseFit g = fitEllipseHalirFlusser(px, py, m);
        // The orientation is defined modulo pi: difference it about the fit.
        out << g.xc, g.yc, g.a, g.b, phi0 + std::remainder(g.phi - phi0, kPi);
        return g.status.ok();
      },
      C);
  if (ok) f.cov = C;
  return f;
}

}  // namespace scanfeat

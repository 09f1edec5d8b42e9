#include "scanfeat/fitting/ellipse_fit.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Dense>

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

namespace {

// Real roots of t^3 + a t^2 + b t + c = 0 (one or three), by the trigonometric method.
int cubicRoots(double a, double b, double c, double* roots) {
  const double q = (a * a - 3 * b) / 9, r = (2 * a * a * a - 9 * a * b + 27 * c) / 54;
  const double q3 = q * q * q;
  if (r * r < q3) {
    const double th = std::acos(std::clamp(r / std::sqrt(q3), -1.0, 1.0)), sq = -2 * std::sqrt(q);
    roots[0] = sq * std::cos(th / 3) - a / 3;
    roots[1] = sq * std::cos((th + 2 * kPi) / 3) - a / 3;
    roots[2] = sq * std::cos((th - 2 * kPi) / 3) - a / 3;
    return 3;
  }
  const double A = -std::copysign(std::cbrt(std::fabs(r) + std::sqrt(r * r - q3)), r);
  const double B = A != 0 ? q / A : 0;
  roots[0] = A + B - a / 3;
  return 1;
}

// The eigenvector of M with 4 v0 v2 - v1^2 > 0 (largest if several), from the real roots of
// its characteristic polynomial; each eigenvector is the longest cross product of two rows of
// M - lambda I.
bool ellipseEigenvector(const Eigen::Matrix3d& M, Eigen::Vector3d& best_v) {
  const double tr = M.trace();
  const double minors = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0) + M(0, 0) * M(2, 2) - M(0, 2) * M(2, 0) +
                        M(1, 1) * M(2, 2) - M(1, 2) * M(2, 1);
  double roots[3];
  const int k = cubicRoots(-tr, minors, -M.determinant(), roots);
  double best = 0;
  bool found = false;
  for (int i = 0; i < k; ++i) {
    const Eigen::Matrix3d D = M - roots[i] * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d c0 = D.row(0).cross(D.row(1)), c1 = D.row(0).cross(D.row(2)), c2 = D.row(1).cross(D.row(2));
    Eigen::Vector3d v = c0;
    if (c1.squaredNorm() > v.squaredNorm()) v = c1;
    if (c2.squaredNorm() > v.squaredNorm()) v = c2;
    const double len = v.norm();
    if (!(len > 0) || !std::isfinite(len)) continue;
    v /= len;
    const double cond = 4 * v[0] * v[2] - v[1] * v[1];
    if (cond > best) {
      best = cond;
      best_v = v;
      found = true;
    }
  }
  return found;
}

}  // namespace

EllipseFit fitEllipseHalirFlusser(const double* x, const double* y, int n) {
  if (n < 6) return failure(StatusCode::too_few_points, "an ellipse needs at least 6 points", n);
  // Centre and scale the data (conditioning); the fit is then mapped back.
  double mx = 0, my = 0;
  for (int i = 0; i < n; ++i) mx += x[i] / n, my += y[i] / n;
  double vx = 0, vy = 0;
  for (int i = 0; i < n; ++i) vx += (x[i] - mx) * (x[i] - mx) / n, vy += (y[i] - my) * (y[i] - my) / n;
  const double s = std::sqrt(std::max(vx, vy));
  if (!(s > 0)) return failure(StatusCode::degenerate, "the points coincide", n);
  // The scatter matrices hold only the 14 moments sum u^a w^b (a + b <= 4) of the data.
  double m40 = 0, m31 = 0, m22 = 0, m13 = 0, m04 = 0, m30 = 0, m21 = 0, m12 = 0, m03 = 0;
  double m20 = 0, m11 = 0, m02 = 0, m10 = 0, m01 = 0;
  const double is = 1.0 / s;
  for (int i = 0; i < n; ++i) {
    const double u = (x[i] - mx) * is, w = (y[i] - my) * is;
    const double uu = u * u, uw = u * w, ww = w * w;
    m40 += uu * uu, m31 += uu * uw, m22 += uu * ww, m13 += uw * ww, m04 += ww * ww;
    m30 += uu * u, m21 += uu * w, m12 += u * ww, m03 += ww * w;
    m20 += uu, m11 += uw, m02 += ww, m10 += u, m01 += w;
  }
  Eigen::Matrix3d S1, S2, S3;  // sums of d1 d1^T, d1 d2^T, d2 d2^T; d1 = (u^2, uw, w^2), d2 = (u, w, 1)
  S1 << m40, m31, m22, m31, m22, m13, m22, m13, m04;
  S2 << m30, m21, m20, m21, m12, m11, m12, m03, m02;
  S3 << m20, m11, m10, m11, m02, m01, m10, m01, static_cast<double>(n);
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
  // The eigenvectors of the 3 x 3 M from its characteristic cubic (a general eigensolver
  // costs more than the rest of the fit): one of them satisfies the ellipse constraint.
  Eigen::Vector3d a1;
  if (!ellipseEigenvector(M, a1)) return failure(StatusCode::degenerate, "not an ellipse", n);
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

namespace {

// Orientation in (-pi/2, pi/2] with a >= b.
void normalise(EllipseFit& f) {
  if (f.b > f.a) {
    std::swap(f.a, f.b);
    f.phi += kPi / 2;
  }
  f.phi = std::remainder(f.phi, kPi);
  if (f.phi <= -kPi / 2) f.phi += kPi;
}

}  // namespace

namespace {

// The geometric fit; with a noise model (r, phi, noise not null) also its first-order covariance.
EllipseFit geometricEllipse(const double* x, const double* y, int n, int max_iterations, const double* r,
                            const double* phi, const NoiseModel* noise) {
  EllipseFit f = fitEllipseHalirFlusser(x, y, n);
  if (!f.status.ok()) return f;
  // Parameters p = (xc, yc, a, b, alpha) and one angle t_i per point: the point
  // z + Q(alpha) (a cos t, b sin t) is the model of reading i.
  Eigen::Matrix<double, 5, 1> p(f.xc, f.yc, f.a, f.b, f.phi);
  std::vector<double> t(n), t_new(n);
  auto initAngles = [&](const Eigen::Matrix<double, 5, 1>& q, std::vector<double>& ang) {
    const double c = std::cos(q(4)), s = std::sin(q(4));
    for (int i = 0; i < n; ++i) {
      const double dx = x[i] - q(0), dy = y[i] - q(1);
      ang[i] = std::atan2((-s * dx + c * dy) / q(3), (c * dx + s * dy) / q(2));
    }
  };
  auto cost = [&](const Eigen::Matrix<double, 5, 1>& q, const std::vector<double>& ang) {
    const double c = std::cos(q(4)), s = std::sin(q(4));
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const double u = q(2) * std::cos(ang[i]), v = q(3) * std::sin(ang[i]);
      const double rx = x[i] - q(0) - (c * u - s * v), ry = y[i] - q(1) - (s * u + c * v);
      sum += rx * rx + ry * ry;
    }
    return sum;
  };
  initAngles(p, t);
  double lambda = 1e-3, current = cost(p, t);
  bool converged = false;
  int it = 0;
  for (; it < max_iterations && !converged; ++it) {
    // Normal equations with the point angles eliminated: for point i the 2 x 5 block A_i and
    // the 2-vector b_i = d r_i / d t_i.
    Eigen::Matrix<double, 5, 5> S = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> g = Eigen::Matrix<double, 5, 1>::Zero();
    std::vector<Eigen::Matrix<double, 1, 5>> bA(n);
    std::vector<double> bb(n), br(n);
    const double c = std::cos(p(4)), s = std::sin(p(4));
    for (int i = 0; i < n; ++i) {
      const double ct = std::cos(t[i]), st = std::sin(t[i]);
      const double u = p(2) * ct, v = p(3) * st;
      const Eigen::Vector2d r(x[i] - p(0) - (c * u - s * v), y[i] - p(1) - (s * u + c * v));
      Eigen::Matrix<double, 2, 5> A;
      A << -1, 0, -c * ct, s * st, s * u + c * v,  //
          0, -1, -s * ct, -c * st, -(c * u - s * v);
      const Eigen::Vector2d b(-(c * -p(2) * st - s * p(3) * ct), -(s * -p(2) * st + c * p(3) * ct));
      const double bi = b.squaredNorm() + 1e-300;
      bA[i] = b.transpose() * A;
      bb[i] = bi;
      br[i] = b.dot(r);
      S.noalias() += A.transpose() * A - bA[i].transpose() * bA[i] / bi;
      g.noalias() += A.transpose() * r - bA[i].transpose() * (br[i] / bi);
    }
    for (int attempt = 0; attempt < 10; ++attempt) {
      Eigen::Matrix<double, 5, 5> M = S;
      M.diagonal() *= 1.0 + lambda;
      const Eigen::Matrix<double, 5, 1> dp = M.ldlt().solve(-g);
      if (!dp.allFinite()) break;
      const Eigen::Matrix<double, 5, 1> q = p + dp;
      for (int i = 0; i < n; ++i) t_new[i] = t[i] - (br[i] + bA[i].dot(dp)) / bb[i];
      const double next = cost(q, t_new);
      if (next <= current && q(2) > 0 && q(3) > 0) {
        // As in the circle fit: a relative step of 1e-7 is far below the noise.
        converged = dp.norm() <= 1e-7 * (1.0 + p.norm()) || current - next <= 1e-12 * current;
        p = q;
        t.swap(t_new);
        current = next;
        lambda = std::max(lambda * 0.3, 1e-12);
        break;
      }
      lambda *= 10;
      if (attempt == 9) converged = true;  // no step lowers the cost: at the minimum
    }
  }
  if (!p.allFinite() || !(p(2) > 0) || !(p(3) > 0)) {
    f.status = Status::error(StatusCode::not_converged, "geometric ellipse fit diverged");
    return f;
  }
  if (!converged) {
    f.status = Status::error(StatusCode::not_converged, "geometric ellipse fit did not converge");
    return f;
  }
  f.xc = p(0), f.yc = p(1), f.a = p(2), f.b = p(3), f.phi = p(4);
  f.cov.setZero();
  if (noise) {
    // Sandwich at the minimum. With the point angle eliminated, reading i moves the fit only
    // through its displacement along the ellipse normal n_i: v_i = A_i^T n_i, normal matrix
    // S = sum v_i v_i^T, cov = S^-1 (sum var_i v_i v_i^T) S^-1, var_i the reading's variance
    // along n_i.
    Eigen::Matrix<double, 5, 5> S = Eigen::Matrix<double, 5, 5>::Zero(), B = S;
    const double c = std::cos(p(4)), s = std::sin(p(4));
    for (int i = 0; i < n; ++i) {
      const double ct = std::cos(t[i]), st = std::sin(t[i]);
      const double u = p(2) * ct, v = p(3) * st;
      // Tangent d(model)/dt and the unit normal perpendicular to it.
      const double tx = -c * p(2) * st - s * p(3) * ct, ty = -s * p(2) * st + c * p(3) * ct;
      const double tn = std::hypot(tx, ty);
      if (!(tn > 0)) continue;
      const double nx = -ty / tn, ny = tx / tn;
      Eigen::Matrix<double, 5, 1> vi;
      vi << -nx, -ny, -(c * ct * nx + s * ct * ny), s * st * nx - c * st * ny,
          (s * u + c * v) * nx - (c * u - s * v) * ny;
      S.noalias() += vi * vi.transpose();
      B.noalias() += noise->varianceAlongCS(r[i], std::cos(phi[i]), std::sin(phi[i]), nx, ny) * vi * vi.transpose();
    }
    const Eigen::LDLT<Eigen::Matrix<double, 5, 5>> l(S);
    if (l.info() != Eigen::Success || !(l.vectorD().minCoeff() > 0)) {
      f.status = Status::error(StatusCode::degenerate, "geometric ellipse fit: singular normal matrix");
      return f;
    }
    const Eigen::Matrix<double, 5, 5> Si = l.solve(Eigen::Matrix<double, 5, 5>::Identity());
    f.cov = Si * B * Si;
    f.cov = 0.5 * (f.cov + f.cov.transpose()).eval();
    if (!(std::sqrt(f.cov(2, 2)) <= kEllipseMaxAxisSigma * p(2)) ||
        !(std::sqrt(f.cov(3, 3)) <= kEllipseMaxAxisSigma * p(3))) {
      f.status = Status::error(StatusCode::rejected,
                               "ellipse not determined: a semi-axis is uncertain by more than 5 %");
      return f;
    }
  }
  if (f.b > f.a) {
    // normalise() swaps the axes; the covariance follows.
    Eigen::PermutationMatrix<5> P;
    P.indices() << 0, 1, 3, 2, 4;
    f.cov = (P * f.cov * P.transpose()).eval();
  }
  normalise(f);
  f.rms = std::sqrt(current / n);
  return f;
}

}  // namespace

EllipseFit fitEllipseGanderGeometric(const double* x, const double* y, int n, int max_iterations) {
  return geometricEllipse(x, y, n, max_iterations, nullptr, nullptr, nullptr);
}

EllipseFit fitEllipseGanderGeometric(const double* x, const double* y, const double* r, const double* phi, int n,
                                     const NoiseModel& noise) {
  return geometricEllipse(x, y, n, 50, r, phi, &noise);
}

EllipseFit fitEllipseHalirFlusser(const double* x, const double* y, const double* r, const double* phi, int n,
                                  const NoiseModel& noise) {
  EllipseFit f = fitEllipseHalirFlusser(x, y, n);
  if (!f.status.ok()) return f;
  // The direct fit is biased on arcs short of half the ellipse, so the covariance of its noise
  // alone is not honest. Its mean squared error given the readings is: the geometric fit g is
  // first-order unbiased with covariance C_g, so f - truth = (f - g) + (g - truth) has second
  // moment C_g + d d^T with d = f - g.
  const EllipseFit g = fitEllipseGanderGeometric(x, y, r, phi, n, noise);
  if (!g.status.ok()) {
    f.status = Status::error(g.status.code, std::string("no covariance: ") + g.status.message);
    return f;
  }
  Eigen::Matrix<double, 5, 1> d;
  d << f.xc - g.xc, f.yc - g.yc, f.a - g.a, f.b - g.b, std::remainder(f.phi - g.phi, kPi);
  f.cov = g.cov + d * d.transpose();
  return f;
}

}  // namespace scanfeat

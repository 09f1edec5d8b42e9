// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/fitting/ellipse_fit.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "scanfeat/fitting/circle_fit.h"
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
  const double F0 =
      A * c.x() * c.x() + B * c.x() * c.y() + C * c.y() * c.y() + D * c.x() + E * c.y() + F;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(Mq);
  const Eigen::Vector2d lam = es.eigenvalues();
  // Semi-axes sqrt(-F0 / lambda_k): real for both iff the conic is a real ellipse, whatever its
  // sign.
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
  const double minors = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0) + M(0, 0) * M(2, 2) -
                        M(0, 2) * M(2, 0) + M(1, 1) * M(2, 2) - M(1, 2) * M(2, 1);
  double roots[3];
  const int k = cubicRoots(-tr, minors, -M.determinant(), roots);
  double best = 0;
  bool found = false;
  for (int i = 0; i < k; ++i) {
    const Eigen::Matrix3d D = M - roots[i] * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d c0 = D.row(0).cross(D.row(1)), c1 = D.row(0).cross(D.row(2)),
                          c2 = D.row(1).cross(D.row(2));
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

namespace {

// Halir-Flusser on the moments of centred data scaled by s (m[a][b] = sum u^a w^b): the
// conic in those coordinates, or a failure.
Status halirFlusserConic(const double m[5][5], Eigen::Matrix<double, 6, 1>& conic) {
  Eigen::Matrix3d S1, S2,
      S3;  // sums of d1 d1^T, d1 d2^T, d2 d2^T; d1 = (u^2, uw, w^2), d2 = (u, w, 1)
  S1 << m[4][0], m[3][1], m[2][2], m[3][1], m[2][2], m[1][3], m[2][2], m[1][3], m[0][4];
  S2 << m[3][0], m[2][1], m[2][0], m[2][1], m[1][2], m[1][1], m[1][2], m[0][3], m[0][2];
  S3 << m[2][0], m[1][1], m[1][0], m[1][1], m[0][2], m[0][1], m[1][0], m[0][1], m[0][0];
  // S3 = sum of (u, w, 1)(u, w, 1)^T: singular exactly when the points are collinear.
  const double det3 = S3.determinant();
  if (!(std::fabs(det3) > 1e-12 * std::pow(S3.diagonal().maxCoeff(), 3)))
    return Status::error(StatusCode::degenerate, "the points are collinear");
  const Eigen::Matrix3d T = -S3.inverse() * S2.transpose();
  const Eigen::Matrix3d M0 = S1 + S2 * T;
  Eigen::Matrix3d M;  // C1^-1 M0 with C1 = [[0, 0, 2], [0, -1, 0], [2, 0, 0]]
  M.row(0) = M0.row(2) / 2;
  M.row(1) = -M0.row(1);
  M.row(2) = M0.row(0) / 2;
  // The eigenvectors of the 3 x 3 M from its characteristic cubic (a general eigensolver
  // costs more than the rest of the fit): one of them satisfies the ellipse constraint.
  Eigen::Vector3d a1;
  if (!ellipseEigenvector(M, a1)) return Status::error(StatusCode::degenerate, "not an ellipse");
  const Eigen::Vector3d a2 = T * a1;
  conic << a1, a2;
  return Status::success();
}

// The ellipse of a conic found in coordinates centred at (mx, my) and scaled by s.
EllipseFit ellipseInDataFrame(const Eigen::Matrix<double, 6, 1>& conic, double mx, double my,
                              double s, int n) {
  EllipseFit f = ellipseFromConic(conic);
  f.n = n;
  if (!f.status.ok()) return f;
  f.xc = mx + s * f.xc;
  f.yc = my + s * f.yc;
  f.a *= s;
  f.b *= s;
  return f;
}

}  // namespace

void ConicMoments::add(double x, double y) {
  double xa = 1;
  for (int a = 0; a <= 4; ++a, xa *= x) {
    double t = xa;
    for (int b = 0; a + b <= 4; ++b, t *= y) m[a][b] += t;
  }
}

ConicMoments ConicMoments::operator-(const ConicMoments& o) const {
  ConicMoments d;
  for (int a = 0; a <= 4; ++a)
    for (int b = 0; a + b <= 4; ++b) d.m[a][b] = m[a][b] - o.m[a][b];
  return d;
}

EllipseFit fitEllipseHalirFlusser(const ConicMoments& raw, double ox, double oy) {
  const double n = raw.m[0][0];
  const int count = static_cast<int>(n);
  if (count < 6)
    return failure(StatusCode::too_few_points, "an ellipse needs at least 6 points", count);
  // Shift the sums to the centroid (binomial expansion), then scale as the direct fit does.
  const double cx = raw.m[1][0] / n, cy = raw.m[0][1] / n;
  static constexpr double kBinom[5][5] = {
      {1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};
  double px[5] = {1}, py[5] = {1};
  for (int k = 1; k <= 4; ++k) px[k] = -cx * px[k - 1], py[k] = -cy * py[k - 1];
  double c[5][5] = {};
  for (int a = 0; a <= 4; ++a)
    for (int b = 0; a + b <= 4; ++b) {
      double sum = 0;
      for (int i = 0; i <= a; ++i)
        for (int j = 0; j <= b; ++j)
          sum += kBinom[a][i] * kBinom[b][j] * px[a - i] * py[b - j] * raw.m[i][j];
      c[a][b] = sum;
    }
  c[1][0] = c[0][1] = 0;  // exactly, by the choice of centre
  const double s = std::sqrt(std::max(c[2][0], c[0][2]) / n);
  if (!(s > 0)) return failure(StatusCode::degenerate, "the points coincide", count);
  double sk = 1;
  for (int k = 0; k <= 4; ++k, sk /= s)
    for (int a = 0; a <= k; ++a) c[a][k - a] *= sk;
  Eigen::Matrix<double, 6, 1> conic;
  const Status st = halirFlusserConic(c, conic);
  if (!st.ok()) return failure(st.code, st.message.c_str(), count);
  EllipseFit f = ellipseInDataFrame(conic, ox + cx, oy + cy, s, count);
  if (!f.status.ok()) return f;
  // Taubin's estimate of the mean squared distance, sum Q^2 / sum |grad Q|^2, from the same
  // moments (the conic's monomials u^2, uw, w^2, u, w, 1 and their pairwise products).
  static constexpr int kExp[6][2] = {{2, 0}, {1, 1}, {0, 2}, {1, 0}, {0, 1}, {0, 0}};
  double qq = 0;
  for (int k = 0; k < 6; ++k)
    for (int l = 0; l < 6; ++l)
      qq += conic[k] * conic[l] * c[kExp[k][0] + kExp[l][0]][kExp[k][1] + kExp[l][1]];
  const double A = conic[0], B = conic[1], C = conic[2], D = conic[3], E = conic[4];
  const double gg = (4 * A * A + B * B) * c[2][0] + (B * B + 4 * C * C) * c[0][2] +
                    (4 * A * B + 4 * B * C) * c[1][1] + (D * D + E * E) * n;
  f.rms = gg > 0 ? s * std::sqrt(std::max(0.0, qq) / gg) : 0.0;
  return f;
}

EllipseFit fitEllipseHalirFlusser(const double* x, const double* y, int n) {
  if (n < 6) return failure(StatusCode::too_few_points, "an ellipse needs at least 6 points", n);
  // Centre and scale the data (conditioning); the fit is then mapped back.
  double mx = 0, my = 0;
  for (int i = 0; i < n; ++i) mx += x[i] / n, my += y[i] / n;
  double vx = 0, vy = 0;
  for (int i = 0; i < n; ++i)
    vx += (x[i] - mx) * (x[i] - mx) / n, vy += (y[i] - my) * (y[i] - my) / n;
  const double s = std::sqrt(std::max(vx, vy));
  if (!(s > 0)) return failure(StatusCode::degenerate, "the points coincide", n);
  // The scatter matrices hold only the 14 moments sum u^a w^b (a + b <= 4) of the data.
  double m[5][5] = {};
  const double is = 1.0 / s;
  for (int i = 0; i < n; ++i) {
    const double u = (x[i] - mx) * is, w = (y[i] - my) * is;
    const double uu = u * u, uw = u * w, ww = w * w;
    m[4][0] += uu * uu, m[3][1] += uu * uw, m[2][2] += uu * ww, m[1][3] += uw * ww,
        m[0][4] += ww * ww;
    m[3][0] += uu * u, m[2][1] += uu * w, m[1][2] += u * ww, m[0][3] += ww * w;
    m[2][0] += uu, m[1][1] += uw, m[0][2] += ww, m[1][0] += u, m[0][1] += w;
  }
  m[0][0] = n;
  Eigen::Matrix<double, 6, 1> conic;
  const Status st = halirFlusserConic(m, conic);
  if (!st.ok()) return failure(st.code, st.message.c_str(), n);
  EllipseFit f = ellipseInDataFrame(conic, mx, my, s, n);
  if (!f.status.ok()) return f;
  // RMS Sampson distance |Q(p)| / |grad Q(p)| in normalised coordinates, scaled back.
  double rss = 0;
  for (int i = 0; i < n; ++i) {
    const double u = (x[i] - mx) / s, w = (y[i] - my) / s;
    const double Q = conic[0] * u * u + conic[1] * u * w + conic[2] * w * w + conic[3] * u +
                     conic[4] * w + conic[5];
    const double gx = 2 * conic[0] * u + conic[1] * w + conic[3],
                 gy = conic[1] * u + 2 * conic[2] * w + conic[4];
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

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;

// Point i of the parametric ellipse p = (xc, yc, a, b, alpha) at the angle t_i, given by its
// cosine and sine: the residual r = x_i - model, A = d r / d p (2 x 5, rows ax and ay) and the
// tangent T = d model / d t.
struct EllipsePoint {
  double rx, ry, ax[5], ay[5], tx, ty;
  EllipsePoint(const Vec5& p, double ca, double sa, double ct, double st, double x, double y) {
    const double u = p(2) * ct, v = p(3) * st;
    rx = x - p(0) - (ca * u - sa * v);
    ry = y - p(1) - (sa * u + ca * v);
    ax[0] = -1, ax[1] = 0, ax[2] = -ca * ct, ax[3] = sa * st, ax[4] = sa * u + ca * v;
    ay[0] = 0, ay[1] = -1, ay[2] = -sa * ct, ay[3] = -ca * st, ay[4] = -(ca * u - sa * v);
    tx = -ca * p(2) * st - sa * p(3) * ct;
    ty = -sa * p(2) * st + ca * p(3) * ct;
  }
  // A^T n for the normal n = (-ty, tx) / |T| (times |T|).
  Vec5 normalColumns() const {
    Vec5 w;
    for (int k = 0; k < 5; ++k) w(k) = -ty * ax[k] + tx * ay[k];
    return w;
  }
};

// f.cov = A^-1 B A^-1 (A the normal matrix); false if A is singular, or, with f rejected (its
// parameters normalised, its covariance not offered), if a semi-axis is uncertain by more than
// kEllipseMaxAxisSigma.
bool sandwich(const Mat5& A, const Mat5& B, const char* fit, EllipseFit& f) {
  const Eigen::LDLT<Mat5> l(A);
  if (l.info() != Eigen::Success || !(l.vectorD().minCoeff() > 0)) {
    f.status = Status::error(StatusCode::degenerate, std::string(fit) + ": singular normal matrix");
    return false;
  }
  const Mat5 Si = l.solve(Mat5::Identity());
  f.cov = Si * B * Si;
  f.cov = 0.5 * (f.cov + f.cov.transpose()).eval();
  if (!(std::sqrt(f.cov(2, 2)) <= kEllipseMaxAxisSigma * f.a) ||
      !(std::sqrt(f.cov(3, 3)) <= kEllipseMaxAxisSigma * f.b)) {
    f.status = Status::error(
        StatusCode::rejected,
        "ellipse not determined: a semi-axis is uncertain by more than " +
            std::to_string(static_cast<int>(kEllipseMaxAxisSigma * 100 + 0.5)) + " %");
    f.cov.setZero();
    normalise(f);
    return false;
  }
  return true;
}

// The iteration's outcome into f: false, with f's status set, if it diverged or did not converge.
bool iterationResult(const Vec5& p, bool converged, const char* fit, EllipseFit& f) {
  if (!p.allFinite() || !(p(2) > 0) || !(p(3) > 0)) {
    f.status = Status::error(StatusCode::not_converged, std::string(fit) + " diverged");
    return false;
  }
  if (!converged) {
    f.status = Status::error(StatusCode::not_converged, std::string(fit) + " did not converge");
    return false;
  }
  f.xc = p(0), f.yc = p(1), f.a = p(2), f.b = p(3), f.phi = p(4);
  return true;
}

// normalise() with the covariance following the swap of the axes.
void normaliseWithCovariance(EllipseFit& f) {
  if (f.b > f.a) {
    Eigen::PermutationMatrix<5> P;
    P.indices() << 0, 1, 3, 2, 4;
    f.cov = (P * f.cov * P.transpose()).eval();
  }
  normalise(f);
}

// Rotates the unit vector (c, s) by the small angle d (the point angle's Gauss-Newton step)
// without trigonometry for |d| < 0.1 (series to d^7, far below rounding), and keeps it unit.
inline void rotate(double& c, double& s, double d) {
  double cd, sd;
  if (std::fabs(d) < 0.1) {
    // Multiplications by constant reciprocals: the compiler keeps a division by 12 as one.
    constexpr double k2 = 1.0 / 2, k12 = 1.0 / 12, k30 = 1.0 / 30, k6 = 1.0 / 6, k20 = 1.0 / 20,
                     k42 = 1.0 / 42;
    const double d2 = d * d;
    cd = 1 - d2 * k2 * (1 - d2 * k12 * (1 - d2 * k30));
    sd = d * (1 - d2 * k6 * (1 - d2 * k20 * (1 - d2 * k42)));
  } else {
    cd = std::cos(d);
    sd = std::sin(d);
  }
  const double c2 = c * cd - s * sd, s2 = s * cd + c * sd;
  const double k = 1.5 - 0.5 * (c2 * c2 + s2 * s2);  // one Newton step to unit length
  c = c2 * k;
  s = s2 * k;
}

// The geometric fit; with a noise model (r, phi, noise not null) also its first-order covariance.
EllipseFit geometricEllipse(const double* x, const double* y, int n, int max_iterations,
                            const double* r, const double* phi, const NoiseModel* noise) {
  EllipseFit f = fitEllipseHalirFlusser(x, y, n);
  if (!f.status.ok()) return f;
  // Parameters p = (xc, yc, a, b, alpha) and one angle t_i per point, kept as its cosine and
  // sine: the point z + Q(alpha) (a cos t, b sin t) is the model of reading i. With t_i
  // eliminated, reading i constrains p only along the ellipse normal n_i: the normal equations
  // are S = sum w_i w_i^T, g = sum w_i (n_i . r_i), w_i = A_i^T n_i, and the best t step
  // given dp is dt_i = T_i . (r_i + A_i dp) / |T_i|^2.
  thread_local std::vector<double> ct, st, ct_new, st_new, tr, tt, tA, tr_new, tt_new, tA_new, NR;
  thread_local std::vector<double> W[5], WI[5];
  for (auto* v : {&ct, &st, &ct_new, &st_new, &tr, &tt, &tr_new, &tt_new, &NR}) v->resize(n);
  for (int k = 0; k < 5; ++k) W[k].resize(n), WI[k].resize(n);
  tA.resize(5 * static_cast<std::size_t>(n));
  tA_new.resize(5 * static_cast<std::size_t>(n));
  Vec5 p(f.xc, f.yc, f.a, f.b, f.phi);
  {
    const double ca = std::cos(p(4)), sa = std::sin(p(4));
    for (int i = 0; i < n; ++i) {
      const double dx = x[i] - p(0), dy = y[i] - p(1);
      const double u = (ca * dx + sa * dy) / p(2), v = (-sa * dx + ca * dy) / p(3),
                   h = std::sqrt(u * u + v * v);
      ct[i] = h > 0 ? u / h : 1.0;
      st[i] = h > 0 ? v / h : 0.0;
    }
  }
  // One pass at (q, angles): the cost and the normal equations, and per point T . r, T^T A and
  // 1 / |T|^2 for the angle steps.
  auto linearise = [&](const Vec5& q, const std::vector<double>& c, const std::vector<double>& s,
                       Mat5& S, Vec5& g, double* Tr, double* ATt, double* iTT) {
    const double ca = std::cos(q(4)), sa = std::sin(q(4));
    double cost = 0;
    // Per point first, then S and g as dot products over the points: accumulating 20 sums
    // point by point keeps them in memory, one store-to-load chain per point.
    for (int i = 0; i < n; ++i) {
      const EllipsePoint e(q, ca, sa, c[i], s[i], x[i], y[i]);
      cost += e.rx * e.rx + e.ry * e.ry;
      const double TT = e.tx * e.tx + e.ty * e.ty;
      const double inv = TT > 0 ? 1.0 / TT : 0.0;
      const Vec5 w = e.normalColumns();
      for (int k = 0; k < 5; ++k) {
        W[k][i] = w(k);
        WI[k][i] = w(k) * inv;
        ATt[5 * i + k] = e.tx * e.ax[k] + e.ty * e.ay[k];
      }
      NR[i] = -e.ty * e.rx + e.tx * e.ry;
      Tr[i] = e.tx * e.rx + e.ty * e.ry;
      iTT[i] = inv;
    }
    // Eigen's dot products keep several partial sums: a plain loop is one chain of n adds.
    using Map = Eigen::Map<const Eigen::VectorXd>;
    const Map nr(NR.data(), n);
    for (int j = 0; j < 5; ++j) {
      const Map wj(WI[j].data(), n);
      g(j) = wj.dot(nr);
      for (int k = j; k < 5; ++k) S(j, k) = S(k, j) = wj.dot(Map(W[k].data(), n));
    }
    return cost;
  };
  Mat5 S, S_new;
  Vec5 g, g_new;
  double current = linearise(p, ct, st, S, g, tr.data(), tA.data(), tt.data());
  double lambda = 1e-3;
  bool converged = false;
  for (int it = 0; it < max_iterations && !converged; ++it) {
    for (int attempt = 0; attempt < 10; ++attempt) {
      Mat5 M = S;
      M.diagonal() *= 1.0 + lambda;
      const Vec5 dp = M.ldlt().solve(-g);
      if (!dp.allFinite()) break;
      const Vec5 q = p + dp;
      for (int i = 0; i < n; ++i) {
        double d = tr[i];
        for (int k = 0; k < 5; ++k) d += tA[5 * i + k] * dp(k);
        ct_new[i] = ct[i];
        st_new[i] = st[i];
        rotate(ct_new[i], st_new[i], d * tt[i]);
      }
      // As in the circle fit: a relative step of 1e-7 is far below the noise; near Gauss-Newton
      // (lambda small) such a step is taken without the pass that would confirm it.
      const bool tiny = dp.norm() <= 1e-7 * (1.0 + p.norm());
      if (tiny && lambda <= 1e-3 && q(2) > 0 && q(3) > 0) {
        p = q;
        ct.swap(ct_new);
        st.swap(st_new);
        converged = true;
        break;
      }
      // The trial point's cost comes with its normal equations, used if the step is taken.
      const double next =
          linearise(q, ct_new, st_new, S_new, g_new, tr_new.data(), tA_new.data(), tt_new.data());
      if (next <= current && q(2) > 0 && q(3) > 0) {
        converged = tiny || current - next <= 1e-12 * current;
        p = q;
        ct.swap(ct_new);
        st.swap(st_new);
        tr.swap(tr_new);
        tA.swap(tA_new);
        tt.swap(tt_new);
        S = S_new;
        g = g_new;
        current = next;
        lambda = std::max(lambda * 0.3, 1e-12);
        break;
      }
      lambda *= 10;
      if (attempt == 9) converged = true;  // no step lowers the cost: at the minimum
    }
  }
  if (!iterationResult(p, converged, "geometric ellipse fit", f)) return f;
  f.cov.setZero();
  if (noise) {
    // Sandwich at the minimum: reading i moves the fit only through its displacement along
    // the normal n_i, so cov = S^-1 (sum var_i v_i v_i^T) S^-1 with v_i = A_i^T n_i and var_i
    // the reading's variance along n_i.
    Mat5 Sv = Mat5::Zero(), B = Mat5::Zero();
    const double ca = std::cos(p(4)), sa = std::sin(p(4));
    for (int i = 0; i < n; ++i) {
      const EllipsePoint e(p, ca, sa, ct[i], st[i], x[i], y[i]);
      const double tn = std::hypot(e.tx, e.ty);
      if (!(tn > 0)) continue;
      const Vec5 v = e.normalColumns() / tn;
      Sv.noalias() += v * v.transpose();
      B.noalias() +=
          noise->varianceAlongCS(r[i], std::cos(phi[i]), std::sin(phi[i]), -e.ty / tn, e.tx / tn) *
          v * v.transpose();
    }
    if (!sandwich(Sv, B, "geometric ellipse fit", f)) return f;
  }
  normaliseWithCovariance(f);
  f.rms = std::sqrt(current / n);
  return f;
}

// What the readings of one pass share: the ellipse p = (xc, yc, a, b, alpha) and the sensor
// in the ellipse's frame.
struct EllipseFrame {
  double ca, sa, ia, ib, ia2, ib2, o1, o2;
  explicit EllipseFrame(const Vec5& p)
      : ca(std::cos(p(4))),
        sa(std::sin(p(4))),
        ia(1.0 / p(2)),
        ib(1.0 / p(3)),
        ia2(ia * ia),
        ib2(ib * ib),
        o1(-(p(0) * ca + p(1) * sa)),
        o2(p(0) * sa - p(1) * ca) {}
};

// Range residual of a reading (range r, bearing cosine c and sine s) at the ellipse p: e = r - t
// with t the range at which the beam meets the ellipse F = (u1 / a)^2 + (u2 / b)^2 - 1 = 0
// (u = the point in the ellipse's frame; nearer or farther crossing as for circles), and
// J = de/dp = F_p / F_t by implicit differentiation. As for circles, a beam meeting the ellipse
// at an incidence whose cosine is below kRangeResidualMinCos, or missing it, counts by its
// Sampson distance F / |grad F| over that cosine. var: e's variance from the reading's noise.
struct EllipseRangeResidual {
  double e, J[5], var = 0.0, sampson = 0.0;
  EllipseRangeResidual(const Vec5& p, const EllipseFrame& q, double px, double py, double r,
                       double c, double s, const NoiseModel* noise, bool want_sampson) {
    constexpr double kCos = kRangeResidualMinCos;
    const double ca = q.ca, sa = q.sa, ia2 = q.ia2, ib2 = q.ib2;
    // The beam o + t d in the ellipse's frame, o the sensor: A t^2 + 2 B t + C = 0.
    const double d1 = c * ca + s * sa, d2 = -c * sa + s * ca;
    const double A = d1 * d1 * ia2 + d2 * d2 * ib2, B = q.o1 * d1 * ia2 + q.o2 * d2 * ib2;
    const double C = q.o1 * q.o1 * ia2 + q.o2 * q.o2 * ib2 - 1.0, disc = B * B - A * C;
    const double iA = 1.0 / A;
    const double side = r > -B * iA ? 1.0 : -1.0;  // beyond the beam's closest approach or not
    const double t = disc > 0 ? (-B + side * std::sqrt(disc)) * iA : 0.0;
    // F's gradient (g1, g2) in the frame and F_p, at the crossing or at the reading.
    auto at = [&](double u1, double u2, double& g1, double& g2, double* Fp) {
      g1 = 2 * u1 * ia2, g2 = 2 * u2 * ib2;
      Fp[0] = -(g1 * ca - g2 * sa);
      Fp[1] = -(g1 * sa + g2 * ca);
      Fp[2] = -g1 * u1 * q.ia;
      Fp[3] = -g2 * u2 * q.ib;
      Fp[4] = g1 * u2 - g2 * u1;
    };
    double g1, g2, Fp[5];
    double Ft = 0, gg = 0;
    bool hit = disc > 0 && t > 0;
    if (hit) {
      at(q.o1 + t * d1, q.o2 + t * d2, g1, g2, Fp);
      Ft = g1 * d1 + g2 * d2;
      gg = g1 * g1 + g2 * g2;
      hit = Ft * Ft >= kCos * kCos * gg;
    }
    if (hit) {
      e = r - t;
      const double iFt = 1.0 / Ft;
      for (int k = 0; k < 5; ++k) J[k] = Fp[k] * iFt;
      if (want_sampson) sampson = e * std::fabs(Ft) / std::sqrt(gg);
      if (noise) {
        // A bearing error turns the beam: dt/dphi = -t (grad F . u') / F_t.
        const double dt = -t * (g1 * (-s * ca + c * sa) + g2 * (s * sa + c * ca)) * iFt;
        var = noise->sigma_range * noise->sigma_range +
              noise->sigma_bearing * noise->sigma_bearing * dt * dt;
      }
    } else {
      const double wx = px - p(0), wy = py - p(1);
      const double u1 = wx * ca + wy * sa, u2 = -wx * sa + wy * ca;
      at(u1, u2, g1, g2, Fp);
      const double gn = std::sqrt(g1 * g1 + g2 * g2), ign = gn > 0 ? 1.0 / gn : 0.0;
      const double F = u1 * u1 * ia2 + u2 * u2 * ib2 - 1.0, k = side * ign / kCos;
      sampson = F * ign;
      e = side * sampson / kCos;
      // d|grad F| / dp = (g1 dg1 + g2 dg2) / |grad F|, g1 = 2 u1 / a^2, g2 = 2 u2 / b^2.
      const double dg1[5] = {-2 * ca * ia2, -2 * sa * ia2, -2 * g1 * q.ia, 0.0, 2 * u2 * ia2};
      const double dg2[5] = {2 * sa * ib2, -2 * ca * ib2, 0.0, -2 * g2 * q.ib, -2 * u1 * ib2};
      for (int m = 0; m < 5; ++m) J[m] = k * (Fp[m] - F * (g1 * dg1[m] + g2 * dg2[m]) * ign * ign);
      if (noise && gn > 0)
        var =
            noise->varianceAlongCS(r, c, s, (g1 * ca - g2 * sa) * ign, (g1 * sa + g2 * ca) * ign) /
            (kCos * kCos);
    }
  }
};

// The range-residual fit; with a noise model (noise not null) also its covariance.
EllipseFit rangeEllipse(const double* x, const double* y, const double* r, int n,
                        const NoiseModel* noise, int max_iterations) {
  EllipseFit f = fitEllipseHalirFlusser(x, y, n);
  if (!f.status.ok()) return f;
  thread_local std::vector<double> bc, bs;
  beamDirections(x, y, r, n, bc, bs);
  auto pass = [&](const Vec5& q, Mat5& A, Vec5& g, const NoiseModel* nm, Mat5* B,
                  double* sampson_ss) {
    const EllipseFrame frame(q);
    double a[15] = {0}, gs[5] = {0}, cost = 0;  // upper triangle of J^T J, J^T e
    A.setZero();
    for (int i = 0; i < n; ++i) {
      const EllipseRangeResidual e(q, frame, x[i], y[i], r[i], bc[i], bs[i], nm,
                                   sampson_ss != nullptr);
      for (int j = 0, m = 0; j < 5; ++j) {
        gs[j] += e.J[j] * e.e;
        for (int k = j; k < 5; ++k) a[m++] += e.J[j] * e.J[k];
      }
      cost += e.e * e.e;
      if (B)
        B->noalias() +=
            e.var * Eigen::Map<const Vec5>(e.J) * Eigen::Map<const Vec5>(e.J).transpose();
      if (sampson_ss) *sampson_ss += e.sampson * e.sampson;
    }
    for (int j = 0, m = 0; j < 5; ++j) {
      g(j) = gs[j];
      for (int k = j; k < 5; ++k, ++m) A(j, k) = A(k, j) = a[m];
    }
    return cost;
  };
  Vec5 p(f.xc, f.yc, f.a, f.b, f.phi);
  Mat5 A, An;
  Vec5 g, gn;
  double current = pass(p, A, g, nullptr, nullptr, nullptr), lambda = 1e-3;
  bool converged = false;
  for (int it = 0; it < max_iterations && !converged; ++it) {
    bool accepted = false;
    while (!accepted) {
      Mat5 M = A;
      M.diagonal() *= 1.0 + lambda;
      const Vec5 dp = M.ldlt().solve(-g);
      const Vec5 q = p + dp;
      const bool tiny = dp.allFinite() && dp.norm() <= 1e-7 * (1.0 + p.norm());
      if (tiny && lambda <= 1e-3 && q(2) > 0 && q(3) > 0) {
        p = q;  // taken without the pass that would confirm it, as in the circle fit
        converged = true;
        break;
      }
      const double next =
          dp.allFinite() && q(2) > 0 && q(3) > 0 ? pass(q, An, gn, nullptr, nullptr, nullptr) : NAN;
      if (std::isfinite(next) && next <= current) {
        converged = tiny || current - next <= 1e-12 * current;
        p = q, A = An, g = gn, current = next;
        lambda = std::max(lambda * 0.3, 1e-12);
        accepted = true;
      } else {
        lambda *= 10;
        if (lambda > 1e12) {
          converged = true;  // no step lowers the cost: at the minimum
          break;
        }
      }
    }
  }
  if (!iterationResult(p, converged, "range ellipse fit", f)) return f;
  // The RMS Sampson distance, and the sandwich covariance of the unweighted fit at the minimum.
  Mat5 B = Mat5::Zero();
  double ss = 0;
  pass(p, A, g, noise, noise ? &B : nullptr, &ss);
  f.rms = std::sqrt(ss / n);
  f.cov.setZero();
  if (noise && !sandwich(A, B, "range ellipse fit", f)) return f;
  normaliseWithCovariance(f);
  return f;
}

}  // namespace

// The bearings' cosines and sines come from (x, y) / r, without trigonometry: phi is not read.
EllipseFit fitEllipseRange(const double* x, const double* y, const double* r, const double*, int n,
                           const NoiseModel& noise, int max_iterations) {
  return rangeEllipse(x, y, r, n, &noise, max_iterations);
}

EllipseFit fitEllipseRange(const double* x, const double* y, const double* r, const double*, int n,
                           int max_iterations) {
  return rangeEllipse(x, y, r, n, nullptr, max_iterations);
}

EllipseFit fitEllipseGanderGeometric(const double* x, const double* y, int n, int max_iterations) {
  return geometricEllipse(x, y, n, max_iterations, nullptr, nullptr, nullptr);
}

EllipseFit fitEllipseGanderGeometric(const double* x, const double* y, const double* r,
                                     const double* phi, int n, const NoiseModel& noise) {
  return geometricEllipse(x, y, n, 50, r, phi, &noise);
}

EllipseFit fitEllipseHalirFlusser(const double* x, const double* y, const double* r,
                                  const double* phi, int n, const NoiseModel& noise) {
  EllipseFit f = fitEllipseHalirFlusser(x, y, n);
  if (!f.status.ok()) return f;
  // The direct fit is biased on arcs short of half the ellipse, so the covariance of its noise
  // alone is not honest. Its mean squared error given the readings is: the range-residual fit g
  // is first-order unbiased with covariance C_g, so f - truth = (f - g) + (g - truth) has second
  // moment C_g + d d^T + cross terms with d = f - g; the cross terms vanish because g is the
  // maximum-likelihood fit (efficient: its error is uncorrelated with its difference from any
  // other unbiased fit). Measured against the orthogonal-distance fit, which is not efficient
  // under range noise, the same sum was conservative (NEES/dof 0.79 on the whole ellipse).
  const EllipseFit g = fitEllipseRange(x, y, r, phi, n, noise);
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

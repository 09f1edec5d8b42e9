// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/fitting/circle_fit.h"

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "scanfeat/math.h"

namespace scanfeat {

bool circleThroughThreePoints(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                              const Eigen::Vector2d& p3, double& xc, double& yc, double& rho) {
  // Eq. 11-12 (solved for yc first, then xc), written to avoid dividing by a = 0.
  const double a = 2 * (p2.x() - p1.x()), b = 2 * (p2.y() - p1.y());
  const double c = p1.squaredNorm() - p2.squaredNorm();
  const double d = 2 * (p3.x() - p1.x()), e = 2 * (p3.y() - p1.y());
  const double f = p1.squaredNorm() - p3.squaredNorm();
  // The two perpendicular bisectors: a xc + b yc + c = 0, d xc + e yc + f = 0.
  const double det = a * e - b * d;
  const double scale = (std::fabs(a) + std::fabs(b)) * (std::fabs(d) + std::fabs(e));
  if (!(std::fabs(det) > 1e-12 * scale) || !(scale > 0)) return false;
  xc = (b * f - c * e) / det;
  yc = (c * d - a * f) / det;
  rho = std::hypot(p1.x() - xc, p1.y() - yc);
  return std::isfinite(xc) && std::isfinite(yc) && std::isfinite(rho);
}

bool circleFromMoments(double n, double sx, double sy, double sxx, double sxy, double syy,
                       double sz, double szx, double szy, double szz, double& xc, double& yc,
                       double& rho, double& rss_geometric) {
  if (n < 3) return false;
  Eigen::Matrix3d A;
  A << sxx, sxy, sx, sxy, syy, sy, sx, sy, n;
  const Eigen::Vector3d b(szx, szy, sz);
  Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success ||
      !(ldlt.vectorD().cwiseAbs().minCoeff() > 1e-12 * A.diagonal().maxCoeff()))
    return false;
  const Eigen::Vector3d u = ldlt.solve(-b);  // (D, E, F)
  xc = -u[0] / 2;
  yc = -u[1] / 2;
  const double r2 = xc * xc + yc * yc - u[2];
  if (!(r2 > 0) || !std::isfinite(r2)) return false;
  rho = std::sqrt(r2);
  const double rss_alg = std::max(0.0, szz + u.dot(b));  // minimum of the quadratic form
  rss_geometric = rss_alg / (4 * r2);
  return true;
}

bool circleFromScan(const Scan& s, int first, int last, double& xc, double& yc, double& rho,
                    double& rss_geometric) {
  const int a = first, b = last + 1;
  return circleFromMoments(b - a, s.sx[b] - s.sx[a], s.sy[b] - s.sy[a], s.sxx[b] - s.sxx[a],
                           s.sxy[b] - s.sxy[a], s.syy[b] - s.syy[a],
                           (s.sxx[b] - s.sxx[a]) + (s.syy[b] - s.syy[a]), s.szx[b] - s.szx[a],
                           s.szy[b] - s.szy[a], s.szz[b] - s.szz[a], xc, yc, rho, rss_geometric);
}

namespace {

struct Residuals {
  // Residual of point i and its derivatives with respect to (xc, yc, rho) and to the point.
  static void eval(CircleFitOptions::Residual kind, double px, double py, const Eigen::Vector3d& u,
                   double& e, Eigen::Vector3d& J, Eigen::Vector2d& g) {
    const double dx = px - u[0], dy = py - u[1];
    const double dist = std::sqrt(dx * dx + dy * dy);
    if (kind == CircleFitOptions::Residual::geometric) {
      e = dist - u[2];
      const double inv = dist > 0 ? 1.0 / dist : 0.0;
      J << -dx * inv, -dy * inv, -1.0;
      g << dx * inv, dy * inv;
    } else {
      e = dist * dist - u[2] * u[2];
      J << -2 * dx, -2 * dy, -2 * u[2];
      g << 2 * dx, 2 * dy;
    }
  }
};

// Range residual of a reading (range r, bearing cosine c and sine s) at u = (xc, yc, rho):
// e = r - rm with rm the range at which the beam meets the circle (the nearer crossing, or
// the farther one for a reading beyond the beam's closest approach to the centre, which a
// sensor sees only of a circle it stands inside or in simulations of whole circles), and
// de/du. A beam meeting the circle at an incidence whose cosine is below kRangeResidualMinCos,
// or missing it, counts by its geometric distance over that cosine: the value and derivative
// the range residual has there to first order, bounded.
struct RangeResidual {
  double e, jx, jy, jr;
  // k = |c|^2 - rho^2, shared by the readings of one pass.
  RangeResidual(double px, double py, double r, double c, double s, const Eigen::Vector3d& u,
                double k) {
    constexpr double kCos = kRangeResidualMinCos;
    const double cu = u[0] * c + u[1] * s, disc = cu * cu - k, lim = kCos * u[2];
    const double sq = disc > 0 ? std::sqrt(disc) : 0.0;
    const double side = r > cu ? 1.0 : -1.0;  // farther or nearer crossing
    const double rm = cu + side * sq;
    if (disc >= lim * lim && rm > 0) {
      // On the circle F = |q - c| - rho = 0 at q = rm (c, s): d rm = (n . dc + d rho) / (n . u)
      // with n = (q - c) / rho and n . u = side sq / rho; e = r - rm.
      const double v = -side / sq;
      e = r - rm;
      jx = v * (rm * c - u[0]), jy = v * (rm * s - u[1]), jr = v * u[2];
    } else {
      const double dx = px - u[0], dy = py - u[1];
      const double d = std::sqrt(dx * dx + dy * dy), inv = d > 0 ? 1.0 / d : 0.0;
      const double w = -side / kCos;
      e = -w * (d - u[2]);
      jx = w * dx * inv, jy = w * dy * inv, jr = w;
    }
  }
  // Variance of e from the reading's noise: its displacement along the circle's normal n over
  // n . u (hit) or over kCos (miss); (jx, jy) = jr n in both cases.
  double variance(const NoiseModel& noise, double r, double c, double s) const {
    return noise.varianceAlongCS(r, c, s, jx, jy);
  }
};

// Solves the symmetric 3 x 3 system A h = -b by cofactors (Eigen's LDLT costs more than a
// pass over 50 readings); h is not finite when A is singular, which rejects the step.
Eigen::Vector3d solveSymmetric3(const Eigen::Matrix3d& A, const Eigen::Vector3d& b) {
  const double c00 = A(1, 1) * A(2, 2) - A(1, 2) * A(1, 2),
               c01 = A(0, 2) * A(1, 2) - A(0, 1) * A(2, 2);
  const double c02 = A(0, 1) * A(1, 2) - A(0, 2) * A(1, 1),
               c11 = A(0, 0) * A(2, 2) - A(0, 2) * A(0, 2);
  const double c12 = A(0, 1) * A(0, 2) - A(0, 0) * A(1, 2),
               c22 = A(0, 0) * A(1, 1) - A(0, 1) * A(0, 1);
  const double det = A(0, 0) * c00 + A(0, 1) * c01 + A(0, 2) * c02;
  const double k = -1.0 / det;
  return {k * (c00 * b[0] + c01 * b[1] + c02 * b[2]), k * (c01 * b[0] + c11 * b[1] + c12 * b[2]),
          k * (c02 * b[0] + c12 * b[1] + c22 * b[2])};
}

Eigen::Matrix3d threePointCovariance(const Eigen::Vector2d* p, const double* r, const double* phi,
                                     const NoiseModel& noise) {
  // Paper appendix: propagate the three points' covariances through eq. 11 (central differences).
  Eigen::Matrix<double, 3, 6> J;
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Eigen::Vector2d q[3] = {p[0], p[1], p[2]};
    Eigen::Vector3d plus, minus;
    q[k / 2][k % 2] += h;
    circleThroughThreePoints(q[0], q[1], q[2], plus[0], plus[1], plus[2]);
    q[k / 2][k % 2] -= 2 * h;
    circleThroughThreePoints(q[0], q[1], q[2], minus[0], minus[1], minus[2]);
    J.col(k) = (plus - minus) / (2 * h);
  }
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Zero();
  for (int k = 0; k < 3; ++k) C.block<2, 2>(2 * k, 2 * k) = noise.pointCovariance(r[k], phi[k]);
  return J * C * J.transpose();
}

// The starting circle: through the first, middle and last points, or the algebraic fit (also
// when the three points are collinear). False when the points are all collinear.
bool initialCircle(const double* x, const double* y, int n, const Eigen::Vector2d* p3,
                   const CircleFitOptions& options, Eigen::Vector3d& u) {
  if (options.initial == CircleFitOptions::Initial::algebraic ||
      !circleThroughThreePoints(p3[0], p3[1], p3[2], u[0], u[1], u[2])) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, sz = 0, szx = 0, szy = 0, szz = 0, rss;
    for (int i = 0; i < n; ++i) {
      const double z = x[i] * x[i] + y[i] * y[i];
      sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i], syy += y[i] * y[i];
      sz += z, szx += z * x[i], szy += z * y[i], szz += z * z;
    }
    if (!circleFromMoments(n, sx, sy, sxx, sxy, syy, sz, szx, szy, szz, u[0], u[1], u[2], rss)) {
      return false;
    }
  }
  return true;
}

// The normal equations J^T J, J^T e of the chosen residual at a circle, and its cost.
struct CircleNormals {
  const double *x, *y, *r;
  int n;
  CircleFitOptions::Residual kind;
  const std::vector<double>&bc, &bs;  // the beams' directions (range residual)

  double operator()(const Eigen::Vector3d& at, Eigen::Matrix3d& A, Eigen::Vector3d& b) const {
    Eigen::Vector3d Ji;
    Eigen::Vector2d gi;
    A.setZero();
    b.setZero();
    double c = 0;
    if (kind == CircleFitOptions::Residual::geometric) {
      // The common case in scalar form (the fit runs for every curve candidate): J = (-dx/d,
      // -dy/d, -1), e = d - rho; only the six distinct entries of J J^T are summed.
      double axx = 0, axy = 0, ayy = 0, ax = 0, ay = 0, bx = 0, by = 0, be = 0;
      for (int i = 0; i < n; ++i) {
        const double dx = x[i] - at[0], dy = y[i] - at[1];
        const double d = std::sqrt(dx * dx + dy * dy), inv = d > 0 ? 1.0 / d : 0.0;
        const double jx = -dx * inv, jy = -dy * inv, e = d - at[2];
        axx += jx * jx, axy += jx * jy, ayy += jy * jy, ax += jx, ay += jy;
        bx += jx * e, by += jy * e, be += e;
        c += e * e;
      }
      A << axx, axy, -ax, axy, ayy, -ay, -ax, -ay, static_cast<double>(n);
      b << bx, by, -be;
      return c;
    }
    if (kind == CircleFitOptions::Residual::range) {
      const double k = at[0] * at[0] + at[1] * at[1] - at[2] * at[2];
      double axx = 0, axy = 0, axr = 0, ayy = 0, ayr = 0, arr = 0, bx = 0, by = 0, br = 0;
      for (int i = 0; i < n; ++i) {
        const RangeResidual q(x[i], y[i], r[i], bc[i], bs[i], at, k);
        axx += q.jx * q.jx, axy += q.jx * q.jy, axr += q.jx * q.jr;
        ayy += q.jy * q.jy, ayr += q.jy * q.jr, arr += q.jr * q.jr;
        bx += q.jx * q.e, by += q.jy * q.e, br += q.jr * q.e;
        c += q.e * q.e;
      }
      A << axx, axy, axr, axy, ayy, ayr, axr, ayr, arr;
      b << bx, by, br;
      return c;
    }
    for (int i = 0; i < n; ++i) {
      double e;
      Residuals::eval(kind, x[i], y[i], at, e, Ji, gi);
      A.noalias() += Ji * Ji.transpose();
      b.noalias() += Ji * e;
      c += e * e;
    }
    return c;
  }
};

// Levenberg-Marquardt with Marquardt's diagonal scaling from u. Each trial point costs one pass,
// which also gives the normal equations for the next step when the trial is accepted; A and b
// end as the last accepted ones. Returns whether the iteration converged.
bool iterateLM(const CircleNormals& normal, const CircleFitOptions& options, Eigen::Vector3d& u,
               Eigen::Matrix3d& A, Eigen::Vector3d& b, int& iterations) {
  Eigen::Matrix3d An;
  Eigen::Vector3d bn;
  double lambda = 1e-3;
  double c = normal(u, A, b);
  bool converged = false;
  int it = 0;
  for (; it < options.max_iterations && !converged; ++it) {
    bool accepted = false;
    while (!accepted) {
      Eigen::Matrix3d Ad = A;
      Ad.diagonal() *= (1.0 + lambda);
      const Eigen::Vector3d h = solveSymmetric3(Ad, b);
      const Eigen::Vector3d un = u + h;
      if (lambda <= 1e-3 && h.norm() <= options.tolerance * (1.0 + u.norm())) {
        // A step this small (near Gauss-Newton, lambda small) changes the fit by less than the
        // tolerance: take it without the pass that would confirm it (A and b stay those of the
        // point before it).
        u = un;
        converged = true;
        break;
      }
      const double cn = normal(un, An, bn);
      if (std::isfinite(cn) && cn <= c) {
        converged = h.norm() <= options.tolerance * (1.0 + u.norm()) || (c - cn) <= 1e-14 * c;
        u = un;
        c = cn;
        A = An;
        b = bn;
        lambda = std::max(lambda * 0.1, 1e-12);
        accepted = true;
      } else {
        lambda *= 10.0;
        if (lambda > 1e12) {
          converged = true;  // no descent direction left: at a minimum to machine precision
          break;
        }
      }
    }
  }
  iterations = it;
  return converged;
}

// The sandwich covariance's middle term B = sum_i var_i J_i J_i^T and the geometric residual sum
// of squares at u; for the algebraic residuals also A = J^T J at u.
// du = -(J^T J)^-1 J^T de, de_i = g_i^T dp_i, so C = A^-1 B A^-1.
void sandwichTerms(CircleFitOptions::Residual kind, const double* x, const double* y,
                   const double* r, int n, const NoiseModel& noise, const std::vector<double>& bc,
                   const std::vector<double>& bs, const Eigen::Vector3d& u, Eigen::Matrix3d& A,
                   Eigen::Matrix3d& B, double& rss) {
  Eigen::Vector3d Ji;
  Eigen::Vector2d gi;
  B.setZero();
  rss = 0;
  if (kind == CircleFitOptions::Residual::geometric) {
    // A = J^T J is the last accepted normal matrix (at u, or one negligible step before it);
    // B in scalar form. The residual's gradient with respect to the point is g = (dx, dy) / d,
    // and var_i = g^T Sigma_i g with Sigma_i = vr (c, s)(c, s)^T + r^2 vp (-s, c)(-s, c)^T.
    const double vr = noise.sigma_range * noise.sigma_range,
                 vb = noise.sigma_bearing * noise.sigma_bearing;
    double bxx = 0, bxy = 0, byy = 0, bx = 0, by = 0, b1 = 0;
    for (int i = 0; i < n; ++i) {
      const double dx = x[i] - u[0], dy = y[i] - u[1];
      const double d = std::sqrt(dx * dx + dy * dy), inv = d > 0 ? 1.0 / d : 0.0;
      const double gx = dx * inv, gy = dy * inv, c = x[i] / r[i], sn = y[i] / r[i];
      const double radial = gx * c + gy * sn, tangential = -gx * sn + gy * c;
      const double var = vr * radial * radial + r[i] * r[i] * vb * tangential * tangential;
      // J = (-gx, -gy, -1)
      bxx += var * gx * gx, bxy += var * gx * gy, byy += var * gy * gy, bx += var * gx,
          by += var * gy, b1 += var;
      const double e = d - u[2];
      rss += e * e;
    }
    B << bxx, bxy, bx, bxy, byy, by, bx, by, b1;
  } else if (kind == CircleFitOptions::Residual::range) {
    // A = J^T J is the last accepted normal matrix (as above); B = sum var_i J_i J_i^T.
    const double k = u[0] * u[0] + u[1] * u[1] - u[2] * u[2];
    for (int i = 0; i < n; ++i) {
      const double c = bc[i], sn = bs[i];
      const RangeResidual q(x[i], y[i], r[i], c, sn, u, k);
      const Eigen::Vector3d J(q.jx, q.jy, q.jr);
      B.noalias() += q.variance(noise, r[i], c, sn) * J * J.transpose();
      const double dx = x[i] - u[0], dy = y[i] - u[1];
      const double e = std::sqrt(dx * dx + dy * dy) - u[2];
      rss += e * e;
    }
  } else {
    A.setZero();
    for (int i = 0; i < n; ++i) {
      double e;
      Residuals::eval(kind, x[i], y[i], u, e, Ji, gi);
      const double var = gi.dot(noise.pointCovarianceCS(r[i], x[i] / r[i], y[i] / r[i]) * gi);
      A.noalias() += Ji * Ji.transpose();
      B.noalias() += var * Ji * Ji.transpose();
      const double gx = x[i] - u[0], gy = y[i] - u[1];
      const double geo = std::sqrt(gx * gx + gy * gy) - u[2];
      rss += geo * geo;
    }
  }
}

// A 3 x 3 normal matrix is singular when its determinant vanishes against its scale (collinear
// points, or all points on the centre).
bool isSingular(const Eigen::Matrix3d& A) {
  const double det = A.determinant(), scale = A.cwiseAbs().maxCoeff();
  return !(std::fabs(det) > 1e-12 * scale * scale * scale);
}

// The first-order (sandwich) covariance A^-1 B A^-1 of the fit at the circle u; false where
// the normal matrix A is singular there.
bool sandwichCovarianceAt(const CircleNormals& normal, const NoiseModel& noise,
                          const Eigen::Vector3d& u, Eigen::Matrix3d& C) {
  Eigen::Matrix3d A, B;
  if (normal.kind == CircleFitOptions::Residual::range) {
    // The default residual in one pass over the readings, where CircleNormals and sandwichTerms
    // take one each: this runs seven times per reported circle.
    const double k = u[0] * u[0] + u[1] * u[1] - u[2] * u[2];
    double a[6] = {0, 0, 0, 0, 0, 0}, w[6] = {0, 0, 0, 0, 0, 0};
    for (int i = 0; i < normal.n; ++i) {
      const double c = normal.bc[i], sn = normal.bs[i];
      const RangeResidual q(normal.x[i], normal.y[i], normal.r[i], c, sn, u, k);
      const double v = q.variance(noise, normal.r[i], c, sn);
      const double j[6] = {q.jx * q.jx, q.jx * q.jy, q.jx * q.jr,
                           q.jy * q.jy, q.jy * q.jr, q.jr * q.jr};
      for (int m = 0; m < 6; ++m) a[m] += j[m], w[m] += v * j[m];
    }
    A << a[0], a[1], a[2], a[1], a[3], a[4], a[2], a[4], a[5];
    B << w[0], w[1], w[2], w[1], w[3], w[4], w[2], w[4], w[5];
  } else {
    Eigen::Vector3d b;
    double rss;
    normal(u, A, b);
    sandwichTerms(normal.kind, normal.x, normal.y, normal.r, normal.n, noise, normal.bc, normal.bs,
                  u, A, B, rss);
  }
  if (isSingular(A)) return false;
  const Eigen::Matrix3d Ai = A.inverse();
  C = Ai * B * Ai;
  return C.allFinite();
}

}  // namespace

double circleRangeResidual(double x, double y, double r, const Eigen::Vector3d& circle,
                           Eigen::Vector3d& gradient) {
  const double k = circle[0] * circle[0] + circle[1] * circle[1] - circle[2] * circle[2];
  const RangeResidual q(x, y, r, x / r, y / r, circle, k);
  gradient = Eigen::Vector3d(q.jx, q.jy, q.jr);
  return q.e;
}

CircleFit fitCircleLM(const double* x, const double* y, const double* r, const double* phi, int n,
                      const NoiseModel& noise, const CircleFitOptions& options) {
  return fitCircleLMFrom(x, y, r, phi, n, noise, options, nullptr);
}

CircleFit fitCircleLMFrom(const double* x, const double* y, const double* r, const double* phi,
                          int n, const NoiseModel& noise, const CircleFitOptions& options,
                          const Eigen::Vector3d* start) {
  CircleFit f;
  f.n = n;
  if (n < 3) {
    f.status = Status::error(StatusCode::too_few_points, "a circle needs at least 3 points");
    return f;
  }
  const int mid = n / 2;
  const Eigen::Vector2d p3[3] = {{x[0], y[0]}, {x[mid], y[mid]}, {x[n - 1], y[n - 1]}};
  Eigen::Vector3d u;
  if (start) {
    u = *start;
  } else if (!initialCircle(x, y, n, p3, options, u)) {
    f.status = Status::error(StatusCode::degenerate, "the points are collinear");
    return f;
  }
  const auto kind = options.residual;
  // The range residual's beam directions, once.
  thread_local std::vector<double> bc, bs;
  if (kind == CircleFitOptions::Residual::range) beamDirections(x, y, r, n, bc, bs);
  const CircleNormals normal{x, y, r, n, kind, bc, bs};
  Eigen::Matrix3d A;
  Eigen::Vector3d b;
  int it = 0;
  const bool converged = iterateLM(normal, options, u, A, b, it);
  f.iterations = it;
  if (!u.allFinite() || !(u[2] > 0.0)) {
    f.status = Status::error(StatusCode::not_converged, "circle fit diverged");
    return f;
  }
  f.xc = u[0];
  f.yc = u[1];
  f.rho = u[2];
  // RMS geometric residual and the first-order (sandwich) covariance of the unweighted fit.
  Eigen::Matrix3d B;
  double rss = 0;
  sandwichTerms(kind, x, y, r, n, noise, bc, bs, u, A, B, rss);
  f.rms = std::sqrt(rss / n);
  // A 3 x 3 inverse in closed form (cofactors).
  if (isSingular(A)) {
    f.status =
        Status::error(StatusCode::degenerate, "circle parameters are not determined by the points");
    return f;
  }
  if (options.covariance == CircleFitOptions::Covariance::three_point) {
    const double r3[3] = {r[0], r[mid], r[n - 1]}, ph3[3] = {phi[0], phi[mid], phi[n - 1]};
    f.cov = threePointCovariance(p3, r3, ph3, noise);
  } else {
    const Eigen::Matrix3d Ai = A.inverse();
    f.cov = Ai * B * Ai;
  }
  f.jtj = A;
  if (!converged) f.status = Status::error(StatusCode::not_converged, "iteration limit reached");
  return f;
}

Eigen::Matrix3d circleCovarianceOverItsUncertainty(const double* x, const double* y,
                                                   const double* r, int n, const NoiseModel& noise,
                                                   const CircleFitOptions& options,
                                                   const Eigen::Vector3d& circle,
                                                   const Eigen::Matrix3d& cov) {
  if (!(std::sqrt(cov(2, 2)) >= kSecondOrderMinRelativeSigma * circle[2])) return cov;
  const Eigen::LLT<Eigen::Matrix3d> llt(cov);
  if (n < 3 || llt.info() != Eigen::Success) return cov;
  thread_local std::vector<double> bc, bs;
  if (options.residual == CircleFitOptions::Residual::range) beamDirections(x, y, r, n, bc, bs);
  const CircleNormals normal{x, y, r, n, options.residual, bc, bs};
  Eigen::Matrix3d at;
  if (!sandwichCovarianceAt(normal, noise, circle, at)) return cov;
  // The unscented transform's sigma points of a 3-vector (kappa = 0): circle +- sqrt(3) L e_j,
  // equally weighted, with L L^T = cov.
  const Eigen::Matrix3d L = std::sqrt(3.0) * llt.matrixL().toDenseMatrix();
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
  for (int j = 0; j < 6; ++j) {
    const Eigen::Vector3d u = circle + (j % 2 ? -1.0 : 1.0) * L.col(j / 2);
    Eigen::Matrix3d C;
    // A sigma point past a zero radius (an arc so shallow that its circle is hardly fixed) or
    // where the readings fix no circle: the covariance is left as it is.
    if (!(u[2] > 0) || !sandwichCovarianceAt(normal, noise, u, C)) return cov;
    mean += C / 6.0;
  }
  const Eigen::Matrix3d out = cov + (mean - at);
  if (Eigen::LLT<Eigen::Matrix3d>(out).info() != Eigen::Success) return cov;
  return out;
}

CircleFit fitCircleLM(const Scan& scan, int first, int last, const NoiseModel& noise,
                      const CircleFitOptions& options) {
  return fitCircleLM(scan.x.data() + first, scan.y.data() + first, scan.r.data() + first,
                     scan.phi.data() + first, last - first + 1, noise, options);
}

}  // namespace scanfeat

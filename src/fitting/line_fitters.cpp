// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/fitting/line_fitters.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "scanfeat/math.h"

namespace scanfeat {

namespace {

// Normal form of a x + b y + c = 0 (d >= 0), with end-points and RMS orthogonal residual.
LineFit fromGeneral(double a, double b, double c, const double* x, const double* y, int n) {
  LineFit f;
  f.n = n;
  const double norm = std::hypot(a, b);
  if (!(norm > 0) || !std::isfinite(norm) || !std::isfinite(c)) {
    f.status = Status::error(StatusCode::degenerate, "the points do not determine the line");
    return f;
  }
  double theta = std::atan2(b, a), d = -c / norm;
  toNormalForm(theta, d);
  f.theta = theta;
  f.d = d;
  const double ct = std::cos(theta), st = std::sin(theta);
  double rss = 0;
  for (int i = 0; i < n; ++i) {
    const double e = x[i] * ct + y[i] * st - d;
    rss += e * e;
  }
  f.rms = std::sqrt(rss / n);
  f.p0 = projectOntoLine(theta, d, x[0], y[0]);
  f.p1 = projectOntoLine(theta, d, x[n - 1], y[n - 1]);
  return f;
}

LineFit tooFew(int n) {
  LineFit f;
  f.n = n;
  f.status = Status::error(StatusCode::too_few_points, "a line needs at least 2 points");
  return f;
}

struct Sums {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  Sums(const double* x, const double* y, int m) : n(m) {
    for (int i = 0; i < m; ++i) {
      sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i], syy += y[i] * y[i];
    }
  }
  // Does the cloud spread more along y than along x (regress x on y)?
  bool steep() const { return syy - sy * sy / n > sxx - sx * sx / n; }
};

}  // namespace

LineFit fitLineLRM(const double* x, const double* y, int n) {
  if (n < 2) return tooFew(n);
  const Sums s(x, y, n);
  if (!s.steep()) {  // y = m x + q: T1 = n Sxy - Sx Sy, T2 = n Sxx - Sx^2, m = T1 / T2
    const double T1 = s.n * s.sxy - s.sx * s.sy, T2 = s.n * s.sxx - s.sx * s.sx;
    if (!(std::fabs(T2) > 0)) return fromGeneral(0, 0, 0, x, y, n);
    const double m = T1 / T2, q = (s.sy - m * s.sx) / s.n;
    return fromGeneral(m, -1, q, x, y, n);  // m x - y + q = 0
  }
  const double T1 = s.n * s.sxy - s.sx * s.sy, T2 = s.n * s.syy - s.sy * s.sy;
  const double m = T1 / T2, q = (s.sx - m * s.sy) / s.n;  // x = m y + q
  return fromGeneral(-1, m, q, x, y, n);
}

LineFit fitLineSiadat(const double* x, const double* y, int n) {
  if (n < 2) return tooFew(n);
  const Sums s(x, y, n);
  const double a = s.sx * s.syy - s.sy * s.sxy, b = s.sy * s.sxx - s.sx * s.sxy,
               c = s.sxy * s.sxy - s.sxx * s.syy;
  // a and b scale like n^2 L^3 for points at distance L: compare with that.
  const double q = s.sxx + s.syy,
               scale = (std::fabs(s.sx) + std::fabs(s.sy) + std::sqrt(s.n * q)) * q;
  if (!(std::hypot(a, b) > 1e-9 * scale))
    return fromGeneral(0, 0, 0, x, y, n);  // a line through the origin: eq. 21 is 0 = 0
  return fromGeneral(a, b, c, x, y, n);
}

LineFit fitLineSVD(const double* x, const double* y, int n) {
  if (n < 2) return tooFew(n);
  // Right singular vectors of B = eigenvectors of B^T B (3 x 3), smallest first.
  const Sums s(x, y, n);
  Eigen::Matrix3d BtB;
  BtB << s.sxx, s.sxy, s.sx, s.sxy, s.syy, s.sy, s.sx, s.sy, s.n;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(BtB);
  if (es.info() != Eigen::Success) return fromGeneral(0, 0, 0, x, y, n);
  const Eigen::Vector3d u = es.eigenvectors().col(0);
  return fromGeneral(u[0], u[1], u[2], x, y, n);
}

LineFit fitLineQR(const double* x, const double* y, int n) {
  if (n < 2) return tooFew(n);
  const bool steep = Sums(x, y, n).steep();
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd rhs(n);
  for (int i = 0; i < n; ++i) {
    A(i, 0) = steep ? y[i] : x[i];
    A(i, 1) = 1.0;
    rhs[i] = steep ? x[i] : y[i];
  }
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  const Eigen::Vector2d mq = qr.solve(rhs);
  if (!mq.allFinite()) return fromGeneral(0, 0, 0, x, y, n);
  return steep ? fromGeneral(-1, mq[0], mq[1], x, y, n) : fromGeneral(mq[0], -1, mq[1], x, y, n);
}

namespace {

void iepf(const double* x, const double* y, int a, int b, double split,
          std::vector<std::pair<int, int>>& out) {
  // Distance of each point to the chord (eq. 23 with the chord as the line).
  const double dx = x[b] - x[a], dy = y[b] - y[a], len = std::hypot(dx, dy);
  int far = -1;
  double dmax = 0;
  for (int k = a + 1; k < b; ++k) {
    const double dist = len > 0 ? std::fabs((x[k] - x[a]) * dy - (y[k] - y[a]) * dx) / len
                                : std::hypot(x[k] - x[a], y[k] - y[a]);
    if (dist > dmax) {
      dmax = dist;
      far = k;
    }
  }
  if (far < 0 || dmax <= split) {
    out.emplace_back(a, b);
    return;
  }
  iepf(x, y, a, far, split, out);
  iepf(x, y, far, b, split, out);
}

}  // namespace

void splitAndMerge(const double* x, const double* y, const double* r, const double* phi, int n,
                   const NoiseModel& noise, const SplitMergeParams& p,
                   std::vector<std::pair<int, int>>& segments, std::vector<LineFit>& lines) {
  segments.clear();
  lines.clear();
  if (n < 2) return;
  std::vector<std::pair<int, int>> raw;
  iepf(x, y, 0, n - 1, p.split_distance, raw);
  // The split point is shared by both halves; give it to the left one.
  for (std::size_t k = 1; k < raw.size(); ++k) raw[k].first = raw[k - 1].second + 1;
  auto fit = [&](int a, int b) {
    return fitLineTLS(x + a, y + a, r + a, phi + a, b - a + 1, noise);
  };
  for (const auto& [a, b] : raw) {
    if (b - a + 1 < 2) continue;
    LineFit f = fit(a, b);
    if (!f.status.ok()) continue;
    segments.emplace_back(a, b);
    lines.push_back(f);
  }
  // Merge: join the most compatible adjacent pair (Mahalanobis distance of the parameter
  // difference under C1 + C2) while one passes the test, refitting the union each time. An
  // agglomerative order, so that one poor fragment does not keep its neighbours apart.
  // Pieces that IEPF cut at noise peaks have lines too poor for the parameter test; such a
  // pair also merges if the union is one line under the noise model (chi-square test of its
  // residuals along the normal at 1e-3), the same test the landmark pipeline grows pieces by.
  auto unionIsLine = [&](int a, int b, const LineFit& u) {
    if (!u.status.ok()) return false;
    const double c = std::cos(u.theta), sn = std::sin(u.theta);
    double chi2 = 0;
    for (int i = a; i <= b; ++i) {
      const double e = x[i] * c + y[i] * sn - u.d;
      chi2 += e * e / std::max(noise.varianceAlongCS(r[i], x[i] / r[i], y[i] / r[i], c, sn), 1e-12);
    }
    return chi2 <= chiSquareQuantile(b - a - 1, 1e-3);
  };
  while (p.merge && segments.size() > 1) {
    std::size_t best = 0;
    double best_chi2 = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < segments.size(); ++k) {
      const int l = segments[k - 1].second, f = segments[k].first;
      if (std::hypot(x[f] - x[l], y[f] - y[l]) >= p.max_gap) continue;
      const Eigen::Vector2d e(wrapAngle(lines[k].theta - lines[k - 1].theta),
                              lines[k].d - lines[k - 1].d);
      const Eigen::Matrix2d C = lines[k].cov + lines[k - 1].cov;
      double chi2 =
          C.determinant() > 0 ? e.dot(C.inverse() * e) : std::numeric_limits<double>::infinity();
      if (!(chi2 < p.merge_chi2)) {
        const LineFit u = fit(segments[k - 1].first, segments[k].second);
        if (!unionIsLine(segments[k - 1].first, segments[k].second, u)) continue;
        chi2 = p.merge_chi2;  // after every pair that passes the parameter test
      }
      if (chi2 < best_chi2) {
        best_chi2 = chi2;
        best = k;
      }
    }
    if (best == 0) break;
    const LineFit u = fit(segments[best - 1].first, segments[best].second);
    if (!u.status.ok()) break;
    segments[best - 1].second = segments[best].second;
    lines[best - 1] = u;
    segments.erase(segments.begin() + static_cast<long>(best));
    lines.erase(lines.begin() + static_cast<long>(best));
  }
  // Drop short segments last, so that they could still be merged.
  std::size_t w = 0;
  for (std::size_t k = 0; k < segments.size(); ++k)
    if (segments[k].second - segments[k].first + 1 >= p.min_points) {
      segments[w] = segments[k];
      lines[w++] = lines[k];
    }
  segments.resize(w);
  lines.resize(w);
}

}  // namespace scanfeat

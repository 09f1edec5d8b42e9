// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "scanfeat/fitting/circle_fit.h"
#include "scanfeat/math.h"

using namespace scanfeat;

namespace {
struct Readings {
  std::vector<double> x, y, r, phi;
};
// Laser readings of the near side of a circle seen from the origin, over `seen` of the angle
// it subtends (1: up to the rims, where the beams graze it), the first beam `phase` of a step
// inside it.
Readings arc(double xc, double yc, double rho, double step, double sr, std::mt19937& rng,
             double seen = 0.98, double phase = 0.0) {
  std::normal_distribution<double> g(0.0, 1.0);
  Readings o;
  const double dist = std::hypot(xc, yc), half = std::asin(rho / dist) * seen,
               mid = std::atan2(yc, xc);
  for (double ph = mid - half + phase * step; ph <= mid + half; ph += step) {
    const Eigen::Vector2d u(std::cos(ph), std::sin(ph)), w(-xc, -yc);
    const double b = u.dot(w), c = w.squaredNorm() - rho * rho;
    const double r = -b - std::sqrt(b * b - c) + sr * g(rng);
    o.r.push_back(r);
    o.phi.push_back(ph);
    o.x.push_back(r * std::cos(ph));
    o.y.push_back(r * std::sin(ph));
  }
  return o;
}
CircleFit fit(const Readings& a, const NoiseModel& n, const CircleFitOptions& o = {}) {
  return fitCircleLM(a.x.data(), a.y.data(), a.r.data(), a.phi.data(), static_cast<int>(a.x.size()),
                     n, o);
}
}  // namespace

TEST(CircleFit, ThreePointCircle) {
  double xc, yc, rho;
  ASSERT_TRUE(circleThroughThreePoints({1, 0}, {0, 1}, {-1, 0}, xc, yc, rho));
  EXPECT_NEAR(xc, 0, 1e-12);
  EXPECT_NEAR(yc, 0, 1e-12);
  EXPECT_NEAR(rho, 1, 1e-12);
  // x2 = x1 (a = 0 in eq. 12) still works.
  ASSERT_TRUE(circleThroughThreePoints({1, 0}, {1, 2}, {0, 1}, xc, yc, rho));
  EXPECT_NEAR(xc, 1, 1e-12);
  EXPECT_NEAR(yc, 1, 1e-12);
  EXPECT_FALSE(circleThroughThreePoints({0, 0}, {1, 1}, {2, 2}, xc, yc, rho));
}

TEST(CircleFit, ExactRecoveryOnArcsAndFullCircles) {
  std::mt19937 rng(1);
  const Readings a = arc(2.5, 0.4, 0.3, deg2rad(0.5), 0, rng);
  const CircleFit f = fit(a, NoiseModel());
  ASSERT_TRUE(f.status.ok()) << f.status.message;
  EXPECT_NEAR(f.xc, 2.5, 1e-9);
  EXPECT_NEAR(f.yc, 0.4, 1e-9);
  EXPECT_NEAR(f.rho, 0.3, 1e-9);
  // Full circle and a 30 deg arc, from points.
  for (double span : {360.0, 30.0}) {
    std::vector<double> x, y, r, phi;
    for (int i = 0; i < 40; ++i) {
      const double t = deg2rad(span) * i / (span == 360.0 ? 40 : 39);
      x.push_back(1 + 0.5 * std::cos(t));
      y.push_back(-2 + 0.5 * std::sin(t));
      r.push_back(std::hypot(x.back(), y.back()));
      phi.push_back(std::atan2(y.back(), x.back()));
    }
    const CircleFit g = fitCircleLM(x.data(), y.data(), r.data(), phi.data(), 40, NoiseModel());
    ASSERT_TRUE(g.status.ok()) << span;
    EXPECT_NEAR(g.xc, 1, 1e-9);
    EXPECT_NEAR(g.yc, -2, 1e-9);
    EXPECT_NEAR(g.rho, 0.5, 1e-9);
  }
}

TEST(CircleFit, GanderSixPointExample) {
  // Gander, Golub & Strebel (1994): geometric fit centre (4.7398, 2.9835), radius 4.7142.
  std::vector<double> x = {1, 2, 5, 7, 9, 3}, y = {7, 6, 8, 7, 5, 7}, r, phi;
  for (int i = 0; i < 6; ++i) {
    r.push_back(std::hypot(x[i], y[i]));
    phi.push_back(std::atan2(y[i], x[i]));
  }
  // The published fit minimises orthogonal distances (these points are not range readings).
  CircleFitOptions o;
  o.residual = CircleFitOptions::Residual::geometric;
  const CircleFit f = fitCircleLM(x.data(), y.data(), r.data(), phi.data(), 6, NoiseModel(), o);
  ASSERT_TRUE(f.status.ok()) << f.status.message;
  EXPECT_NEAR(f.xc, 4.7398, 1e-4);
  EXPECT_NEAR(f.yc, 2.9835, 1e-4);
  EXPECT_NEAR(f.rho, 4.7142, 1e-4);
}

TEST(CircleFit, RangeResidualIsUnbiasedUnderRangeNoiseWhereOrthogonalDistanceIsNot) {
  // 120 readings of a 90 deg arc of radius 0.3 m facing the sensor 3 m away, sigma_r = 2 cm
  // along the beams: the orthogonal-distance fit shrinks the radius by about 2 cm (its bias
  // does not fall with the number of readings, so its covariance is far from honest); the
  // range residual, the maximum-likelihood fit here, is unbiased and its covariance holds.
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  NoiseModel noise;
  noise.sigma_range = 0.02;
  const int n = 120, trials = 300;
  double bias[2] = {0, 0}, nees[2] = {0, 0};
  int ok[2] = {0, 0};
  for (int t = 0; t < trials; ++t) {
    Readings a;
    for (int i = 0; i < n; ++i) {
      const double th = kPi - kPi / 4 + kPi / 2 * i / (n - 1);
      const double px = 3.0 + 0.3 * std::cos(th), py = 0.3 * std::sin(th);
      const double ph = std::atan2(py, px), rr = std::hypot(px, py) + noise.sigma_range * g(rng);
      a.r.push_back(rr), a.phi.push_back(ph), a.x.push_back(rr * std::cos(ph)),
          a.y.push_back(rr * std::sin(ph));
    }
    for (int k = 0; k < 2; ++k) {
      CircleFitOptions o;
      o.residual =
          k == 0 ? CircleFitOptions::Residual::range : CircleFitOptions::Residual::geometric;
      const CircleFit f = fit(a, noise, o);
      if (!f.status.ok()) continue;
      const Eigen::Vector3d e(f.xc - 3.0, f.yc, f.rho - 0.3);
      bias[k] += e[2];
      nees[k] += e.dot(f.cov.ldlt().solve(e)) / 3;
      ++ok[k];
    }
  }
  ASSERT_EQ(ok[0], trials);
  ASSERT_EQ(ok[1], trials);
  // Radius standard deviation about 15 mm: the mean of 300 is within 1 mm at 1.2 sigma.
  EXPECT_NEAR(bias[0] / trials, 0.0, 0.002);
  EXPECT_LT(bias[1] / trials, -0.012);
  EXPECT_GT(nees[0] / trials, 0.8);
  EXPECT_LT(nees[0] / trials, 1.25);
  EXPECT_GT(nees[1] / trials, 1.5);
}

TEST(CircleFit, RangeResidualCountsGrazingAndMissedBeamsByTheirDistance) {
  // The whole visible half of a circle, out to 89 deg of incidence: the beams at its rim meet
  // the fitted circle beyond the range residual's limit or miss it; noise-free, the fit is
  // exact, and with noise every fit converges.
  std::mt19937 rng(5);
  const Readings exact = arc(2.0, -0.5, 0.4, deg2rad(0.25), 0.0, rng);
  const CircleFit f = fit(exact, NoiseModel());
  ASSERT_TRUE(f.status.ok()) << f.status.message;
  EXPECT_NEAR(f.xc, 2.0, 1e-9);
  EXPECT_NEAR(f.yc, -0.5, 1e-9);
  EXPECT_NEAR(f.rho, 0.4, 1e-9);
  NoiseModel noise;
  noise.sigma_range = 0.01;
  noise.sigma_bearing = 0.002;
  for (int t = 0; t < 50; ++t) {
    const Readings a = arc(2.0, -0.5, 0.4, deg2rad(0.25), 0.01, rng);
    const CircleFit g = fit(a, noise);
    ASSERT_TRUE(g.status.ok()) << g.status.message;
    EXPECT_NEAR(g.rho, 0.4, 0.02);
    EXPECT_TRUE(g.cov.allFinite());
    EXPECT_GT(g.cov.determinant(), 0.0);
  }
}

TEST(CircleFit, DegenerateInputHasAStatus) {
  std::vector<double> x = {0, 1, 2, 3}, y = {0, 1, 2, 3}, r = {0, 1, 2, 3}, phi(4, 0.78);
  EXPECT_FALSE(fitCircleLM(x.data(), y.data(), r.data(), phi.data(), 4, NoiseModel()).status.ok());
  EXPECT_EQ(fitCircleLM(x.data(), y.data(), r.data(), phi.data(), 2, NoiseModel()).status.code,
            StatusCode::too_few_points);
}

TEST(CircleFit, AlgebraicMomentsFitIsExactWithoutNoise) {
  std::mt19937 rng(2);
  const Readings a = arc(3.0, -1.0, 0.4, deg2rad(0.5), 0, rng);
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, sz = 0, szx = 0, szy = 0, szz = 0;
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    const double z = a.x[i] * a.x[i] + a.y[i] * a.y[i];
    sx += a.x[i], sy += a.y[i], sxx += a.x[i] * a.x[i], sxy += a.x[i] * a.y[i],
        syy += a.y[i] * a.y[i];
    sz += z, szx += z * a.x[i], szy += z * a.y[i], szz += z * z;
  }
  double xc, yc, rho, rss;
  ASSERT_TRUE(
      circleFromMoments(a.x.size(), sx, sy, sxx, sxy, syy, sz, szx, szy, szz, xc, yc, rho, rss));
  EXPECT_NEAR(xc, 3.0, 1e-6);
  EXPECT_NEAR(yc, -1.0, 1e-6);
  EXPECT_NEAR(rho, 0.4, 1e-6);
  EXPECT_NEAR(rss, 0.0, 1e-9);
}

TEST(CircleFit, MonteCarloNeesIsCalibratedAndUnbiased) {
  std::mt19937 rng(5);
  NoiseModel n;
  n.sigma_range = 0.01;
  double nees = 0, bias_r = 0;
  const int trials = 1000;
  for (int t = 0; t < trials; ++t) {
    const Readings a = arc(2.5, 0.4, 0.3, deg2rad(0.5), n.sigma_range, rng);
    const CircleFit f = fit(a, n);
    ASSERT_TRUE(f.status.ok());
    const Eigen::Vector3d e(f.xc - 2.5, f.yc - 0.4, f.rho - 0.3);
    nees += e.dot(f.cov.inverse() * e) / 3;
    bias_r += e[2];
  }
  nees /= trials;
  EXPECT_GT(nees, 0.85);
  EXPECT_LT(nees, 1.2);
  EXPECT_LT(std::fabs(bias_r / trials), 2e-3);
}

TEST(CircleFit, ThreePointCovarianceOption) {
  std::mt19937 rng(6);
  const Readings a = arc(2.5, 0.4, 0.3, deg2rad(0.5), 0.0, rng);
  CircleFitOptions o;
  o.covariance = CircleFitOptions::Covariance::three_point;
  const CircleFit f3 = fit(a, NoiseModel(), o);
  const CircleFit fp = fit(a, NoiseModel());
  ASSERT_TRUE(f3.status.ok());
  // Three points carry far less information than the whole arc.
  EXPECT_GT(f3.cov.trace(), fp.cov.trace());
  o.residual = CircleFitOptions::Residual::algebraic;
  const CircleFit fa = fit(a, NoiseModel(), o);
  EXPECT_NEAR(fa.rho, 0.3, 1e-9);  // exact data: both residuals have the same minimum
}

TEST(CircleFit, ItsResidualGradientAndNormalMatrixDescribeTheFit) {
  // The range residual of each reading against the fitted circle, with its gradient (checked by
  // central differences), sums to the fit's normal matrix jtj, whose inverse sandwiches the
  // covariance; started from its own result the fit stays there.
  std::mt19937 rng(3);
  const Readings o = arc(3.0, 0.5, 0.3, deg2rad(0.5), 0.02, rng);
  const int n = static_cast<int>(o.x.size());
  NoiseModel noise;
  noise.sigma_range = 0.02;
  const CircleFit f = fitCircleLM(o.x.data(), o.y.data(), o.r.data(), o.phi.data(), n, noise);
  ASSERT_TRUE(f.status.ok());
  const Eigen::Vector3d u(f.xc, f.yc, f.rho);
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d J, Jp, Jm;
    circleRangeResidual(o.x[i], o.y[i], o.r[i], u, J);
    for (int q = 0; q < 3; ++q) {
      Eigen::Vector3d up = u, dn = u;
      up[q] += 1e-7;
      dn[q] -= 1e-7;
      const double d = (circleRangeResidual(o.x[i], o.y[i], o.r[i], up, Jp) -
                        circleRangeResidual(o.x[i], o.y[i], o.r[i], dn, Jm)) /
                       2e-7;
      EXPECT_NEAR(J[q], d, 1e-5 * (1 + std::fabs(d)));
    }
    A += J * J.transpose();
  }
  EXPECT_LT((A - f.jtj).norm(), 1e-6 * A.norm());
  const CircleFit g =
      fitCircleLMFrom(o.x.data(), o.y.data(), o.r.data(), o.phi.data(), n, noise, {}, &u);
  ASSERT_TRUE(g.status.ok());
  EXPECT_NEAR(g.xc, f.xc, 1e-7);
  EXPECT_NEAR(g.yc, f.yc, 1e-7);
  EXPECT_NEAR(g.rho, f.rho, 1e-7);
  EXPECT_LE(g.iterations, 2);
}

TEST(CircleFit, TheCovarianceOverItsUncertaintyIsHonestForASmallNoisyCircle) {
  // A 0.15 m bin 1.5 m away at 2 cm (about 22 readings at 0.5 degrees), 1000 fits: the
  // first-order covariance is optimistic (NEES/dof 1.47; the fits too small meet their rim beams
  // at more grazing incidence and report the smallest covariances). Averaged over the circle's
  // uncertainty it is less so (1.32), also where the fit is too small, and not cautious (what
  // is left is the fit's own second-order error). A 0.5 m pillar at 1 cm keeps its covariance
  // (radius sigma under 2 %).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);  // where the beams fall on the bin
  NoiseModel n;
  n.sigma_range = 0.02;
  CircleFitOptions o;
  double first = 0, second = 0, first_small = 0, second_small = 0;
  int trials = 0, small = 0;
  for (int t = 0; t < 1000; ++t) {
    const Readings a = arc(1.5, 0.2, 0.15, deg2rad(0.5), n.sigma_range, rng, 1.0, u(rng));
    const CircleFit f = fit(a, n, o);
    ASSERT_TRUE(f.status.ok());
    const Eigen::Matrix3d c2 = circleCovarianceOverItsUncertainty(
        a.x.data(), a.y.data(), a.r.data(), static_cast<int>(a.x.size()), n, o, {f.xc, f.yc, f.rho},
        f.cov);
    const Eigen::Vector3d e(f.xc - 1.5, f.yc - 0.2, f.rho - 0.15);
    const double n1 = e.dot(f.cov.ldlt().solve(e)) / 3, n2 = e.dot(c2.ldlt().solve(e)) / 3;
    first += n1, second += n2, ++trials;
    if (e[2] < -0.01) first_small += n1, second_small += n2, ++small;
  }
  SCOPED_TRACE("NEES/dof first order " + std::to_string(first / trials) + ", second " +
               std::to_string(second / trials));
  EXPECT_GT(first / trials, 1.35);
  EXPECT_GT(second / trials, 0.8);
  EXPECT_LT(second / trials, 0.92 * first / trials);
  ASSERT_GT(small, 50);
  EXPECT_LT(second_small / small, 0.9 * first_small / small);

  n.sigma_range = 0.01;
  const Readings big = arc(3.0, 0.0, 0.5, deg2rad(0.5), n.sigma_range, rng);
  const CircleFit g = fit(big, n, o);
  ASSERT_TRUE(g.status.ok());
  ASSERT_LT(std::sqrt(g.cov(2, 2)), kSecondOrderMinRelativeSigma * g.rho);
  const Eigen::Matrix3d same = circleCovarianceOverItsUncertainty(
      big.x.data(), big.y.data(), big.r.data(), static_cast<int>(big.x.size()), n, o,
      {g.xc, g.yc, g.rho}, g.cov);
  EXPECT_TRUE(same.isApprox(g.cov));
}

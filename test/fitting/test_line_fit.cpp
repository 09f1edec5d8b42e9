// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "scanfeat/fitting/line_fit.h"
#include "scanfeat/fitting/two_line_split.h"
#include "scanfeat/math.h"
#include "test_helpers.h"

using namespace scanfeat;

namespace {
struct Readings {
  std::vector<double> x, y, r, phi;
};
// n readings of the line (theta, d) between bearings phi0, phi1 with polar noise.
Readings wall(double theta, double d, int n, double phi0, double phi1, double sr, double sp,
              std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Readings o;
  for (int i = 0; i < n; ++i) {
    const double ph_true = phi0 + (phi1 - phi0) * i / (n - 1);
    const double r = d / std::cos(ph_true - theta) + sr * g(rng);
    const double ph = ph_true + sp * g(rng);
    o.r.push_back(r);
    o.phi.push_back(ph);
    o.x.push_back(r * std::cos(ph));
    o.y.push_back(r * std::sin(ph));
  }
  return o;
}
LineFit fit(const Readings& w, const NoiseModel& n) {
  return fitLineTLS(w.x.data(), w.y.data(), w.r.data(), w.phi.data(), static_cast<int>(w.x.size()),
                    n);
}
}  // namespace

TEST(LineFit, ExactRecoveryAtAllOrientations) {
  std::mt19937 rng(1);
  for (double th_deg : {0.0, 45.0, 90.0, 135.0, 180.0, -90.0, -30.0, 170.0}) {
    const double th = deg2rad(th_deg);
    const Readings w = wall(th, 2.5, 40, th - 0.4, th + 0.4, 0, 0, rng);
    const LineFit f = fit(w, NoiseModel());
    ASSERT_TRUE(f.status.ok());
    EXPECT_NEAR(wrapAngle(f.theta - th), 0.0, 1e-12) << th_deg;
    EXPECT_NEAR(f.d, 2.5, 1e-12);
    EXPECT_NEAR(f.rms, 0.0, 1e-12);
    EXPECT_NEAR(f.p0.x(), w.x.front(), 1e-12);
    EXPECT_NEAR(f.p1.y(), w.y.back(), 1e-12);
  }
}

TEST(LineFit, NormalFormHasNonNegativeDistance) {
  // Vertical line x = -1 seen behind the sensor (bearings around 180 deg): theta = pi, d = 1.
  std::vector<double> x, y, r, phi;
  for (int i = 0; i < 10; ++i) {
    x.push_back(-1.0);
    y.push_back(-0.5 + 0.1 * i);
    r.push_back(std::hypot(x.back(), y.back()));
    phi.push_back(std::atan2(y.back(), x.back()));
  }
  const LineFit f = fitLineTLS(x.data(), y.data(), r.data(), phi.data(), 10, NoiseModel());
  EXPECT_NEAR(f.d, 1.0, 1e-12);
  EXPECT_NEAR(std::fabs(f.theta), kPi, 1e-12);
}

TEST(LineFit, MomentsAgreeWithTheFullFit) {
  std::mt19937 rng(2);
  const Readings w = wall(0.3, 3.0, 60, -0.2, 0.9, 0.01, 0, rng);
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < w.x.size(); ++i) {
    sx += w.x[i], sy += w.y[i], sxx += w.x[i] * w.x[i], sxy += w.x[i] * w.y[i],
        syy += w.y[i] * w.y[i];
  }
  const LineEstimate e = lineFromMoments(60, sx, sy, sxx, sxy, syy);
  const LineFit f = fit(w, NoiseModel());
  EXPECT_NEAR(e.theta, f.theta, 1e-9);
  EXPECT_NEAR(e.d, f.d, 1e-9);
  EXPECT_NEAR(e.rss, f.rms * f.rms * 60, 1e-9);
}

TEST(LineFit, DegenerateInputHasAStatus) {
  std::vector<double> x = {1, 1, 1}, y = {2, 2, 2}, r(3, std::sqrt(5.0)), phi(3, std::atan2(2, 1));
  EXPECT_EQ(fitLineTLS(x.data(), y.data(), r.data(), phi.data(), 3, NoiseModel()).status.code,
            StatusCode::degenerate);
  EXPECT_EQ(fitLineTLS(x.data(), y.data(), r.data(), phi.data(), 1, NoiseModel()).status.code,
            StatusCode::too_few_points);
}

TEST(LineFit, CovarianceMatchesFiniteDifferencePropagation) {
  // Both the d < 0 flip and no flip, with range and bearing noise.
  std::mt19937 rng(3);
  NoiseModel n;
  n.sigma_range = 0.02;
  n.sigma_bearing = 0.003;
  for (double th : {0.4, 2.8, -2.0}) {
    const Readings w = wall(th, 2.0, 25, th - 0.5, th + 0.3, 0.01, 0, rng);
    const LineFit f = fit(w, n);
    Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
    const double h = 1e-7;
    for (std::size_t i = 0; i < w.x.size(); ++i) {
      Eigen::Matrix2d J;  // d(theta, d) / d(r_i, phi_i)
      for (int k = 0; k < 2; ++k) {
        Readings p = w, m = w;
        (k == 0 ? p.r[i] : p.phi[i]) += h;
        (k == 0 ? m.r[i] : m.phi[i]) -= h;
        for (Readings* q : {&p, &m}) {
          q->x[i] = q->r[i] * std::cos(q->phi[i]);
          q->y[i] = q->r[i] * std::sin(q->phi[i]);
        }
        const LineFit fp = fit(p, n), fm = fit(m, n);
        J(0, k) = wrapAngle(fp.theta - fm.theta) / (2 * h);
        J(1, k) = (fp.d - fm.d) / (2 * h);
      }
      C += J *
           Eigen::Vector2d(n.sigma_range * n.sigma_range, n.sigma_bearing * n.sigma_bearing)
               .asDiagonal() *
           J.transpose();
    }
    EXPECT_TRUE(f.cov.isApprox(C, 1e-5)) << "theta " << th << "\n" << f.cov << "\n" << C;
  }
}

TEST(LineFit, MonteCarloNeesIsCalibrated) {
  std::mt19937 rng(4);
  NoiseModel n;
  n.sigma_range = 0.01;
  n.sigma_bearing = 0.002;
  const double th = 0.35, d = 2.2;
  double nees = 0, bias_t = 0, bias_d = 0;
  const int trials = 2000;
  for (int t = 0; t < trials; ++t) {
    const Readings w = wall(th, d, 40, -0.3, 0.8, n.sigma_range, n.sigma_bearing, rng);
    const LineFit f = fit(w, n);
    const Eigen::Vector2d e(wrapAngle(f.theta - th), f.d - d);
    nees += e.dot(f.cov.inverse() * e) / 2;
    bias_t += e[0];
    bias_d += e[1];
  }
  nees /= trials;
  EXPECT_GT(nees, 0.9);
  EXPECT_LT(nees, 1.1);
  EXPECT_LT(std::fabs(bias_t / trials), 5e-4);
  EXPECT_LT(std::fabs(bias_d / trials), 5e-4);
}

// The branch-and-bound split search gives what trying every split gives (the same leftmost
// minimum), and its threshold form answers "is any split below t" as the full scan would, on
// runs of simulated scans with corners, arcs and noise.
TEST(TwoLineSplit, MatchesTheScanOfEverySplit) {
  std::mt19937 rng(3);
  int runs = 0;
  for (const auto& scene : {sim::laboratoryScene(), sim::cornerScene(), sim::circleScene()}) {
    for (const double sigma : {0.0, 0.01}) {
      const Scan scan = scanfeat::testing::toScan(scanfeat::testing::simulate(scene, sigma, 7));
      const int n = static_cast<int>(scan.readings());
      std::uniform_int_distribution<int> pick(0, n - 1);
      for (int t = 0; t < 200; ++t) {
        int a = pick(rng), b = pick(rng);
        if (a > b) std::swap(a, b);
        double best = std::numeric_limits<double>::infinity();
        int split = -1;
        for (int k = a + 2; k <= b - 3; ++k) {
          const double rss =
              lineResidualFromScan(scan, a, k).rss + lineResidualFromScan(scan, k + 1, b).rss;
          if (rss < best) best = rss, split = k;
        }
        const TwoLineSplit s = bestTwoLineSplit(scan, a, b);
        ASSERT_EQ(s.split, split) << a << " " << b;
        if (split >= 0) {
          ASSERT_EQ(s.rss, best);
          ++runs;
          for (const double f : {0.5, 1.0, 1.5}) {
            const TwoLineSplit below = bestTwoLineSplit(scan, a, b, f * best, true);
            EXPECT_EQ(below.split >= 0, f * best > best) << a << " " << b << " " << f;
            if (below.split >= 0) EXPECT_LT(below.rss, f * best);
          }
        }
      }
    }
  }
  EXPECT_GT(runs, 800);
}

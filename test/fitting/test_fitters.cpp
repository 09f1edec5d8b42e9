// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "scanfeat/fitting/circle_fitters.h"
#include "scanfeat/fitting/ellipse_fit.h"
#include "scanfeat/fitting/fit_by_method.h"
#include "scanfeat/fitting/propagation.h"
#include "scanfeat/fitting/line_fitters.h"
#include "scanfeat/math.h"

using namespace scanfeat;

namespace {
struct Pts {
  std::vector<double> x, y, r, phi;
  void add(double px, double py) {
    x.push_back(px);
    y.push_back(py);
    r.push_back(std::hypot(px, py));
    phi.push_back(std::atan2(py, px));
  }
  int n() const { return static_cast<int>(x.size()); }
};
// Points of the line (theta, d) around its foot, spanning `half` on either side.
Pts linePoints(double theta, double d, int n, double half = 1.0) {
  Pts p;
  const double fx = d * std::cos(theta), fy = d * std::sin(theta), tx = -std::sin(theta),
               ty = std::cos(theta);
  for (int i = 0; i < n; ++i) {
    const double t = -half + 2 * half * i / (n - 1);
    p.add(fx + t * tx, fy + t * ty);
  }
  return p;
}
Pts arcPoints(double xc, double yc, double rho, double from_deg, double span_deg, int n,
              double sigma = 0, std::mt19937* rng = nullptr) {
  Pts p;
  std::normal_distribution<double> g(0, 1);
  for (int i = 0; i < n; ++i) {
    const double t = deg2rad(from_deg + span_deg * i / (span_deg >= 360 ? n : n - 1));
    const double e = rng ? sigma * g(*rng) : 0.0;
    p.add(xc + (rho + e) * std::cos(t), yc + (rho + e) * std::sin(t));
  }
  return p;
}
}  // namespace

TEST(LineFitters, ExactRecoveryIncludingVerticalAndHorizontalLines) {
  using Fn = LineFit (*)(const double*, const double*, int);
  const std::pair<const char*, Fn> fitters[] = {
      {"lrm", fitLineLRM}, {"siadat", fitLineSiadat}, {"svd", fitLineSVD}, {"qr", fitLineQR}};
  for (const auto& [name, fn] : fitters)
    for (double th_deg : {0.0, 90.0, 180.0, -90.0, 30.0, 135.0, -60.0, 89.0}) {
      const double th = deg2rad(th_deg);
      const Pts p = linePoints(th, 2.0, 30);
      const LineFit f = fn(p.x.data(), p.y.data(), p.n());
      ASSERT_TRUE(f.status.ok()) << name << " " << th_deg;
      EXPECT_NEAR(wrapAngle(f.theta - th), 0.0, 1e-9) << name << " " << th_deg;
      EXPECT_NEAR(f.d, 2.0, 1e-9) << name << " " << th_deg;
      EXPECT_NEAR(f.rms, 0.0, 1e-9) << name;
    }
}

TEST(LineFitters, DegenerateInputGivesAStatus) {
  const double x[3] = {1, 1, 1}, y[3] = {2, 2, 2};
  for (auto fn : {fitLineLRM, fitLineSiadat, fitLineSVD, fitLineQR}) {
    EXPECT_EQ(fn(x, y, 1).status.code, StatusCode::too_few_points);
    const LineFit f = fn(x, y, 3);
    EXPECT_FALSE(f.status.ok() && !std::isfinite(f.theta));
  }
  // Siadat's closed form vanishes for a line through the origin (the sensor).
  const Pts p = linePoints(deg2rad(30), 0.0, 10);
  EXPECT_EQ(fitLineSiadat(p.x.data(), p.y.data(), p.n()).status.code, StatusCode::degenerate);
  EXPECT_TRUE(fitLineLRM(p.x.data(), p.y.data(), p.n()).status.ok());
}

TEST(LineFitters, SplitAndMergeFindsTheTwoWallsOfACorner) {
  Pts p;
  for (int i = 0; i <= 40; ++i) p.add(3.0, -2.0 + 3.0 * i / 40);                // x = 3
  for (int i = 1; i <= 40; ++i) p.add(3.0 - 2.5 * i / 40, 1.0 + 1.5 * i / 40);  // to (0.5, 2.5)
  std::vector<std::pair<int, int>> seg;
  std::vector<LineFit> lines;
  splitAndMerge(p.x.data(), p.y.data(), p.r.data(), p.phi.data(), p.n(), NoiseModel(),
                SplitMergeParams(), seg, lines);
  ASSERT_EQ(seg.size(), 2u);
  EXPECT_EQ(seg[0].second, 40);
  EXPECT_NEAR(lines[0].theta, 0.0, 1e-9);
  EXPECT_NEAR(lines[0].d, 3.0, 1e-9);
  // A noisy straight wall: IEPF may split it, the chi-square merge joins it again.
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 0.01);
  Pts w;
  for (int i = 0; i < 200; ++i) {
    const double ph = deg2rad(-40 + 0.4 * i), rr = 2.0 / std::cos(ph) + g(rng);
    w.add(rr * std::cos(ph), rr * std::sin(ph));
  }
  SplitMergeParams sp;
  sp.split_distance = 0.02;
  splitAndMerge(w.x.data(), w.y.data(), w.r.data(), w.phi.data(), w.n(), NoiseModel(), sp, seg,
                lines);
  ASSERT_EQ(seg.size(), 1u);
  EXPECT_NEAR(lines[0].d, 2.0, 0.01);
  sp.merge = false;
  splitAndMerge(w.x.data(), w.y.data(), w.r.data(), w.phi.data(), w.n(), NoiseModel(), sp, seg,
                lines);
  EXPECT_GT(seg.size(), 1u);  // without the merge the noise splits it
}

TEST(CircleFitters, GanderSixPointExample) {
  // Gander, Golub & Strebel (1994): algebraic centre (5.3794, 7.2532), radius 3.0370;
  // geometric centre (4.7398, 2.9835), radius 4.7142.
  Pts p;
  const double x[6] = {1, 2, 5, 7, 9, 3}, y[6] = {7, 6, 8, 7, 5, 7};
  for (int i = 0; i < 6; ++i) p.add(x[i], y[i]);
  const CircleFit a = fitCircleGanderAlgebraic(p.x.data(), p.y.data(), 6);
  ASSERT_TRUE(a.status.ok());
  EXPECT_NEAR(a.xc, 5.3794, 1e-4);
  EXPECT_NEAR(a.yc, 7.2532, 1e-4);
  EXPECT_NEAR(a.rho, 3.0370, 1e-4);
  const CircleFit g =
      fitCircleGanderGeometric(p.x.data(), p.y.data(), p.r.data(), p.phi.data(), 6, NoiseModel());
  ASSERT_TRUE(g.status.ok());
  EXPECT_NEAR(g.xc, 4.7398, 1e-4);
  EXPECT_NEAR(g.yc, 2.9835, 1e-4);
  EXPECT_NEAR(g.rho, 4.7142, 1e-4);
}

TEST(CircleFitters, ExactRecoveryOnShortArcsAndFullCircles) {
  for (double span : {30.0, 90.0, 360.0}) {
    const Pts p = arcPoints(2.0, -1.0, 0.4, 100, span, 40);
    const CircleFit a = fitCircleGanderAlgebraic(p.x.data(), p.y.data(), p.n());
    const CircleFit g = fitCircleGanderGeometric(p.x.data(), p.y.data(), p.r.data(), p.phi.data(),
                                                 p.n(), NoiseModel());
    for (const CircleFit* f : {&a, &g}) {
      ASSERT_TRUE(f->status.ok()) << span;
      EXPECT_NEAR(f->xc, 2.0, 1e-6) << span;
      EXPECT_NEAR(f->yc, -1.0, 1e-6) << span;
      EXPECT_NEAR(f->rho, 0.4, 1e-6) << span;
    }
  }
  // Vandorpe: exact centre on an evenly sampled full circle, radius sqrt(n / (n - 1)) too large.
  const Pts full = arcPoints(1.0, 2.0, 0.5, 0, 360, 40);
  const CircleFit v = fitCircleVandorpe(full.x.data(), full.y.data(), full.n());
  EXPECT_NEAR(v.xc, 1.0, 1e-12);
  EXPECT_NEAR(v.yc, 2.0, 1e-12);
  EXPECT_NEAR(v.rho, 0.5 * std::sqrt(40.0 / 39.0), 1e-12);
  // ... and on an arc its centre moves towards the arc (the known weakness).
  const Pts arc = arcPoints(1.0, 2.0, 0.5, 180, 90, 40);
  EXPECT_GT(std::hypot(fitCircleVandorpe(arc.x.data(), arc.y.data(), arc.n()).xc - 1.0, 0.0), 0.1);
}

TEST(CircleFitters, GuivantFollowsEquations31To33) {
  // Readings of a post of radius 0.2 m at 3 m seen from the origin.
  Pts p;
  for (double ph = -3.6; ph <= 3.6; ph += 0.5) {
    const double t = deg2rad(ph), b = -3.0 * std::cos(t), c = 9.0 - 0.04;
    const double rr = -b - std::sqrt(b * b - c);
    p.add(rr * std::cos(t), rr * std::sin(t));
  }
  const int n = p.n();
  double rmean = 0;
  for (double rr : p.r) rmean += rr / n;
  const double rho = 0.5 * (p.phi.back() - p.phi.front()) * rmean;
  const CircleFit a = fitCircleGuivant(p.r.data(), p.phi.data(), n, GuivantCentre::nearest);
  const CircleFit b = fitCircleGuivant(p.r.data(), p.phi.data(), n, GuivantCentre::mean);
  ASSERT_TRUE(a.status.ok());
  EXPECT_NEAR(a.rho, rho, 1e-12);
  EXPECT_NEAR(std::hypot(a.xc, a.yc), *std::min_element(p.r.begin(), p.r.end()) + rho, 1e-12);
  EXPECT_NEAR(std::hypot(b.xc, b.yc), rmean + rho / 2, 1e-12);
  // Both are approximations: the radius from the angular width is within 15 % here, and the
  // nearest-point centre is the better one (the paper's conclusion).
  EXPECT_NEAR(a.rho, 0.2, 0.03);
  EXPECT_LT(std::hypot(a.xc - 3.0, a.yc), std::hypot(b.xc - 3.0, b.yc));
}

TEST(CircleFitters, DegenerateInputGivesAStatus) {
  const Pts line = linePoints(0.3, 2.0, 10);
  EXPECT_EQ(fitCircleGanderAlgebraic(line.x.data(), line.y.data(), line.n()).status.code,
            StatusCode::degenerate);
  EXPECT_EQ(fitCircleVandorpe(line.x.data(), line.y.data(), 2).status.code,
            StatusCode::too_few_points);
  EXPECT_EQ(fitCircleGuivant(line.r.data(), line.phi.data(), 1, GuivantCentre::mean).status.code,
            StatusCode::too_few_points);
}

TEST(CircleFitters, GeometricFitIsUnbiasedWhereAlgebraicFitsShrink) {
  // 60 deg arc of radius 0.3 m, 40 points, sigma 5 mm: the geometric radius bias is below 2 mm.
  std::mt19937 rng(11);
  double bias_geo = 0, bias_alg = 0;
  const int trials = 500;
  for (int t = 0; t < trials; ++t) {
    const Pts p = arcPoints(2.0, 0.0, 0.3, 150, 60, 40, 0.005, &rng);
    const CircleFit g = fitCircleGanderGeometric(p.x.data(), p.y.data(), p.r.data(), p.phi.data(),
                                                 p.n(), NoiseModel());
    const CircleFit a = fitCircleGanderAlgebraic(p.x.data(), p.y.data(), p.n());
    ASSERT_TRUE(g.status.ok());
    ASSERT_TRUE(a.status.ok());
    bias_geo += (g.rho - 0.3) / trials;
    bias_alg += (a.rho - 0.3) / trials;
  }
  std::cout << "60 deg arc, sigma 5 mm: radius bias geometric " << bias_geo << " m, algebraic "
            << bias_alg << " m\n";
  EXPECT_LT(std::fabs(bias_geo), 0.002);
  EXPECT_LT(bias_alg, -0.002);  // the algebraic fit's known shrinking
}

#include "scanfeat/fitting/ellipse_fit.h"
#include "scanfeat/fitting/inscribed_angle.h"

namespace {
TEST(CircleFitters, BiasedFittersOfferTheirMeanSquaredError) {
  // Vandorpe, Guivant and the algebraic fit miss the radius by up to 160 mm on these arcs, and
  // the orthogonal-distance fit is biased under range noise; the covariance they offer must
  // cover that error, not only their noise. The LM fit's own is checked alongside. (At 2 cm
  // on 20 readings of 90 deg the radius is uncertain by 12 %, where first order ends: NEES/dof
  // 1.20-1.26 for every fitter.)
  NoiseModel noise;
  for (double sigma : {0.005, 0.01})
    for (double span : {90.0, 180.0})
      for (auto m :
           {CircleFitter::lm, CircleFitter::gander_geometric, CircleFitter::gander_algebraic,
            CircleFitter::vandorpe, CircleFitter::guivant, CircleFitter::guivant_mean}) {
        noise.sigma_range = sigma;
        std::mt19937 rng(21);
        std::normal_distribution<double> g(0, noise.sigma_range);
        double nees = 0;
        const int trials = 400;
        for (int t = 0; t < trials; ++t) {
          // The side of a 0.3 m post 3 m ahead that faces the sensor, in bearing order.
          const Pts clean = arcPoints(3.0, 0.0, 0.3, 180 + span / 2, -span, 20);
          Pts p;
          for (int i = 0; i < clean.n(); ++i) {
            const double rr = clean.r[i] + g(rng);
            p.add(rr * std::cos(clean.phi[i]), rr * std::sin(clean.phi[i]));
          }
          const CircleFit f = fitCircleWithCovariance(m, p.x.data(), p.y.data(), p.r.data(),
                                                      p.phi.data(), p.n(), noise);
          ASSERT_TRUE(f.status.ok()) << f.status.message;
          const Eigen::Vector3d e(f.xc - 3.0, f.yc, f.rho - 0.3);
          nees += e.dot(f.cov.ldlt().solve(e)) / 3 / trials;
        }
        std::cout << "method " << static_cast<int>(m) << " on " << span << " deg, sigma " << sigma
                  << ": mean NEES/dof " << nees << "\n";
        EXPECT_GE(nees, 0.8);
        EXPECT_LE(nees, 1.25);
      }
}

Pts ellipsePoints(double xc, double yc, double a, double b, double phi, double from_deg,
                  double span_deg, int n, double sigma = 0, std::mt19937* rng = nullptr) {
  Pts p;
  std::normal_distribution<double> g(0, 1);
  for (int i = 0; i < n; ++i) {
    const double t = deg2rad(from_deg + span_deg * i / (n - 1));
    const double ex = a * std::cos(t), ey = b * std::sin(t);
    double px = xc + ex * std::cos(phi) - ey * std::sin(phi),
           py = yc + ex * std::sin(phi) + ey * std::cos(phi);
    if (rng) {
      px += sigma * g(*rng);
      py += sigma * g(*rng);
    }
    p.add(px, py);
  }
  return p;
}
}  // namespace

// The fit is the ellipse (3, 1), axes 1 and 0.6, at 0.4 rad, within tol.
static void expectTestEllipse(const EllipseFit& f, double tol) {
  EXPECT_NEAR(f.xc, 3.0, tol);
  EXPECT_NEAR(f.yc, 1.0, tol);
  EXPECT_NEAR(f.a, 1.0, tol);
  EXPECT_NEAR(f.b, 0.6, tol);
  EXPECT_NEAR(f.phi, 0.4, tol);
}

TEST(EllipseFit, ExactRecoveryAndConicSign) {
  const Pts p = ellipsePoints(3.0, 1.0, 1.0, 0.6, 0.4, -30, 216, 40);
  const EllipseFit f = fitEllipseHalirFlusser(p.x.data(), p.y.data(), p.n());
  ASSERT_TRUE(f.status.ok()) << f.status.message;
  expectTestEllipse(f, 1e-8);
  EXPECT_NEAR(f.rms, 0.0, 1e-8);
  // The conic of a unit circle scaled by -1 gives the same ellipse; a major axis at 100 deg wraps.
  Eigen::Matrix<double, 6, 1> c;
  c << -1, 0, -1, 0, 0, 1;  // -(x^2 + y^2 - 1)
  const EllipseFit u = ellipseFromConic(c);
  ASSERT_TRUE(u.status.ok());
  EXPECT_NEAR(u.a, 1.0, 1e-12);
  const Pts q = ellipsePoints(0.0, 0.0, 2.0, 1.0, deg2rad(100), 0, 360, 30);
  const EllipseFit w = fitEllipseHalirFlusser(q.x.data(), q.y.data(), q.n());
  ASSERT_TRUE(w.status.ok());
  EXPECT_NEAR(w.phi, deg2rad(100) - kPi, 1e-8);
}

TEST(EllipseFit, WithinOnePercentOnSixtyNoisyPointsOver216Degrees) {
  std::mt19937 rng(21);
  const Pts p = ellipsePoints(3.0, 1.0, 1.0, 0.6, 0.4, -30, 216, 60, 0.005, &rng);
  const EllipseFit f = fitEllipseHalirFlusser(p.x.data(), p.y.data(), p.n());
  ASSERT_TRUE(f.status.ok());
  EXPECT_LT(std::hypot(f.xc - 3.0, f.yc - 1.0), 0.01);  // 1 % of the major axis
  EXPECT_LT(std::fabs(f.a - 1.0), 0.01);
  EXPECT_LT(std::fabs(f.b - 0.6), 0.006);
}

TEST(EllipseFit, DegenerateInputGivesAStatus) {
  const Pts line = linePoints(0.3, 2.0, 10);
  EXPECT_FALSE(fitEllipseHalirFlusser(line.x.data(), line.y.data(), line.n()).status.ok());
  EXPECT_EQ(fitEllipseHalirFlusser(line.x.data(), line.y.data(), 5).status.code,
            StatusCode::too_few_points);
  // The direct fit is ellipse-specific: points of a hyperbola (x y = 1) still give the best
  // ellipse, and its residual is what tells that it is not one.
  Pts hyp;
  for (int i = 1; i <= 12; ++i) hyp.add(0.3 * i, 1.0 / (0.3 * i));
  const EllipseFit h = fitEllipseHalirFlusser(hyp.x.data(), hyp.y.data(), hyp.n());
  std::cout << "hyperbola: ellipse rms " << h.rms << " m\n";
  EXPECT_TRUE(!h.status.ok() || h.rms > 0.02);
  Eigen::Matrix<double, 6, 1> c;
  c << 1, 0, -1, 0, 0, -1;  // x^2 - y^2 = 1
  EXPECT_FALSE(ellipseFromConic(c).status.ok());
}

// The O(1) fit from moments (shifted from a far origin) is the direct fit up to round-off;
// its rms (Taubin's estimate) is 0 on exact data and within a factor of the RMS Sampson
// distance on a noisy arc.
TEST(EllipseFit, FromMomentsIsTheDirectFit) {
  std::mt19937 rng(5);
  for (const double sigma : {0.0, 0.005}) {
    const Pts p = ellipsePoints(3.0, 1.0, 1.0, 0.6, 0.4, -30, 216, 60, sigma, &rng);
    const EllipseFit d = fitEllipseHalirFlusser(p.x.data(), p.y.data(), p.n());
    ConicMoments m;
    const double ox = 12.5, oy = -7.25;  // sums about a point 14 m away, as a cluster's start
    for (int i = 0; i < p.n(); ++i) m.add(p.x[i] - ox, p.y[i] - oy);
    const EllipseFit f = fitEllipseHalirFlusser(m, ox, oy);
    ASSERT_TRUE(d.status.ok() && f.status.ok()) << f.status.message;
    EXPECT_NEAR(f.xc, d.xc, 1e-8);
    EXPECT_NEAR(f.yc, d.yc, 1e-8);
    EXPECT_NEAR(f.a, d.a, 1e-8);
    EXPECT_NEAR(f.b, d.b, 1e-8);
    EXPECT_NEAR(f.phi, d.phi, 1e-8);
    EXPECT_EQ(f.n, p.n());
    if (sigma == 0) {
      EXPECT_NEAR(f.rms, 0.0, 1e-7);
    } else {
      EXPECT_GT(f.rms, 0.5 * d.rms);
      EXPECT_LT(f.rms, 2.0 * d.rms);
    }
  }
  // Differences of running sums give the fit of a sub-run.
  const Pts q = ellipsePoints(0.0, 2.0, 0.8, 0.5, -0.3, 0, 300, 90);
  ConicMoments before, all;
  for (int i = 0; i < q.n(); ++i) {
    if (i == 20) before = all;
    all.add(q.x[i], q.y[i]);
  }
  const EllipseFit sub = fitEllipseHalirFlusser(all - before, 0.0, 0.0);
  const EllipseFit direct = fitEllipseHalirFlusser(q.x.data() + 20, q.y.data() + 20, q.n() - 20);
  ASSERT_TRUE(sub.status.ok() && direct.status.ok());
  EXPECT_NEAR(sub.a, direct.a, 1e-9);
  EXPECT_NEAR(sub.b, 0.5, 1e-9);
  // Too few points and collinear points fail as the direct fit does.
  ConicMoments few;
  for (int i = 0; i < 5; ++i) few.add(q.x[i], q.y[i]);
  EXPECT_EQ(fitEllipseHalirFlusser(few, 0, 0).status.code, StatusCode::too_few_points);
  const Pts line = linePoints(0.3, 2.0, 10);
  ConicMoments ml;
  for (int i = 0; i < line.n(); ++i) ml.add(line.x[i], line.y[i]);
  EXPECT_FALSE(fitEllipseHalirFlusser(ml, 0, 0).status.ok());
}

namespace {
// Readings of a clean shape with Gaussian noise along each ray, as the sensor makes it.
Pts rangeNoise(const Pts& clean, double sigma, std::mt19937& rng) {
  std::normal_distribution<double> g(0, sigma);
  Pts p;
  for (int i = 0; i < clean.n(); ++i) {
    const double rr = clean.r[i] + g(rng);
    p.add(rr * std::cos(clean.phi[i]), rr * std::sin(clean.phi[i]));
  }
  return p;
}

// Mean NEES/dof of an ellipse fitter's covariance on 60 readings of the 1 x 0.6 m ellipse
// (the range-residual fit if range is set).
double ellipseNees(EllipseFitter m, double from_deg, double span_deg, int trials,
                   bool range = false) {
  std::mt19937 rng(5);
  NoiseModel noise;
  noise.sigma_range = 0.005;
  double nees = 0;
  for (int t = 0; t < trials; ++t) {
    const Pts p =
        rangeNoise(ellipsePoints(3.0, 1.0, 1.0, 0.6, 0.4, from_deg, span_deg, 60), 0.005, rng);
    const EllipseFit f =
        range ? fitEllipseRange(p.x.data(), p.y.data(), p.r.data(), p.phi.data(), p.n(), noise)
              : fitEllipseWithCovariance(m, p.x.data(), p.y.data(), p.r.data(), p.phi.data(), p.n(),
                                         noise);
    EXPECT_TRUE(f.status.ok()) << f.status.message;
    if (!f.status.ok()) return NAN;
    Eigen::Matrix<double, 5, 1> e;
    e << f.xc - 3.0, f.yc - 1.0, f.a - 1.0, f.b - 0.6, f.phi - 0.4;
    nees += e.dot(f.cov.ldlt().solve(e)) / 5 / trials;
  }
  return nees;
}
}  // namespace

TEST(EllipseFit, CovariancesAreCalibratedWhereTheDirectFitIsBiasedAndWhereItIsNot) {
  // 150 deg: the direct fit shrinks the ellipse, and only its mean squared error about the
  // range-residual fit covers that; 216 deg: all fits unbiased.
  using EM = EllipseFitter;
  for (double span : {150.0, 216.0})
    for (auto m : {EM::halir_flusser, EM::gander_geometric, EM::range}) {
      const double nees = ellipseNees(m, 90 - span / 2, span, 300);
      std::cout << (m == EM::halir_flusser      ? "Halir-Flusser"
                    : m == EM::gander_geometric ? "geometric"
                                                : "range")
                << " on " << span << " deg: mean NEES/dof " << nees << "\n";
      EXPECT_GE(nees, 0.8);
      EXPECT_LE(nees, 1.25);
    }
}

TEST(EllipseFit, RangeResidualFitIsExactAndItsCovarianceHolds) {
  // Noise-free: exact on an arc and on the whole ellipse (whose far side the beams meet at
  // their farther crossing), grazing beams included.
  for (double span : {216.0, 359.0}) {
    const Pts p = ellipsePoints(3.0, 1.0, 1.0, 0.6, 0.4, -30, span, 60);
    const EllipseFit f =
        fitEllipseRange(p.x.data(), p.y.data(), p.r.data(), p.phi.data(), p.n(), NoiseModel());
    ASSERT_TRUE(f.status.ok()) << f.status.message;
    expectTestEllipse(f, 1e-7);
  }
  // Its own covariance, and the direct fit's mean squared error about it, which on the whole
  // ellipse was conservative (NEES/dof 0.79) about the orthogonal-distance fit.
  for (double span : {150.0, 216.0, 359.0}) {
    const double own = ellipseNees(EllipseFitter::halir_flusser, 90 - span / 2, span, 300, true);
    const double direct = ellipseNees(EllipseFitter::halir_flusser, 90 - span / 2, span, 300);
    std::cout << "range-residual fit on " << span << " deg: mean NEES/dof " << own
              << ", direct fit " << direct << "\n";
    EXPECT_GE(own, 0.8);
    EXPECT_LE(own, 1.25);
    EXPECT_GE(direct, 0.8);
    EXPECT_LE(direct, 1.25);
  }
}

TEST(EllipseFit, GeometricCovarianceEqualsPropagationThroughTheFit) {
  std::mt19937 rng(11);
  NoiseModel noise;
  noise.sigma_range = 0.005;
  noise.sigma_bearing = 0.001;
  const Pts p = rangeNoise(ellipsePoints(3.0, 1.0, 1.0, 0.6, 0.4, -30, 216, 60), 0.005, rng);
  const EllipseFit f =
      fitEllipseGanderGeometric(p.x.data(), p.y.data(), p.r.data(), p.phi.data(), p.n(), noise);
  ASSERT_TRUE(f.status.ok()) << f.status.message;
  Eigen::Matrix<double, 5, 5> C;
  ASSERT_TRUE(propagateCovariance<5>(
      p.x.data(), p.y.data(), p.r.data(), p.phi.data(), p.n(), noise,
      [&](const double* x, const double* y, const double*, const double*, int m,
          Eigen::Matrix<double, 5, 1>& out) {
        const EllipseFit g = fitEllipseGanderGeometric(x, y, m, 200);
        out << g.xc, g.yc, g.a, g.b, g.phi;
        return g.status.ok();
      },
      C));
  for (int k = 0; k < 5; ++k)
    EXPECT_NEAR(f.cov(k, k), C(k, k), 0.02 * C(k, k)) << "parameter " << k;
}

TEST(EllipseFit, AnEllipseNotDeterminedOffersNoCovariance) {
  // 90 deg of arc: a first-order covariance would be far from honest (docs/fitting.md).
  std::mt19937 rng(3);
  NoiseModel noise;
  noise.sigma_range = 0.005;
  const Pts p = rangeNoise(ellipsePoints(3.0, 1.0, 1.0, 0.6, 0.4, 45, 90, 60), 0.005, rng);
  for (auto m :
       {EllipseFitter::halir_flusser, EllipseFitter::gander_geometric, EllipseFitter::range}) {
    const EllipseFit f =
        fitEllipseWithCovariance(m, p.x.data(), p.y.data(), p.r.data(), p.phi.data(), p.n(), noise);
    EXPECT_EQ(f.status.code, StatusCode::rejected) << f.status.message;
    EXPECT_NE(f.status.message.find("not determined"), std::string::npos) << f.status.message;
  }
  EXPECT_TRUE(fitEllipseHalirFlusser(p.x.data(), p.y.data(), p.n()).status.ok());
}

TEST(EllipseFit, GanderGeometricIsExactAndRemovesTheDirectFitsBias) {
  const Pts p = ellipsePoints(3.0, 1.0, 1.0, 0.6, 0.4, -30, 216, 40);
  const EllipseFit f = fitEllipseGanderGeometric(p.x.data(), p.y.data(), p.n());
  ASSERT_TRUE(f.status.ok()) << f.status.message;
  expectTestEllipse(f, 1e-7);
  // On 120 deg of arc the direct fit shrinks the ellipse; the geometric fit does not.
  std::mt19937 rng(8);
  double bias_hf = 0, bias_g = 0;
  int used = 0;
  for (int t = 0; t < 200; ++t) {
    const Pts q = ellipsePoints(3.0, 1.0, 1.0, 0.6, 0.4, 120, 120, 40, 0.01, &rng);
    const EllipseFit h = fitEllipseHalirFlusser(q.x.data(), q.y.data(), q.n());
    const EllipseFit g = fitEllipseGanderGeometric(q.x.data(), q.y.data(), q.n());
    if (!h.status.ok() || !g.status.ok()) continue;
    bias_hf += h.a - 1.0;
    bias_g += g.a - 1.0;
    ++used;
  }
  ASSERT_GE(used, 190);
  bias_hf /= used;
  bias_g /= used;
  std::cout << "semi-major bias on 120 deg: direct " << bias_hf << " m, geometric " << bias_g
            << " m\n";
  EXPECT_LT(bias_hf, -0.02);
  EXPECT_LT(std::fabs(bias_g), 0.5 * std::fabs(bias_hf));
  const Pts line = linePoints(0.3, 2.0, 10);
  EXPECT_FALSE(fitEllipseGanderGeometric(line.x.data(), line.y.data(), line.n()).status.ok());
}

TEST(InscribedAngle, ArcsAndLines) {
  const Pts half = arcPoints(0, 0, 1.0, 0, 180, 30);
  InscribedAngleResult r = inscribedAngleVariance(half.x.data(), half.y.data(), half.n());
  ASSERT_TRUE(r.status.ok());
  EXPECT_NEAR(r.mean, deg2rad(90), 1e-9);  // pi - 180 deg / 2
  EXPECT_NEAR(r.std, 0.0, 1e-9);
  EXPECT_EQ(r.shape, InscribedAngleResult::Shape::arc);
  EXPECT_NEAR(r.radius, 1.0, 1e-9);
  const Pts quarter = arcPoints(0, 0, 0.5, 10, 90, 20);
  r = inscribedAngleVariance(quarter.x.data(), quarter.y.data(), quarter.n());
  EXPECT_NEAR(r.mean, deg2rad(135), 1e-9);
  EXPECT_EQ(r.shape, InscribedAngleResult::Shape::arc);
  const Pts line = linePoints(0.2, 2.0, 20);
  r = inscribedAngleVariance(line.x.data(), line.y.data(), line.n());
  EXPECT_NEAR(r.mean, kPi, 1e-9);
  EXPECT_EQ(r.shape, InscribedAngleResult::Shape::line);
  EXPECT_EQ(inscribedAngleVariance(line.x.data(), line.y.data(), 3).status.code,
            StatusCode::too_few_points);
}

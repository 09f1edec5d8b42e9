// SPDX-License-Identifier: BSD-3-Clause
// Accuracy study of every fitter: bias, RMSE and NEES over the number of points, the noise,
// the range and the arc aperture, by Monte Carlo with fixed seeds. Prints docs/fitting.md's
// tables (Markdown) and draws its charts.
//   scanfeat_fitting_study IMAGE_DIR > docs/fitting.md
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "scanfeat/fitting/ellipse_fit.h"
#include "scanfeat/fitting/fit_by_method.h"
#include "scanfeat/math.h"
#include "scanfeat/visualization/charts.h"

using namespace scanfeat;

namespace {

constexpr int kTrials = 400;

struct Readings {
  std::vector<double> x, y, r, phi;
  void clear() { x.clear(), y.clear(), r.clear(), phi.clear(); }
  // Sort by bearing: fitters take readings in scan order.
  void sort() {
    std::vector<int> idx(r.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return phi[a] < phi[b]; });
    Readings s;
    for (int i : idx)
      s.x.push_back(x[i]), s.y.push_back(y[i]), s.r.push_back(r[i]), s.phi.push_back(phi[i]);
    *this = s;
  }
  // Points seen from the origin with Gaussian range noise.
  void add(const Eigen::Vector2d& p, double sigma, std::mt19937_64& rng) {
    std::normal_distribution<double> g(0.0, sigma);
    const double ph = std::atan2(p.y(), p.x()), rr = p.norm() + g(rng);
    r.push_back(rr), phi.push_back(ph), x.push_back(rr * std::cos(ph)),
        y.push_back(rr * std::sin(ph));
  }
};

struct Stats {
  double sum[3] = {0, 0, 0}, sq[3] = {0, 0, 0}, nees = 0;
  long n = 0, nees_n = 0, failed = 0, withheld = 0;
  double bias(int k) const { return n ? sum[k] / n : NAN; }
  double rmse(int k) const { return n ? std::sqrt(sq[k] / n) : NAN; }
  double neesPerDof() const { return nees_n ? nees / nees_n : NAN; }
};

template <int P>
void addError(Stats& s, const Eigen::Matrix<double, P, 1>& e, const Eigen::Matrix<double, P, P>& C,
              bool has_cov) {
  ++s.n;
  for (int k = 0; k < std::min(P, 3); ++k) s.sum[k] += e(k), s.sq[k] += e(k) * e(k);
  if (!has_cov) return;
  Eigen::LDLT<Eigen::Matrix<double, P, P>> l(C);
  if (l.info() != Eigen::Success || !(l.vectorD().minCoeff() > 0)) return;
  s.nees += e.dot(l.solve(e)) / P;
  ++s.nees_n;
}

const std::vector<std::pair<CircleFitter, const char*>> kCircles = {
    {CircleFitter::lm, "Núñez LM"},
    {CircleFitter::gander_geometric, "Gander geometric"},
    {CircleFitter::gander_algebraic, "Gander algebraic"},
    {CircleFitter::vandorpe, "Vandorpe"},
    {CircleFitter::guivant, "Guivant (nearest)"},
    {CircleFitter::guivant_mean, "Guivant (mean)"}};
const std::vector<std::pair<LineFitter, const char*>> kLines = {{LineFitter::tls, "TLS (polar)"},
                                                                {LineFitter::lrm, "LRM (Vandorpe)"},
                                                                {LineFitter::siadat, "Siadat"},
                                                                {LineFitter::svd, "LSM (SVD)"},
                                                                {LineFitter::qr, "LSM (QR)"}};

struct CircleCase {
  double aperture_deg = 90, radius = 0.3, range = 3.0, sigma = 0.005;
  int n = 30;
};

Stats circleStudy(CircleFitter m, const CircleCase& c, unsigned seed) {
  std::mt19937_64 rng(seed);
  NoiseModel noise;
  noise.sigma_range = c.sigma;
  Stats s;
  Readings pts;
  const Eigen::Vector2d centre(c.range, 0.0);
  const double ap = deg2rad(c.aperture_deg);
  for (int t = 0; t < kTrials; ++t) {
    pts.clear();
    for (int i = 0; i < c.n; ++i) {
      // The arc faces the sensor (around angle pi); a full circle spreads over 2 pi.
      const double th =
          kPi - ap / 2 + ap * (c.aperture_deg >= 360 ? i / double(c.n) : i / double(c.n - 1));
      pts.add(centre + c.radius * Eigen::Vector2d(std::cos(th), std::sin(th)), c.sigma, rng);
    }
    pts.sort();
    const CircleFit f = fitCircleWithCovariance(m, pts.x.data(), pts.y.data(), pts.r.data(),
                                                pts.phi.data(), c.n, noise);
    if (!f.status.ok() || !std::isfinite(f.rho)) {
      ++s.failed;
      continue;
    }
    addError<3>(s, Eigen::Vector3d(f.xc - centre.x(), f.yc - centre.y(), f.rho - c.radius), f.cov,
                f.cov.allFinite());
  }
  return s;
}

struct LineCase {
  double theta_deg = 30, d = 3.0, length = 2.0, sigma = 0.01;
  double offset = 0.0;  ///< [m] of the segment's middle along the line from the foot of the normal
  int n = 20;
};

Stats lineStudy(LineFitter m, const LineCase& c, unsigned seed) {
  std::mt19937_64 rng(seed);
  NoiseModel noise;
  noise.sigma_range = c.sigma;
  Stats s;
  Readings pts;
  const double th = deg2rad(c.theta_deg);
  const Eigen::Vector2d nrm(std::cos(th), std::sin(th)), tan(-nrm.y(), nrm.x());
  for (int t = 0; t < kTrials; ++t) {
    pts.clear();
    for (int i = 0; i < c.n; ++i)
      pts.add(c.d * nrm + (c.offset - c.length / 2 + c.length * i / (c.n - 1)) * tan, c.sigma, rng);
    pts.sort();
    const LineFit f = fitLineWithCovariance(m, pts.x.data(), pts.y.data(), pts.r.data(),
                                            pts.phi.data(), c.n, noise);
    if (!f.status.ok()) {
      ++s.failed;
      continue;
    }
    addError<2>(s, Eigen::Vector2d(wrapAngle(f.theta - th), f.d - c.d), f.cov, f.cov.allFinite());
  }
  return s;
}

Stats ellipseStudy(EllipseFitter method, double aperture_deg, int n, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  NoiseModel noise;
  noise.sigma_range = sigma;
  Stats s;
  Readings pts;
  const double a = 0.5, b = 0.3, phi0 = deg2rad(20), ap = deg2rad(aperture_deg);
  const Eigen::Vector2d centre(3.0, 0.0);
  for (int t = 0; t < kTrials; ++t) {
    pts.clear();
    for (int i = 0; i < n; ++i) {
      const double u =
          kPi - ap / 2 + ap * (aperture_deg >= 360 ? i / double(n) : i / double(n - 1));
      const Eigen::Vector2d q(a * std::cos(u), b * std::sin(u));
      pts.add(centre + Eigen::Vector2d(std::cos(phi0) * q.x() - std::sin(phi0) * q.y(),
                                       std::sin(phi0) * q.x() + std::cos(phi0) * q.y()),
              sigma, rng);
    }
    pts.sort();
    // The fitter's accuracy over every fit; NEES over the fits that offer a covariance.
    const EllipseFit f =
        fitEllipseBy(method, pts.x.data(), pts.y.data(), pts.r.data(), pts.phi.data(), n);
    if (!f.status.ok()) {
      ++s.failed;
      continue;
    }
    const EllipseFit fc = fitEllipseWithCovariance(method, pts.x.data(), pts.y.data(), pts.r.data(),
                                                   pts.phi.data(), n, noise);
    if (!fc.status.ok()) ++s.withheld;
    Eigen::Matrix<double, 5, 1> e;
    e << f.xc - centre.x(), f.yc - centre.y(), f.a - a, f.b - b, wrapAngle(2 * (f.phi - phi0)) / 2;
    // Errors reported relative: centre distance / a, a, b.
    Eigen::Matrix<double, 3, 1> rel(std::hypot(e(0), e(1)) / a, e(2) / a, e(3) / b);
    ++s.n;
    for (int k = 0; k < 3; ++k) s.sum[k] += rel(k), s.sq[k] += rel(k) * rel(k);
    Eigen::LDLT<Eigen::Matrix<double, 5, 5>> l(fc.cov);
    if (fc.status.ok() && fc.cov.allFinite() && l.info() == Eigen::Success &&
        l.vectorD().minCoeff() > 0) {
      s.nees += e.dot(l.solve(e)) / 5;
      ++s.nees_n;
    }
  }
  return s;
}

std::string fmt(double v, const char* f = "%.2f") {
  if (!std::isfinite(v)) return "–";
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// NEES far from 1 says the covariance describes the noise but not the method's bias.
std::string nees(double v) {
  if (!std::isfinite(v)) return "–";
  char b[32];
  std::snprintf(b, sizeof b, v < 100 ? "%.2f" : "%.0e", v);
  return b;
}

void chart(const std::string& dir, const std::string& name, const std::string& title,
           const std::string& xl, const std::string& yl, const std::vector<ChartSeries>& series) {
  ChartOptions o;
  o.title = title;
  o.x_label = xl;
  o.y_label = yl;
  o.width = 900;
  o.height = 450;
  const Status s = lineChart(series, o, dir + "/" + name);
  if (!s.ok()) std::fprintf(stderr, "fitting_study: %s: %s\n", name.c_str(), s.message.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  std::printf("# Accuracy of the fitters\n\n");
  std::printf(
      "Monte Carlo, %d trials per cell, fixed seeds: `bash scripts/fitting-study.sh` regenerates "
      "this\n"
      "page and its charts (`bench/fitting_study.cpp`). Readings are seen from the origin with "
      "Gaussian\n"
      "range noise. Covariances are those the library offers: first order for the unbiased fitters "
      "(closed\n"
      "form for TLS, the sandwich of the LM circle fit and of the geometric ellipse fit, "
      "numerical\n"
      "propagation through the other line fitters); for the biased circle fitters (all but the LM "
      "fit) and\n"
      "the direct ellipse fit, their mean squared error given the readings, the reference fit's "
      "covariance\n"
      "plus d d^T with d their difference from it (the LM fit for circles, the geometric fit for "
      "ellipses).\n"
      "NEES/dof should be 1 where the covariance is honest. Failed fits are counted, not "
      "scored.\n\n",
      kTrials);

  // --- Circles over the aperture.
  const std::vector<double> apertures = {30, 60, 90, 120, 180, 270, 360};
  std::printf(
      "## Circles: arc aperture\n\nRadius 0.3 m at 3 m, 30 readings, sigma_r = 5 mm. Cells: radius "
      "bias [mm] / "
      "radius RMSE [mm] / NEES per dof.\n\n| fitter |");
  for (double a : apertures) std::printf(" %.0f° |", a);
  std::printf("\n|---|");
  for (std::size_t i = 0; i < apertures.size(); ++i) std::printf("---:|");
  std::printf("\n");
  std::vector<ChartSeries> bias_series, rmse_series;
  for (const auto& [m, name] : kCircles) {
    ChartSeries b{name, {}, {}}, r{name, {}, {}};
    std::printf("| %s |", name);
    for (double a : apertures) {
      CircleCase c;
      c.aperture_deg = a;
      const Stats s = circleStudy(m, c, 11);
      std::printf(" %s / %s / %s |", fmt(1e3 * s.bias(2), "%+.1f").c_str(),
                  fmt(1e3 * s.rmse(2), "%.1f").c_str(), nees(s.neesPerDof()).c_str());
      if (std::isfinite(s.bias(2))) b.x.push_back(a), b.y.push_back(1e3 * s.bias(2));
      if (std::isfinite(s.rmse(2)))
        r.x.push_back(a), r.y.push_back(std::min(100.0, 1e3 * s.rmse(2)));
    }
    std::printf("\n");
    bias_series.push_back(b);
    rmse_series.push_back(r);
  }
  chart(dir, "fitting-circle-bias.png",
        "Circle radius bias vs arc aperture (R 0.3 m, 30 readings, 5 mm)", "aperture [deg]",
        "radius bias [mm]", bias_series);
  chart(dir, "fitting-circle-rmse.png", "Circle radius RMSE vs arc aperture (clipped at 100 mm)",
        "aperture [deg]", "radius RMSE [mm]", rmse_series);
  std::printf(
      "\n![radius bias](images/fitting-circle-bias.png)\n\n![radius "
      "RMSE](images/fitting-circle-rmse.png)\n\n");

  // --- Circles over the number of readings, the noise and the range.
  struct Sweep {
    const char* title;
    const char* unit;
    std::vector<double> values;
    std::function<void(CircleCase&, double)> set;
  };
  const std::vector<Sweep> sweeps = {{"number of readings (90° arc, 5 mm)",
                                      "n",
                                      {5, 8, 12, 20, 40, 80},
                                      [](CircleCase& c, double v) { c.n = int(v); }},
                                     {"range noise (90° arc, 30 readings)",
                                      "sigma_r [mm]",
                                      {1, 3, 5, 10, 20},
                                      [](CircleCase& c, double v) { c.sigma = v / 1e3; }},
                                     {"range (90° arc, 30 readings, 5 mm)",
                                      "range [m]",
                                      {1, 2, 4, 8},
                                      [](CircleCase& c, double v) { c.range = v; }}};
  int chart_no = 0;
  for (const auto& sw : sweeps) {
    std::printf(
        "## Circles: %s\n\nCells: centre RMSE [mm] / radius RMSE [mm] / NEES per dof (failed "
        "fits).\n\n| fitter |",
        sw.title);
    for (double v : sw.values) std::printf(" %s %g |", sw.unit, v);
    std::printf("\n|---|");
    for (std::size_t i = 0; i < sw.values.size(); ++i) std::printf("---:|");
    std::printf("\n");
    std::vector<ChartSeries> ser;
    for (const auto& [m, name] : kCircles) {
      ChartSeries cs{name, {}, {}};
      std::printf("| %s |", name);
      for (double v : sw.values) {
        CircleCase c;
        sw.set(c, v);
        const Stats s = circleStudy(m, c, 23);
        const double centre = std::sqrt(s.rmse(0) * s.rmse(0) + s.rmse(1) * s.rmse(1));
        std::printf(" %s / %s / %s%s |", fmt(1e3 * centre, "%.1f").c_str(),
                    fmt(1e3 * s.rmse(2), "%.1f").c_str(), nees(s.neesPerDof()).c_str(),
                    s.failed ? (" (" + std::to_string(s.failed) + ")").c_str() : "");
        if (std::isfinite(centre)) cs.x.push_back(v), cs.y.push_back(std::min(200.0, 1e3 * centre));
      }
      std::printf("\n");
      ser.push_back(cs);
    }
    const std::string png = "fitting-circle-sweep-" + std::to_string(++chart_no) + ".png";
    chart(dir, png, std::string("Circle centre RMSE vs ") + sw.title + " (clipped at 200 mm)",
          sw.unit, "centre RMSE [mm]", ser);
    std::printf("\n![centre RMSE](images/%s)\n\n", png.c_str());
  }

  // --- Lines.
  const std::vector<int> ns = {5, 10, 20, 50, 100};
  for (double offset : {0.0, 3.0, 6.0}) {
    std::printf(
        "## Lines: 3 m away, normal at 30°, 2 m long, middle %.0f m along the line (incidence "
        "%.0f°), "
        "sigma_r = 10 mm\n\nCells: theta RMSE [mrad] / d RMSE [mm] / NEES per dof.\n\n| fitter |",
        offset, rad2deg(std::atan2(offset, 3.0)));
    for (int n : ns) std::printf(" n %d |", n);
    std::printf("\n|---|");
    for (std::size_t i = 0; i < ns.size(); ++i) std::printf("---:|");
    std::printf("\n");
    std::vector<ChartSeries> ser;
    for (const auto& [m, name] : kLines) {
      ChartSeries cs{name, {}, {}};
      std::printf("| %s |", name);
      for (int n : ns) {
        LineCase c;
        c.offset = offset;
        c.n = n;
        const Stats s = lineStudy(m, c, 37);
        std::printf(" %s / %s / %s |", fmt(1e3 * s.rmse(0), "%.2f").c_str(),
                    fmt(1e3 * s.rmse(1), "%.2f").c_str(), nees(s.neesPerDof()).c_str());
        if (std::isfinite(s.rmse(1)))
          cs.x.push_back(n), cs.y.push_back(std::min(50.0, 1e3 * s.rmse(1)));
      }
      std::printf("\n");
      ser.push_back(cs);
    }
    if (offset == 6.0) {
      chart(dir, "fitting-line-rmse.png", "Line d RMSE vs readings (incidence 63 deg)", "readings",
            "d RMSE [mm]", ser);
      std::printf("\n![line d RMSE](images/fitting-line-rmse.png)\n");
    }
    std::printf("\n");
  }

  // --- Ellipses.
  std::printf(
      "## Ellipses: arc aperture\n\nSemi-axes 0.5 and 0.3 m at 3 m, tilted 20°, 60 readings, "
      "sigma_r = 5 mm. Cells: centre error / a error / b error, each relative to its axis [%%] "
      "(RMSE), "
      "and NEES per dof (5 parameters) over the fits that offer a covariance; fits without one (a "
      "semi-axis "
      "uncertain by more than 4 %%, or no reference fit) are counted.\n\n"
      "| fitter | aperture | centre | a | b | NEES/dof | no covariance | failed |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|\n");
  using EM = EllipseFitter;
  for (auto method : {EM::halir_flusser, EM::gander_geometric, EM::range})
    for (double a : {90.0, 120.0, 135.0, 150.0, 180.0, 216.0, 270.0, 360.0}) {
      const Stats s = ellipseStudy(method, a, 60, 0.005, 53);
      const char* name = method == EM::halir_flusser      ? "Halíř–Flusser"
                         : method == EM::gander_geometric ? "Gander geometric"
                                                          : "range residuals (LM)";
      std::printf("| %s | %.0f° | %s | %s | %s | %s | %ld | %ld |\n", name, a,
                  fmt(100 * s.rmse(0), "%.2f").c_str(), fmt(100 * s.rmse(1), "%.2f").c_str(),
                  fmt(100 * s.rmse(2), "%.2f").c_str(), nees(s.neesPerDof()).c_str(), s.withheld,
                  s.failed);
    }
  std::printf("\n");
  std::printf(
      "## What the study says\n\n"
      "- **The range-residual LM fit is the one to use.** The LM fit (Núñez; from the algebraic "
      "circle)\n"
      "  minimises the readings' range residuals, the maximum-likelihood fit under range noise; "
      "Gander's\n"
      "  geometric fit minimises orthogonal distances, which under noise along the beams is biased "
      "by order\n"
      "  sigma^2 / rho, amplified on partial arcs (-21 mm in radius on a 90° arc of 0.3 m at 20 mm "
      "of noise\n"
      "  and 480 readings, a bias that does not fall with the number of readings; unit test\n"
      "  CircleFit.RangeResidualIsUnbiasedUnderRangeNoiseWhereOrthogonalDistanceIsNot). The LM "
      "fit's radius\n"
      "  bias is below 1.3 mm from 60° of arc on and its own covariance holds (NEES/dof 0.97–1.09) "
      "from 60°\n"
      "  of arc, 5 readings and up to 20 mm of noise, where the orthogonal fit's own covariance "
      "gave 1.57.\n"
      "  At 30° of arc the radius is not determined (RMSE 205 mm of 300): NEES/dof 1.26 there, the "
      "error\n"
      "  of the radius being skewed (1/curvature) beyond what a first-order covariance of (xc, yc, "
      "rho) can\n"
      "  follow.\n"
      "- **Gander's geometric fit** is as precise up to 120° of arc (RMSE within 11 %% of the LM "
      "fit's at\n"
      "  5 mm), less so on longer arcs (radius RMSE 0.6 against 0.4 mm from 180°), and its bias is "
      "what its\n"
      "  own covariance leaves out; the covariance it offers is its mean squared error about\n"
      "  the LM fit, as for the biased fitters below (NEES/dof 0.96–1.14 from 60°, 1.31 at 30°).\n"
      "- **Gander's algebraic fit shrinks** short arcs (-27 mm at 60°, -184 mm at 30°), and its "
      "error grows\n"
      "  with the noise faster than the geometric fits'. Its offered covariance is its mean "
      "squared error about\n"
      "  the LM fit and covers that bias wherever the LM fit's own covariance holds (the noise "
      "alone gave\n"
      "  NEES 1.2 to 7 here). On half a circle or more it equals the geometric fits. Use it as the "
      "LM fit's\n"
      "  start.\n"
      "- **Vandorpe and Guivant are not usable with few points either: they assume what a laser "
      "sees of the\n"
      "  object.** Vandorpe's centroid lies inside the circle on any arc short of a full one "
      "(radius -163 mm on\n"
      "  90°); Guivant's angular-width diameter needs the full silhouette between the two tangent "
      "rays (-17 mm\n"
      "  on 180°, -92 mm on 90°). Their cost is O(n) without iteration, which is their one "
      "advantage (bench/RESULTS.md);\n"
      "  the paper's advice to use them with few points holds only for small objects seen whole "
      "(legs, poles).\n"
      "  Propagating their noise alone gave NEES/dof of 10^3 to 10^23 (it says nothing of the "
      "bias); the\n"
      "  covariance they offer is their mean squared error about the LM fit, which holds "
      "(NEES/dof\n"
      "  0.95–1.14 from 60° of arc and up to 20 mm of noise; 1.13–1.19 at 30°). The pipeline uses "
      "the LM fit\n"
      "  unless asked otherwise.\n"
      "- **Lines: every fitter is within 2 %% of TLS** on these segments (normal at 30°, where "
      "neither\n"
      "  regression axis is degenerate; LRM regresses x on y for steep lines), and every "
      "covariance holds\n"
      "  (NEES/dof 0.90–1.05). Grazing incidence multiplies the d error about five times at 63° "
      "for all of\n"
      "  them, and their covariances follow it.\n"
      "- **Halíř–Flusser (Fitzgibbon's direct fit)** recovers an ellipse within 1.4 %% from 180° "
      "of arc and\n"
      "  within 0.7 %% at 216°; below 150° the direct fit is biased towards smaller ellipses — "
      "simple, one\n"
      "  eigenproblem, but only for arcs of half the ellipse or more. Gander's geometric fit, "
      "started from\n"
      "  it, roughly halves the errors on 90°–120° arcs (and fails to converge on 22 of 400 90° "
      "arcs),\n"
      "  matches it from 180° on, and takes about 5 µs on 50 readings, 6 times the direct fit\n"
      "  (bench/RESULTS.md).\n"
      "- **The range-residual ellipse fit** (LM on the readings' range residuals, the "
      "maximum-likelihood\n"
      "  fit under range noise, as for circles) is the most precise from 120° on (semi-axis a "
      "within 2.75 %%\n"
      "  at 150° against 3.32 %% for Gander's fit and 3.60 %% for the direct fit) and needs no "
      "angle per\n"
      "  reading: O(n) per step on five unknowns (7.6 µs with its covariance on 50 readings).\n"
      "- **Ellipse covariances.** The geometric and range-residual fits' sandwich covariances hold "
      "from 150°\n"
      "  of arc (NEES/dof 0.97–1.07). Below that a semi-axis is uncertain by more than 4 %% and "
      "the\n"
      "  first-order covariance is far from honest (NEES/dof 5 at 120°, 56 at 90°), so no "
      "covariance is\n"
      "  offered there: the fit is rejected as not determined and the pipeline keeps the circle. "
      "At 135°,\n"
      "  where the test passes about a third of the fits, it passes those that came out small, "
      "whose\n"
      "  estimated spread is small with them: NEES/dof 1.4–1.5 over those (8.5 over the three "
      "geometric\n"
      "  fits that pass). The direct fit's mean squared error about the range-residual fit holds "
      "from 150°\n"
      "  (1.01–1.02): that fit being the maximum-likelihood one, its error is uncorrelated with "
      "its\n"
      "  difference from the direct fit, so C + d d^T has no cross term to miss; about Gander's "
      "fit, which\n"
      "  is not efficient under range noise, the same sum was conservative on long arcs "
      "(0.79–0.90). A\n"
      "  laser sees at most half of a convex object, so arcs past 180° come only from several "
      "scans.\n");
  return 0;
}

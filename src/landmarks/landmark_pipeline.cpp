// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/landmarks/landmark_pipeline.h"

#include <stdexcept>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "scanfeat/fitting/circle_fitters.h"
#include "scanfeat/fitting/ellipse_fit.h"
#include "scanfeat/fitting/inscribed_angle.h"
#include "scanfeat/fitting/line_fit.h"
#include "scanfeat/fitting/line_fitters.h"
#include "scanfeat/fitting/two_line_split.h"
#include "scanfeat/fitting/fit_by_method.h"
#include "scanfeat/landmarks/corners.h"
#include "scanfeat/math.h"
#include "scanfeat/features/curvature_segmentation.h"

namespace scanfeat {

namespace {
// An end reading this many standard deviations off the line through the rest is an outlier
// (a Gaussian reading falls there with probability 6e-5).
constexpr double kOutlierSigmas = 4.0;
// A circle's rim reading of lower leverage is left out to first order; one of higher, by
// fitting the circle again. Above 0.8 the first-order residual of a short arc's rim reading
// can have the wrong sign (a 0.25 m post at 6 m, 9 readings: -4 cm against +10 cm refitted);
// 0.7 gives the refitted figures of docs/evaluation.md to within 0.05 in NEES.
constexpr double kLinearLeverage = 0.7;
// Beams between two lines' ends across which they may still meet at a real corner: the corner
// reading and one beside it lost to a dropout or a mixed pixel.
constexpr int kCornerGapBeams = 2;
// Chi-square, 2 dof, 0.99: two corner estimates of the same point.
constexpr double kSamePointChi2 = 9.21;
// Readings of no landmark between two lines' ends, each on one wall or the other, past which
// they may still meet at a real corner.
constexpr int kCornerWallReadings = 6;
// Readings of no piece that the test whether a wall goes on across a breakpoint looks past.
constexpr int kStrayReadings = 2;
// Readings past a line's end, left out of it where a piece boundary fell near a depth jump but
// still on it, that the edge test before a mixed pixel passes over to the wall's last reading.
constexpr int kLeftOutWallReadings = 3;
// Below this cosine of the incidence a beam runs too nearly along a line for the range at which
// it meets the line to be of use (84 deg).
constexpr double kMinIncidenceCos = 0.1;
// Readings of a small object's cluster that no landmark holds, beside its line, from which the
// line may be a round object's (LandmarkPipeline::markRoundObjectLines).
constexpr int kRoundObjectRemainder = 3;
// Reading k's |n . p| for a line of normal angle theta: its range times the sine of the angle
// between its beam and the line (0 along the line, the range when seen head-on).
double acrossBeam(const Scan& s, int k, double theta) {
  return std::fabs(s.x[k] * std::cos(theta) + s.y[k] * std::sin(theta));
}
// The unit normal (cosine, sine) of the line a LineResidual fits, from the products of its
// components, without trigonometry; its sign is arbitrary.
std::pair<double, double> normalOf(const LineResidual& w) {
  return {std::sqrt(w.cc), std::copysign(std::sqrt(w.ss), w.cs)};
}
// Standard normal distribution function.
double normalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }
// Posterior probability that a reading beside a depth jump is a mixed pixel, at prior `prior`
// (NoiseModel::mixed_pixel_probability): its range residual e against the surface it would
// belong to, of standard deviation sd, is normal for a true reading, and uniform over the jump
// beyond that surface, blurred by the noise, for a mixed one. Negative where there is no jump
// beyond the surface, no spread, or neither explains e.
double mixedPixelPosterior(double e, double sd, double jump, double prior) {
  if (!(jump > 0) || !(sd > 0)) return -1.0;
  const double true_like = std::exp(-0.5 * e * e / (sd * sd)) / (sd * std::sqrt(2.0 * kPi));
  const double mixed_like = normalCdf(e / sd) - normalCdf((e - jump) / sd);
  const double wm = prior * mixed_like / jump, wt = (1 - prior) * true_like;
  if (!(wm + wt > 0)) return -1.0;
  return wm / (wm + wt);
}
}  // namespace

LandmarkPipeline::LandmarkPipeline(const LandmarkParams& params) {
  const Status s = setParams(params);
  if (!s.ok()) throw std::invalid_argument(s.message);
}

Status LandmarkPipeline::setParams(const LandmarkParams& params) {
  Status s = params.validate();
  if (s.ok()) {
    params_ = params;
    chi2_table_.clear();
  }
  return s;
}

double LandmarkPipeline::chi2(int dof) const {
  if (dof <= 0) return 0.0;
  if (static_cast<int>(chi2_table_.size()) <= dof) {
    const int old = static_cast<int>(chi2_table_.size());
    chi2_table_.resize(std::max(dof + 1, 2 * old));
    for (int k = old; k < static_cast<int>(chi2_table_.size()); ++k)
      chi2_table_[k] = chiSquareQuantile(k, params_.lines.significance);
  }
  return chi2_table_[dof];
}

// Mean noise variance along a line's normal (given by cos^2, sin cos, sin^2 of its angle)
// over readings [first, last], plus the model variance, in O(1) from the prefix sums.
double LandmarkPipeline::meanLineVariance(int first, int last, double cc, double cs,
                                          double ss) const {
  const Scan& s = *scan_;
  const int a = first, b = last + 1;
  const double radial = cc * (s.scc[b] - s.scc[a]) + 2 * cs * (s.scs[b] - s.scs[a]) +
                        ss * ((b - a) - (s.scc[b] - s.scc[a]));
  const NoiseModel& nm = params_.noise;
  double var = nm.sigma_range * nm.sigma_range * radial;
  if (nm.sigma_bearing > 0) {
    const double tang =
        ss * (s.sxx[b] - s.sxx[a]) - 2 * cs * (s.sxy[b] - s.sxy[a]) + cc * (s.syy[b] - s.syy[a]);
    var += nm.sigma_bearing * nm.sigma_bearing * tang;
  }
  const double ms = params_.lines.model_sigma;
  return var / (b - a) + ms * ms;
}

// Range variance plus model variance: the residual variance of the circle and ellipse tests.
double LandmarkPipeline::rangeVariance() const {
  const double sr = params_.noise.sigma_range, ms = params_.lines.model_sigma;
  return sr * sr + ms * ms;
}

// Chi-square test of the line hypothesis on readings [first, last], in O(1): the residual
// sum of squares against the mean variance along the normal times the chi-square quantile.
bool LandmarkPipeline::lineConsistent(int first, int last) const {
  const int n = last - first + 1;
  if (n <= 2) return true;
  const LineResidual e = lineResidualFromScan(*scan_, first, last);
  if (!e.ok) return false;
  return e.rss <= meanLineVariance(first, last, e.cc, e.cs, e.ss) * chi2(n - 2);
}

// Model selection between a circle and a corner (two lines) on [first, last], O(n): the
// algebraic circle must pass the chi-square test (radial noise) and explain the readings at
// least as well as the best pair of lines, by the Bayesian information criterion.
bool LandmarkPipeline::circleBeatsTwoLines(int first, int last) const {
  const int n = last - first + 1;
  if (n < params_.circles.min_points) return false;
  double xc, yc, rho, rss;
  if (!circleFromScan(*scan_, first, last, xc, yc, rho, rss)) return false;
  if (rho < params_.circles.min_radius || rho > params_.circles.max_radius) return false;
  if (rss > rangeVariance() * chi2(n - 3)) return false;
  return noTwoLinesExplainBetter(first, last, rss);
}

// Does no pair of lines explain [first, last] better than a circle of residual sum of squares
// rss? Two lines have two more parameters (BIC penalty ln(n) each, in units of the variance).
bool LandmarkPipeline::noTwoLinesExplainBetter(int first, int last, double rss) const {
  const double n = static_cast<double>(last - first + 1);
  return bestTwoLineSplit(*scan_, first, last, rss - 2.0 * std::log(n) * rangeVariance(), true)
             .split < 0;
}

// CircleRules::fitted_selection: the circle-or-two-lines test again, with the fitted circle's
// residual instead of the algebraic one, where the algebraic circle passes the circle's test.
// Only readings in front of what lies beside them: a corner of two short faces is explained by
// a small circle about as well as a post is, but one of its ends lies in front of its
// neighbour. The iterative fit runs only where the algebraic circle has lost that test.
bool LandmarkPipeline::fittedCircleBeatsTwoLines(int first, int last, CircleFit* fit) const {
  using C = CurvatureSegmentationParams::Classifier;
  if (!params_.circles.fitted_selection || params_.segmentation.classifier != C::fit) return false;
  const int n = last - first + 1;
  if (n < params_.circles.min_points) return false;
  if (inFrontOfBeside(first, -1) < 0 || inFrontOfBeside(last, +1) < 0) return false;
  if (!noWiderThanACircle(first, last) || !algebraicCircleNear(first, last, 1.0)) return false;
  return circleConsistent(first, last, fit) &&
         noTwoLinesExplainBetter(first, last, fit->rms * fit->rms * n);
}

// A circle's rim reading beside a depth jump may be a mixed pixel: a range between the object
// and what lies behind it. It is the reading that fixes a short arc's circle most (the rim is
// where the range changes fastest with the centre), and the data cannot tell it from a true rim
// reading there. The circle stays the fit through every reading; its covariance is that of
// this fit about the mixture of the two hypotheses, the reading true (the fit's own) or mixed
// (the circle through the others, theta_0 and P_0), at the posterior probability w of the
// latter (prior NoiseModel::mixed_pixel_probability; the reading's residual against theta_0
// is normal for a true reading, and uniform over the depth jump, blurred by the noise, for a
// mixed one):
//   P = (1 - w) P + w (P_0 + d d^T),  d = theta - theta_0.
// Moving the estimate to the mixture's mean instead raised the circles' RMSE on every scene
// (docs/evaluation.md).
void LandmarkPipeline::weighMixedRims(const Piece& p) {
  const double prior = params_.noise.mixed_pixel_probability;
  // The leave-one-out below is that of the range residual's normal equations.
  if (!(prior > 0) || params_.circles.fit.residual != CircleFitOptions::Residual::range ||
      p.last - p.first < params_.circles.min_points)
    return;
  const Scan& s = *scan_;
  CircleFit& f = circle_fit_;
  const Eigen::Matrix3d Ai = f.jtj.inverse();  // the rims change the covariance, not jtj
  for (int side : {-1, +1}) {
    const int k = side < 0 ? p.first : p.last, nb = k + side;
    // A mixed pixel lies between two returns: the next reading on that side (beyond any beams
    // that gave none) must be farther. That reading may be in the same cluster: at 2 cm a post's
    // 14 cm step to the wall behind it at 6 m is no breakpoint.
    if (nb < 0 || nb >= static_cast<int>(s.readings()) || !(s.r[nb] > s.r[k])) continue;
    // The circle through the others (theta_0, P_0) and the reading's residual e against it,
    // with its standard deviation. To first order from this circle's normal equations: leaving
    // out reading k (residual e1, gradient J, leverage h = J^T A^-1 J) moves the circle by
    // A^-1 J e1 / (1 - h), and its residual there is e1 / (1 - h). A reading of high leverage
    // (a short arc's rim) moves it too far for that: there the circle is fitted again.
    const Eigen::Vector3d u(f.xc, f.yc, f.rho);
    Eigen::Vector3d J;
    const double e1 = circleRangeResidual(s.x[k], s.y[k], s.r[k], u, J);
    const double h = J.dot(Ai * J);
    const double cos_k = s.x[k] / s.r[k], sin_k = s.y[k] / s.r[k];
    Eigen::Vector3d d;  // theta_with - theta_without
    Eigen::Matrix3d cov0;
    double e, var_e;
    if (h < kLinearLeverage && Ai.allFinite()) {
      const double var_k = params_.noise.varianceAlongCS(s.r[k], cos_k, sin_k, J[0], J[1]);
      const Eigen::Matrix3d A0i = Ai + (Ai * J) * (Ai * J).transpose() / (1 - h);
      cov0 = A0i * (f.jtj * f.cov * f.jtj - var_k * J * J.transpose()) * A0i;
      d = -(Ai * J) * (e1 / (1 - h));
      e = e1 / (1 - h);
      var_e = var_k + J.dot(cov0 * J);
    } else {
      const int a = side < 0 ? p.first + 1 : p.first, n = p.last - p.first;
      const CircleFit g =
          fitCircleLMFrom(s.x.data() + a, s.y.data() + a, s.r.data() + a, s.phi.data() + a, n,
                          params_.noise, params_.circles.fit, &u);
      if (!g.status.ok() || !(g.rho >= params_.circles.min_radius) ||
          !(g.rho <= params_.circles.max_radius))
        continue;
      Eigen::Vector3d Jg;
      e = circleRangeResidual(s.x[k], s.y[k], s.r[k], {g.xc, g.yc, g.rho}, Jg);
      cov0 = g.cov;
      d = u - Eigen::Vector3d(g.xc, g.yc, g.rho);
      var_e =
          params_.noise.varianceAlongCS(s.r[k], cos_k, sin_k, Jg[0], Jg[1]) + Jg.dot(g.cov * Jg);
    }
    const double sd = std::sqrt(var_e), jump = s.r[nb] - (s.r[k] - e);
    const double w = mixedPixelPosterior(e, sd, jump, prior);
    if (!(w >= 0)) continue;
    f.cov = (1 - w) * f.cov + w * (cov0 + d * d.transpose());
  }
}

// A small object seen by a few readings far away: its arc is shallow (a 0.25 m post at 17 m,
// 6 readings: 8 cm deep), so its readings pass the line test (the caller's condition; where
// they fail it, the circle-or-two-lines test decides), but the circle explains them
// better than a line by more than its one more parameter can by chance (CircleRules::
// small_objects, 1 %): a circle. Where Akaike's criterion prefers the circle (an improvement of
// more than 2, the price of one more parameter) and that test does not, the readings lean to a
// circle without telling it: a line whose ends are not taken for edges (they are most often a
// post's rims, docs/evaluation.md), or, too short for a line, a circle at 5 % (below). Only a whole
// cluster in front of what lies beside it, as a post stands before its background, and no wider
// than the largest circle. At the edge of the field of view nothing is known of what lies beyond:
// there the other side must be in front, the cluster must hold two lines' readings (a glimpse of a
// few readings there is as often a corner cut by the view), and a circle not told is a plain line.
// An end reading on a sparse face at grazing incidence beyond is a box's corner, not a rim
// (CircleRules::skip_grazing_faces).
LandmarkPipeline::SmallObject LandmarkPipeline::smallObject(int first, int last, int cluster,
                                                            CircleFit* fit) const {
  constexpr double kMargin = 6.635;  // chi-square, 1 dof, 0.99
  constexpr double kAkaike = 2.0;
  if (!params_.circles.small_objects) return SmallObject::line;
  const Cluster& c = segmentation_.clusters[cluster];
  if (first != c.first || last != c.last) return SmallObject::line;
  const int n = last - first + 1;
  if (n < params_.circles.min_points) return SmallObject::line;
  const Scan& s = *scan_;
  const int before = inFrontOfBeside(first, -1), after = inFrontOfBeside(last, +1);
  if (before < 0 || after < 0 || before + after < 1) return SmallObject::line;
  const bool at_view_edge = before + after == 1;
  if (at_view_edge && n < 2 * params_.lines.min_points) return SmallObject::line;
  if (!noWiderThanACircle(first, last)) return SmallObject::line;
  if (endOnGrazingFace(first, last, cluster)) return SmallObject::line;
  const LineResidual line = lineResidualFromScan(s, first, last);
  // The circle's residual is not negative: a line this close needs no fit to lean either way.
  if (!line.ok || line.rss <= kAkaike * rangeVariance()) return SmallObject::line;
  // The algebraic circle must pass the circle's chi-square test first, as in the
  // circle-or-two-lines test: on a flat cluster it does not, and the iterative fit is not
  // needed to say no.
  if (!algebraicCircleNear(first, last, 1.0)) return SmallObject::line;
  if (!circleConsistent(first, last, fit)) return SmallObject::line;
  const double gain = (line.rss - fit->rms * fit->rms * n) / rangeVariance();
  if (at_view_edge) return gain > kMargin ? SmallObject::circle : SmallObject::line;
  if (gain > kMargin) return SmallObject::circle;
  if (!(gain > kAkaike)) return SmallObject::line;
  // Leaning to a circle, and shorter than a line may be: the choice is between the circle and
  // nothing. The circle where its gain is significant at 5 %: at Akaike's 2, short flat boards
  // became circles three times as often for 12 % more small posts (the test
  // ASmallPostTooShortForALineThatLeansToACircleIsACircle). Not by too few readings for a line
  // (a flat panel far away, 5 readings over half a metre, then gave 15 circles in 300).
  const auto [nc, ns] = normalOf(line);
  const double extent = std::fabs((s.x[last] - s.x[first]) * ns - (s.y[last] - s.y[first]) * nc);
  if (extent >= params_.lines.min_length) return SmallObject::round_line;
  constexpr double kSignificant = 3.841;  // chi-square, 1 dof, 0.95
  return gain > kSignificant ? SmallObject::circle : SmallObject::round_line;
}

// Is reading k in front of the beam beside it (step -1 or +1), which has no reading or a
// farther one: 1; at the edge of the field of view: 0; else -1.
int LandmarkPipeline::inFrontOfBeside(int k, int step) const {
  const Scan& s = *scan_;
  const int b = s.beam[k] + step;
  if (b < 0 || b >= static_cast<int>(s.beams())) return 0;
  if (!s.valid[b]) return 1;
  return s.r[k + step] > s.r[k] ? 1 : -1;  // readings are in beam order: beam b is k + step
}

// Could the fitted circle on [first, last] pass its test? The algebraic circle, O(1) from the
// prefix sums, is biased small on a short noisy arc, which its residual overstates: it is only
// asked for a radius within twice the largest and a residual within `margin` times the test's.
bool LandmarkPipeline::algebraicCircleNear(int first, int last, double margin) const {
  double xc, yc, rho, rss;
  return circleFromScan(*scan_, first, last, xc, yc, rho, rss) &&
         rho <= 2.0 * params_.circles.max_radius &&
         rss <= margin * rangeVariance() * chi2(last - first + 1 - 3);
}

// Readings [first, last] span no more than the largest circle's diameter.
bool LandmarkPipeline::noWiderThanACircle(int first, int last) const {
  const Scan& s = *scan_;
  return std::hypot(s.x[last] - s.x[first], s.y[last] - s.y[first]) <=
         2.0 * params_.circles.max_radius;
}

bool LandmarkPipeline::circleConsistent(int first, int last, CircleFit* out) const {
  const int n = last - first + 1;
  if (n < 3) return false;
  const Scan& s = *scan_;
  CircleFit f = fitCircleLM(s, first, last, params_.noise, params_.circles.fit);
  bool ok =
      f.status.ok() && f.rho >= params_.circles.min_radius && f.rho <= params_.circles.max_radius;
  if (ok) {
    double var = 0;
    for (int k = first; k <= last; ++k) {
      const double dx = s.x[k] - f.xc, dy = s.y[k] - f.yc, inv = 1.0 / std::sqrt(dx * dx + dy * dy);
      var += params_.noise.varianceAlongCS(s.r[k], s.x[k] / s.r[k], s.y[k] / s.r[k], dx * inv,
                                           dy * inv);
    }
    const double ms = params_.lines.model_sigma;
    const double rss = f.rms * f.rms * n;
    ok = rss <= (var / n + ms * ms) * chi2(n - 3);
  }
  // Readings on a solid object's far half cannot be seen (CircleRules::min_facing_cosine): a
  // circle through them is clutter that noise bent into an arc (docs/evaluation.md).
  const double min_cos = params_.circles.min_facing_cosine;
  if (ok && min_cos > -1.0 && f.xc * f.xc + f.yc * f.yc > f.rho * f.rho) {
    for (int k = first; k <= last && ok; ++k) {
      const double dx = s.x[k] - f.xc, dy = s.y[k] - f.yc;
      // cos of (reading - centre) against (sensor - reading) = -(reading).
      ok = -(dx * s.x[k] + dy * s.y[k]) >= min_cos * std::sqrt(dx * dx + dy * dy) * s.r[k];
    }
  }
  if (out) *out = f;
  return ok;
}

// Conic moments of the current cluster about its first reading, summed up to each corner
// candidate (the piece boundaries in raw_), which is where the unions tried start and end.
void LandmarkPipeline::prepareEllipseMoments(const Cluster& c) {
  const Scan& s = *scan_;
  conic_base_ = c.first;
  conic_prefix_.resize(raw_.size() + 1);
  ConicMoments sum;
  conic_prefix_[0] = sum;
  for (std::size_t i = 0; i < raw_.size(); ++i) {
    for (int k = raw_[i].first; k <= raw_[i].last; ++k)
      sum.add(s.x[k] - s.x[c.first], s.y[k] - s.y[c.first]);
    conic_prefix_[i + 1] = sum;
  }
}

// O(1) rejection of an ellipse on [first, last] of the current cluster from its algebraic
// (Halir-Flusser) ellipse by moments, before the O(n) fit. Every fitter starts from that fit
// and fails with it; the Halir-Flusser fitter reports it, so its size bounds (with round-off
// slack) are exact there, while the iterative fitters move the axes: for them only an ellipse
// twice too large or half too small is ruled out. The residual test uses Taubin's estimate of
// the Sampson residuals (within a factor of two of them on arcs, tested) with a margin: 4 times
// the chi-square bound on their sum, 16 for the iterative fitters, whose range residuals exceed
// the distances at oblique incidence. Short runs are left to the fit: it is as cheap.
bool LandmarkPipeline::ellipseRuledOut(int first, int last) const {
  constexpr int kShortRun = 64;
  const int n = last - first + 1;
  if (n <= kShortRun || conic_prefix_.size() != raw_.size() + 1) return false;
  // The run must start and end at piece boundaries (as every union the growing step tries).
  auto starts = std::lower_bound(raw_.begin(), raw_.end(), first,
                                 [](const Piece& p, int k) { return p.first < k; });
  auto ends = std::lower_bound(raw_.begin(), raw_.end(), last,
                               [](const Piece& p, int k) { return p.last < k; });
  if (starts == raw_.end() || starts->first != first || ends == raw_.end() || ends->last != last)
    return false;
  const Scan& s = *scan_;
  const EllipseFit g = fitEllipseHalirFlusser(
      conic_prefix_[ends - raw_.begin() + 1] - conic_prefix_[starts - raw_.begin()],
      s.x[conic_base_], s.y[conic_base_]);
  if (!g.status.ok()) return true;
  const bool exact = params_.circles.ellipse_method == EllipseFitter::halir_flusser;
  const double grow = exact ? 1 + 1e-6 : 2.0, shrink = exact ? 1 - 1e-6 : 0.5;
  const double margin = exact ? 4.0 : 16.0;
  return g.b < params_.circles.min_radius * shrink || g.a > params_.circles.max_radius * grow ||
         g.rms * g.rms * n > margin * rangeVariance() * chi2(n - 5);
}

// An ellipse explains [first, last]: the chi-square test of its (Sampson) residuals, and
// no worse than the best two lines, which have as many parameters. A run of more than
// kEllipseTestReadings readings (only dense scans have them) is tested on that many, evenly
// strided: the chi-square test with their count, the comparison with two lines by the mean
// squared residual, so that each test costs O(1) and a dense scan's search stays linear.
bool LandmarkPipeline::ellipseConsistent(int first, int last) const {
  constexpr int kEllipseTestReadings = 2048;
  const int n = last - first + 1;
  if (n < std::max(6, params_.circles.min_points)) return false;
  if (ellipseRuledOut(first, last)) return false;
  const Scan& s = *scan_;
  const double *x = s.x.data() + first, *y = s.y.data() + first, *r = s.r.data() + first,
               *phi = s.phi.data() + first;
  int m = n;
  if (n > kEllipseTestReadings) {
    const int stride = (n + kEllipseTestReadings - 1) / kEllipseTestReadings;
    m = (n + stride - 1) / stride;
    sample_xyrp_.resize(4 * static_cast<std::size_t>(m));
    double* out = sample_xyrp_.data();
    for (int i = 0, k = first; i < m; ++i, k += stride)
      out[i] = s.x[k], out[m + i] = s.y[k], out[2 * m + i] = s.r[k], out[3 * m + i] = s.phi[k];
    x = out, y = out + m, r = out + 2 * m, phi = out + 3 * m;
  }
  const EllipseFit e = fitEllipseBy(params_.circles.ellipse_method, x, y, r, phi, m);
  if (!e.status.ok() || e.b < params_.circles.min_radius || e.a > params_.circles.max_radius)
    return false;
  const double ms = e.rms * e.rms;
  return ms * m <= rangeVariance() * chi2(m - 5) &&
         bestTwoLineSplit(*scan_, first, last, ms * n, true).split < 0;
}

// Is [first, last] a curve by the chosen classifier (before the circle fit's own test)?
bool LandmarkPipeline::curveCandidate(int first, int last) const {
  using C = CurvatureSegmentationParams::Classifier;
  switch (params_.segmentation.classifier) {
    case C::fit: return circleBeatsTwoLines(first, last);
    case C::curvature:
      return last - first + 1 >= params_.circles.min_points &&
             isCurvePiece(profile_, first, last, params_.segmentation);
    case C::iav: {
      if (last - first + 1 < std::max(4, params_.circles.min_points)) return false;
      const Scan& s = *scan_;
      const InscribedAngleResult r =
          inscribedAngleVariance(s.x.data() + first, s.y.data() + first, last - first + 1);
      return r.status.ok() && r.shape == InscribedAngleResult::Shape::arc;
    }
  }
  return false;
}

// A stray reading at a cluster's end (a mixed pixel at a depth jump) breaks the line test:
// leave out up to max_end_outliers readings there if the rest is a line. Left-out readings
// belong to no piece. Ends inside a cluster are corners, handled by the junction refinement.
bool LandmarkPipeline::trimEnds(int first, int last, int cluster, int depth) {
  const int n = last - first + 1;
  const Cluster& c = segmentation_.clusters[cluster];
  const bool at_start = first == c.first, at_end = last == c.last;
  for (int drop = 1; drop <= params_.lines.max_end_outliers && n - drop >= params_.lines.min_points;
       ++drop) {
    if (at_start && lineConsistent(first + drop, last)) {
      classify(first + drop, last, cluster, depth + 1);
      return true;
    }
    if (at_end && lineConsistent(first, last - drop)) {
      classify(first, last - drop, cluster, depth + 1);
      return true;
    }
  }
  return false;
}

// Residual of reading k, in standard deviations, from the line through readings [a, b]
// (k outside them): sensor noise along the line's normal plus the model variance.
double LandmarkPipeline::endResidual(int k, int a, int b) const {
  return endResidual(k, lineFromScan(*scan_, a, b));
}

double LandmarkPipeline::endResidual(int k, const LineEstimate& e) const {
  const Scan& s = *scan_;
  if (!e.ok) return 0.0;
  const double c = std::cos(e.theta), sn = std::sin(e.theta);
  const double var =
      params_.noise.varianceAlongCS(s.r[k], s.x[k] / s.r[k], s.y[k] / s.r[k], c, sn) +
      params_.lines.model_sigma * params_.lines.model_sigma;
  return std::fabs(s.x[k] * c + s.y[k] * sn - e.d) / std::sqrt(var);
}

// Classify readings [first, last]: line if the line test passes, else curve if a circle
// explains it, else split at the reading farthest from the chord (end-point fit) and recurse.
void LandmarkPipeline::classify(int first, int last, int cluster, int depth) {
  if (last < first) return;
  Piece p;
  p.first = first;
  p.last = last;
  p.cluster = cluster;
  const int n = last - first + 1;
  const bool line = lineConsistent(first, last);
  const SmallObject small =
      line ? smallObject(first, last, cluster, &circle_fit_) : SmallObject::line;
  if (small == SmallObject::circle) {
    p.type = Piece::Type::curve;
    weighMixedRims(p);
    p.fit = static_cast<int>(circle_fits_.size());
    circle_fits_.push_back(circle_fit_);
  } else if (line) {
    // One stray reading at a cluster end (a mixed pixel) passes the sum-of-squares test of a
    // long line: test the end readings against the line through the others.
    const Cluster& c = segmentation_.clusters[cluster];
    const int m = params_.lines.max_end_outliers, need = params_.lines.min_points;
    int f = first, l = last;
    while (f == c.first && f - first < m && l - f >= need &&
           endResidual(f, f + 1, l) > kOutlierSigmas)
      ++f;
    while (l == c.last && last - l < m && l - f >= need &&
           endResidual(l, f, l - 1) > kOutlierSigmas)
      --l;
    if (f != first || l != last) {
      classify(f, l, cluster, depth + 1);
      return;
    }
    p.type = Piece::Type::line;
    p.round = small == SmallObject::round_line;
  } else if ((curveCandidate(first, last) ? circleConsistent(first, last, &circle_fit_)
                                          : fittedCircleBeatsTwoLines(first, last, &circle_fit_)) &&
             !endOnGrazingFace(first, last, cluster)) {
    p.type = Piece::Type::curve;
    weighMixedRims(p);
    p.fit = static_cast<int>(circle_fits_.size());
    circle_fits_.push_back(circle_fit_);
  } else if (params_.circles.ellipses && ellipseConsistent(first, last)) {
    p.type = Piece::Type::curve;  // no circle fit: reported as an ellipse
  } else if (trimEnds(first, last, cluster, depth)) {
    return;
  } else if (depth < params_.lines.max_split_depth && n >= 4) {
    // Split where two lines explain the piece best if both are lines (a corner the curvature
    // missed), else at the reading farthest from the chord (end-point fit).
    int best = bestTwoLineSplit(*scan_, first, last).split;
    if (best < 0 || !lineConsistent(first, best) || !lineConsistent(best + 1, last)) {
      const Scan& s = *scan_;
      const double ax = s.x[first], ay = s.y[first];
      const double dx = s.x[last] - ax, dy = s.y[last] - ay, len = std::sqrt(dx * dx + dy * dy);
      best = first + n / 2;
      if (len > 0) {
        double dmax = -1;
        for (int k = first + 1; k < last; ++k) {
          const double dist = std::fabs((s.x[k] - ax) * dy - (s.y[k] - ay) * dx) / len;
          if (dist > dmax) {
            dmax = dist;
            best = k;
          }
        }
      }
    }
    classify(first, best, cluster, depth + 1);
    classify(best + 1, last, cluster, depth + 1);
    return;
  }
  pieces_.push_back(p);
}

// A wall seen at grazing incidence: its readings lie far apart along it, each across a
// breakpoint from the last (the breakpoint test's incidence limit), in clusters too small for
// any landmark. A line that reaches its cluster's end grows over the readings beyond that no
// piece holds, one by one, while each is seen at grazing incidence (its beam within the
// breakpoint test's lambda plus 5 deg of the line) and lies on the line through the readings so
// far (within the outlier test's sigmas of its noise along the normal). A reading across a
// depth jump seen head-on, such as a mixed pixel, is not taken.
void LandmarkPipeline::extendAlongSparseReadings() {
  const Scan& s = *scan_;
  const int m = static_cast<int>(s.readings());
  used_.assign(m, 0);
  for (const Piece& p : pieces_)
    for (int k = p.first; k <= p.last; ++k) used_[k] = 1;
  const double grazing = std::sin(grazingLimit(params_.segmenter.breakpoints.lambda));
  auto takes = [&](int k, const Piece& p) {
    if (k < 0 || k >= m || used_[k]) return false;
    const LineEstimate e = lineFromScan(s, p.first, p.last);
    if (!e.ok || acrossBeam(s, k, e.theta) > grazing * s.r[k]) return false;
    return endResidual(k, e) <= kOutlierSigmas;
  };
  for (Piece& p : pieces_) {
    if (p.type != Piece::Type::line) continue;
    const Cluster& c = segmentation_.clusters[p.cluster];
    if (p.last == c.last)
      while (takes(p.last + 1, p)) used_[++p.last] = 1;
    if (p.first == c.first)
      while (takes(p.first - 1, p)) used_[--p.first] = 1;
  }
}

// Join adjacent line pieces whose union is still a line: splitting a piece that held a few
// readings of its neighbour leaves a sliver that belongs to the neighbour.
void LandmarkPipeline::mergeAdjacentLines(std::size_t begin) {
  std::size_t out = begin;
  for (std::size_t j = begin; j < pieces_.size(); ++j) {
    if (out > begin) {
      Piece& a = pieces_[out - 1];
      const Piece& b = pieces_[j];
      if (a.type == Piece::Type::line && b.type == Piece::Type::line && b.first == a.last + 1 &&
          lineConsistent(a.first, b.last)) {
        a.last = b.last;
        continue;
      }
    }
    pieces_[out++] = pieces_[j];
  }
  pieces_.resize(out);
}

// Move each split between two adjacent line pieces to where the two fits leave the least
// residual (the curvature peak can be off by a reading or two).
void LandmarkPipeline::refineJunctions(std::size_t begin) {
  const int radius = params_.lines.refine_radius;
  for (std::size_t j = begin; j + 1 < pieces_.size(); ++j) {
    Piece& a = pieces_[j];
    Piece& b = pieces_[j + 1];
    if (a.type != Piece::Type::line || b.type != Piece::Type::line || b.first != a.last + 1)
      continue;
    const int lo = std::max(a.first + 1, a.last - radius);
    const int hi = std::min(b.last - 2, a.last + radius);
    int best = a.last;
    double best_rss = lineResidualFromScan(*scan_, a.first, a.last).rss +
                      lineResidualFromScan(*scan_, b.first, b.last).rss;
    for (int k = lo; k <= hi; ++k) {
      const double rss = lineResidualFromScan(*scan_, a.first, k).rss +
                         lineResidualFromScan(*scan_, k + 1, b.last).rss;
      if (rss < best_rss) {
        best_rss = rss;
        best = k;
      }
    }
    a.last = best;
    b.first = best + 1;
  }
}

void LandmarkPipeline::fitPieces(Landmarks& out) {
  const Scan& s = *scan_;
  const int margin = params_.lines.corner_margin;
  fit_range_.clear();
  for (std::size_t j = 0; j < pieces_.size(); ++j) {
    Piece& p = pieces_[j];
    if (p.type == Piece::Type::line) {
      // Leave out the readings next to a corner with another line: they may belong to either.
      auto joined = [&](std::size_t o) {
        return pieces_[o].type == Piece::Type::line && pieces_[o].cluster == p.cluster;
      };
      const bool join_left = j > 0 && joined(j - 1) && pieces_[j - 1].last + 1 == p.first;
      const bool join_right =
          j + 1 < pieces_.size() && joined(j + 1) && pieces_[j + 1].first == p.last + 1;
      int first = p.first + (join_left ? margin : 0), last = p.last - (join_right ? margin : 0);
      auto accept = [&](const LineFit& f) {
        return f.status.ok() && f.n >= params_.lines.min_points &&
               f.length() >= params_.lines.min_length;
      };
      const auto method = params_.lines.method;
      auto lineFit = [&](int a, int b) {
        return fitLineBy(method, s.x.data() + a, s.y.data() + a, s.r.data() + a, s.phi.data() + a,
                         b - a + 1, params_.noise);
      };
      LineFit f;
      if (last - first + 1 >= 2) f = lineFit(first, last);
      if (!accept(f) && (first != p.first || last != p.last)) {
        // ... unless only the margin makes the line too short: then fit the whole piece.
        first = p.first;
        last = p.last;
        f = lineFit(first, last);
      }
      if (!accept(f)) continue;
      if (method != LineRules::Method::tls) {
        // The covariance through the chosen fitter itself.
        f = fitLineWithCovariance(method, s.x.data() + first, s.y.data() + first,
                                  s.r.data() + first, s.phi.data() + first, last - first + 1,
                                  params_.noise);
        if (!f.status.ok()) continue;
      }
      const int n = last - first + 1;
      LineSegment l;
      l.theta = f.theta;
      l.d = f.d;
      l.cov = f.cov;
      l.p0 = f.p0;
      l.p1 = f.p1;
      l.first = s.beam[first];
      l.last = s.beam[last];
      l.n = n;
      l.rms = f.rms;
      p.landmark = static_cast<int>(out.lines.size());
      out.lines.push_back(l);
      fit_range_.emplace_back(first, last);
    } else if (p.type == Piece::Type::curve) {
      const int n = p.last - p.first + 1;
      if (n < params_.circles.min_points) continue;
      CircleFit f;  // no circle fit: the piece is an ellipse (the BIC test below then takes it)
      f.status = Status::error(StatusCode::rejected, "no circle");
      f.rms = std::numeric_limits<double>::infinity();
      if (p.fit >= 0)
        f = circle_fits_[p.fit];
      else if (!params_.circles.ellipses)
        continue;
      const auto cm = params_.circles.method;
      if (cm != CircleRules::Method::lm && p.fit >= 0) {
        const double *x = s.x.data() + p.first, *y = s.y.data() + p.first;
        const double *r = s.r.data() + p.first, *ph = s.phi.data() + p.first;
        f = fitCircleWithCovariance(cm, x, y, r, ph, n, params_.noise, params_.circles.fit);
        if (!f.status.ok()) continue;
      }
      if (params_.circles.ellipses && n >= 6) {
        // An ellipse has two more parameters: it must lower the residual sum of squares by more
        // than the BIC penalty 2 ln(n) sigma^2.
        const double *x = s.x.data() + p.first, *y = s.y.data() + p.first;
        const double *r = s.r.data() + p.first, *ph = s.phi.data() + p.first;
        const auto em = params_.circles.ellipse_method;
        const double var = rangeVariance();
        // The covariance (a geometric fit) only for an ellipse that wins the test.
        EllipseFit e = fitEllipseBy(em, x, y, r, ph, n);
        const bool better =
            e.status.ok() &&
            e.rms * e.rms * n + 2.0 * std::log(static_cast<double>(n)) * var < f.rms * f.rms * n;
        if (better) e = fitEllipseWithCovariance(em, x, y, r, ph, n, params_.noise);
        if (better && e.status.ok() && e.cov.allFinite()) {
          EllipseSegment es;
          es.xc = e.xc;
          es.yc = e.yc;
          es.a = e.a;
          es.b = e.b;
          es.phi = e.phi;
          es.cov = e.cov;
          es.first = s.beam[p.first];
          es.last = s.beam[p.last];
          es.n = n;
          es.rms = e.rms;
          out.ellipses.push_back(es);
          continue;
        }
      }
      if (!f.status.ok()) continue;
      CircleSegment c;
      c.xc = f.xc;
      c.yc = f.yc;
      c.rho = f.rho;
      c.cov = f.cov;
      if (params_.circles.second_order_covariance && cm == CircleRules::Method::lm)
        c.cov = circleCovarianceOverItsUncertainty(s.x.data() + p.first, s.y.data() + p.first,
                                                   s.r.data() + p.first, n, params_.noise,
                                                   params_.circles.fit, {f.xc, f.yc, f.rho}, f.cov);
      c.first = s.beam[p.first];
      c.last = s.beam[p.last];
      c.n = n;
      c.rms = f.rms;
      p.landmark = static_cast<int>(out.circles.size());
      out.circles.push_back(c);
    }
  }
}

// Past the ends ga and gb of two lines la and lb that meet across a gap, the readings that lie
// on their walls (their wall's readings near the corner, parted from its line by no-returns or
// noise and too few for a line of their own): moves ga and gb to each wall's reading nearest
// the corner. On its wall means within the outlier test and seen at an incidence where the
// wall's readings, without noise, would not part by the breakpoint test (as the truth's walls
// are continuous): the spacing of neighbouring beams' readings on the wall,
// r sin(dphi) / sin(psi - dphi) at incidence psi, within the test's distance. At grazing
// incidence they part without noise too, and the truth's corner is virtual.
void LandmarkPipeline::nearestWallReadings(const LineSegment& la, const LineSegment& lb, int& ga,
                                           int& gb) const {
  const Scan& s = *scan_;
  LineEstimate ea, eb;
  ea.ok = eb.ok = true;
  ea.theta = la.theta, ea.d = la.d, eb.theta = lb.theta, eb.d = lb.d;
  const double lambda = params_.segmenter.breakpoints.lambda, inc = s.angle_increment;
  auto onWall = [&](int k, const LineEstimate& e) {
    if (endResidual(k, e) > kOutlierSigmas) return false;
    const double psi = std::asin(std::min(1.0, acrossBeam(s, k, e.theta) / s.r[k]));
    return psi > inc &&
           s.r[k] * std::sin(inc) / std::sin(psi - inc) <=
               adaptiveBreakpointThreshold(s.r[k], inc, lambda, params_.noise.sigma_range);
  };
  while (ga + 1 < gb && onWall(ga + 1, ea)) ++ga;
  while (gb - 1 > ga && onWall(gb - 1, eb)) --gb;
}

// The line of piece j and the next reported line, past at most kCornerWallReadings readings of
// no landmark that lie on one of the two (nearestWallReadings) but for at most kCornerGapBeams
// beams at the corner: sets that line's piece `nj` and the walls' readings nearest the corner,
// `ga` and `gb`.
bool LandmarkPipeline::meetPastWallReadings(const Landmarks& out, std::size_t j, std::size_t& nj,
                                            int& ga, int& gb) const {
  const Scan& s = *scan_;
  const Piece& a = pieces_[j];
  nj = j + 1;
  while (nj + 1 < pieces_.size() && pieces_[nj].landmark < 0 &&
         pieces_[nj].last - a.last <= kCornerWallReadings)
    ++nj;
  const Piece& w = pieces_[nj];
  if (w.type != Piece::Type::line || w.landmark < 0 || w.first - a.last - 1 > kCornerWallReadings)
    return false;
  ga = a.last, gb = w.first;
  nearestWallReadings(out.lines[a.landmark], out.lines[w.landmark], ga, gb);
  // What is left between them (a mixed pixel or a dropout at the corner) spans at most
  // kCornerGapBeams beams.
  return s.beam[gb] - s.beam[ga] <= kCornerGapBeams + 1;
}

// A small object read as a line and a remainder: its cluster stands in front of what lies
// beside it, is no wider than the largest circle, holds at least kRoundObjectRemainder readings
// that no landmark holds, and a circle through its readings (a stray one or two of no landmark
// at its ends left out) passes the circle's test. Noise made a round object's readings look
// like a line and a few more (a 0.25 m post at 5.6 m, 10 readings at 2 cm: two lines leave 1.1
// variances, the circle 7.6; docs/evaluation.md). The line stays, but as a round line
// (Piece::round): no virtual corner and no edges. Also indexes the lines' pieces and round
// flags for the corners and edges.
void LandmarkPipeline::markRoundObjectLines(const Landmarks& out) {
  const int m = params_.lines.max_end_outliers;
  for (std::size_t i = 0; i < pieces_.size();) {
    // The pieces of one cluster are consecutive; lo and hi bound the readings landmarks hold.
    std::size_t e = i;
    int held = 0, lo = -1, hi = -1;
    bool has_line = false;
    for (; e < pieces_.size() && pieces_[e].cluster == pieces_[i].cluster; ++e) {
      const Piece& p = pieces_[e];
      if (p.landmark < 0) continue;
      held += p.last - p.first + 1;
      has_line = has_line || p.type == Piece::Type::line;
      if (lo < 0) lo = p.first;
      hi = p.last;
    }
    const Cluster& c = segmentation_.clusters[pieces_[i].cluster];
    const bool round = has_line && inFrontOfBeside(c.first, -1) > 0 &&
                       inFrontOfBeside(c.last, +1) > 0 && noWiderThanACircle(c.first, c.last);
    // Up to max_end_outliers readings of no landmark at either end (a mixed pixel) may be left
    // out of the circle, as the line test leaves them out of a line; fewest first.
    bool found = false;
    for (int drop = 0; round && !found && drop <= 2 * m; ++drop)
      for (int a = std::max(0, drop - m); !found && a <= std::min(drop, m); ++a) {
        const int f = c.first + a, l = c.last - (drop - a);
        found = f <= lo && l >= hi && (l - f + 1) - held >= kRoundObjectRemainder &&
                algebraicCircleNear(f, l, 4.0) && circleConsistent(f, l, nullptr);
      }
    if (found)
      for (std::size_t j = i; j < e; ++j)
        if (pieces_[j].type == Piece::Type::line) pieces_[j].round = true;
    i = e;
  }
  round_lines_.assign(out.lines.size(), 0);
  line_piece_.assign(out.lines.size(), -1);
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    const Piece& p = pieces_[i];
    if (p.type != Piece::Type::line || p.landmark < 0) continue;
    round_lines_[p.landmark] = p.round;
    line_piece_[p.landmark] = static_cast<int>(i);
  }
}

void LandmarkPipeline::findRealCorners(Landmarks& out) {
  real_pairs_.clear();
  const Scan& s = *scan_;
  const auto& rules = params_.corners;
  for (std::size_t j = 0; j + 1 < pieces_.size(); ++j) {
    const Piece& a = pieces_[j];
    if (a.type != Piece::Type::line || a.landmark < 0) continue;
    // The next piece in the same cluster; or the next reported one, past at most
    // kCornerGapBeams beams that gave no reading or readings of no landmark (a dropout or a
    // mixed pixel at the corner), each line's end then near the corner.
    std::size_t nj = j + 1;
    while (nj + 1 < pieces_.size() && pieces_[nj].landmark < 0 &&
           s.beam[pieces_[nj].last] - s.beam[a.last] <= kCornerGapBeams)
      ++nj;
    int ga = a.last, gb = pieces_[nj].first;  // the walls' readings nearest the corner
    bool adjacent = false, across = false;
    if (pieces_[nj].type == Piece::Type::line && pieces_[nj].landmark >= 0) {
      adjacent = nj == j + 1 && a.cluster == pieces_[nj].cluster && gb == a.last + 1;
      across = !adjacent && s.beam[gb] - s.beam[a.last] <= kCornerGapBeams + 1;
    }
    // Or past readings of no landmark that lie on one wall or the other. Across a gap, the
    // walls' nearest readings to the corner are those past the lines' ends that lie on them.
    if (!adjacent && !across) {
      if (!meetPastWallReadings(out, j, nj, ga, gb)) continue;
      across = true;
    } else if (across) {
      nearestWallReadings(out.lines[a.landmark], out.lines[pieces_[nj].landmark], ga, gb);
    }
    const Piece& b = pieces_[nj];
    const LineSegment& la = out.lines[a.landmark];
    const LineSegment& lb = out.lines[b.landmark];
    const double delta = lineDirectionDifference(la.theta, lb.theta);
    if (delta < rules.min_angle || delta > rules.max_angle) continue;
    Corner c;
    if (!cornerFromLines(la, lb, CornerType::real, c)) continue;
    // The intersection near the junction: within the distance of the walls' readings' midpoint,
    // or for adjacent pieces within half their spacing (plus 3 sigma), since they meet between
    // them; along a wall at grazing incidence, or across a dropout at the corner, those lie
    // farther apart than twice the distance. (Across a gap the spacing may be a depth jump.)
    const double jx = 0.5 * (s.x[ga] + s.x[gb]), jy = 0.5 * (s.y[ga] + s.y[gb]);
    const double spacing = std::hypot(s.x[gb] - s.x[ga], s.y[gb] - s.y[ga]);
    const double three_sigma = 3.0 * params_.noise.sigma_range;
    const double junction_reach =
        adjacent ? std::max(rules.real_max_distance, 0.5 * spacing + three_sigma)
                 : rules.real_max_distance;
    if (std::hypot(c.x - jx, c.y - jy) > junction_reach) continue;
    // Across a gap each wall's nearest reading lies near the corner too: within the distance,
    // or no farther than the other wall's nearest reading is (plus 3 sigma), so that the corner
    // lies in the gap; at grazing incidence one beam spans more than the distance.
    const double reach = std::max(rules.real_max_distance, spacing + three_sigma);
    if (across && (std::hypot(c.x - s.x[ga], c.y - s.y[ga]) > reach ||
                   std::hypot(c.x - s.x[gb], c.y - s.y[gb]) > reach))
      continue;
    c.line_a = a.landmark;
    c.line_b = b.landmark;
    out.corners.push_back(c);
    real_pairs_.emplace_back(a.landmark, b.landmark);
  }
}

void LandmarkPipeline::findVirtualCorners(Landmarks& out) {
  const auto& rules = params_.corners;
  if (!rules.virtual_corners) return;
  const int nl = static_cast<int>(out.lines.size());
  const double vmax2 = rules.virtual_max_distance * rules.virtual_max_distance;
  const double dd2 = rules.dedup_distance * rules.dedup_distance;
  const std::size_t n_real = out.corners.size();
  auto near_end = [&](const LineSegment& l, const Eigen::Vector2d& q) {
    return std::min((l.p0 - q).squaredNorm(), (l.p1 - q).squaredNorm()) <= vmax2;
  };
  for (int i = 0; i < nl; ++i)
    for (int j = i + 1; j < nl; ++j) {
      // A round object's line is not a wall whose extension means anything.
      if (round_lines_[i] || round_lines_[j]) continue;
      bool is_real = false;
      for (std::size_t k = 0; k < n_real && !is_real; ++k)
        is_real = (real_pairs_[k].first == i && real_pairs_[k].second == j) ||
                  (real_pairs_[k].first == j && real_pairs_[k].second == i);
      if (is_real) continue;
      const LineSegment& a = out.lines[i];
      const LineSegment& b = out.lines[j];
      const double delta = lineDirectionDifference(a.theta, b.theta);
      if (delta < rules.min_angle || delta > rules.max_angle) continue;
      // The cheap gate first, the covariance only for accepted pairs.
      const auto [c1, s1] = line_cs_[i];
      const auto [c2, s2] = line_cs_[j];
      const double sn = s2 * c1 - c2 * s1;  // sin(theta_b - theta_a), non-zero past the angle gate
      const Eigen::Vector2d q((a.d * s2 - b.d * s1) / sn, (b.d * c1 - a.d * c2) / sn);
      if (!near_end(a, q) || !near_end(b, q)) continue;
      Corner c;
      if (!cornerFromLines(a, b, CornerType::virtual_corner, c)) continue;
      if (rules.virtual_max_sigma > 0 && positionSigma(c) > rules.virtual_max_sigma) continue;
      // A duplicate of an earlier corner: nearer than the distance, or the same point by their
      // position covariances (a short wall's line, tilted by its noise, meets another a little
      // beside their real corner).
      bool dup = false;
      for (std::size_t k = 0; k < out.corners.size() && !dup; ++k) {
        const Corner& o = out.corners[k];
        const double dx = c.x - o.x, dy = c.y - o.y, d2 = dx * dx + dy * dy;
        const double sxx = c.cov(0, 0) + o.cov(0, 0), syy = c.cov(1, 1) + o.cov(1, 1),
                     sxy = c.cov(0, 1) + o.cov(0, 1);
        // d^T S^-1 d >= |d|^2 / trace S: most pairs are told apart without the inverse.
        dup = d2 < dd2 || (d2 < kSamePointChi2 * (sxx + syy) &&
                           syy * dx * dx - 2 * sxy * dx * dy + sxx * dy * dy <
                               kSamePointChi2 * (sxx * syy - sxy * sxy));
      }
      if (dup) continue;
      c.line_a = i;
      c.line_b = j;
      out.corners.push_back(c);
    }
}

// The index of the accepted cluster that holds reading o, or -1 (a reading of a cluster too small
// to accept is in none): the clusters are in scan order and do not overlap.
int LandmarkPipeline::clusterOf(int o) const {
  const auto& cs = segmentation_.clusters;
  const auto it = std::upper_bound(cs.begin(), cs.end(), o,
                                   [](int k, const Cluster& x) { return k < x.first; });
  return it == cs.begin() || std::prev(it)->last < o ? -1 : static_cast<int>(it - cs.begin()) - 1;
}

// Whether a piece holds reading o: the pieces are in scan order and do not overlap.
bool LandmarkPipeline::heldByPiece(int o) const {
  const auto it = std::lower_bound(pieces_.begin(), pieces_.end(), o,
                                   [](const Piece& p, int k) { return p.last < k; });
  return it != pieces_.end() && it->first <= o;
}

// The line goes on at reading o: within the distance, or within 3 sigma of where the line
// predicts it (the line's uncertainty there and the reading's noise along its normal).
// (c, sn) are the cosine and sine of the line's theta.
bool LandmarkPipeline::lineGoesOnAt(const LineSegment& line, double c, double sn, int o) const {
  const Scan& s = *scan_;
  const double off = std::fabs(s.x[o] * c + s.y[o] * sn - line.d);
  const Eigen::Vector2d J(-s.x[o] * sn + s.y[o] * c, -1.0);
  const double var = J.dot(line.cov * J) +
                     params_.noise.varianceAlongCS(s.r[o], s.x[o] / s.r[o], s.y[o] / s.r[o], c, sn);
  return off <= params_.edges.same_line_distance || off * off <= 9.0 * var;
}

// A mixed pixel (a range between a wall's and what lies behind it) past the end k of a line
// inside its cluster, step -1 or +1 along the scan: the wall's last reading is the edge, though
// the line does not reach a breakpoint. Either the mixed pixel is the cluster's last reading,
// before a breakpoint to a farther one, or it splits the depth jump into two steps that are each
// too small for a breakpoint, and the wall and what lies behind it share a cluster; then the
// jump over it must exceed what the breakpoint test allows between neighbouring beams. The
// wall's last reading may have been left out of the line (a piece boundary falls there). The
// mixed pixel is held by no other landmark and lies off the line, as does the farther reading.
// Returns the wall's last reading, or -1.
int LandmarkPipeline::edgeBeforeMixedPixel(int piece, const LineSegment& line, double c, double sn,
                                           int k, int step, const Cluster& cl,
                                           double breakpoint_factor) const {
  if (!(params_.noise.mixed_pixel_probability > 0)) return -1;  // a sensor without them
  const Scan& s = *scan_;
  const int m = static_cast<int>(s.readings());
  auto next = [&](int o) {  // reading o + step, if it lies on the next beam
    const int q = o + step;
    return q >= 0 && q < m && std::abs(s.beam[q] - s.beam[o]) == 1 ? q : -1;
  };
  auto inCluster = [&](int o) { return o >= cl.first && o <= cl.last; };
  // On ranges alone first: the wall's last reading, at most kLeftOutWallReadings past k, is
  // followed by two rises in a row that together come near the breakpoint test's distance (a
  // breakpoint after the first rise, or a jump over both beyond it). Most line ends inside a
  // cluster are corners or walls going on, with none.
  const double three_sigma = 3.0 * params_.noise.sigma_range;
  bool rises = false;
  for (int j = k, hops = 0; hops <= kLeftOutWallReadings && !rises; ++hops) {
    const int a = next(j), b = a >= 0 ? next(a) : -1;
    if (!inCluster(a) || b < 0) break;
    rises = s.r[j] < s.r[a] && s.r[a] < s.r[b] &&
            s.r[b] - s.r[j] > 0.9 * (s.r[j] * breakpoint_factor + three_sigma);
    j = a;
  }
  if (!rises) return -1;
  // Whether a landmark's piece other than the line's holds reading q, for q moving away from
  // the line's piece (the pieces are in scan order and do not overlap).
  int j = piece;
  const int np = static_cast<int>(pieces_.size());
  auto heldByOther = [&](int q) {
    while (j >= 0 && j < np && (step > 0 ? pieces_[j].last < q : pieces_[j].first > q)) j += step;
    return j >= 0 && j < np && j != piece && pieces_[j].first <= q && q <= pieces_[j].last &&
           pieces_[j].landmark >= 0;
  };
  int f = k;
  for (int hops = 0; hops < kLeftOutWallReadings; ++hops) {
    const int q = next(f);
    if (!inCluster(q) || !lineGoesOnAt(line, c, sn, q) || heldByOther(q)) break;
    f = q;
  }
  // The ranges first, then the pieces and the line.
  const int mixed = next(f), back = mixed >= 0 ? next(mixed) : -1;
  if (!inCluster(mixed) || back < 0 || !(s.r[f] < s.r[mixed] && s.r[mixed] < s.r[back])) return -1;
  if (heldByOther(mixed) || lineGoesOnAt(line, c, sn, mixed) || lineGoesOnAt(line, c, sn, back))
    return -1;
  const double jump = s.r[back] - s.r[f];
  if (inCluster(back) && !(jump > s.r[f] * breakpoint_factor + three_sigma)) return -1;
  // Behind a wall's edge the range levels off (the next step within a quarter of the jump, or
  // the noise of two readings); along a wall that turns away from the beams at a convex corner
  // it goes on growing by steps like the last. A lone no-return beyond is passed over.
  int beyond = back + step;
  if (beyond < 0 || beyond >= m || std::abs(s.beam[beyond] - s.beam[back]) > 2) beyond = -1;
  return beyond < 0 || std::fabs(s.r[beyond] - s.r[back]) <
                           std::max(0.25 * jump, 3.0 * std::sqrt(2.0) * params_.noise.sigma_range)
             ? f
             : -1;
}

// Is the end reading k of a line (c, sn: the cosine and sine of its theta) the first reading of a
// face that turns away from it at a convex corner, seen at grazing incidence (a door recess's
// side), rather than the end of a wall before an occlusion (EdgeRules::skip_grazing_faces)?
// Then its breakpoint is the face's own spacing, the face is too sparse for a line, and the
// corner is no edge. Three readings beyond (step -1 or +1 along the scan, across at most one
// no-return each) must step away from the sensor, within the breakpoint test's grazing limit of
// the face through the first and the last of them, and k and the middle one must lie on that face
// (chi-square, 2 dof, 1 %, on their noise along its normal). Along a face at grazing incidence that
// noise is the range noise times the small sine of the beams' angle to it, so a wall's end and a
// mixed pixel beside it fall on the line of the background behind only by chance; with two
// readings beyond instead of three they did in 20 of the laboratory's 280 edges at 2 cm. Last,
// beam k must have hit the face: the face meets the line on the line's side of beam k, or within
// one standard deviation of the face's position there. The other way beam k hit the wall, and
// the wall's end is an edge (a margin of 0 kept four false positives, one of 2 sigma lost a true
// edge, docs/evaluation.md).
bool LandmarkPipeline::grazingFaceBeyond(const LineSegment& line, double c, double sn, int k,
                                         int step) const {
  if (!params_.edges.skip_grazing_faces) return false;
  GrazingFace f;
  if (!grazingFaceThrough(k, step, f)) return false;
  // The corner, and its distance from beam k, positive on the line's side.
  const double along = c * f.fx + sn * f.fy;
  if (std::fabs(along) < 1e-9) return false;
  const Scan& s = *scan_;
  const double u = (line.d - (c * s.x[f.a] + sn * s.y[f.a])) / along;
  const double cx = s.x[f.a] + u * f.fx, cy = s.y[f.a] + u * f.fy;
  const double lateral = (s.x[k] * cy - s.y[k] * cx) / s.r[k] * -step;
  return lateral > -std::sqrt(f.variance(u / f.len));
}

// CircleRules::skip_grazing_faces: is an end of the curve candidate [first, last] of `cluster`,
// in front of what lies beyond it, a box's corner whose side runs away at grazing incidence? Its
// end reading and the three beyond lie on one face (grazingFaceThrough), and that face's
// readings lie across breakpoints from each other: its side is too sparse for a line, and the
// end reading, farther than the front's, looks like a rim (a car's corner 24 m away, its side's
// readings a metre apart). Behind a post's rim such a face would have to pass through the rim
// reading within the small noise along a grazing face's normal.
bool LandmarkPipeline::endOnGrazingFace(int first, int last, int cluster) const {
  if (!params_.circles.skip_grazing_faces) return false;
  const Cluster& c = segmentation_.clusters[cluster];
  auto own = [&](int o) {  // reading o's cluster; one in none is its own
    const int i = clusterOf(o);
    return i < 0 ? -1 - o : i;
  };
  auto sparseFace = [&](int k, int step) {
    GrazingFace f;
    if (inFrontOfBeside(k, step) <= 0 || !grazingFaceThrough(k, step, f)) return false;
    const int cm = own(f.mid);
    return own(f.a) != cm && cm != own(f.b);
  };
  return (first == c.first && sparseFace(first, -1)) || (last == c.last && sparseFace(last, +1));
}

// Do reading k and the three readings beyond it (step -1 or +1 along the scan, across at most
// one no-return each) lie on one face that steps away from the sensor at grazing incidence (the
// test of grazingFaceBeyond without the line)? Fills the face through the first and the last
// readings beyond.
bool LandmarkPipeline::grazingFaceThrough(int k, int step, GrazingFace& f) const {
  const Scan& s = *scan_;
  const int m = static_cast<int>(s.readings());
  int q[4] = {k, -1, -1, -1};
  for (int i = 1; i < 4; ++i) {
    const int o = q[i - 1] + step;
    if (o < 0 || o >= m || std::abs(s.beam[o] - s.beam[q[i - 1]]) > 2 || !(s.r[q[i - 1]] < s.r[o]))
      return false;
    q[i] = o;
  }
  f.a = q[1];
  f.mid = q[2];
  f.b = q[3];
  const int a = f.a, b = f.b;
  f.len = std::hypot(s.x[b] - s.x[a], s.y[b] - s.y[a]);
  f.fx = (s.x[b] - s.x[a]) / f.len;
  f.fy = (s.y[b] - s.y[a]) / f.len;
  const double nx = -f.fy, ny = f.fx;
  const double grazing = std::sin(grazingLimit(params_.segmenter.breakpoints.lambda));
  auto var = [&](int o) {
    return params_.noise.varianceAlongCS(s.r[o], s.x[o] / s.r[o], s.y[o] / s.r[o], nx, ny);
  };
  f.var_a = var(a);
  f.var_b = var(b);
  double chi = 0;
  for (int o : {k, q[2]}) {
    if (std::fabs(s.x[o] * f.fy - s.y[o] * f.fx) > grazing * s.r[o]) return false;
    const double dx = s.x[o] - s.x[a], dy = s.y[o] - s.y[a];
    const double e = dx * nx + dy * ny;
    chi += e * e / (var(o) + f.variance((dx * f.fx + dy * f.fy) / f.len));
  }
  constexpr double kChi2TwoDof = 9.21;  // 0.99
  return chi <= kChi2TwoDof;
}

// Is the end reading k of a line over readings [first, last], across a breakpoint from a farther
// reading on the next beam (step -1 or +1 along the scan), more likely a mixed pixel than the
// wall's (EdgeRules::skip_mixed_end)? Only a reading beyond the line (c, sn: the cosine and sine
// of its theta) is asked; its range residual is taken against the line through the others. The
// line's end test leaves out only a reading kOutlierSigmas off; beside a jump of half a metre
// one 2.6 sigma beyond the wall is already more likely mixed at the default prior. No-returns
// beyond are no second surface to mix with.
bool LandmarkPipeline::mixedLineEnd(const LineSegment& line, double c, double sn, int k, int step,
                                    int first, int last) const {
  const double prior = params_.noise.mixed_pixel_probability;
  if (!params_.edges.skip_mixed_end || !(prior > 0)) return false;
  const Scan& s = *scan_;
  const int m = static_cast<int>(s.readings()), other = k + step, prev = k - step;
  if (other < 0 || other >= m || std::abs(s.beam[other] - s.beam[k]) != 1 || !(s.r[other] > s.r[k]))
    return false;
  if (prev < first || prev > last || std::abs(s.beam[prev] - s.beam[k]) != 1) return false;
  if (!(s.x[k] * c + s.y[k] * sn > line.d)) return false;
  // The line through the others from the prefix sums: its normal turned away from the sensor,
  // through the centroid.
  const int a = step > 0 ? first : first + 1, b = step > 0 ? last - 1 : last;
  const LineResidual w = lineResidualFromScan(s, a, b);
  if (!w.ok) return false;
  const double n = b - a + 1, mx = (s.sx[b + 1] - s.sx[a]) / n, my = (s.sy[b + 1] - s.sy[a]) / n;
  auto [nc, ns] = normalOf(w);
  if (nc * mx + ns * my < 0) nc = -nc, ns = -ns;
  const double d = nc * mx + ns * my;
  const double bc = s.x[k] / s.r[k], bs = s.y[k] / s.r[k];
  const double cos_in = bc * nc + bs * ns;  // of the incidence: the beam along the normal
  if (!(cos_in > kMinIncidenceCos)) return false;
  const double expected = d / cos_in;  // where the beam meets the line
  // The reading's noise and the line's uncertainty there (the reported line's covariance) along
  // the normal, in range over the incidence.
  const Eigen::Vector2d J(-s.x[k] * sn + s.y[k] * c, -1.0);
  const double ms = params_.lines.model_sigma;
  const double var =
      params_.noise.varianceAlongCS(s.r[k], bc, bs, nc, ns) + J.dot(line.cov * J) + ms * ms;
  const double sd = std::sqrt(var) / cos_in, jump = s.r[other] - expected;
  return mixedPixelPosterior(s.r[k] - expected, sd, jump, prior) > 0.5;
}

// Edges: the end reading of a line that is a cluster end, nearer than the reading on the
// other side of the breakpoint or next to a no-return beam, not at the scan's angular
// limits, and not continued by the other side on the same line; or, inside its cluster, the
// wall's last reading before a mixed pixel.
void LandmarkPipeline::findEdges(Landmarks& out) {
  if (!params_.edges.enabled) return;
  const Scan& s = *scan_;
  const int m = static_cast<int>(s.readings());
  const int last_beam = static_cast<int>(s.beams()) - 1;
  // sin(dphi) / sin(lambda - dphi) of the breakpoint test between neighbouring beams.
  const double lambda = params_.segmenter.breakpoints.lambda, inc = s.angle_increment;
  const double breakpoint_factor = std::sin(inc) / std::sin(lambda - inc);

  auto emit = [&](int k, const LineSegment& line, std::size_t li) {
    Edge e = edgeAtReading(s.r[k], s.phi[k], line, params_.noise);
    e.index = s.beam[k];
    e.line = static_cast<int>(li);
    out.edges.push_back(e);
  };
  for (std::size_t li = 0; li < out.lines.size(); ++li) {
    if (round_lines_[li]) continue;
    const LineSegment& line = out.lines[li];
    const auto [ct, st] = line_cs_[li];
    const auto [first, last] = fit_range_[li];
    for (int side = 0; side < 2; ++side) {
      const int k = side == 0 ? first : last;
      const int step = side == 0 ? -1 : 1;
      // The cluster of reading k: its piece's, unless the piece grew past it along sparse
      // readings (lines.extend_grazing).
      const Cluster* cl = nullptr;
      if (line_piece_[li] >= 0) {
        const Cluster& c = segmentation_.clusters[pieces_[line_piece_[li]].cluster];
        if (k >= c.first && k <= c.last) cl = &c;
      }
      if (!cl) {
        const int i = clusterOf(k);
        if (i >= 0) cl = &segmentation_.clusters[i];
      }
      if (!cl) continue;
      // Inside its cluster, only before a mixed pixel. Otherwise the line must reach its
      // cluster's end, so that the neighbour reading lies across a breakpoint. (A line whose end
      // reading was left out as an outlier does not: that reading may be a glimpse of the next
      // surface, and the breakpoint is not the line's.)
      if (side == 0 ? cl->first != k : cl->last != k) {
        const int f = line_piece_[li] < 0 ? -1
                                          : edgeBeforeMixedPixel(line_piece_[li], line, ct, st, k,
                                                                 step, *cl, breakpoint_factor);
        if (f >= 0 && s.beam[f] != 0 && s.beam[f] != last_beam) emit(f, line, li);
        continue;
      }
      const int other = k + step;
      const int beam = s.beam[k];
      if (beam == 0 || beam == last_beam) continue;  // angular limit of the scan
      bool edge;
      if (other < 0 || other >= m) {
        edge = true;  // only no-returns beyond: next to a no-return beam
      } else {
        const bool gap = std::abs(s.beam[other] - beam) > 1;
        edge = gap || s.r[k] < s.r[other];
        // Across a run of no-returns, past readings that no piece holds and that lie farther
        // than the line's end (a mixed pixel on each side of the run, or a few readings of the
        // wall too few for a piece), up to the first that a piece holds, each is tested too.
        bool across_gap = false;
        for (int o = other, hops = 0; o >= 0 && o < m && hops <= kStrayReadings;
             o += step, ++hops) {
          across_gap = across_gap || std::abs(s.beam[o] - s.beam[o - step]) > 1;
          if ((hops == 0 || across_gap) && lineGoesOnAt(line, ct, st, o)) {
            edge = false;
            break;
          }
          if (heldByPiece(o) || s.r[o] <= s.r[k]) break;
        }
      }
      if (edge && grazingFaceBeyond(line, ct, st, k, step)) edge = false;
      if (edge) emit(mixedLineEnd(line, ct, st, k, step, first, last) ? k - step : k, line, li);
    }
  }
}

// One past the last piece e >= j whose union with the piece starting at reading `first` could
// still be a circle or an ellipse: a curve landmark is at most 2 max_radius across, so the
// search stops at the first piece that ends farther than that (plus 3 sigma of range noise
// at each end) from the union's first reading. This keeps the search linear in the pieces a
// curve can span instead of quadratic in those of the cluster.
std::size_t LandmarkPipeline::curveSearchEnd(std::size_t j, int first) const {
  const Scan& s = *scan_;
  const double reach = 2 * params_.circles.max_radius + 6 * std::sqrt(rangeVariance());
  const double reach2 = reach * reach;
  std::size_t e = j;
  for (; e < raw_.size(); ++e) {
    const int k = raw_[e].last;
    const double dx = s.x[k] - s.x[first], dy = s.y[k] - s.y[first];
    if (dx * dx + dy * dy > reach2) break;
  }
  return e;
}

Status LandmarkPipeline::run(const Scan& scan, Landmarks& out) {
  out.clear();
  pieces_.clear();
  circle_fits_.clear();
  scan_ = &scan;
  const int need = std::min(params_.lines.min_points, params_.circles.min_points);
  if (static_cast<int>(scan.readings()) < need) {
    std::ostringstream os;
    os << "too few valid readings (" << scan.readings() << ") for any landmark (at least " << need
       << " needed)";
    return Status::error(StatusCode::invalid_input, os.str());
  }
  Status st = params_.segmenter.validate(scan.angle_increment);
  if (!st.ok()) return st;
  runSegmenter(scan, params_.segmenter, params_.noise, segmentation_);
  computeAdaptiveCurvature(scan, segmentation_.clusters, params_.curvature, profile_);
  for (std::size_t ci = 0; ci < segmentation_.clusters.size(); ++ci) {
    const Cluster& c = segmentation_.clusters[ci];
    if (c.size() < need) continue;
    findCurvatureCorners(profile_, c, params_.curvature.k_min, params_.segmentation, corners_);
    raw_.clear();
    int start = c.first;
    for (int k : corners_) {
      raw_.push_back({start, k, static_cast<int>(ci)});
      start = k + 1;
    }
    raw_.push_back({start, c.last, static_cast<int>(ci)});
    if (params_.circles.ellipses)
      prepareEllipseMoments(c);
    else
      conic_prefix_.clear();
    // Grow pieces while their union still passes the line test, or is better explained by a
    // circle than by two lines: this removes corner candidates that noise put on a straight
    // wall or a curved surface.
    const std::size_t begin = pieces_.size();
    Piece cur = raw_[0];
    for (std::size_t j = 1; j < raw_.size(); ++j) {
      const Piece& nx = raw_[j];
      if (lineConsistent(cur.first, nx.last)) {
        cur.last = nx.last;
        continue;
      }
      // A curved surface is split by many candidates, and a short union does not yet tell a
      // circle from two lines: try the longest union first, among those no larger than a
      // circle or an ellipse may be.
      const std::size_t search_end = curveSearchEnd(j, cur.first);
      std::size_t e = search_end;
      auto curved = [&](std::size_t end) {
        return circleBeatsTwoLines(cur.first, raw_[end].last) ||
               (params_.circles.ellipses && ellipseConsistent(cur.first, raw_[end].last));
      };
      while (--e >= j && !curved(e)) {
      }
      // Then the fitted circle (CircleRules::fitted_selection); whether the union's first
      // reading is in front of its neighbour is the same for every union, so it is asked once.
      if (!(e >= j && e < raw_.size()) && params_.circles.fitted_selection &&
          inFrontOfBeside(cur.first, -1) >= 0) {
        CircleFit fit;
        e = search_end;
        while (--e >= j && !fittedCircleBeatsTwoLines(cur.first, raw_[e].last, &fit)) {
        }
      }
      if (e >= j && e < raw_.size()) {
        cur.last = raw_[e].last;
        j = e;
        continue;
      }
      classify(cur.first, cur.last, static_cast<int>(ci), 0);
      cur = nx;
    }
    classify(cur.first, cur.last, static_cast<int>(ci), 0);
    mergeAdjacentLines(begin);
    refineJunctions(begin);
  }
  if (params_.lines.extend_grazing) extendAlongSparseReadings();
  fitPieces(out);
  line_cs_.resize(out.lines.size());  // for the virtual corners and the edges
  for (std::size_t i = 0; i < out.lines.size(); ++i)
    line_cs_[i] = {std::cos(out.lines[i].theta), std::sin(out.lines[i].theta)};
  markRoundObjectLines(out);
  findRealCorners(out);
  findVirtualCorners(out);
  findEdges(out);
  return Status::success();
}

}  // namespace scanfeat

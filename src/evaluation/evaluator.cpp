// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/evaluation/evaluator.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "scanfeat/landmarks/corners.h"

namespace scanfeat {
namespace eval {

namespace {
template <typename T, typename F>
void keepIf(std::vector<T>& v, F inside) {
  v.erase(std::remove_if(v.begin(), v.end(), [&](const T& x) { return !inside(x); }), v.end());
}
bool withinRange(const Eigen::Vector2d& p, double lo, double hi) {
  const double r = p.norm();
  return r >= lo && r <= hi;
}
}  // namespace

void keepWithinRange(Landmarks& lm, double lo, double hi) {
  auto in = [lo, hi](double x, double y) { return withinRange(Eigen::Vector2d(x, y), lo, hi); };
  keepIf(lm.lines, [&](const LineSegment& l) { return withinRange(l.midpoint(), lo, hi); });
  keepIf(lm.circles, [&](const CircleSegment& c) { return in(c.xc, c.yc); });
  keepIf(lm.ellipses, [&](const EllipseSegment& e) { return in(e.xc, e.yc); });
  keepIf(lm.corners, [&](const Corner& c) { return in(c.x, c.y); });
  keepIf(lm.edges, [&](const Edge& e) { return in(e.x, e.y); });
}

void keepWithinRange(sim::GroundTruth& t, double lo, double hi) {
  if (t.marginal_edges.size() == t.visible.edges.size()) {
    std::vector<std::uint8_t> flags;
    for (std::size_t k = 0; k < t.visible.edges.size(); ++k) {
      const Edge& e = t.visible.edges[k];
      if (withinRange(Eigen::Vector2d(e.x, e.y), lo, hi)) flags.push_back(t.marginal_edges[k]);
    }
    t.marginal_edges.swap(flags);
  }
  keepWithinRange(t.visible, lo, hi);
  keepWithinRange(t.acceptable, lo, hi);
}

const char* typeName(int t) {
  static const char* names[] = {"line segments", "circle segments", "real corners",
                                "virtual corners", "edges"};
  return t >= 0 && t < kTypes ? names[t] : "?";
}

std::vector<std::string> Evaluation::parameterNames(int t) {
  switch (t) {
    case kLine: return {"theta [deg]", "d [m]"};
    case kCircle: return {"xc,yc [m]", "rho [m]"};
    case kRealCorner:
    case kVirtualCorner: return {"x,y [m]", "alpha [deg]"};
    case kEdge: return {"x,y [m]", "alpha [deg]"};
  }
  return {};
}

namespace {

const double kInf = std::numeric_limits<double>::infinity();

// Score of a detection against a truth (lower is better), or infinity if out of tolerance.
// err receives the squared parameter errors; e the error vector for NEES.
struct Match {
  double score = kInf;
  std::array<double, 3> sq{{0, 0, 0}};
  Eigen::VectorXd e;
};

double overlap(const LineSegment& a, const LineSegment& b) {
  const Eigen::Vector2d t(-std::sin(a.theta), std::cos(a.theta));
  double a0 = t.dot(a.p0), a1 = t.dot(a.p1), b0 = t.dot(b.p0), b1 = t.dot(b.p1);
  if (a0 > a1) std::swap(a0, a1);
  if (b0 > b1) std::swap(b0, b1);
  const double inter = std::min(a1, b1) - std::max(a0, b0);
  const double shorter = std::min(a1 - a0, b1 - b0);
  return shorter > 0 ? inter / shorter : 0.0;
}

// Standard deviation of that offset for a line with g's covariance: the offset at p is
// p . n(theta) - d, whose gradient is (t, -1), t the coordinate of p along the line.
double offsetSigma(const LineSegment& g) {
  const Eigen::Vector2d p = g.midpoint();
  const double t = -p.x() * std::sin(g.theta) + p.y() * std::cos(g.theta);
  const Eigen::Vector2d j(t, -1.0);
  return std::sqrt(std::max(0.0, j.dot(g.cov * j)));
}

Match matchLine(const LineSegment& g, const LineSegment& d, const Tolerances& t) {
  Match m;
  const double dth = wrapAngle(d.theta - g.theta), dd = d.d - g.d;
  const double off = offsetAtMidpoint(g, d);
  if (std::fabs(dth) > t.line_angle || std::fabs(off) > t.line_distance) return m;
  if (overlap(g, d) < t.line_overlap) return m;
  m.score = std::fabs(dth) / t.line_angle + std::fabs(off) / t.line_distance;
  m.sq = {rad2deg(dth) * rad2deg(dth), dd * dd, 0};
  m.e = Eigen::Vector2d(dth, dd);
  return m;
}

Match matchCircle(const CircleSegment& g, const CircleSegment& d, const Tolerances& t) {
  Match m;
  const double dc = std::hypot(d.xc - g.xc, d.yc - g.yc), dr = d.rho - g.rho;
  const double tc = std::max(t.circle_centre_min, t.circle_centre_factor * g.rho);
  const double tr = std::max(t.circle_radius_min, t.circle_radius_factor * g.rho);
  if (dc > tc || std::fabs(dr) > tr) return m;
  m.score = dc / tc + std::fabs(dr) / tr;
  m.sq = {dc * dc, dr * dr, 0};
  m.e = Eigen::Vector3d(d.xc - g.xc, d.yc - g.yc, dr);
  return m;
}

Match matchPoint(double gx, double gy, double ga, double dx, double dy, double da, double tol) {
  Match m;
  const double dp = std::hypot(dx - gx, dy - gy);
  if (dp > tol) return m;
  const double dal = wrapAngle(da - ga);
  m.score = dp / tol;
  m.sq = {dp * dp, rad2deg(dal) * rad2deg(dal), 0};
  m.e = Eigen::Vector3d(dx - gx, dy - gy, dal);
  return m;
}

Match matchCorner(const Corner& g, const Corner& d, const Tolerances& t) {
  const double tol = g.type == CornerType::real ? t.real_corner : t.virtual_corner;
  const double angle = std::max(t.corner_angle, 3.0 * std::sqrt(std::max(0.0, g.cov(2, 2))));
  if (std::fabs(wrapAngle(d.alpha - g.alpha)) > angle) return Match{};
  return matchPoint(g.x, g.y, g.alpha, d.x, d.y, d.alpha, tol);
}

}  // namespace

double offsetAtMidpoint(const LineSegment& a, const LineSegment& b) {
  const Eigen::Vector2d p = a.midpoint();
  return p.x() * std::cos(b.theta) + p.y() * std::sin(b.theta) - b.d;
}

bool withinTolerance(const LineSegment& a, const LineSegment& b, const Tolerances& t) {
  return matchLine(a, b, t).score < kInf;
}
bool withinTolerance(const CircleSegment& a, const CircleSegment& b, const Tolerances& t) {
  return matchCircle(a, b, t).score < kInf;
}
bool withinTolerance(const Corner& a, const Corner& b, const Tolerances& t) {
  return a.type == b.type && matchCorner(a, b, t).score < kInf;
}
bool withinTolerance(const Edge& a, const Edge& b, const Tolerances& t) {
  return matchPoint(a.x, a.y, a.alpha, b.x, b.y, b.alpha, t.edge).score < kInf;
}

namespace {

// NEES of error e under covariance C on the support of C (a reading covariance without
// bearing noise has rank one in x, y). Returns false if C has no support.
bool neesOnSupport(const Eigen::VectorXd& e, const Eigen::MatrixXd& C, double& nees, int& dof) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C);
  if (es.info() != Eigen::Success) return false;
  const double top = es.eigenvalues().maxCoeff();
  if (!(top > 0)) return false;
  nees = 0;
  dof = 0;
  for (int k = 0; k < static_cast<int>(e.size()); ++k) {
    const double lam = es.eigenvalues()[k];
    if (lam <= 1e-9 * top) continue;
    const double p = es.eigenvectors().col(k).dot(e);
    nees += p * p / lam;
    ++dof;
  }
  return dof > 0;
}

std::string describe(const LineSegment& l) {
  std::ostringstream os;
  os << "line theta=" << rad2deg(l.theta) << " d=" << l.d << " beams " << l.first << "-" << l.last;
  return os.str();
}
std::string describe(const CircleSegment& c) {
  std::ostringstream os;
  os << "circle (" << c.xc << ", " << c.yc << ") rho=" << c.rho << " beams " << c.first << "-"
     << c.last;
  return os.str();
}
std::string describe(const Corner& c) {
  std::ostringstream os;
  os << (c.type == CornerType::real ? "real" : "virtual") << " corner (" << c.x << ", " << c.y
     << ")";
  return os.str();
}
std::string describe(const Edge& e) {
  std::ostringstream os;
  os << "edge (" << e.x << ", " << e.y << ") beam " << e.index;
  return os.str();
}

bool observable(const LineSegment& g, const Tolerances& t) {
  return 3 * std::sqrt(g.cov(0, 0)) <= t.line_angle && 3 * offsetSigma(g) <= t.line_distance;
}
bool observable(const CircleSegment& g, const Tolerances& t) {
  return 3 * largestSigma(g.cov.topLeftCorner<2, 2>()) <=
             std::max(t.circle_centre_min, t.circle_centre_factor * g.rho) &&
         3 * std::sqrt(g.cov(2, 2)) <=
             std::max(t.circle_radius_min, t.circle_radius_factor * g.rho);
}
bool observable(const Corner& g, const Tolerances& t) {
  return 3 * largestSigma(g.cov.topLeftCorner<2, 2>()) <=
         (g.type == CornerType::real ? t.real_corner : t.virtual_corner);
}
bool observable(const Edge& g, const Tolerances& t) {
  return 3 * largestSigma(g.cov.topLeftCorner<2, 2>()) <= t.edge;
}

// Tolerances widened to k predicted standard deviations of the truth g.
Tolerances widened(const LineSegment& g, Tolerances t) {
  const double k = t.false_positive_sigmas;
  t.line_angle = std::max(t.line_angle, k * std::sqrt(g.cov(0, 0)));
  t.line_distance = std::max(t.line_distance, k * offsetSigma(g));
  return t;
}
Tolerances widened(const CircleSegment& g, Tolerances t) {
  const double k = t.false_positive_sigmas;
  t.circle_centre_min =
      std::max(t.circle_centre_min, k * largestSigma(g.cov.topLeftCorner<2, 2>()));
  t.circle_radius_min = std::max(t.circle_radius_min, k * std::sqrt(g.cov(2, 2)));
  return t;
}
Tolerances widened(const Corner& g, Tolerances t) {
  const double k = t.false_positive_sigmas, s = k * largestSigma(g.cov.topLeftCorner<2, 2>());
  t.real_corner = std::max(t.real_corner, s);
  t.virtual_corner = std::max(t.virtual_corner, s);
  t.corner_angle = std::max(t.corner_angle, k * std::sqrt(std::max(0.0, g.cov(2, 2))));
  return t;
}
Tolerances widened(const Edge& g, Tolerances t) {
  t.edge = std::max(t.edge, t.false_positive_sigmas * largestSigma(g.cov.topLeftCorner<2, 2>()));
  return t;
}

// Standard normal 3-vectors, the same for every landmark (common random numbers: a fixed
// seed, so the figure does not move between runs, and one landmark against another differs by
// its covariance only).
const std::vector<Eigen::Vector3d>& normalSamples() {
  static const std::vector<Eigen::Vector3d> samples = [] {
    constexpr int kSamples = 4096;
    std::mt19937_64 rng(20261224);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::vector<Eigen::Vector3d> v(kSamples);
    for (auto& e : v) e = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    return v;
  }();
  return samples;
}

// Probability that an estimate of g with g's predicted covariance and no bias matches g by
// the matching rule: g's parameters moved by errors drawn from N(0, cov), matched against g.
// `moved(g, e)` returns g with its parameters moved by e (only cov's dimension of e is used).
template <typename G, typename Cov, typename Moved, typename F>
double matchProbability(const G& g, const Cov& cov, Moved moved, F match, const Tolerances& t) {
  constexpr int n = Cov::RowsAtCompileTime;
  if (!cov.allFinite()) return 0.0;
  const Eigen::SelfAdjointEigenSolver<Cov> es(cov);
  if (es.info() != Eigen::Success) return 0.0;
  // A square root of a positive semi-definite covariance (a reading's has rank one without
  // bearing noise): V sqrt(max(lambda, 0)).
  const Cov root = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  long inside = 0;
  for (const Eigen::Vector3d& z : normalSamples()) {
    const Eigen::Matrix<double, n, 1> e = root * z.head<n>();
    inside += match(g, moved(g, e), t).score < kInf;
  }
  return static_cast<double>(inside) / normalSamples().size();
}

double attainable(const LineSegment& g, const Tolerances& t) {
  return matchProbability(
      g, g.cov,
      [](LineSegment d, const Eigen::Vector2d& e) {
        d.theta += e[0];
        d.d += e[1];
        return d;
      },
      matchLine, t);
}
double attainable(const CircleSegment& g, const Tolerances& t) {
  return matchProbability(
      g, g.cov,
      [](CircleSegment d, const Eigen::Vector3d& e) {
        d.xc += e[0];
        d.yc += e[1];
        d.rho += e[2];
        return d;
      },
      matchCircle, t);
}
// A corner or an edge moved by e in (x, y, alpha).
template <typename P>
P movedBy(P d, const Eigen::Vector3d& e) {
  d.x += e[0];
  d.y += e[1];
  d.alpha += e[2];
  return d;
}
double attainable(const Corner& g, const Tolerances& t) {
  return matchProbability(g, g.cov, movedBy<Corner>, matchCorner, t);
}
double attainable(const Edge& g, const Tolerances& t) {
  return matchProbability(
      g, g.cov, movedBy<Edge>,
      [](const Edge& a, const Edge& b, const Tolerances& tt) {
        return matchPoint(a.x, a.y, a.alpha, b.x, b.y, b.alpha, tt.edge);
      },
      t);
}

template <typename G, typename D, typename F, typename CovOf>
void score(const std::vector<G>& visible, const std::vector<G>& acceptable,
           const std::vector<D>& det, F match, CovOf cov_of, bool (*nees_ok)(const G&, const D&),
           TypeStats& st, std::vector<std::string>* log, long scan, const Tolerances& tol,
           const std::vector<std::uint8_t>* marginal = nullptr) {
  st.visible += static_cast<long>(visible.size());
  st.detections += static_cast<long>(det.size());
  std::vector<int> count(visible.size(), 0);
  std::vector<Match> best(visible.size());
  std::vector<int> best_det(visible.size(), -1);
  for (std::size_t j = 0; j < det.size(); ++j) {
    int gi = -1;
    Match bm;
    for (std::size_t i = 0; i < visible.size(); ++i) {
      Match m = match(visible[i], det[j], tol);
      if (m.score < bm.score) {
        bm = m;
        gi = static_cast<int>(i);
      }
    }
    if (gi >= 0) {
      ++count[gi];
      if (bm.score < best[gi].score) {
        best[gi] = bm;
        best_det[gi] = static_cast<int>(j);
      }
      continue;
    }
    bool ok = false;
    for (const auto* set : {&visible, &acceptable})
      for (const G& a : *set) ok = ok || match(a, det[j], widened(a, tol)).score < kInf;
    if (!ok) {
      ++st.false_positives;
      if (log)
        log->push_back("scan " + std::to_string(scan) + ": false positive " + describe(det[j]));
    }
  }
  for (std::size_t i = 0; i < visible.size(); ++i) {
    const bool obs =
        observable(visible[i], tol) && !(marginal && i < marginal->size() && (*marginal)[i]);
    st.observable += obs;
    st.detected_observable += obs && count[i] > 0;
    st.attainable += attainable(visible[i], tol);
    if (count[i] == 0) {
      if (log)
        log->push_back("scan " + std::to_string(scan) + ": missed " + describe(visible[i]) +
                       (obs ? "" : " (not observable within tolerance)"));
      continue;
    }
    ++st.detected;
    st.multiple += count[i] - 1;
    ++st.matched;
    for (int k = 0; k < 3; ++k) st.sq_error[k] += best[i].sq[k];
    const D& d = det[best_det[i]];
    if (!nees_ok(visible[i], d)) continue;
    double nees;
    int dof;
    if (!neesOnSupport(best[i].e, cov_of(d), nees, dof)) continue;
    st.nees += nees / dof;
    ++st.nees_count;
  }
}

template <typename T>
bool always(const T&, const T&) {
  return true;
}
bool sameBeam(const Edge& g, const Edge& d) { return g.index == d.index; }

std::vector<Corner> ofType(const std::vector<Corner>& v, CornerType t) {
  std::vector<Corner> o;
  for (const Corner& c : v)
    if (c.type == t) o.push_back(c);
  return o;
}

}  // namespace

void Evaluation::add(const sim::GroundTruth& truth, const Landmarks& det) {
  ++scans_;
  landmarks_ += static_cast<long>(det.size());
  const Tolerances& t = tol_;
  std::vector<std::string>* lg = logging_ ? &log_ : nullptr;
  score(
      truth.visible.lines, truth.acceptable.lines, det.lines,
      [](const LineSegment& g, const LineSegment& d, const Tolerances& tt) {
        return matchLine(g, d, tt);
      },
      [](const LineSegment& d) { return Eigen::MatrixXd(d.cov); }, always<LineSegment>,
      stats_[kLine], lg, scans_ - 1, t);
  score(
      truth.visible.circles, truth.acceptable.circles, det.circles,
      [](const CircleSegment& g, const CircleSegment& d, const Tolerances& tt) {
        return matchCircle(g, d, tt);
      },
      [](const CircleSegment& d) { return Eigen::MatrixXd(d.cov); }, always<CircleSegment>,
      stats_[kCircle], lg, scans_ - 1, t);
  for (int type : {kRealCorner, kVirtualCorner}) {
    const CornerType ct = type == kRealCorner ? CornerType::real : CornerType::virtual_corner;
    score(
        ofType(truth.visible.corners, ct), ofType(truth.acceptable.corners, ct),
        ofType(det.corners, ct),
        [](const Corner& g, const Corner& d, const Tolerances& tt) {
          return matchCorner(g, d, tt);
        },
        [](const Corner& d) { return Eigen::MatrixXd(d.cov); }, always<Corner>, stats_[type], lg,
        scans_ - 1, t);
  }
  // Edge NEES only where the detection is the same reading as the truth: otherwise the error
  // is the beam spacing, which no reading covariance describes.
  score(
      truth.visible.edges, truth.acceptable.edges, det.edges,
      [](const Edge& g, const Edge& d, const Tolerances& tt) {
        return matchPoint(g.x, g.y, g.alpha, d.x, d.y, d.alpha, tt.edge);
      },
      [](const Edge& d) { return Eigen::MatrixXd(d.cov); }, sameBeam, stats_[kEdge], lg, scans_ - 1,
      t, &truth.marginal_edges);
}

double Evaluation::robustness(int type) const {
  const auto& s = stats_[type];
  return s.visible ? static_cast<double>(s.detected) / s.visible
                   : std::numeric_limits<double>::quiet_NaN();
}

double Evaluation::attainableRobustness(int type) const {
  const auto& s = stats_[type];
  return s.visible ? s.attainable / s.visible : std::numeric_limits<double>::quiet_NaN();
}

double Evaluation::observableRobustness(int type) const {
  const auto& s = stats_[type];
  return s.observable ? static_cast<double>(s.detected_observable) / s.observable
                      : std::numeric_limits<double>::quiet_NaN();
}

double Evaluation::falsePositiveShare(int type) const {
  const auto& s = stats_[type];
  return s.detections ? static_cast<double>(s.false_positives) / s.detections : 0.0;
}

double Evaluation::rmse(int type, int param) const {
  const auto& s = stats_[type];
  return s.matched ? std::sqrt(s.sq_error[param] / s.matched)
                   : std::numeric_limits<double>::quiet_NaN();
}

double Evaluation::meanNees(int type) const {
  const auto& s = stats_[type];
  return s.nees_count ? s.nees / s.nees_count : std::numeric_limits<double>::quiet_NaN();
}

std::string Evaluation::table() const {
  std::ostringstream os;
  os << std::fixed;
  os << "| type | visible | detected | r | observable | r_obs | k | k_m | false pos. | RMSE | "
        "NEES/dof |\n";
  os << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|\n";
  for (int t = 0; t < kTypes; ++t) {
    const auto& s = stats_[t];
    const auto names = parameterNames(t);
    os << "| " << typeName(t) << " | " << s.visible << " | " << s.detected << " | "
       << std::setprecision(3) << robustness(t) << " | " << s.observable << " | "
       << observableRobustness(t) << " | " << std::setprecision(2) << perScan(s.detections) << " | "
       << std::setprecision(3) << perScan(s.multiple) << " | " << std::setprecision(1)
       << 100.0 * falsePositiveShare(t) << " % | " << std::setprecision(4) << names[0] << " "
       << rmse(t, 0) << ", " << names[1] << " " << rmse(t, 1) << " | " << std::setprecision(2)
       << meanNees(t) << " |\n";
  }
  os << "\nAttainable r (an unbiased estimator with the predicted covariance that detects every "
        "visible landmark):";
  for (int t = 0; t < kTypes; ++t)
    os << (t ? ", " : " ") << typeName(t) << " " << std::setprecision(3) << attainableRobustness(t);
  os << "\n";
  os << "\nScans: " << scans_ << "; landmarks per scan k = " << std::setprecision(1)
     << perScan(landmarks_) << "\n";
  return os.str();
}

std::string Evaluation::json() const {
  nlohmann::json j;
  j["scans"] = scans_;
  j["k"] = perScan(landmarks_);
  static const char* keys[] = {"lines", "circles", "real_corners", "virtual_corners", "edges"};
  for (int t = 0; t < kTypes; ++t) {
    const auto& s = stats_[t];
    auto nan0 = [](double v) {
      return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
    };
    j[keys[t]] = {{"visible", s.visible},
                  {"detected", s.detected},
                  {"r", nan0(robustness(t))},
                  {"observable", s.observable},
                  {"r_observable", nan0(observableRobustness(t))},
                  {"r_attainable", nan0(attainableRobustness(t))},
                  {"k", perScan(s.detections)},
                  {"k_m", perScan(s.multiple)},
                  {"false_positive_share", falsePositiveShare(t)},
                  {"rmse", {nan0(rmse(t, 0)), nan0(rmse(t, 1))}},
                  {"nees_per_dof", nan0(meanNees(t))},
                  {"nees_samples", s.nees_count}};
  }
  return j.dump(2);
}

}  // namespace eval
}  // namespace scanfeat

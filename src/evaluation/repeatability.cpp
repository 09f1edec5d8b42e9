// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/evaluation/repeatability.h"

#include <algorithm>
#include <cmath>

namespace scanfeat {
namespace eval {

namespace {

struct Frame {
  Eigen::Matrix2d R;  // rotation from the `from` frame to the `to` frame
  Eigen::Vector2d t;  // origin of `from` in `to`
  double dtheta;
};

Frame frameChange(const Pose& a, const Pose& b) {
  Frame f;
  f.dtheta = wrapAngle(a[2] - b[2]);
  f.R << std::cos(f.dtheta), -std::sin(f.dtheta), std::sin(f.dtheta), std::cos(f.dtheta);
  const double c = std::cos(b[2]), s = std::sin(b[2]);
  const Eigen::Vector2d d(a[0] - b[0], a[1] - b[1]);
  f.t = Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  return f;
}

// A point landmark (x, y, alpha) with its covariance in the new frame.
template <typename T>
void movePoint(const Frame& f, T& p) {
  const Eigen::Vector2d q = f.R * Eigen::Vector2d(p.x, p.y) + f.t;
  p.x = q.x();
  p.y = q.y();
  p.alpha = wrapAngle(p.alpha + f.dtheta);
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  J.topLeftCorner<2, 2>() = f.R;
  p.cov = J * p.cov * J.transpose();
}

}  // namespace

Landmarks transformLandmarks(const Landmarks& in, const Pose& from, const Pose& to) {
  const Frame f = frameChange(from, to);
  Landmarks out = in;
  for (auto& l : out.lines) {
    // n' = R n, d' = d + n' . t; the covariance over (theta, d) picks up d'(theta).
    const double th = l.theta + f.dtheta;
    const Eigen::Vector2d n(std::cos(th), std::sin(th)), dn(-std::sin(th), std::cos(th));
    double d = l.d + n.dot(f.t);
    Eigen::Matrix2d J;
    J << 1, 0, dn.dot(f.t), 1;
    double theta = th;
    if (d < 0) {
      d = -d;
      theta += kPi;
      J.row(1) *= -1;
    }
    l.theta = wrapAngle(theta);
    l.d = d;
    l.cov = J * l.cov * J.transpose();
    l.p0 = f.R * l.p0 + f.t;
    l.p1 = f.R * l.p1 + f.t;
  }
  for (auto& c : out.circles) {
    const Eigen::Vector2d q = f.R * Eigen::Vector2d(c.xc, c.yc) + f.t;
    c.xc = q.x();
    c.yc = q.y();
    c.cov.topLeftCorner<2, 2>() = f.R * c.cov.topLeftCorner<2, 2>() * f.R.transpose();
    c.cov.block<2, 1>(0, 2) = f.R * c.cov.block<2, 1>(0, 2);
    c.cov.block<1, 2>(2, 0) = c.cov.block<2, 1>(0, 2).transpose();
  }
  for (auto& e : out.ellipses) {
    const Eigen::Vector2d q = f.R * Eigen::Vector2d(e.xc, e.yc) + f.t;
    e.xc = q.x();
    e.yc = q.y();
    e.phi = wrapAngle(e.phi + f.dtheta);
  }
  for (auto& c : out.corners) movePoint(f, c);
  for (auto& e : out.edges) movePoint(f, e);
  return out;
}

Tolerances repeatabilityTolerances() {
  Tolerances t;
  t.line_distance = 0.10;
  t.line_angle = deg2rad(5.0);
  t.line_overlap = 0.3;
  t.real_corner = 0.15;
  t.virtual_corner = 0.25;
  t.edge = 0.15;
  return t;
}

namespace {

// Readings of the next scan near a landmark (the sampling rule).
int near(const LineSegment& l, const std::vector<Eigen::Vector2d>& pts, double dist) {
  const Eigen::Vector2d n(std::cos(l.theta), std::sin(l.theta)), t(-n.y(), n.x());
  double s0 = t.dot(l.p0), s1 = t.dot(l.p1);
  if (s0 > s1) std::swap(s0, s1);
  int k = 0;
  for (const auto& p : pts) {
    const double s = t.dot(p);
    if (s >= s0 && s <= s1 && std::fabs(n.dot(p) - l.d) <= dist) ++k;
  }
  return k;
}
int near(const CircleSegment& c, const std::vector<Eigen::Vector2d>& pts, double dist) {
  int k = 0;
  for (const auto& p : pts) k += std::fabs(std::hypot(p.x() - c.xc, p.y() - c.yc) - c.rho) <= dist;
  return k;
}
template <typename T>
int nearPoint(const T& q, const std::vector<Eigen::Vector2d>& pts, double dist) {
  for (const auto& p : pts)
    if (std::hypot(p.x() - q.x, p.y() - q.y) <= dist) return 1;
  return 0;
}
bool sampled(const LineSegment& l, const std::vector<Eigen::Vector2d>& pts, const SamplingRule& r) {
  return near(l, pts, r.distance) >= r.line_min_points;
}
bool sampled(const CircleSegment& c, const std::vector<Eigen::Vector2d>& pts,
             const SamplingRule& r) {
  return near(c, pts, r.distance) >= r.circle_min_points;
}
// Readings within `dist` of line l and within `reach` of point q along it.
int nearLineAround(const LineSegment& l, const Eigen::Vector2d& q, double reach,
                   const std::vector<Eigen::Vector2d>& pts, double dist) {
  const Eigen::Vector2d n(std::cos(l.theta), std::sin(l.theta)), t(-n.y(), n.x());
  const double sq = t.dot(q);
  int k = 0;
  for (const auto& p : pts)
    k += std::fabs(n.dot(p) - l.d) <= dist && std::fabs(t.dot(p) - sq) <= reach;
  return k;
}
// A corner is sampled when the next scan sees both of its walls near it well enough for the
// detector's own rules (min_points readings within line_reach of the corner on each).
bool sampled(const Corner& c, const std::vector<Eigen::Vector2d>& pts, const SamplingRule& r,
             const std::vector<LineSegment>& lines) {
  if (nearPoint(c, pts, r.distance) == 0 && c.type == CornerType::real) return false;
  const Eigen::Vector2d q(c.x, c.y);
  for (int li : {c.line_a, c.line_b}) {
    if (li < 0 || li >= static_cast<int>(lines.size())) return false;
    if (nearLineAround(lines[li], q, r.line_reach, pts, r.distance) < r.line_min_points)
      return false;
  }
  return true;
}
// An edge is sampled when the next scan has a reading at it and sees its wall near it.
bool sampled(const Edge& e, const std::vector<Eigen::Vector2d>& pts, const SamplingRule& r,
             const std::vector<LineSegment>& lines) {
  if (nearPoint(e, pts, r.distance) == 0) return false;
  if (e.line < 0 || e.line >= static_cast<int>(lines.size())) return false;
  return nearLineAround(lines[e.line], Eigen::Vector2d(e.x, e.y), r.line_reach, pts, r.distance) >=
         r.line_min_points;
}
bool sampled(const LineSegment& l, const std::vector<Eigen::Vector2d>& pts, const SamplingRule& r,
             const std::vector<LineSegment>&) {
  return sampled(l, pts, r);
}
bool sampled(const CircleSegment& c, const std::vector<Eigen::Vector2d>& pts, const SamplingRule& r,
             const std::vector<LineSegment>&) {
  return sampled(c, pts, r);
}

void explainCornerMiss(const Corner& c, const std::vector<LineSegment>& prev_lines,
                       const std::vector<LineSegment>& next_lines, const std::vector<Corner>& next,
                       const Tolerances& tol, RepeatabilityStats& s) {
  int walls = 0;
  for (int li : {c.line_a, c.line_b})
    for (const auto& l : next_lines)
      if (withinTolerance(prev_lines[li], l, tol)) {
        ++walls;
        break;
      }
  if (walls < 2) {
    ++s.corner_walls_missed;
    return;
  }
  Corner as_virtual = c;
  as_virtual.type = CornerType::virtual_corner;
  Tolerances t = tol;
  t.virtual_corner = tol.real_corner;
  for (const auto& q : next)
    if (withinTolerance(as_virtual, q, t)) {
      ++s.corner_called_virtual;
      return;
    }
  ++s.corner_other;
}

template <typename T>
void countType(const std::vector<T>& prev, const std::vector<T>& next,
               const std::vector<Eigen::Vector2d>& pts, const std::vector<LineSegment>& prev_lines,
               const std::vector<LineSegment>& next_lines, const Tolerances& tol,
               const SamplingRule& rule, RepeatabilityStats& s, int type, std::vector<T>* missed,
               int only = -1) {
  for (const auto& p : prev) {
    if constexpr (std::is_same_v<T, Corner>)
      if (only >= 0 && static_cast<int>(p.type) != only) continue;
    ++s.seen[type];
    bool found = false;
    for (const auto& q : next)
      if (withinTolerance(p, q, tol)) {
        found = true;
        break;
      }
    const bool in_view = sampled(p, pts, rule, prev_lines);
    s.again[type] += found;
    s.sampled[type] += in_view;
    s.sampled_again[type] += in_view && found;
    if (in_view && !found && missed) missed->push_back(p);
    if constexpr (std::is_same_v<T, Corner>)
      if (in_view && !found && p.type == CornerType::real)
        explainCornerMiss(p, prev_lines, next_lines, next, tol, s);
  }
}
}  // namespace

bool lineFoundAgain(const LineSegment& prev, const std::vector<LineSegment>& next,
                    const LineRule& rule) {
  for (const LineSegment& l : next) {
    if (std::fabs(wrapAngle(l.theta - prev.theta)) > rule.angle) continue;
    if (std::fabs(offsetAtMidpoint(prev, l)) <= rule.distance) return true;
  }
  return false;
}

const char* toString(LineLoss loss) {
  switch (loss) {
    case LineLoss::found: return "found";
    case LineLoss::out_of_view: return "out_of_view";
    case LineLoss::no_return: return "no_return";
    case LineLoss::occluded: return "occluded";
    case LineLoss::gone: return "gone";
    case LineLoss::other_angle: return "other_angle";
    case LineLoss::no_line: return "no_line";
  }
  return "unknown";
}

LineLoss lineLoss(const LineSegment& prev, const std::vector<LineSegment>& next, const Scan& scan,
                  const LineRule& rule) {
  if (lineFoundAgain(prev, next, rule)) return LineLoss::found;
  const Eigen::Vector2d mid = prev.midpoint();
  const long n = static_cast<long>(scan.beams());
  // The bearing from the first beam's, in [0, 2 pi) but for half a step before it.
  const double two_pi = 2 * kPi;
  double rel = std::fmod(std::atan2(mid.y(), mid.x()) - scan.angle_min, two_pi);
  if (rel < 0) rel += two_pi;
  if (!std::isfinite(rel)) return LineLoss::out_of_view;
  if (rel > two_pi - 0.5 * scan.angle_increment) rel -= two_pi;
  const long b = std::lround(rel / scan.angle_increment);
  if (b < 0 || b >= n) return LineLoss::out_of_view;
  if (!scan.valid[b]) return LineLoss::no_return;
  const auto it = std::lower_bound(scan.beam.begin(), scan.beam.end(), static_cast<int>(b));
  const double r = scan.r[it - scan.beam.begin()], rm = mid.norm();
  if (r < rm - rule.distance) return LineLoss::occluded;
  if (r > rm + rule.distance) return LineLoss::gone;
  for (const LineSegment& l : next)
    if (distanceToSegment(mid, l.p0, l.p1) <= rule.distance) return LineLoss::other_angle;
  return LineLoss::no_line;
}

void countLinesByRule(const Landmarks& prev, const Landmarks& next, const Scan& next_scan,
                      const LineRule& rule, LineRuleStats& s, std::vector<LineLoss>* losses) {
  ++s.pairs;
  if (losses) losses->clear();
  for (const LineSegment& l : prev.lines) {
    const LineLoss loss = lineLoss(l, next.lines, next_scan, rule);
    (loss == LineLoss::found ? s.found : s.not_found)++;
    ++s.by_loss[static_cast<int>(loss)];
    if (losses) losses->push_back(loss);
  }
}

void StabilityStats::add(double score, bool found) {
  scored_.emplace_back(score, found);
  const int b = std::clamp(static_cast<int>(score * kBands), 0, kBands - 1);
  ++band_lines_[b];
  band_found_[b] += found;
  band_score_[b] += score;
}

double StabilityStats::auc() const {
  // Mann-Whitney: over the lines in order of score, each found line beats the lost ones below
  // it; a run of equal scores shares its pairs half and half.
  std::vector<std::pair<double, bool>> v = scored_;
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  double wins = 0, lost_below = 0;
  long found = 0, lost = 0;
  for (std::size_t i = 0; i < v.size();) {
    std::size_t j = i;
    long f = 0, l = 0;
    for (; j < v.size() && v[j].first == v[i].first; ++j) (v[j].second ? f : l)++;
    wins += f * (lost_below + 0.5 * l);
    lost_below += l;
    found += f, lost += l;
    i = j;
  }
  return found && lost ? wins / (static_cast<double>(found) * lost) : 0.5;
}

double StabilityStats::topShare(double fraction) const {
  std::vector<std::pair<double, bool>> v = scored_;
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  const std::size_t n =
      std::min(v.size(), static_cast<std::size_t>(std::ceil(fraction * v.size())));
  long found = 0;
  for (std::size_t i = 0; i < n; ++i) found += v[i].second;
  return n ? static_cast<double>(found) / n : 0.0;
}

void countRepeated(const Landmarks& prev, const Landmarks& next,
                   const std::vector<Eigen::Vector2d>& pts, const Tolerances& tol,
                   RepeatabilityStats& s, Landmarks* missed, const SamplingRule& rule) {
  ++s.pairs;
  countType(prev.lines, next.lines, pts, prev.lines, next.lines, tol, rule, s, kLine,
            missed ? &missed->lines : nullptr);
  countType(prev.circles, next.circles, pts, prev.lines, next.lines, tol, rule, s, kCircle,
            missed ? &missed->circles : nullptr);
  countType(prev.corners, next.corners, pts, prev.lines, next.lines, tol, rule, s, kRealCorner,
            missed ? &missed->corners : nullptr, static_cast<int>(CornerType::real));
  countType(prev.corners, next.corners, pts, prev.lines, next.lines, tol, rule, s, kVirtualCorner,
            missed ? &missed->corners : nullptr, static_cast<int>(CornerType::virtual_corner));
  countType(prev.edges, next.edges, pts, prev.lines, next.lines, tol, rule, s, kEdge,
            missed ? &missed->edges : nullptr);
}

}  // namespace eval
}  // namespace scanfeat

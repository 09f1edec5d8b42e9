// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/simulation/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "scanfeat/fitting/circle_fit.h"
#include "scanfeat/fitting/line_fit.h"
#include "scanfeat/landmarks/corners.h"
#include "scanfeat/segmentation/adaptive_breakpoint.h"

namespace scanfeat {
namespace sim {

VisibilityRules VisibilityRules::fromParams(const LandmarkParams& p) {
  VisibilityRules r;
  r.line_min_points = p.lines.min_points;
  r.line_min_length = p.lines.min_length;
  r.circle_min_points = p.circles.min_points;
  r.corner_min_angle = p.corners.min_angle;
  r.corner_max_angle = p.corners.max_angle;
  r.virtual_max_distance = p.corners.virtual_max_distance;
  r.dedup_distance = p.corners.dedup_distance;
  r.virtual_max_sigma = p.corners.virtual_max_sigma;
  r.lambda = p.segmenter.breakpoints.lambda;
  r.max_gap_beams = p.segmenter.breakpoints.max_gap_beams;
  return r;
}

Simulator::Simulator(const Scene& scene, const SensorModel& sensor, unsigned seed)
    : scene_(scene), sensor_(sensor), rng_(seed) {
  // Which wall segments touch (share a point): a ray moving from one to the other sees a
  // continuous surface.
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segs;
  for (const auto& pl : scene_.polylines)
    for (std::size_t k = 0; k < pl.segments(); ++k) segs.emplace_back(pl.a(k), pl.b(k));
  const std::size_t n = segs.size();
  touching_.assign(n, std::vector<std::uint8_t>(n, 0));
  contact_.assign(n, std::vector<Eigen::Vector2d>(n, Eigen::Vector2d::Zero()));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) {
        touching_[i][j] = 1;
        continue;
      }
      // An end point of one lying on the other (a shared vertex or a T-junction).
      for (const auto& [e, a, b] : {std::tuple{segs[i].first, segs[j].first, segs[j].second},
                                    std::tuple{segs[i].second, segs[j].first, segs[j].second},
                                    std::tuple{segs[j].first, segs[i].first, segs[i].second},
                                    std::tuple{segs[j].second, segs[i].first, segs[i].second}})
        if (distanceToSegment(e, a, b) < 1e-9) {
          touching_[i][j] = 1;
          contact_[i][j] = e;
          break;
        }
    }
}

void Simulator::groundTruthSegments(const std::vector<RayHit>& hits,
                                    const std::vector<std::uint8_t>& on_surface, const Pose2& pose,
                                    double angle_min, double inc,
                                    std::vector<std::pair<int, int>>& out) const {
  out.clear();
  const Eigen::Vector2d o(pose.x, pose.y);
  // Readings j < i on two walls that touch see a continuous surface only if the contact lies
  // between their rays and in view: not a T-junction behind the first wall, nor a corner
  // hidden by something nearer.
  auto seenBetween = [&](int a, int b, int j, int i) {
    const Eigen::Vector2d v = contact_[a][b] - o;
    const double bearing = wrapAngle(std::atan2(v.y(), v.x()) - pose.theta);
    const double tol = 1e-9;
    if (bearing < angle_min + inc * j - tol || bearing > angle_min + inc * i + tol) return false;
    const RayHit h = castRay(scene_, o, pose.theta + bearing, v.norm() + 1.0);
    return !h.hit || h.range >= v.norm() - 1e-6;
  };
  const int n = static_cast<int>(hits.size());
  const int cbase = circlePrimitiveBase(scene_);
  int last = -1, prim = -1;
  for (int i = 0; i < n; ++i) {
    if (!hits[i].hit) continue;  // a no-return: bridged if short
    if (!on_surface[i]) {        // a mixed pixel: always a discontinuity
      last = -1;
      continue;
    }
    const int p = hits[i].primitive;
    bool goes_on = last >= 0 && i - last - 1 <= rules_.max_gap_beams;
    if (goes_on)
      goes_on = p == prim ||
                (p < cbase && prim < cbase && touching_[p][prim] && seenBetween(p, prim, last, i));
    if (goes_on)
      out.back().second = i;
    else
      out.emplace_back(i, i);
    last = i;
    prim = p;
  }
}

namespace {

// Segment endpoints of primitive id (polyline segment), and whether two ids are adjacent
// segments of one polyline (sharing the returned vertex).
struct SegmentIndex {
  std::vector<std::pair<int, int>> where;  // (polyline, segment) per segment primitive
  explicit SegmentIndex(const Scene& s) {
    for (std::size_t p = 0; p < s.polylines.size(); ++p)
      for (std::size_t k = 0; k < s.polylines[p].segments(); ++k)
        where.emplace_back(int(p), int(k));
  }
};

Eigen::Vector2d toSensor(const Pose2& pose, const Eigen::Vector2d& w) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const Eigen::Vector2d d = w - Eigen::Vector2d(pose.x, pose.y);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

void normalForm(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double& theta, double& d) {
  const Eigen::Vector2d t = (b - a).normalized();
  theta = std::atan2(-t.x(), t.y());  // normal = t rotated by -90 deg; the sign is fixed below
  d = a.x() * std::cos(theta) + a.y() * std::sin(theta);
  toNormalForm(theta, d);
}

}  // namespace

namespace {

// The ground truth of one scan, built in stages that share the scan's rays and the rules.
struct GroundTruthBuilder {
  struct Run {  // consecutive readings on one primitive with no breakpoint between them
    int prim, first, last, count;
  };
  const Scene& scene;
  const SensorModel& sensor;
  const VisibilityRules& rules;
  const std::vector<RayHit>& hits;
  const std::vector<RayHit>& unmixed;  // the rays' hits before mixed pixels
  const std::vector<std::uint8_t>& on_surface;
  const Pose2& pose;
  double amin, inc;
  int n, cbase;
  SegmentIndex seg;
  NoiseModel noise;
  std::vector<Run> runs;
  std::vector<int> line_of_run;
  std::vector<std::pair<int, int>> real_pairs;
  std::vector<double> px, py, pr, pp;

  GroundTruthBuilder(const Scene& sc, const SensorModel& se, const VisibilityRules& ru,
                     const std::vector<RayHit>& h, const std::vector<RayHit>& unmixed_hits,
                     const std::vector<std::uint8_t>& on, const Pose2& po, double a, double i)
      : scene(sc),
        sensor(se),
        rules(ru),
        hits(h),
        unmixed(unmixed_hits),
        on_surface(on),
        pose(po),
        amin(a),
        inc(i),
        n(static_cast<int>(h.size())),
        cbase(circlePrimitiveBase(sc)),
        seg(sc) {
    // Each landmark carries the covariance the noise model predicts for its true geometry
    // (the fit's first-order covariance at the noise-free readings), so that the evaluator
    // can tell which landmarks the sensor can measure within a tolerance at all.
    noise.sigma_range = std::max(sensor.sigma_range, 1e-6);
    noise.sigma_bearing = sensor.sigma_bearing;
  }
  // Reading i of `h` (the returned hits, or those before mixed pixels) in the sensor frame.
  Eigen::Vector2d point(int i, const std::vector<RayHit>& h) const {
    const double ph = amin + inc * i;
    return Eigen::Vector2d(h[i].range * std::cos(ph), h[i].range * std::sin(ph));
  }
  Eigen::Vector2d point(int i) const { return point(i, hits); }
  // Signed margin of the breakpoint test between beams j < k (both with returns) of `h`:
  // positive when they are continuous. A gap of more than max_gap_beams no-returns always breaks.
  double margin(int j, int k, const std::vector<RayHit>& h) const {
    if (k - j - 1 > rules.max_gap_beams) return -std::numeric_limits<double>::infinity();
    const double dmax =
        adaptiveBreakpointThreshold(h[j].range, (k - j) * inc, rules.lambda, sensor.sigma_range);
    return dmax - (point(k, h) - point(j, h)).norm();
  }
  double margin(int j, int k) const { return margin(j, k, hits); }
  bool continuous(int j, int k) const { return margin(j, k) >= 0; }
  // The breakpoint test between beams j < k on the ranges before mixed pixels.
  bool continuousUnmixed(int j, int k) const { return margin(j, k, unmixed) >= 0; }
  // The noise-free readings of a run, in the fitters' arrays.
  int gather(const Run& r) {
    px.clear(), py.clear(), pr.clear(), pp.clear();
    for (int i = r.first; i <= r.last; ++i) {
      if (!on_surface[i] || hits[i].primitive != r.prim) continue;
      const Eigen::Vector2d q = point(i);
      px.push_back(q.x());
      py.push_back(q.y());
      pr.push_back(hits[i].range);
      pp.push_back(amin + inc * i);
    }
    return static_cast<int>(px.size());
  }
  // Is beam i within the breakpoint test's lambda plus 5 deg of its wall (a line primitive)?
  // The extractor grows a line over such readings across the breakpoints that incidence makes.
  bool grazing(int i) const {
    const int prim = hits[i].primitive;
    if (prim < 0 || prim >= cbase) return false;
    const auto [pl, sg] = seg.where[prim];
    const Polyline& poly = scene.polylines[pl];
    const Eigen::Vector2d u = (poly.b(sg) - poly.a(sg)).normalized();
    const double ph = pose.theta + amin + inc * i;
    return std::fabs(u.x() * std::sin(ph) - u.y() * std::cos(ph)) <=
           std::sin(grazingLimit(rules.lambda));
  }
  void findRuns(bool join_grazing) {
    for (int i = 0; i < n; ++i) {
      if (!on_surface[i]) continue;
      if (!runs.empty()) {
        Run& r = runs.back();
        if (r.prim == hits[i].primitive &&
            (continuous(r.last, i) || (join_grazing && grazing(i)))) {
          r.last = i;
          ++r.count;
          continue;
        }
      }
      runs.push_back({hits[i].primitive, i, i, 1});
    }
  }
  // Lines and circles seen by enough readings.
  void linesAndCircles(int min_line, double min_len, int min_circle, Landmarks& out) {
    line_of_run.assign(runs.size(), -1);
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const Run& r = runs[k];
      if (r.prim < cbase) {
        const Eigen::Vector2d p0 = point(r.first), p1 = point(r.last);
        if (r.count < min_line || (p1 - p0).norm() < min_len) continue;
        const auto [pl, s] = seg.where[r.prim];
        const Polyline& poly = scene.polylines[pl];
        LineSegment l;
        normalForm(toSensor(pose, poly.a(s)), toSensor(pose, poly.b(s)), l.theta, l.d);
        l.p0 = p0;
        l.p1 = p1;
        l.first = r.first;
        l.last = r.last;
        l.n = r.count;
        const int m = gather(r);
        const LineFit f = fitLineTLS(px.data(), py.data(), pr.data(), pp.data(), m, noise);
        if (f.status.ok()) l.cov = f.cov;
        line_of_run[k] = static_cast<int>(out.lines.size());
        out.lines.push_back(l);
      } else if (r.count >= min_circle) {
        const CircleObject& c = scene.circles[r.prim - cbase];
        CircleSegment cs;
        const Eigen::Vector2d cc = toSensor(pose, c.centre);
        cs.xc = cc.x();
        cs.yc = cc.y();
        cs.rho = c.radius;
        cs.first = r.first;
        cs.last = r.last;
        cs.n = r.count;
        const int m = gather(r);
        const CircleFit f = fitCircleLM(px.data(), py.data(), pr.data(), pp.data(), m, noise);
        if (f.status.ok()) cs.cov = f.cov;
        out.circles.push_back(cs);
      }
    }
  }
  void realCorners(Landmarks& out) {
    // Real corners: two visible line runs adjacent in the scan, on adjacent segments of one
    // polyline, with no breakpoint between them.
    for (std::size_t k = 0; k + 1 < runs.size(); ++k) {
      const int la = line_of_run[k], lb = line_of_run[k + 1];
      if (la < 0 || lb < 0) continue;
      // The two surfaces must touch: the lines' intersection lies on both segments (a vertex of
      // one polyline, or a cabinet side meeting a wall).
      const auto [pa, sa] = seg.where[runs[k].prim];
      const auto [pb, sb] = seg.where[runs[k + 1].prim];
      const Polyline &qa = scene.polylines[pa], &qb = scene.polylines[pb];
      Eigen::Vector2d vtx;
      const Eigen::Vector2d a0 = qa.a(sa), a1 = qa.b(sa), b0 = qb.a(sb), b1 = qb.b(sb);
      {
        const Eigen::Vector2d da = a1 - a0, db = b1 - b0;
        const double den = da.x() * db.y() - da.y() * db.x();
        if (std::fabs(den) < 1e-12) continue;
        const Eigen::Vector2d w = b0 - a0;
        vtx = a0 + da * ((w.x() * db.y() - w.y() * db.x()) / den);
      }
      if (distanceToSegment(vtx, a0, a1) > 1e-6 || distanceToSegment(vtx, b0, b1) > 1e-6) continue;
      if (!continuous(runs[k].last, runs[k + 1].first)) continue;
      const double delta = lineDirectionDifference(out.lines[la].theta, out.lines[lb].theta);
      if (delta < rules.corner_min_angle || delta > rules.corner_max_angle) continue;
      Corner c;
      if (!cornerFromLines(out.lines[la], out.lines[lb], CornerType::real, c)) continue;
      c.line_a = la;
      c.line_b = lb;
      out.corners.push_back(c);
      real_pairs.emplace_back(la, lb);
    }
  }
  void virtualCorners(Landmarks& out) const {
    // Virtual corners: as the detector defines them, on the true lines and visible extents.
    const double vmax = rules.virtual_max_distance;
    for (int i = 0; i < static_cast<int>(out.lines.size()); ++i)
      for (int j = i + 1; j < static_cast<int>(out.lines.size()); ++j) {
        bool real = false;
        for (const auto& rp : real_pairs) real = real || (rp.first == i && rp.second == j);
        if (real) continue;
        const LineSegment &a = out.lines[i], &b = out.lines[j];
        const double delta = lineDirectionDifference(a.theta, b.theta);
        if (delta < rules.corner_min_angle || delta > rules.corner_max_angle) continue;
        Corner c;
        if (!cornerFromLines(a, b, CornerType::virtual_corner, c)) continue;
        // As the detector: an intersection the noise fixes poorly is not reported, so not
        // required (the acceptable set, built with a limit of 0, keeps it).
        if (rules.virtual_max_sigma > 0 && positionSigma(c) > rules.virtual_max_sigma) continue;
        const Eigen::Vector2d p(c.x, c.y);
        auto near = [&](const LineSegment& l) {
          return std::min((l.p0 - p).norm(), (l.p1 - p).norm()) <= vmax;
        };
        if (!near(a) || !near(b)) continue;
        bool dup = false;
        for (const Corner& o : out.corners)
          dup = dup || std::hypot(o.x - c.x, o.y - c.y) < rules.dedup_distance;
        if (dup) continue;
        c.line_a = i;
        c.line_b = j;
        out.corners.push_back(c);
      }
  }
  void edges(int min_line, Landmarks& out, std::vector<std::uint8_t>* marginal) const {
    const double noise_margin =
        3.0 * std::sqrt(2.0) * sensor.sigma_range;  // of the gap between two readings
    // Edges: ends of visible line runs at an occluding breakpoint or next to a no-return beam.
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const int li = line_of_run[k];
      if (li < 0) continue;
      const LineSegment& l = out.lines[li];
      for (int side = 0; side < 2; ++side) {
        const int e = side == 0 ? runs[k].first : runs[k].last;
        if (e == 0 || e == n - 1) continue;
        const int step = side == 0 ? -1 : 1;
        // The other side: the next reading on a surface. Mixed pixels lie between two
        // surfaces and belong to neither, so they are passed over like no-returns.
        int o = e + step;
        while (o >= 0 && o < n && !on_surface[o]) o += step;
        // Marginal: noise may split the run within min_line readings of this end (leaving too
        // few readings for the line), or join it to the other side.
        bool is_marginal = false;
        int prev = e, seen = 1;
        for (int q = e - step; q >= runs[k].first && q <= runs[k].last && seen < min_line;
             q -= step) {
          if (!on_surface[q]) continue;
          is_marginal = is_marginal || margin(std::min(prev, q), std::max(prev, q)) < noise_margin;
          prev = q;
          ++seen;
        }
        if (o >= 0 && o < n)
          is_marginal =
              is_marginal || std::fabs(margin(std::min(e, o), std::max(e, o))) < noise_margin;
        bool edge = true;
        if (o >= 0 && o < n) {
          const int j = std::min(e, o), kk = std::max(e, o);
          int gap = 0, mixed = 0;  // no-return beams and mixed pixels between the two readings
          for (int q = j + 1; q < kk; ++q) (hits[q].hit ? mixed : gap)++;
          // The other side's reading, where the wall may go on beyond the line's end.
          Eigen::Vector2d beyond = point(o);
          if (mixed == 0) {
            const bool goes_on = continuous(j, kk);  // no discontinuity
            edge = !goes_on && (gap >= 1 || hits[e].range < hits[o].range);
          } else {
            // A mixed pixel moves an edge onto the last reading left on its surface; it makes
            // none. Judged as the scan without mixed pixels has it: the run goes on over its
            // surface's own mixed pixels as far as the breakpoint test lets it, and the other
            // side is the next beam with a return.
            int ee = e, q = e + step, skipped = 0;  // no-return beams between ee and q
            for (; q != o; q += step) {
              if (!hits[q].hit) {
                ++skipped;
              } else if (hits[q].primitive == hits[e].primitive &&
                         continuousUnmixed(std::min(ee, q), std::max(ee, q))) {
                ee = q;
                skipped = 0;
              } else {
                break;
              }
            }
            edge = !continuousUnmixed(std::min(ee, q), std::max(ee, q)) &&
                   (skipped >= 1 || unmixed[ee].range < unmixed[q].range);
            beyond = point(q, unmixed);
          }
          if (std::fabs(beyond.x() * std::cos(l.theta) + beyond.y() * std::sin(l.theta) - l.d) <=
              0.05)
            edge = false;
        }
        if (!edge) continue;
        Edge ed = edgeAtReading(hits[e].range, amin + inc * e, l, noise);
        ed.index = e;
        ed.line = li;
        out.edges.push_back(ed);
        if (marginal) marginal->push_back(is_marginal);
      }
    }
  }
};

}  // namespace

void Simulator::groundTruth(const std::vector<RayHit>& hits, const std::vector<RayHit>& unmixed,
                            const std::vector<std::uint8_t>& on_surface, const Pose2& pose,
                            double amin, double inc, int min_line, double min_len, int min_circle,
                            Landmarks& out, std::vector<std::uint8_t>* marginal, bool join_grazing,
                            bool every_virtual_corner) const {
  out.clear();
  if (marginal) marginal->clear();
  VisibilityRules rules = rules_;
  if (every_virtual_corner) rules.virtual_max_sigma = 0.0;
  GroundTruthBuilder b(scene_, sensor_, rules, hits, unmixed, on_surface, pose, amin, inc);
  b.findRuns(join_grazing);
  b.linesAndCircles(min_line, min_len, min_circle, out);
  b.realCorners(out);
  b.virtualCorners(out);
  b.edges(min_line, out, marginal);
}

SimulatedScan Simulator::scan(const Pose2& pose) {
  SimulatedScan out;
  const int n = sensor_.beams;
  const double inc = sensor_.angleIncrement(), amin = sensor_.angleMin();
  out.angle_min = amin;
  out.angle_increment = inc;
  out.pose = pose;
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<RayHit> hits(n);
  const Eigen::Vector2d o(pose.x, pose.y);
  for (int i = 0; i < n; ++i) {
    const double jitter = sensor_.sigma_bearing > 0 ? sensor_.sigma_bearing * gauss(rng_) : 0.0;
    hits[i] = castRay(scene_, o, pose.theta + amin + inc * i + jitter, sensor_.max_range);
  }
  // Returned ranges: mixed pixels at depth jumps, dropouts, then noise.
  std::vector<std::uint8_t> on_surface(n, 0);
  std::vector<RayHit> returned = hits;
  for (int i = 0; i < n; ++i) on_surface[i] = hits[i].hit;
  if (sensor_.mixed_pixel_probability > 0) {
    for (int i = 1; i + 1 < n; ++i) {
      if (!hits[i].hit) continue;
      for (int nb : {i - 1, i + 1}) {
        // Only where the footprint straddles two surfaces (or a surface and nothing): a
        // continuous surface at grazing incidence also has large range steps.
        if (hits[nb].hit && hits[nb].primitive == hits[i].primitive) continue;
        const double far = hits[nb].hit ? hits[nb].range : sensor_.max_range;
        if (far - hits[i].range > sensor_.mixed_pixel_jump &&
            uni(rng_) < sensor_.mixed_pixel_probability) {
          // The footprint straddles the jump: a range between the two surfaces. One within
          // three standard deviations of its own surface is a reading of it, as far as any
          // detector (or the truth it is scored against) can tell.
          const double bias = uni(rng_) * (far - hits[i].range);
          returned[i].range = hits[i].range + bias;
          // Beyond, it is on no surface; it keeps the primitive its beam hit, which the ground
          // truth's edges need.
          if (bias > 3.0 * sensor_.sigma_range) on_surface[i] = 0;
          break;
        }
      }
    }
  }
  out.ranges.assign(n, std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < n; ++i) {
    if (!returned[i].hit) continue;
    if (sensor_.dropout_probability > 0 && uni(rng_) < sensor_.dropout_probability) {
      returned[i].hit = false;
      on_surface[i] = 0;
      continue;
    }
    const double r = returned[i].range + sensor_.sigma_range * gauss(rng_);
    if (r > 0 && r < sensor_.max_range)
      out.ranges[i] = r;
    else {
      returned[i].hit = false;
      on_surface[i] = 0;
    }
  }
  groundTruth(returned, hits, on_surface, pose, amin, inc, rules_.line_min_points,
              rules_.line_min_length, rules_.circle_min_points, out.truth.visible,
              &out.truth.marginal_edges);
  // Acceptable: also lines over readings that only incidence parts (the extractor joins them),
  // and virtual corners however poorly their lines fix them.
  groundTruth(returned, hits, on_surface, pose, amin, inc, 3, 0.0, 3, out.truth.acceptable, nullptr,
              true, true);
  groundTruthSegments(returned, on_surface, pose, amin, inc, out.truth.segments);
  return out;
}

}  // namespace sim
}  // namespace scanfeat

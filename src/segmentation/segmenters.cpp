// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/segmentation/segmenters.h"

#include <cmath>
#include <sstream>

#include "pair_segmentation.h"

namespace scanfeat {

namespace {
Status bad(const std::string& msg) { return Status::error(StatusCode::invalid_parameter, msg); }
bool finiteNonNeg(double v) { return std::isfinite(v) && v >= 0; }
Status checkAlpha(const char* method, double alpha) {
  if (!(alpha > 0 && alpha < 0.5)) return bad(std::string(method) + ".alpha must lie in (0, 0.5)");
  return Status::success();
}
}  // namespace

// ---- distance-based ----

Status DietmayerParams::validate(double) const {
  if (!finiteNonNeg(c0)) return bad("dietmayer.c0 must be a finite value >= 0 (m)");
  return Status::success();
}

double dietmayerThreshold(double ri, double rj, double dphi, const DietmayerParams& p) {
  const double c1 = std::sqrt(2.0 * (1.0 - std::cos(dphi)));
  return p.c0 + c1 * std::min(ri, rj);
}

Status SantosParams::validate(double angle_increment) const {
  if (!finiteNonNeg(c0)) return bad("santos.c0 must be a finite value >= 0 (m)");
  if (!(beta > 0 && beta < kPi / 2)) return bad("santos.beta_deg must lie in (0, 90) deg");
  if (!(angle_increment < kPi / 4)) return bad("santos: the angular step must be below 45 deg");
  return Status::success();
}

double santosThreshold(double ri, double rj, double dphi, const SantosParams& p) {
  const double c1 = std::sqrt(2.0 * (1.0 - std::cos(dphi)));
  const double den = (1.0 / std::tan(p.beta)) * (std::cos(dphi / 2) - std::sin(dphi / 2));
  return p.c0 + c1 * std::min(ri, rj) / den;
}

Status LeeParams::validate(double) const {
  if (!(threshold > 0 && threshold < 1))
    return bad("lee.threshold must lie in (0, 1) (dimensionless)");
  return Status::success();
}

double leeRatio(double ri, double rj) { return std::fabs(ri - rj) / (ri + rj); }

void segmentDietmayer(const Scan& s, const DietmayerParams& p, const BreakpointParams& common,
                      const NoiseModel&, BreakpointSegmentation& out) {
  double c1[12];
  for (int k = 1; k <= common.max_gap_beams + 1; ++k)
    c1[k] = std::sqrt(2.0 * (1.0 - std::cos(k * s.angle_increment)));
  detail::segmentByPairs(
      s, common,
      [&](int j, int k, int apart) {
        const double thr = p.c0 + c1[apart] * std::min(s.r[j], s.r[k]);
        return detail::gap2(s, j, k) > thr * thr;
      },
      out);
}

void segmentSantos(const Scan& s, const SantosParams& p, const BreakpointParams& common,
                   const NoiseModel&, BreakpointSegmentation& out) {
  double f[12];
  for (int k = 1; k <= common.max_gap_beams + 1; ++k) {
    const double a = k * s.angle_increment;
    f[k] = std::sqrt(2.0 * (1.0 - std::cos(a))) /
           ((1.0 / std::tan(p.beta)) * (std::cos(a / 2) - std::sin(a / 2)));
  }
  detail::segmentByPairs(
      s, common,
      [&](int j, int k, int apart) {
        const double thr = p.c0 + f[apart] * std::min(s.r[j], s.r[k]);
        return detail::gap2(s, j, k) > thr * thr;
      },
      out);
}

void segmentLee(const Scan& s, const LeeParams& p, const BreakpointParams& common,
                const NoiseModel&, BreakpointSegmentation& out) {
  detail::segmentByPairs(
      s, common, [&](int j, int k, int) { return leeRatio(s.r[j], s.r[k]) > p.threshold; }, out);
}

// ---- Kalman-based ----

Status KalmanBreakpointParams::validate(double) const {
  if (!finiteNonNeg(q)) return bad("kf.q must be a finite value >= 0 (1/rad^3, relative to r^2)");
  return checkAlpha("kf", alpha);
}
Status SegmentsParams::validate(double) const {
  if (!finiteNonNeg(q_range)) return bad("segments.q_range must be a finite value >= 0 (m^2)");
  if (!finiteNonNeg(q_angle)) return bad("segments.q_angle must be a finite value >= 0 (rad^2)");
  return checkAlpha("segments", alpha);
}
Status AdaParams::validate(double) const {
  if (!finiteNonNeg(q_slope))
    return bad("ada.q_slope must be a finite value >= 0 (relative to u^2)");
  return checkAlpha("ada", alpha);
}

namespace {

// 2x2 Kalman state in scalars: x = (x0, x1), symmetric P = [[p00, p01], [p01, p11]].
struct FilterState {
  double x0 = 0, x1 = 0, p00 = 0, p01 = 0, p11 = 0;
  // P <- F P F^T for F = [[a, b], [c, d]].
  void propagate(double a, double b, double c, double d) {
    const double q00 = a * a * p00 + 2 * a * b * p01 + b * b * p11;
    const double q01 = a * c * p00 + (a * d + b * c) * p01 + b * d * p11;
    const double q11 = c * c * p00 + 2 * c * d * p01 + d * d * p11;
    p00 = q00, p01 = q01, p11 = q11;
  }
  // Update with a range measurement (H = [1 0]) of innovation nu and inverse innovation
  // variance inv_S.
  void update(double nu, double inv_S) {
    const double k0 = p00 * inv_S, k1 = p01 * inv_S;
    x0 += k0 * nu;
    x1 += k1 * nu;
    p11 -= k1 * p01;
    p01 -= k0 * p01;
    p00 -= k0 * p00;
  }
};

// Sequential gating shared by the three filters. The filter provides
//   int initReadings();                       readings that start a segment (1 or 2)
//   void init(const Scan&, int k, FilterState&);   from readings k .. k + initReadings() - 1
//   bool predict(FilterState&, double R, double& S, double& inv_S)
//                                             one beam step, and the innovation variance of a
//                                             range measurement with variance R and its inverse
//                                             (computed so that its division does not wait for
//                                             the prediction's); false if the model breaks down
//   double measure(const Scan&, int k, double& R);  reading k as the measured first state
//                                             component (H = [1 0]) and its variance R
// A pass is resumable so that two can run interleaved (segmentSequential).
template <typename Filter>
struct GatePass {
  const Scan& s;
  const BreakpointParams& common;
  double gate;
  Filter f;
  BreakpointSegmentation& out;
  FilterState st;
  int start = 0, count = 1;
  int k = 1;  // the next reading to test

  GatePass(const Scan& scan, const BreakpointParams& c, double g, const Filter& model,
           BreakpointSegmentation& o)
      : s(scan), common(c), gate(g), f(model), out(o) {}

  void begin(int first) {
    start = first;
    count = 1;
    k = first + 1;
    if (f.initReadings() == 1) f.init(s, first, st);
  }
  void close(int last) {
    if (last - start + 1 >= common.min_cluster_points) out.clusters.push_back({start, last});
  }
  void breakAt(int left) {
    Breakpoint bp;
    bp.left = left;
    bp.gap_beams = s.beam[left + 1] - s.beam[left] - 1;
    bp.nearer = s.r[left] < s.r[left + 1] ? Breakpoint::Nearer::left : Breakpoint::Nearer::right;
    out.breakpoints.push_back(bp);
    close(left);
    start = left + 1;
  }
  // Tests reading k and moves on; true if a segment ended there. The pass's state after a
  // restart is a function of (k, start, count) alone: the filter is re-initialised from the
  // scan.
  bool step() {
    const int need = f.initReadings();
    const int apart = s.beam[k] - s.beam[k - 1];
    bool split = apart - 1 > common.max_gap_beams;
    if (!split && count < need) {  // second reading of a two-reading start: nothing to test yet
      ++count;
      f.init(s, start, st);
      ++k;
      return false;
    }
    if (!split) {
      double S = 0, inv_S = 0, R = 0;
      const double z = f.measure(s, k, R);
      for (int a = 0; a < apart && !split; ++a) split = !f.predict(st, R, S, inv_S);
      if (!split) {
        const double nu = z - st.x0;
        split = nu * nu > gate * S;
        if (!split) {
          st.update(nu, inv_S);
          ++count;
          ++k;
          return false;
        }
      }
    }
    if (need == 2 && count == 2 && apart - 1 <= common.max_gap_beams && k == start + 2) {
      // The first test after a two-reading start failed: the start reading is the odd one
      // out (an isolated reading); restart from the next two.
      breakAt(start);
      count = 2;
      f.init(s, start, st);
    } else {
      breakAt(k - 1);
      count = 1;
      if (need == 1) f.init(s, k, st);
    }
    ++k;
    return true;
  }
};

// Each reading's update waits for the previous one, so one pass is bound by latency, not by
// throughput. The scan is therefore cut in two and the second half run as its own pass, from
// a fresh start, interleaved with the first. The first pass then goes on into the second
// half until it restarts in exactly the state in which the second pass restarted at the same
// reading: from there both passes compute the same thing, and the second pass's segments are
// taken. The result is identical to one pass over the whole scan (tested); if the passes
// never meet, the first pass simply runs to the end.
thread_local bool interleaved_passes = true;

template <typename Filter>
void segmentSequential(const Scan& s, const BreakpointParams& common, double alpha,
                       const Filter& model, BreakpointSegmentation& out) {
  out.clear();
  const int m = static_cast<int>(s.readings());
  if (m == 0) return;
  const double gate = chiSquareQuantile(1, alpha);
  GatePass<Filter> a{s, common, gate, model, out};
  a.begin(0);
  constexpr int kMinReadingsToSplit = 64;
  if (m < kMinReadingsToSplit || !interleaved_passes) {
    while (a.k < m) a.step();
    a.close(m - 1);
    return;
  }
  struct Restart {
    int k, start, count;
    std::size_t breakpoints, clusters;  // sizes of the second pass's output after it
  };
  thread_local BreakpointSegmentation tail;
  thread_local std::vector<Restart> restarts;
  tail.clear();
  restarts.clear();
  GatePass<Filter> b{s, common, gate, model, tail};
  const int h = m / 2;
  b.begin(h);
  auto stepB = [&] {
    if (b.step())
      restarts.push_back({b.k, b.start, b.count, tail.breakpoints.size(), tail.clusters.size()});
  };
  while (a.k < h && b.k < m) {
    a.step();
    stepB();
  }
  while (b.k < m) stepB();
  b.close(m - 1);
  while (a.k < h) a.step();
  std::size_t e = 0;
  while (a.k < m) {
    if (!a.step()) continue;
    while (e < restarts.size() && restarts[e].k < a.k) ++e;
    if (e == restarts.size()) continue;
    const Restart& r = restarts[e];
    if (r.k == a.k && r.start == a.start && r.count == a.count) {
      out.breakpoints.insert(out.breakpoints.end(),
                             tail.breakpoints.begin() + static_cast<std::ptrdiff_t>(r.breakpoints),
                             tail.breakpoints.end());
      out.clusters.insert(out.clusters.end(),
                          tail.clusters.begin() + static_cast<std::ptrdiff_t>(r.clusters),
                          tail.clusters.end());
      return;
    }
  }
  a.close(m - 1);
}

struct KalmanFilterModel {
  const KalmanBreakpointParams& p;
  const NoiseModel& noise;
  double d;  // angular step
  int initReadings() const { return 1; }
  void init(const Scan& s, int k, FilterState& st) {
    // Range known to sigma_r, slope unknown: |dr/dphi| = r tan(incidence) <= 5.7 r up to 80 deg.
    st.x0 = s.r[k];
    st.x1 = 0;
    st.p00 = noise.sigma_range * noise.sigma_range;
    st.p01 = 0;
    st.p11 = 25.0 * s.r[k] * s.r[k];
  }
  bool predict(FilterState& st, double R, double& S, double& inv_S) {
    // F = [[1, d], [0, 1]], Q = q r^2 [[d^3/3, d^2/2], [d^2/2, d]]: the slope dr/dphi of a
    // surface scales with the range, so does its change at a corner. r is the reading's
    // measured range (from measure()), which keeps the scaling off the filter's dependency chain.
    const double qr = p.q * r2_;
    st.x0 += d * st.x1;
    st.propagate(1, d, 0, 1);
    st.p00 += qr * d * d * d / 3;
    st.p01 += qr * d * d / 2;
    st.p11 += qr * d;
    S = st.p00 + R;
    inv_S = 1.0 / S;
    return true;
  }
  double measure(const Scan& s, int k, double& R) {
    R = noise.sigma_range * noise.sigma_range;
    r2_ = s.r[k] * s.r[k];
    return s.r[k];
  }
  double r2_ = 0;
};

// Covariance J diag(v, v) J^T of a state derived from two readings, J = [[0, 1], [a0, a1]].
void twoReadingCovariance(double v, double a0, double a1, FilterState& st) {
  st.p00 = v;
  st.p01 = v * a1;
  st.p11 = v * (a0 * a0 + a1 * a1);
}

struct SegmentsModel {
  const SegmentsParams& p;
  const NoiseModel& noise;
  double sd, cd;  // sine and cosine of the angular step
  // Sine and cosine of 1 .. 11 steps, for the pair that starts a segment across a gap.
  double sn[12], cs[12];
  SegmentsModel(const SegmentsParams& params, const NoiseModel& n, double step)
      : p(params), noise(n), sd(std::sin(step)), cd(std::cos(step)) {
    for (int a = 1; a < 12; ++a) sn[a] = std::sin(a * step), cs[a] = std::cos(a * step);
  }
  int initReadings() const { return 2; }
  // Table 1's state (r, phi), phi the angle between the wall and the ray back to the sensor,
  // carried as (r, t = cot phi): the law-of-sines step r' = r sin(phi) / sin(phi + d) becomes
  // r' = r / D, t' = (t cos d - sin d) / D with D = cos d + t sin d, one division and no
  // trigonometry. (The printed Jacobian has sin(phi) where dr'/dphi has sin(d).)
  void init(const Scan& s, int k, FilterState& st) {
    // The angle phi0 at reading k between the ray back to the sensor and the line to reading
    // k + 1 (law of sines): cot phi0 = B / A with A = r1 sin d, B = r0 - r1 cos d; then one
    // step on to reading k + 1, t1 = cot(phi0 + d), and d t1 / d phi = -(1 + t1^2).
    const int a = s.beam[k + 1] - s.beam[k];
    const double sdk = a < 12 ? sn[a] : std::sin(s.phi[k + 1] - s.phi[k]);
    const double cdk = a < 12 ? cs[a] : std::cos(s.phi[k + 1] - s.phi[k]);
    const double r0 = s.r[k], r1 = s.r[k + 1];
    const double A = r1 * sdk, B = r0 - r1 * cdk, n2 = A * A + B * B;
    const double t0 = B / A, t1 = (t0 * cdk - sdk) / (t0 * sdk + cdk);
    const double dt = -(1.0 + t1 * t1);
    const double a0 = -A / n2, a1 = (B * sdk + A * cdk) / n2;  // d phi0 / d r0, d phi0 / d r1
    st.x0 = r1;
    st.x1 = t1;
    twoReadingCovariance(noise.sigma_range * noise.sigma_range, dt * a0, dt * a1, st);
  }
  bool predict(FilterState& st, double R, double& S, double& inv_S) {
    const double r = st.x0, t = st.x1;
    const double D = cd + t * sd;
    if (!(D > 1e-3)) return false;  // phi + d reaches pi: the ray no longer meets the line ahead
    const double iD = 1.0 / D;
    // F = [[1/D, -r sd / D^2], [0, 1/D^2]]; predicted p00 = A / D^4 + q_range with A free of
    // divisions, so 1 / S = D^4 / (A + (q_range + R) D^4) needs no 1/D.
    const double D2 = D * D, D4 = D2 * D2, rs = r * sd;
    const double A = D2 * st.p00 - 2 * D * rs * st.p01 + rs * rs * st.p11;
    inv_S = D4 / (A + (p.q_range + R) * D4);
    const double a = iD, b = -rs * iD * iD, dd = iD * iD;
    const double q01 = a * dd * st.p01 + b * dd * st.p11;
    st.p11 = dd * dd * st.p11 + p.q_angle;
    st.p01 = q01;
    st.p00 = A * dd * dd + p.q_range;
    S = st.p00 + R;
    st.x0 = r * iD;
    st.x1 = (t * cd - sd) * iD;
    return true;
  }
  double measure(const Scan& s, int k, double& R) const {
    R = noise.sigma_range * noise.sigma_range;
    return s.r[k];
  }
};

struct AdaModel {
  const AdaParams& p;
  const NoiseModel& noise;
  double c;  // cosine of the angular step
  int initReadings() const { return 2; }
  // Eq. 13's planar prediction r_{k+2} = r_k r_{k+1} / (2 r_k cos da - r_{k+1}) is linear in
  // the inverse range u = 1/r: u_{k+2} = 2 cos(da) u_{k+1} - u_k. The filter runs on
  // (u_k, u_{k-1}) with F = [[2 cos da, -1], [1, 0]]; a range reading is the measurement
  // u = 1/r with variance sigma_r^2 / r^4 (first order).
  void init(const Scan& s, int k, FilterState& st) {
    const double u0 = 1.0 / s.r[k], u1 = 1.0 / s.r[k + 1];
    st.x0 = u1;
    st.x1 = u0;
    const double v = noise.sigma_range * noise.sigma_range;
    st.p00 = v * u1 * u1 * u1 * u1;
    st.p01 = 0;
    st.p11 = v * u0 * u0 * u0 * u0;
  }
  bool predict(FilterState& st, double R, double& S, double& inv_S) {
    const double u = 2 * c * st.x0 - st.x1;
    if (!(u > 0)) return false;  // the predicted range is at infinity or behind: no plane ahead
    st.propagate(2 * c, -1, 1, 0);
    st.p00 += p.q_slope * u * u;  // relative: curvature and corners change u by a share of itself
    st.x1 = st.x0;
    st.x0 = u;
    S = st.p00 + R;
    inv_S = 1.0 / S;
    return true;
  }
  double measure(const Scan& s, int k, double& R) const {
    const double u = 1.0 / s.r[k];
    R = noise.sigma_range * noise.sigma_range * u * u * u * u;
    return u;
  }
};

}  // namespace

void setInterleavedKalmanPasses(bool on) { interleaved_passes = on; }

void segmentKalman(const Scan& s, const KalmanBreakpointParams& p, const BreakpointParams& common,
                   const NoiseModel& noise, BreakpointSegmentation& out) {
  KalmanFilterModel f{p, noise, s.angle_increment};
  segmentSequential(s, common, p.alpha, f, out);
}
void segmentSegments(const Scan& s, const SegmentsParams& p, const BreakpointParams& common,
                     const NoiseModel& noise, BreakpointSegmentation& out) {
  SegmentsModel f(p, noise, s.angle_increment);
  segmentSequential(s, common, p.alpha, f, out);
}
void segmentAda(const Scan& s, const AdaParams& p, const BreakpointParams& common,
                const NoiseModel& noise, BreakpointSegmentation& out) {
  AdaModel f{p, noise, std::cos(s.angle_increment)};
  segmentSequential(s, common, p.alpha, f, out);
}

// ---- registry ----

#define SCANFEAT_FIELDS(Params, ...)                                \
  const std::vector<ParamField<Params>>& Params::fields() {         \
    static const std::vector<ParamField<Params>> f = {__VA_ARGS__}; \
    return f;                                                       \
  }
SCANFEAT_FIELDS(DietmayerParams, {"c0", &DietmayerParams::c0})
SCANFEAT_FIELDS(SantosParams, {"c0", &SantosParams::c0}, {"beta_deg", &SantosParams::beta, true})
SCANFEAT_FIELDS(LeeParams, {"threshold", &LeeParams::threshold})
SCANFEAT_FIELDS(KalmanBreakpointParams, {"q", &KalmanBreakpointParams::q},
                {"alpha", &KalmanBreakpointParams::alpha})
SCANFEAT_FIELDS(SegmentsParams, {"q_range", &SegmentsParams::q_range},
                {"q_angle", &SegmentsParams::q_angle}, {"alpha", &SegmentsParams::alpha})
SCANFEAT_FIELDS(AdaParams, {"q_slope", &AdaParams::q_slope}, {"alpha", &AdaParams::alpha})
#undef SCANFEAT_FIELDS

#define SCANFEAT_SEGMENT(Params, function)                                                     \
  void Params::segment(const Scan& s, const BreakpointParams& common, const NoiseModel& noise, \
                       BreakpointSegmentation& out) const {                                    \
    function(s, *this, common, noise, out);                                                    \
  }
SCANFEAT_SEGMENT(DietmayerParams, segmentDietmayer)
SCANFEAT_SEGMENT(SantosParams, segmentSantos)
SCANFEAT_SEGMENT(LeeParams, segmentLee)
SCANFEAT_SEGMENT(KalmanBreakpointParams, segmentKalman)
SCANFEAT_SEGMENT(SegmentsParams, segmentSegments)
SCANFEAT_SEGMENT(AdaParams, segmentAda)
#undef SCANFEAT_SEGMENT

Status SegmenterParams::validate(double inc) const {
  if (Status s = breakpoints.validateShared(); !s.ok()) return s;
  switch (kind) {
    case Kind::abd: return breakpoints.validate(inc);
#define SCANFEAT_VALIDATE(id, Params) \
  case Kind::id: return id.validate(inc);
      SCANFEAT_SEGMENTERS(SCANFEAT_VALIDATE)
#undef SCANFEAT_VALIDATE
  }
  return Status::success();
}

void runSegmenter(const Scan& s, const SegmenterParams& p, const NoiseModel& noise,
                  BreakpointSegmentation& out) {
  switch (p.kind) {
    case SegmenterKind::abd: segmentAdaptiveBreakpoints(s, p.breakpoints, noise, out); break;
#define SCANFEAT_RUN(id, Params) \
  case SegmenterKind::id: p.id.segment(s, p.breakpoints, noise, out); break;
      SCANFEAT_SEGMENTERS(SCANFEAT_RUN)
#undef SCANFEAT_RUN
  }
}

}  // namespace scanfeat

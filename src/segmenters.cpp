#include "scanfeat/segmentation/segmenters.h"

#include <cmath>
#include <sstream>

#include <Eigen/Core>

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
  if (!(threshold > 0 && threshold < 1)) return bad("lee.threshold must lie in (0, 1) (dimensionless)");
  return Status::success();
}

double leeRatio(double ri, double rj) { return std::fabs(ri - rj) / (ri + rj); }

void segmentDietmayer(const Scan& s, const DietmayerParams& p, const BreakpointParams& common, const NoiseModel&,
                      BreakpointSegmentation& out) {
  double c1[12];
  for (int k = 1; k <= common.max_gap_beams + 1; ++k) c1[k] = std::sqrt(2.0 * (1.0 - std::cos(k * s.angle_increment)));
  detail::segmentByPairs(s, common, [&](int j, int k, int apart) {
    const double thr = p.c0 + c1[apart] * std::min(s.r[j], s.r[k]);
    return detail::gap2(s, j, k) > thr * thr;
  }, out);
}

void segmentSantos(const Scan& s, const SantosParams& p, const BreakpointParams& common, const NoiseModel&,
                   BreakpointSegmentation& out) {
  double f[12];
  for (int k = 1; k <= common.max_gap_beams + 1; ++k) {
    const double a = k * s.angle_increment;
    f[k] = std::sqrt(2.0 * (1.0 - std::cos(a))) / ((1.0 / std::tan(p.beta)) * (std::cos(a / 2) - std::sin(a / 2)));
  }
  detail::segmentByPairs(s, common, [&](int j, int k, int apart) {
    const double thr = p.c0 + f[apart] * std::min(s.r[j], s.r[k]);
    return detail::gap2(s, j, k) > thr * thr;
  }, out);
}

void segmentLee(const Scan& s, const LeeParams& p, const BreakpointParams& common, const NoiseModel&,
                BreakpointSegmentation& out) {
  detail::segmentByPairs(s, common, [&](int j, int k, int) { return leeRatio(s.r[j], s.r[k]) > p.threshold; }, out);
}

// ---- Kalman-based ----

Status KalmanBreakpointParams::validate(double) const {
  if (!finiteNonNeg(q)) return bad("kf.q must be a finite value >= 0 (m^2/rad^3)");
  return checkAlpha("kf", alpha);
}
Status SegmentsParams::validate(double) const {
  if (!finiteNonNeg(q_range)) return bad("segments.q_range must be a finite value >= 0 (m^2)");
  if (!finiteNonNeg(q_angle)) return bad("segments.q_angle must be a finite value >= 0 (rad^2)");
  return checkAlpha("segments", alpha);
}
Status AdaParams::validate(double) const {
  if (!finiteNonNeg(q_range)) return bad("ada.q_range must be a finite value >= 0 (m^2)");
  if (!finiteNonNeg(q_slope)) return bad("ada.q_slope must be a finite value >= 0 ((m/rad)^2)");
  return checkAlpha("ada", alpha);
}

namespace {

struct FilterState {
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  Eigen::Matrix2d P = Eigen::Matrix2d::Zero();
};

// Sequential gating shared by the three filters. The filter provides
//   int initReadings();                       readings that start a segment (1 or 2)
//   void init(const Scan&, int k, FilterState&);   from readings k .. k + initReadings() - 1
//   bool predict(FilterState&, double dphi);  one step of dphi; false if the model breaks down
// and the measurement is the range (H = [1 0]).
template <typename Filter>
void segmentSequential(const Scan& s, const BreakpointParams& common, const NoiseModel& noise, double alpha,
                       const Filter& f, BreakpointSegmentation& out) {
  out.clear();
  const int m = static_cast<int>(s.readings());
  if (m == 0) return;
  const double gate = chiSquareQuantile(1, alpha);
  const double R = noise.sigma_range * noise.sigma_range;
  const int need = f.initReadings();
  FilterState st;
  int start = 0, count = 1;
  if (need == 1) f.init(s, 0, st);
  auto close = [&](int last) {
    if (last - start + 1 >= common.min_cluster_points) out.clusters.push_back({start, last});
  };
  auto breakAt = [&](int left) {
    Breakpoint bp;
    bp.left = left;
    bp.gap_beams = s.beam[left + 1] - s.beam[left] - 1;
    bp.nearer = s.r[left] < s.r[left + 1] ? Breakpoint::Nearer::left : Breakpoint::Nearer::right;
    out.breakpoints.push_back(bp);
    close(left);
    start = left + 1;
  };
  for (int k = 1; k < m; ++k) {
    const int apart = s.beam[k] - s.beam[k - 1];
    bool split = apart - 1 > common.max_gap_beams;
    if (!split && count < need) {  // second reading of a two-reading start: nothing to test yet
      ++count;
      f.init(s, start, st);
      continue;
    }
    if (!split) {
      const double step = (s.phi[k] - s.phi[k - 1]) / apart;
      for (int a = 0; a < apart && !split; ++a) split = !f.predict(st, step);
      if (!split) {
        const double S = st.P(0, 0) + R;
        const double nu = s.r[k] - st.x[0];
        split = nu * nu > gate * S;
        if (!split) {  // update with H = [1 0]
          const Eigen::Vector2d K = st.P.col(0) / S;
          st.x += K * nu;
          st.P -= K * st.P.row(0);
          ++count;
        }
      }
    }
    if (!split) continue;
    if (need == 2 && count == 2 && apart - 1 <= common.max_gap_beams && k == start + 2) {
      // The first test after a two-reading start failed: the start reading is the odd one
      // out (an isolated reading); restart from the next two.
      breakAt(start);
      count = 2;
      f.init(s, start, st);
      continue;
    }
    breakAt(k - 1);
    count = 1;
    if (need == 1) f.init(s, k, st);
  }
  close(m - 1);
}

struct KalmanFilterModel {
  const KalmanBreakpointParams& p;
  const NoiseModel& noise;
  int initReadings() const { return 1; }
  void init(const Scan& s, int k, FilterState& st) const {
    // Range known to sigma_r, slope unknown: |dr/dphi| = r tan(incidence) <= 5.7 r up to 80 deg.
    st.x << s.r[k], 0.0;
    st.P << noise.sigma_range * noise.sigma_range, 0, 0, 25.0 * s.r[k] * s.r[k];
  }
  bool predict(FilterState& st, double d) const {
    Eigen::Matrix2d F;
    F << 1, d, 0, 1;
    Eigen::Matrix2d Q;
    Q << d * d * d / 3, d * d / 2, d * d / 2, d;
    st.x = F * st.x;
    st.P = F * st.P * F.transpose() + p.q * Q;
    return true;
  }
};

// Angle at the reading between the ray back to the sensor and the line through the next one,
// from two readings (law of sines), with its derivatives with respect to both ranges.
void startAngle(double r0, double r1, double d, double& phi, double& dphi_dr0, double& dphi_dr1) {
  const double A = r1 * std::sin(d), B = r0 - r1 * std::cos(d), n2 = A * A + B * B;
  phi = std::atan2(A, B);
  dphi_dr0 = -A / n2;
  dphi_dr1 = (B * std::sin(d) + A * std::cos(d)) / n2;
}

struct SegmentsModel {
  const SegmentsParams& p;
  const NoiseModel& noise;
  int initReadings() const { return 2; }
  void init(const Scan& s, int k, FilterState& st) const {
    const double d = s.phi[k + 1] - s.phi[k];
    double phi0, a0, a1;
    startAngle(s.r[k], s.r[k + 1], d, phi0, a0, a1);
    // State at reading k+1: (r1, phi0 + d); d(state)/d(r0, r1) = [[0, 1], [a0, a1]].
    st.x << s.r[k + 1], phi0 + d;
    Eigen::Matrix2d J;
    J << 0, 1, a0, a1;
    st.P = noise.sigma_range * noise.sigma_range * J * J.transpose();
  }
  bool predict(FilterState& st, double d) const {
    // Table 1: r' = r sin(phi) / sin(phi + d), phi' = phi + d. The printed Jacobian has sin(phi)
    // where the derivative has sin(d): dr'/dphi = r sin(d) / sin^2(phi + d).
    const double r = st.x[0], phi = st.x[1], sn = std::sin(phi + d);
    if (!(sn > 1e-3) || !(std::sin(phi) > 0)) return false;  // the ray no longer meets the line ahead
    Eigen::Matrix2d F;
    F << std::sin(phi) / sn, r * std::sin(d) / (sn * sn), 0, 1;
    st.x << r * std::sin(phi) / sn, phi + d;
    st.P = F * st.P * F.transpose();
    st.P(0, 0) += p.q_range;
    st.P(1, 1) += p.q_angle;
    return true;
  }
};

struct AdaModel {
  const AdaParams& p;
  const NoiseModel& noise;
  int initReadings() const { return 2; }
  void init(const Scan& s, int k, FilterState& st) const {
    // Slope of the plane through the two readings at the second one: dr/dphi = -r cot(phi).
    const double d = s.phi[k + 1] - s.phi[k], r1 = s.r[k + 1];
    double phi0, a0, a1;
    startAngle(s.r[k], r1, d, phi0, a0, a1);
    const double phi1 = phi0 + d, sn = std::sin(phi1), cot = std::cos(phi1) / sn;
    const double ds_dphi = r1 / (sn * sn);  // d(-r cot(phi))/d(phi)
    st.x << r1, -r1 * cot;
    Eigen::Matrix2d J;  // d(r1, r1') / d(r0, r1)
    J << 0, 1, ds_dphi * a0, -cot + ds_dphi * a1;
    st.P = noise.sigma_range * noise.sigma_range * J * J.transpose();
  }
  bool predict(FilterState& st, double d) const {
    // Exact step of a plane r = rho / cos(phi - alpha) (notes §4).
    const double r = st.x[0], rp = st.x[1], c = std::cos(d), s = std::sin(d);
    const double g = r * c - rp * s;
    if (!(g > 1e-6 * r)) return false;  // the ray no longer meets the plane
    const double h = rp * c + r * s, g2 = g * g, g3 = g2 * g;
    Eigen::Matrix2d F;
    F << r * (r * c - 2 * rp * s) / g2, r * r * s / g2,
        (2 * r * h + r * r * s) / g2 - 2 * r * r * h * c / g3, r * r * c / g2 + 2 * r * r * h * s / g3;
    st.x << r * r / g, r * r * h / g2;
    st.P = F * st.P * F.transpose();
    st.P(0, 0) += p.q_range;
    st.P(1, 1) += p.q_slope;
    return true;
  }
};

}  // namespace

void segmentKalman(const Scan& s, const KalmanBreakpointParams& p, const BreakpointParams& common,
                   const NoiseModel& noise, BreakpointSegmentation& out) {
  segmentSequential(s, common, noise, p.alpha, KalmanFilterModel{p, noise}, out);
}
void segmentSegments(const Scan& s, const SegmentsParams& p, const BreakpointParams& common,
                     const NoiseModel& noise, BreakpointSegmentation& out) {
  segmentSequential(s, common, noise, p.alpha, SegmentsModel{p, noise}, out);
}
void segmentAda(const Scan& s, const AdaParams& p, const BreakpointParams& common, const NoiseModel& noise,
                BreakpointSegmentation& out) {
  segmentSequential(s, common, noise, p.alpha, AdaModel{p, noise}, out);
}

// ---- registry ----

const char* segmenterName(SegmenterParams::Kind k) {
  switch (k) {
    case SegmenterParams::Kind::abd: return "abd";
    case SegmenterParams::Kind::dietmayer: return DietmayerParams::name;
    case SegmenterParams::Kind::santos: return SantosParams::name;
    case SegmenterParams::Kind::lee: return LeeParams::name;
    case SegmenterParams::Kind::kf: return KalmanBreakpointParams::name;
    case SegmenterParams::Kind::segments: return SegmentsParams::name;
    case SegmenterParams::Kind::ada: return AdaParams::name;
  }
  return "?";
}

std::vector<SegmenterParams::Kind> allSegmenters() {
  using K = SegmenterParams::Kind;
  return {K::abd, K::dietmayer, K::santos, K::lee, K::kf, K::segments, K::ada};
}

bool segmenterFromName(const std::string& name, SegmenterParams::Kind& kind) {
  for (auto k : allSegmenters())
    if (name == segmenterName(k)) {
      kind = k;
      return true;
    }
  return false;
}

Status SegmenterParams::validate(double inc) const {
  using K = Kind;
  if (breakpoints.min_cluster_points < 1) return bad("breakpoints.min_cluster_points must be >= 1");
  if (breakpoints.max_gap_beams < 0 || breakpoints.max_gap_beams > 10)
    return bad("breakpoints.max_gap_beams must lie in [0, 10]");
  switch (kind) {
    case K::abd: return breakpoints.validate(inc);
    case K::dietmayer: return dietmayer.validate(inc);
    case K::santos: return santos.validate(inc);
    case K::lee: return lee.validate(inc);
    case K::kf: return kf.validate(inc);
    case K::segments: return segments.validate(inc);
    case K::ada: return ada.validate(inc);
  }
  return Status::success();
}

void runSegmenter(const Scan& s, const SegmenterParams& p, const NoiseModel& noise, BreakpointSegmentation& out) {
  using K = SegmenterParams::Kind;
  switch (p.kind) {
    case K::abd: segmentAdaptiveBreakpoints(s, p.breakpoints, noise, out); break;
    case K::dietmayer: segmentDietmayer(s, p.dietmayer, p.breakpoints, noise, out); break;
    case K::santos: segmentSantos(s, p.santos, p.breakpoints, noise, out); break;
    case K::lee: segmentLee(s, p.lee, p.breakpoints, noise, out); break;
    case K::kf: segmentKalman(s, p.kf, p.breakpoints, noise, out); break;
    case K::segments: segmentSegments(s, p.segments, p.breakpoints, noise, out); break;
    case K::ada: segmentAda(s, p.ada, p.breakpoints, noise, out); break;
  }
}

}  // namespace scanfeat

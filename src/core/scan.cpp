// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/scan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <tuple>

#include "scanfeat/math.h"

namespace scanfeat {

const char* toString(StatusCode code) {
  switch (code) {
    case StatusCode::ok: return "ok";
    case StatusCode::too_few_points: return "too_few_points";
    case StatusCode::degenerate: return "degenerate";
    case StatusCode::not_converged: return "not_converged";
    case StatusCode::rejected: return "rejected";
    case StatusCode::invalid_input: return "invalid_input";
    case StatusCode::invalid_parameter: return "invalid_parameter";
    case StatusCode::io_error: return "io_error";
  }
  return "unknown";
}

Eigen::Matrix2d NoiseModel::pointCovariance(double range, double bearing) const {
  return pointCovarianceCS(range, std::cos(bearing), std::sin(bearing));
}

double NoiseModel::varianceAlong(double range, double bearing, double nx, double ny) const {
  return varianceAlongCS(range, std::cos(bearing), std::sin(bearing), nx, ny);
}

Status NoiseModel::validate() const {
  // Beyond these no sensor is meant, and the covariances would overflow.
  if (!(sigma_range > 0.0 && sigma_range <= kMaxSigmaRange))
    return Status::error(StatusCode::invalid_parameter,
                         "noise.sigma_range must lie in (0, 10] (m)");
  if (!(sigma_bearing >= 0.0 && sigma_bearing <= kMaxSigmaBearing))
    return Status::error(StatusCode::invalid_parameter,
                         "noise.sigma_bearing must lie in [0, 0.5] (rad)");
  if (!(mixed_pixel_probability >= 0.0 && mixed_pixel_probability < 1.0))
    return Status::error(StatusCode::invalid_parameter,
                         "noise.mixed_pixel_probability must lie in [0, 1)");
  return Status::success();
}

void Scan::reset(std::size_t n) {
  valid.assign(n, 0);
  beam_offset = 0;
  beam.clear();
  r.clear();
  phi.clear();
  x.clear();
  y.clear();
}

void Scan::addReading(int b, double range, double bearing) {
  valid[b] = 1;
  beam.push_back(b);
  r.push_back(range);
  phi.push_back(bearing);
  x.push_back(range * std::cos(bearing));
  y.push_back(range * std::sin(bearing));
}

void Scan::finalize() {
  const std::size_t m = r.size();
  for (auto* v : {&sx, &sy, &sxx, &sxy, &syy, &scc, &scs, &szx, &szy, &szz}) v->resize(m + 1);
  sx[0] = sy[0] = sxx[0] = sxy[0] = syy[0] = scc[0] = scs[0] = 0.0;
  szx[0] = szy[0] = szz[0] = 0.0;
  // The running sums stay in registers (the arrays could alias, so the compiler would reload
  // each from memory); the additions are the same, in the same order.
  double azx = 0, azy = 0, azz = 0, acc = 0, acs = 0;
  double ax = 0, ay = 0, axx = 0, axy = 0, ayy = 0;
  const double *px = x.data(), *py = y.data(), *pr = r.data();
  for (std::size_t k = 0; k < m; ++k) {
    const double xk = px[k], yk = py[k], rk = pr[k];
    const double z = xk * xk + yk * yk;
    szx[k + 1] = azx += z * xk;
    szy[k + 1] = azy += z * yk;
    szz[k + 1] = azz += z * z;
    const double c = xk / rk, s = yk / rk;
    scc[k + 1] = acc += c * c;
    scs[k + 1] = acs += c * s;
    sx[k + 1] = ax += xk;
    sy[k + 1] = ay += yk;
    sxx[k + 1] = axx += xk * xk;
    sxy[k + 1] = axy += xk * yk;
    syy[k + 1] = ayy += yk * yk;
  }
}

bool coversFullCircle(const Scan& scan) {
  const double n = static_cast<double>(scan.beams());
  return scan.beams() >= 3 &&
         std::fabs(n * scan.angle_increment - 2.0 * kPi) <= 0.5 * scan.angle_increment;
}

void rotateScan(Scan& scan, int s) {
  const int n = static_cast<int>(scan.beams());
  const std::size_t m = scan.readings();
  // In place (a scan may have 10^6 beams): the readings from beam s on come first, then those
  // before it, a turn further on.
  const std::size_t first = static_cast<std::size_t>(
      std::lower_bound(scan.beam.begin(), scan.beam.end(), s) - scan.beam.begin());
  std::rotate(scan.beam.begin(), scan.beam.begin() + first, scan.beam.end());
  for (auto* v : {&scan.r, &scan.phi, &scan.x, &scan.y})
    std::rotate(v->begin(), v->begin() + first, v->end());
  std::rotate(scan.valid.begin(), scan.valid.begin() + s, scan.valid.end());
  const std::size_t moved = m - first;  // readings that were at or after beam s
  for (std::size_t k = 0; k < m; ++k) {
    if (k < moved) {
      scan.beam[k] -= s;
    } else {
      scan.beam[k] += n - s;
      scan.phi[k] += 2.0 * kPi;
    }
  }
  scan.angle_min += scan.angle_increment * s;
  scan.beam_offset = (scan.beam_offset + s) % n;
  scan.finalize();
}

Status CloudOptions::validate() const {
  if (!(angle_increment >= 0.0 && angle_increment < kPi))
    return Status::error(StatusCode::invalid_parameter,
                         "cloud.angle_increment_deg must lie in [0, 180) (0 = from the points)");
  if (sensor_pose)
    for (double v : *sensor_pose)
      if (!std::isfinite(v) || std::fabs(v) > kMaxRange)
        return Status::error(StatusCode::invalid_parameter,
                             "cloud.sensor_pose must be three finite numbers [x, y, theta_deg]");
  return Status::success();
}

namespace detail {

Status cloudSensorPose(const CloudOptions* options, const double origin[3], const double q[4],
                       std::optional<std::array<double, 3>>& pose) {
  pose.reset();
  if (options && options->sensor_pose) {
    pose = options->sensor_pose;
    return Status::success();
  }
  if (options && !options->use_viewpoint) return Status::success();
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(norm > 0) || !std::isfinite(norm) || !std::isfinite(origin[0]) ||
      !std::isfinite(origin[1]) || !std::isfinite(origin[2]))
    return Status::error(StatusCode::invalid_input,
                         "the cloud's viewpoint (PCD VIEWPOINT) is not a pose: give the sensor "
                         "pose instead (--sensor-pose x,y,theta_deg, or cloud.sensor_pose)");
  const double w = q[0] / norm, x = q[1] / norm, y = q[2] / norm, z = q[3] / norm;
  // The sensor's z axis in the cloud's frame: level and upright means (0, 0, 1).
  if (1.0 - 2.0 * (x * x + y * y) < std::cos(deg2rad(1.0)))
    return Status::error(StatusCode::invalid_input,
                         "the cloud's viewpoint (PCD VIEWPOINT) tilts the sensor by more than 1 "
                         "deg or turns it upside down: a 2D scan's sensor turns about z only "
                         "(give --sensor-pose x,y,theta_deg, or cloud.use_viewpoint: false to "
                         "ignore it)");
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  if (origin[0] == 0 && origin[1] == 0 && std::fabs(yaw) < 1e-12) return Status::success();
  pose = std::array<double, 3>{origin[0], origin[1], yaw};
  return Status::success();
}

}  // namespace detail

namespace {
// What makes a cloud acceptable, for the messages that refuse one.
constexpr const char* kCloudAdvice =
    " (a scan cloud has one point per beam, in beam order, in the sensor frame, with NaN for a "
    "beam without a return: keep the NaNs when filtering, and move the cloud into the sensor "
    "frame first)";

// The per-reading arrays at n entries (the builders write them by index).
void resizeReadings(Scan& scan, std::size_t n) {
  scan.beam.resize(n);
  for (auto* v : {&scan.r, &scan.phi, &scan.x, &scan.y}) v->resize(n);
}

Status tooManyBeams(std::size_t n) {
  return Status::error(StatusCode::invalid_input, std::to_string(n) +
                                                      " beams, more than a scan may have (" +
                                                      std::to_string(kMaxScanBeams) + ")");
}

// Cut the arrays to the m readings written and compute the prefix sums.
Status finishReadings(Scan& scan, std::size_t m) {
  resizeReadings(scan, m);
  if (scan.readings() == 0)
    return Status::error(StatusCode::invalid_input, "no valid readings (all beams are no-returns)");
  scan.finalize();
  return Status::success();
}
}  // namespace

Status scanFromRanges(const double* ranges, std::size_t n, double angle_min, double angle_increment,
                      Scan& scan) {
  if (n == 0) return Status::error(StatusCode::invalid_input, "empty scan (0 beams)");
  if (n > kMaxScanBeams) return tooManyBeams(n);
  if (!(angle_increment > 0.0) || !std::isfinite(angle_increment) || !std::isfinite(angle_min))
    return Status::error(StatusCode::invalid_input, "angular increment must be finite and > 0");
  const double angle_max = angle_min + angle_increment * static_cast<double>(n - 1);
  if (!(std::fabs(angle_min) <= kMaxBearing && std::fabs(angle_max) <= kMaxBearing)) {
    char buf[128];
    std::snprintf(buf, sizeof buf,
                  "bearings must lie within +-4 pi rad (the scan runs from %.6g to %.6g rad)",
                  angle_min, angle_max);
    return Status::error(StatusCode::invalid_input, buf);
  }
  scan.reset(n);
  scan.angle_min = angle_min;
  scan.angle_increment = angle_increment;
  // The beams' bearings and their cosines and sines depend only on the scan's geometry, which
  // a log keeps from one scan to the next: they are computed once per geometry and thread
  // (the same values addReading would compute, so the scan is the same to the bit).
  struct BeamTable {
    double angle_min = 0.0, angle_increment = 0.0;
    std::vector<double> phi, c, s;
  };
  thread_local BeamTable t;
  // Written by index into arrays sized for every beam, then cut to the readings; bearing(i)
  // gives beam i's angle, cosine and sine.
  auto readings = [&](auto bearing) {
    resizeReadings(scan, n);
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double rr = ranges[i];
      if (!usableRange(rr)) continue;
      const auto [phi, c, s] = bearing(i);
      scan.valid[i] = 1;
      scan.beam[m] = static_cast<int>(i);
      scan.r[m] = rr;
      scan.phi[m] = phi;
      scan.x[m] = rr * c;
      scan.y[m] = rr * s;
      ++m;
    }
    return finishReadings(scan, m);
  };
  // A huge scan's table would cost 24 bytes a beam for as long as the thread lives: there the
  // bearings are computed in place (the same values).
  if (n > kReuseBeams)
    return readings([&](std::size_t i) {
      const double phi = angle_min + angle_increment * static_cast<double>(i);
      return std::tuple(phi, std::cos(phi), std::sin(phi));
    });
  if (t.phi.size() != n || t.angle_min != angle_min || t.angle_increment != angle_increment) {
    t.angle_min = angle_min;
    t.angle_increment = angle_increment;
    t.phi.resize(n);
    t.c.resize(n);
    t.s.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      t.phi[i] = angle_min + angle_increment * static_cast<double>(i);
      t.c[i] = std::cos(t.phi[i]);
      t.s[i] = std::sin(t.phi[i]);
    }
  }
  return readings([&](std::size_t i) { return std::tuple(t.phi[i], t.c[i], t.s[i]); });
}

namespace {

// Put the readings on the beams of a regular grid of `step` (0: the median spacing of
// consecutive readings), the first reading on beam 0, when each lies within a quarter step of
// a grid beam of its own; the scan then has the grid's beams. False (the scan as it was) if not.
bool onBeamGrid(Scan& scan, double step) {
  const std::size_t m = scan.readings();
  if (m < 2) return false;
  if (!(step > 0)) {
    thread_local std::vector<double> d;
    d.resize(m - 1);
    for (std::size_t k = 1; k < m; ++k) d[k - 1] = scan.phi[k] - scan.phi[k - 1];
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    step = d[d.size() / 2];
    if (!(step > 0)) return false;
  }
  thread_local std::vector<int> b;
  b.resize(m);
  const double p0 = scan.phi[0];
  for (std::size_t k = 0; k < m; ++k) {
    const double g = (scan.phi[k] - p0) / step;
    if (!(g < static_cast<double>(kMaxScanBeams))) return false;
    b[k] = static_cast<int>(std::lround(g));
    if (std::fabs(g - b[k]) > 0.25 || (k > 0 && b[k] <= b[k - 1])) return false;
  }
  // The least-squares grid through the readings (no round-off of the step adds up).
  double sb = 0, sp = 0, sbb = 0, sbp = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const double p = scan.phi[k] - p0;
    sb += b[k], sp += p, sbb += double(b[k]) * b[k], sbp += b[k] * p;
  }
  const double den = m * sbb - sb * sb, fit = den > 0 ? (m * sbp - sb * sp) / den : step;
  if (fit > 0 && std::fabs(fit - step) <= 0.01 * step) step = fit;
  const std::size_t beams = static_cast<std::size_t>(b[m - 1]) + 1;
  scan.valid.assign(beams, 0);
  for (std::size_t k = 0; k < m; ++k) {
    scan.beam[k] = b[k];
    scan.valid[b[k]] = 1;
  }
  scan.angle_increment = step;
  scan.angle_min = p0 + (sp - step * sb) / m;
  return true;
}

}  // namespace

Status scanFromPoints(const double* px, const double* py, const double* bearings, std::size_t n,
                      Scan& scan) {
  const Status s = detail::collectPoints(px, py, bearings, n, scan);
  if (s.ok()) scan.finalize();
  return s;
}

namespace detail {

Status collectPoints(const double* px, const double* py, const double* bearings, std::size_t n,
                     Scan& scan, double grid_step) {
  if (n == 0) return Status::error(StatusCode::invalid_input, "empty cloud (0 points)");
  if (n > kMaxScanBeams) return tooManyBeams(n);
  scan.reset(n);
  // Collect the valid readings with their (possibly estimated) bearings.
  int prev = -1;
  double prev_phi = 0.0;
  bool given_bearings = bearings != nullptr;
  if (given_bearings)
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(bearings[i])) given_bearings = false;
  // Written by index into arrays sized for every beam, then cut to the readings.
  resizeReadings(scan, n);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = px[i], yi = py[i];
    if (!std::isfinite(xi) || !std::isfinite(yi)) continue;
    const double ri = std::sqrt(xi * xi + yi * yi);
    if (!usableRange(ri)) continue;
    double ph = given_bearings ? bearings[i] : std::atan2(yi, xi);
    if (prev >= 0) {
      if (xi == scan.x[m - 1] && yi == scan.y[m - 1]) {
        std::ostringstream os;
        os << "duplicate points at beams " << prev << " and " << i;
        return Status::error(StatusCode::invalid_input, os.str());
      }
      if (!given_bearings && ph < prev_phi - kPi) ph += 2.0 * kPi;  // unwrap past +-pi
      if (!(ph > prev_phi)) {
        std::ostringstream os;
        os << "non-monotonic bearings: beam " << i << " (" << rad2deg(ph)
           << " deg) does not follow beam " << prev << " (" << rad2deg(prev_phi) << " deg)"
           << kCloudAdvice;
        return Status::error(StatusCode::invalid_input, os.str());
      }
    }
    scan.valid[i] = 1;
    scan.beam[m] = static_cast<int>(i);
    scan.r[m] = ri;
    scan.phi[m] = ph;
    scan.x[m] = xi;
    scan.y[m] = yi;
    ++m;
    prev = static_cast<int>(i);
    prev_phi = ph;
  }
  resizeReadings(scan, m);
  if (m == 0)
    return Status::error(StatusCode::invalid_input, "no valid readings (all points are NaN)");

  // Angular geometry.
  if (given_bearings && n >= 2) {
    for (std::size_t i = 1; i < n; ++i)
      if (!(bearings[i] > bearings[i - 1])) {
        std::ostringstream os;
        os << "non-monotonic bearings at beams " << i - 1 << " and " << i << kCloudAdvice;
        return Status::error(StatusCode::invalid_input, os.str());
      }
    scan.angle_min = bearings[0];
    scan.angle_increment = (bearings[n - 1] - bearings[0]) / static_cast<double>(n - 1);
  } else {
    if (m < 2)
      return Status::error(StatusCode::invalid_input,
                           "cannot infer the angular step from a single valid reading");
    // Step = median of per-beam increments between consecutive valid readings.
    thread_local std::vector<double> steps;
    steps.clear();
    for (std::size_t k = 1; k < m; ++k)
      steps.push_back((scan.phi[k] - scan.phi[k - 1]) /
                      static_cast<double>(scan.beam[k] - scan.beam[k - 1]));
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    scan.angle_increment = steps[steps.size() / 2];
    scan.angle_min = scan.phi[0] - scan.angle_increment * scan.beam[0];
  }
  // The bearings must lie on the regular grid angle_min + i * increment.
  auto offGrid = [&scan, m]() {
    for (std::size_t k = 0; k < m; ++k)
      if (std::fabs(scan.phi[k] - (scan.angle_min + scan.angle_increment * scan.beam[k])) >
          0.5 * scan.angle_increment)
        return k;
    return m;
  };
  if (!given_bearings && offGrid() < m) {
    // Over very many beams the median step's round-off (bearings from single-precision x, y)
    // adds up: the least-squares grid through every reading has none of it.
    double sb = 0, sp = 0, sbb = 0, sbp = 0;
    const double b0 = scan.beam[0], p0 = scan.phi[0];
    for (std::size_t k = 0; k < m; ++k) {
      const double b = scan.beam[k] - b0, p = scan.phi[k] - p0;
      sb += b, sp += p, sbb += b * b, sbp += b * p;
    }
    const double den = m * sbb - sb * sb;
    if (den > 0) {
      const double step = (m * sbp - sb * sp) / den;
      // Only round-off: a grid that needs another step is irregular, not imprecise.
      if (step > 0 && std::fabs(step - scan.angle_increment) <= 1e-3 * scan.angle_increment) {
        scan.angle_increment = step;
        scan.angle_min = p0 + (sp - step * sb) / m - step * b0;
      }
    }
  }
  // A cloud whose no-return points were removed: its readings lie on a grid with gaps.
  if (offGrid() < m && onBeamGrid(scan, grid_step)) return Status::success();
  if (const std::size_t k = offGrid(); k < m) {
    const double expect = scan.angle_min + scan.angle_increment * scan.beam[k];
    std::ostringstream os;
    os << "irregular bearings: beam " << scan.beam[k] << " is at " << rad2deg(scan.phi[k])
       << " deg, expected " << rad2deg(expect) << " deg from the angular step "
       << rad2deg(scan.angle_increment) << " deg, and the points lie on no grid of one angular step"
       << kCloudAdvice;
    return Status::error(StatusCode::invalid_input, os.str());
  }
  return Status::success();
}

}  // namespace detail
}  // namespace scanfeat

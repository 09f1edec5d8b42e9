// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/preprocessing/preprocess.h"

#include <algorithm>
#include <cmath>

#include "scanfeat/math.h"

namespace scanfeat {

Status PreprocessParams::validate() const {
  auto bad = [](const char* m) { return Status::error(StatusCode::invalid_parameter, m); };
  if (median_window != 0 && (median_window < 3 || median_window % 2 == 0 || median_window > 51))
    return bad("preprocess.median_window must be 0 (off) or odd in [3, 51]");
  if (range_bias.size() > 8) return bad("preprocess.range_bias may have at most 8 coefficients");
  for (double c : range_bias)
    if (!std::isfinite(c)) return bad("preprocess.range_bias coefficients must be finite");
  if (!(beam_time >= 0) || beam_time > 1.0) return bad("preprocess.beam_time must lie in [0, 1] s");
  if (!(rotation_period > 0) || rotation_period > 10.0)
    return bad("preprocess.rotation_period must lie in (0, 10] s");
  return Status::success();
}

Twist sensorTwist(double tv, double rv, const std::array<double, 3>& mount) {
  // Velocity of the mount point in the robot frame: v + omega x offset.
  const double vx = tv - rv * mount[1], vy = rv * mount[0];
  const double c = std::cos(mount[2]), s = std::sin(mount[2]);
  return {c * vx + s * vy, -s * vx + c * vy, rv};
}

std::optional<Twist> twistFromOdometry(const std::array<double, 3>& a,
                                       const std::array<double, 3>& b, double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) return std::nullopt;
  const double dth = wrapAngle(b[2] - a[2]);
  // The displacement in the frame of the earlier pose, then the exact inverse of
  // integrateTwist for a constant twist (a chord of the arc, not its tangent).
  const double c = std::cos(a[2]), s = std::sin(a[2]);
  const double dx = c * (b[0] - a[0]) + s * (b[1] - a[1]),
               dy = -s * (b[0] - a[0]) + c * (b[1] - a[1]);
  double ax, ay;
  if (std::fabs(dth) < 1e-9) {
    ax = dx;
    ay = dy;
  } else {
    // [dx, dy] = V [ux, uy] with V = [[sin t, -(1 - cos t)], [1 - cos t, sin t]] / t.
    const double sa = std::sin(dth) / dth, ca = (1.0 - std::cos(dth)) / dth;
    const double det = sa * sa + ca * ca;
    ax = (sa * dx + ca * dy) / det;
    ay = (-ca * dx + sa * dy) / det;
  }
  return Twist{ax / dt, ay / dt, dth / dt};
}

std::array<double, 3> integrateTwist(const Twist& t, double dt) {
  const double th = t.omega * dt, ux = t.vx * dt, uy = t.vy * dt;
  double sa = 1.0, ca = 0.0;
  if (std::fabs(th) > 1e-9) {
    sa = std::sin(th) / th;
    ca = (1.0 - std::cos(th)) / th;
  } else {
    ca = th / 2.0;
  }
  return {sa * ux - ca * uy, ca * ux + sa * uy, th};
}

Status preprocessScan(const PreprocessParams& p, const Scan& in, const std::optional<Twist>& twist,
                      double beam_time, Scan& out) {
  Status s = p.validate();
  if (!s.ok()) return s;
  const std::size_t m = in.readings();
  std::vector<double> r(in.r.begin(), in.r.end());
  // Range bias first: it is a property of each reading, before any neighbourhood is formed.
  if (!p.range_bias.empty())
    for (double& v : r) {
      double b = 0.0, pw = 1.0;
      for (double c : p.range_bias) {
        b += c * pw;
        pw *= v;
      }
      v -= b;
    }
  if (p.median_window > 0 && m > 0) {
    const int h = p.median_window / 2;
    std::vector<double> f(m), w;
    w.reserve(p.median_window);
    // Contiguous runs: readings k-1, k are neighbours when their beams are adjacent.
    for (std::size_t k = 0; k < m; ++k) {
      std::size_t lo = k, hi = k;
      while (lo > 0 && k - lo < static_cast<std::size_t>(h) && in.beam[lo - 1] + 1 == in.beam[lo])
        --lo;
      while (hi + 1 < m && hi - k < static_cast<std::size_t>(h) &&
             in.beam[hi] + 1 == in.beam[hi + 1])
        ++hi;
      // Symmetric about k so that a ramp is not shifted near the end of a run.
      const std::size_t half = std::min(k - lo, hi - k);
      w.assign(r.begin() + (k - half), r.begin() + (k + half + 1));
      std::nth_element(w.begin(), w.begin() + half, w.end());
      f[k] = w[half];
    }
    r.swap(f);
  }
  out.reset(in.beams());
  out.angle_min = in.angle_min;
  out.angle_increment = in.angle_increment;
  const bool move = p.deskew && twist && beam_time != 0;
  // A negative beam time: the beams were taken last to first (a reversed LaserScan,
  // laser_scan.h), so the first beam taken is the last one here.
  const bool reversed = beam_time < 0;
  int ref = 0;
  const int n = static_cast<int>(in.beams());
  if (p.reference == PreprocessParams::Reference::middle) ref = (n - 1) / 2;
  if ((p.reference == PreprocessParams::Reference::last) != reversed) ref = n - 1;
  double last_phi = -1e300;
  for (std::size_t k = 0; k < m; ++k) {
    if (!usableRange(r[k])) continue;
    double rr = r[k], ph = in.phi[k];
    if (move) {
      // The sensor's pose at this beam relative to the reference beam, applied to the reading.
      const auto d = integrateTwist(*twist, (in.beam[k] - ref) * beam_time);
      const double px = rr * std::cos(ph), py = rr * std::sin(ph);
      const double c = std::cos(d[2]), sn = std::sin(d[2]);
      const double qx = d[0] + c * px - sn * py, qy = d[1] + sn * px + c * py;
      rr = std::hypot(qx, qy);
      ph = std::atan2(qy, qx);
      // Bearings must keep increasing; a reading the motion folds behind its neighbour is
      // hidden from the reference pose and dropped.
      if (ph <= last_phi) continue;
    }
    last_phi = ph;
    out.addReading(in.beam[k], rr, ph);
  }
  if (out.readings() == 0)
    return Status::error(StatusCode::invalid_input, "no valid readings after pre-processing");
  out.finalize();
  return Status::success();
}

}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/slam/trajectory_error.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace scanfeat {
namespace slam {

TrajectoryError trajectoryError(const std::vector<Pose>& est, const std::vector<Pose>& ref,
                                const std::vector<int>& deltas) {
  TrajectoryError e;
  const std::size_t n = std::min(est.size(), ref.size());
  e.poses = static_cast<long>(n);
  double sp = 0.0, sh = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    sp += (est[k].head<2>() - ref[k].head<2>()).squaredNorm();
    const double dh = wrapAngle(est[k].z() - ref[k].z());
    sh += dh * dh;
  }
  if (n) e.ate_position = std::sqrt(sp / n), e.ate_heading = std::sqrt(sh / n);
  if (n) {
    Eigen::Vector2d ce = Eigen::Vector2d::Zero(), cr = Eigen::Vector2d::Zero();
    for (std::size_t k = 0; k < n; ++k) ce += est[k].head<2>(), cr += ref[k].head<2>();
    ce /= static_cast<double>(n), cr /= static_cast<double>(n);
    double sxx = 0, sxy = 0;  // sum of dot and cross products of the centred positions
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector2d a = est[k].head<2>() - ce, b = ref[k].head<2>() - cr;
      sxx += a.dot(b);
      sxy += a.x() * b.y() - a.y() * b.x();
    }
    const double ang = std::atan2(sxy, sxx), c = std::cos(ang), s = std::sin(ang);
    double sa = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector2d a = est[k].head<2>() - ce;
      sa += (Eigen::Vector2d(c * a.x() - s * a.y(), s * a.x() + c * a.y()) + cr - ref[k].head<2>())
                .squaredNorm();
    }
    e.ate_position_aligned = std::sqrt(sa / n);
  }
  for (int d : deltas) {
    RelativeError r;
    r.delta = d;
    double st = 0, st2 = 0, sr = 0, sr2 = 0;
    for (std::size_t k = 0; d > 0 && k + d < n; ++k) {
      const Pose re = between(ref[k], ref[k + d]), es = between(est[k], est[k + d]);
      const Pose err = between(es, re);
      const double t = err.head<2>().norm(), a = std::abs(err.z());
      st += t, st2 += t * t, sr += a, sr2 += a * a;
      ++r.pairs;
    }
    if (r.pairs) {
      const double m = static_cast<double>(r.pairs);
      r.trans_mean = st / m, r.rot_mean = sr / m;
      r.trans_std = std::sqrt(std::max(0.0, st2 / m - r.trans_mean * r.trans_mean));
      r.rot_std = std::sqrt(std::max(0.0, sr2 / m - r.rot_mean * r.rot_mean));
    }
    e.relative.push_back(r);
  }
  return e;
}

double poseNees(const std::vector<Pose>& est, const std::vector<Eigen::Matrix3d>& cov,
                const std::vector<Pose>& ref) {
  const std::size_t n = std::min({est.size(), cov.size(), ref.size()});
  double s = 0.0;
  long used = 0;
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::LLT<Eigen::Matrix3d> llt(cov[k]);
    if (llt.info() != Eigen::Success) continue;
    Eigen::Vector3d e = est[k] - ref[k];
    e.z() = wrapAngle(e.z());
    s += e.dot(llt.solve(e));
    ++used;
  }
  return used ? s / used / 3.0 : 0.0;
}

}  // namespace slam
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/slam/map_quality.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace scanfeat {
namespace slam {

bool sameShape(const MapLandmark& a, const MapLandmark& b, const AssociationParams& p) {
  if (a.cls != b.cls) return false;
  if (a.cls == LandmarkClass::line) return segmentGap(a.mean.x(), a.e0, a.e1, b.e0, b.e1) <= 0.0;
  return (a.mean.head<2>() - b.mean.head<2>()).norm() <= p.search_radius;
}

double duplicateDistance(const MapLandmark& a, const Eigen::MatrixXd& ca, const MapLandmark& b,
                         const Eigen::MatrixXd& cb, const AssociationParams& p) {
  constexpr double kFar = std::numeric_limits<double>::infinity();
  if (!sameShape(a, b, p)) return kFar;
  const int dim = dimension(a.cls);
  Eigen::VectorXd v = (b.mean - a.mean).head(dim);
  if (a.cls == LandmarkClass::line) v(0) = wrapAngle(v(0));
  const Eigen::MatrixXd S = ca.topLeftCorner(dim, dim) + cb.topLeftCorner(dim, dim);
  Eigen::LLT<Eigen::MatrixXd> llt(S);
  return llt.info() == Eigen::Success ? v.dot(llt.solve(v)) : kFar;
}

int countDuplicates(const std::vector<MapEntry>& map, const AssociationParams& p) {
  int dups = 0;
  for (std::size_t j = 1; j < map.size(); ++j) {
    const MapLandmark& b = map[j].landmark;
    if (b.merged) continue;
    const double gate = gateThreshold(dimension(b.cls), p.gate_probability);
    for (std::size_t i = 0; i < j; ++i)
      if (!map[i].landmark.merged &&
          duplicateDistance(map[i].landmark, map[i].cov, b, map[j].cov, p) < gate) {
        ++dups;
        break;
      }
  }
  return dups;
}

MapError mapError(const std::vector<MapEntry>& map, const std::vector<MapLandmark>& truth,
                  double max_distance) {
  MapError out;
  for (const MapEntry& e : map) {
    const MapLandmark& m = e.landmark;
    MapError::PerClass& pc = out.per_class[static_cast<int>(m.cls)];
    ++pc.landmarks;
    const int dim = dimension(m.cls);
    const Eigen::MatrixXd C = e.cov.topLeftCorner(dim, dim);
    Eigen::LLT<Eigen::MatrixXd> llt(C);
    if (llt.info() != Eigen::Success) continue;
    const Eigen::Vector2d mid = 0.5 * (m.e0 + m.e1);
    double best = std::numeric_limits<double>::infinity();
    Eigen::VectorXd best_v;
    for (const MapLandmark& t : truth) {
      if (t.cls != m.cls) continue;
      if (m.cls == LandmarkClass::line) {
        // The same wall: parallel within 10 deg, the map segment's middle within max_distance of
        // the true line, and the two segments overlapping along it.
        if (std::abs(wrapAngle(m.mean.x() - t.mean.x())) > deg2rad(10.0)) continue;
        const Eigen::Vector2d n(std::cos(t.mean.x()), std::sin(t.mean.x()));
        if (std::abs(n.dot(mid) - t.mean.y()) > max_distance) continue;
        if (segmentGap(t.mean.x(), t.e0, t.e1, m.e0, m.e1) > 0.0) continue;
      } else if ((t.mean.head<2>() - m.mean.head<2>()).norm() > max_distance) {
        continue;
      }
      Eigen::VectorXd v = (m.mean - t.mean).head(dim);
      if (m.cls == LandmarkClass::line) v(0) = wrapAngle(v(0));
      const double d2 = v.dot(llt.solve(v));
      if (d2 < best) best = d2, best_v = v;
    }
    if (!std::isfinite(best)) continue;
    ++pc.matched;
    pc.mean_abs_error.head(dim) += best_v.cwiseAbs();
    pc.nees += best / dim;
  }
  for (auto& pc : out.per_class)
    if (pc.matched) pc.mean_abs_error /= pc.matched, pc.nees /= pc.matched;
  return out;
}

}  // namespace slam
}  // namespace scanfeat

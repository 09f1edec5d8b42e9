// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/slam/map_quality.h"

#include <algorithm>

#include <Eigen/Cholesky>

namespace scanfeat {
namespace slam {

int countDuplicates(const std::vector<MapEntry>& map, const AssociationParams& p) {
  int dups = 0;
  for (std::size_t j = 1; j < map.size(); ++j) {
    const MapLandmark& b = map[j].landmark;
    const int dim = dimension(b.cls);
    const double gate = chiSquareQuantile(dim, 1.0 - p.gate_probability);
    for (std::size_t i = 0; i < j; ++i) {
      const MapLandmark& a = map[i].landmark;
      if (a.cls != b.cls) continue;
      if (a.cls == LandmarkClass::line) {
        const Eigen::Vector2d u(-std::sin(a.mean.x()), std::cos(a.mean.x()));
        const double a0 = u.dot(a.e0), a1 = u.dot(a.e1), b0 = u.dot(b.e0), b1 = u.dot(b.e1);
        const double gap = std::max(std::min(b0, b1) - std::max(a0, a1),
                                    std::min(a0, a1) - std::max(b0, b1));
        if (gap > 0.0) continue;
      } else if ((a.mean.head<2>() - b.mean.head<2>()).norm() > p.search_radius) {
        continue;
      }
      Eigen::VectorXd v = (b.mean - a.mean).head(dim);
      if (a.cls == LandmarkClass::line) v(0) = wrapAngle(v(0));
      const Eigen::MatrixXd S = map[i].cov.topLeftCorner(dim, dim) + map[j].cov.topLeftCorner(dim, dim);
      Eigen::LLT<Eigen::MatrixXd> llt(S);
      if (llt.info() == Eigen::Success && v.dot(llt.solve(v)) < gate) {
        ++dups;
        break;
      }
    }
  }
  return dups;
}

}  // namespace slam
}  // namespace scanfeat

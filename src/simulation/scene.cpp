// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/simulation/scene.h"

#include <cmath>
#include <limits>

namespace scanfeat {
namespace sim {

void Scene::addBox(double cx, double cy, double w, double h, double angle) {
  Polyline p;
  p.closed = true;
  const double c = std::cos(angle), s = std::sin(angle);
  const double hx[4] = {-w / 2, w / 2, w / 2, -w / 2}, hy[4] = {-h / 2, -h / 2, h / 2, h / 2};
  for (int k = 0; k < 4; ++k)
    p.points.emplace_back(cx + c * hx[k] - s * hy[k], cy + s * hx[k] + c * hy[k]);
  polylines.push_back(p);
}

void Scene::addPerson(double x, double y, double heading) {
  const double nx = -std::sin(heading), ny = std::cos(heading);
  circles.push_back({{x + 0.15 * nx, y + 0.15 * ny}, 0.06});
  circles.push_back({{x - 0.15 * nx, y - 0.15 * ny}, 0.06});
}

int circlePrimitiveBase(const Scene& scene) {
  int n = 0;
  for (const auto& p : scene.polylines) n += static_cast<int>(p.segments());
  return n;
}

RayHit castRay(const Scene& scene, const Eigen::Vector2d& o, double angle, double max_range) {
  RayHit best;
  best.range = max_range;
  const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
  int id = 0;
  for (const auto& pl : scene.polylines) {
    for (std::size_t s = 0; s < pl.segments(); ++s, ++id) {
      const Eigen::Vector2d a = pl.a(s), e = pl.b(s) - pl.a(s);
      const double den = u.x() * e.y() - u.y() * e.x();  // u x e
      if (std::fabs(den) < 1e-15) continue;
      const Eigen::Vector2d w = a - o;
      const double t = (w.x() * e.y() - w.y() * e.x()) / den;  // along the ray
      const double q = (w.x() * u.y() - w.y() * u.x()) / den;  // along the segment
      if (t > 1e-9 && q >= 0.0 && q <= 1.0 && t < best.range) {
        best.hit = true;
        best.range = t;
        best.primitive = id;
      }
    }
  }
  for (const auto& c : scene.circles) {
    const Eigen::Vector2d w = o - c.centre;
    const double b = u.dot(w), cc = w.squaredNorm() - c.radius * c.radius;
    const double disc = b * b - cc;
    if (disc >= 0 && cc > 0) {
      const double t = -b - std::sqrt(disc);
      if (t > 1e-9 && t < best.range) {
        best.hit = true;
        best.range = t;
        best.primitive = id;
      }
    }
    ++id;
  }
  return best;
}

}  // namespace sim
}  // namespace scanfeat

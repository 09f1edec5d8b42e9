// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file scene.h
/// 2D scenes of polylines and circles, and a 2D pose.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace scanfeat {
namespace sim {

struct Pose2 {
  double x = 0.0, y = 0.0, theta = 0.0;
};

/// An open or closed chain of wall segments. Consecutive segments share a vertex.
struct Polyline {
  std::vector<Eigen::Vector2d> points;
  bool closed = false;
  std::size_t segments() const { return points.size() < 2 ? 0 : points.size() - (closed ? 0 : 1); }
  Eigen::Vector2d a(std::size_t s) const { return points[s]; }
  Eigen::Vector2d b(std::size_t s) const { return points[(s + 1) % points.size()]; }
};

struct CircleObject {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.1;
};

struct Scene {
  std::string name;
  std::vector<Polyline> polylines;
  std::vector<CircleObject> circles;
  std::vector<Pose2> trajectory;  ///< sensor poses of the scans
  double max_range = 8.0;         ///< [m] the sensor range the scene is meant for

  /// Axis-aligned rectangle as a closed polyline, optionally rotated about its centre.
  void addBox(double cx, double cy, double w, double h, double angle = 0.0);
  /// A standing person: two legs (circles of radius 0.06 m) 0.3 m apart across the heading.
  void addPerson(double x, double y, double heading);
};

/// What a ray hits: primitive id (polyline segments are numbered first, circles after).
struct RayHit {
  bool hit = false;
  double range = 0.0;
  int primitive = -1;
};

/// Nearest hit of the ray from `origin` in direction `angle` within max_range.
RayHit castRay(const Scene& scene, const Eigen::Vector2d& origin, double angle, double max_range);

/// Index of the first circle primitive (= number of polyline segments).
int circlePrimitiveBase(const Scene& scene);

}  // namespace sim
}  // namespace scanfeat

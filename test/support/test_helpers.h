// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Helpers shared by the tests: simulated scans with known geometry.
#include <cmath>
#include <random>

#include "scanfeat/landmarks/landmarks.h"
#include "scanfeat/math.h"
#include "scanfeat/scan.h"
#include "scanfeat/simulation/scenes.h"
#include "scanfeat/simulation/simulator.h"

namespace scanfeat {
namespace testing {

/// Scan of `scene` from its first pose with range noise sigma (LMS200-like, 361 beams).
inline sim::SimulatedScan simulate(const sim::Scene& scene, double sigma, unsigned seed,
                                   const sim::Pose2* pose = nullptr, int beams = 361) {
  sim::SensorModel sensor;
  sensor.sigma_range = sigma;
  sensor.beams = beams;
  sim::Simulator s(scene, sensor, seed);
  return s.scan(pose ? *pose : scene.trajectory.front());
}

inline Scan toScan(const sim::SimulatedScan& s) {
  Scan scan;
  scanFromRanges(s.ranges, s.angle_min, s.angle_increment, scan);
  return scan;
}

/// A straight wall x cos(theta) + y sin(theta) = d seen by n beams between phi0 and phi1.
inline std::vector<double> wallRanges(double theta, double d, int n, double phi0, double phi1,
                                      double sigma = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> r(n);
  for (int i = 0; i < n; ++i) {
    const double ph = phi0 + (phi1 - phi0) * i / (n - 1);
    r[i] = d / std::cos(ph - theta) + sigma * g(rng);
  }
  return r;
}

/// The line segment from a to b, its (theta, d) with d >= 0.
inline LineSegment segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  LineSegment l;
  l.p0 = a, l.p1 = b;
  const Eigen::Vector2d t = (b - a).normalized(), n(-t.y(), t.x());
  l.theta = std::atan2(n.y(), n.x());
  l.d = n.dot(a);
  if (l.d < 0) l.theta = wrapAngle(l.theta + kPi), l.d = -l.d;
  return l;
}

}  // namespace testing
}  // namespace scanfeat

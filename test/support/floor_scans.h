// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The simulated floor scene's scans through the extractor, as the SLAM tests use them: each
// scan's landmarks, its readings in the sensor frame and its true pose.
#include <algorithm>
#include <vector>

#include <Eigen/Core>

#include "scanfeat/landmarks/scan_extractor.h"
#include "scanfeat/simulation/scenes.h"
#include "scanfeat/simulation/simulator.h"
#include "scanfeat/slam/pose.h"

namespace scanfeat {
namespace testing {

struct FloorScans {
  std::vector<std::vector<Eigen::Vector2d>> points;
  std::vector<Landmarks> landmarks;
  std::vector<slam::Pose> truth;
};

/// The first `scans` poses of the floor scene at range noise `sigma`, simulated with `seed`.
inline FloorScans floorScans(double sigma, unsigned seed, int scans) {
  const sim::Scene scene = sim::floorScene();
  sim::SensorModel sensor;
  sensor.sigma_range = sigma;
  sim::Simulator simulator(scene, sensor, seed);
  ScanExtractor extractor;
  FloorScans f;
  const int n = std::min<int>(scans, static_cast<int>(scene.trajectory.size()));
  for (int k = 0; k < n; ++k) {
    const sim::Pose2& q = scene.trajectory[k];
    const sim::SimulatedScan s = simulator.scan(q);
    Landmarks lm;
    extractor.extract(s.ranges.data(), s.ranges.size(), s.angle_min, s.angle_increment, 0.0,
                      std::nullopt, lm);
    const Scan& sc = extractor.scan();
    std::vector<Eigen::Vector2d> pts(sc.readings());
    for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = Eigen::Vector2d(sc.x[i], sc.y[i]);
    f.points.push_back(std::move(pts));
    f.landmarks.push_back(std::move(lm));
    f.truth.emplace_back(q.x, q.y, q.theta);
  }
  return f;
}

}  // namespace testing
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
// Association cost against map size: a scan's observations against maps of 100 to 10 000
// landmarks spread at a constant density (a building that grows, not a room that fills), so
// that the k-d tree's search, not the map's size, sets the cost.
#include <cmath>
#include <random>

#include <benchmark/benchmark.h>

#include "scanfeat/slam/association.h"

using namespace scanfeat;
using namespace scanfeat::slam;

namespace {

struct World {
  std::vector<MapLandmark> map;
  LandmarkIndex index{0.5};
  std::vector<Observation> obs;
  Pose pose = Pose::Zero();
};

// `n` landmarks (two corners to each 2 m line) on a square of 4 n m^2 (one per 4 m^2), and 12
// observations of those near the pose.
World makeWorld(int n, unsigned seed) {
  World w;
  std::mt19937 rng(seed);
  const double side = 2.0 * std::sqrt(static_cast<double>(n));
  std::uniform_real_distribution<double> u(0.0, side), a(-kPi, kPi);
  for (int k = 0; k < n; ++k) {
    MapLandmark m;
    const Eigen::Vector2d p(u(rng), u(rng));
    if (k % 3 == 0) {
      m.cls = LandmarkClass::line;
      const double th = a(rng);
      const Eigen::Vector2d nrm(std::cos(th), std::sin(th)), dir(-nrm.y(), nrm.x());
      m.mean = Eigen::Vector3d(th, nrm.dot(p), 0.0);
      if (m.mean.y() < 0) m.mean = Eigen::Vector3d(wrapAngle(th + kPi), -m.mean.y(), 0.0);
      m.e0 = p - dir, m.e1 = p + dir;
    } else {
      m.cls = LandmarkClass::real_corner;
      m.mean = Eigen::Vector3d(p.x(), p.y(), 0.0);
      m.e0 = m.e1 = p;
      m.direction = a(rng);
    }
    w.map.push_back(m);
    w.index.update(k, m);
  }
  w.pose = Pose(side / 2, side / 2, 0.3);
  // Observations of the landmarks nearest the pose (within 6 m), as the pose predicts them.
  for (std::size_t k = 0; k < w.map.size() && w.obs.size() < 12; ++k) {
    const MapLandmark& m = w.map[k];
    if (((m.e0 + m.e1) / 2 - w.pose.head<2>()).norm() > 6.0) continue;
    Observation o;
    o.cls = m.cls;
    predictObservation(m.cls, w.pose, m.mean, o.z);
    o.R.topLeftCorner<2, 2>() = 1e-4 * Eigen::Matrix2d::Identity();
    o.p0 = toLocal(w.pose, m.e0), o.p1 = toLocal(w.pose, m.e1);
    o.direction = wrapAngle(m.direction - w.pose.z());
    w.obs.push_back(o);
  }
  return w;
}

void BM_Association(benchmark::State& state) {
  const World w = makeWorld(static_cast<int>(state.range(0)), 1);
  AssociationParams p;
  p.strategy = state.range(1) ? AssociationStrategy::jcbb : AssociationStrategy::nearest_neighbour;
  const Eigen::Matrix3d pose_cov = Eigen::Vector3d(0.01, 0.01, 1e-4).asDiagonal();
  // Pose and landmarks independent: the covariance costs O(candidates), as a back end's does.
  auto cov = [&](const std::vector<int>& ids) {
    int n = 3;
    for (int id : ids) n += dimension(w.map[id].cls);
    Eigen::MatrixXd C = 1e-4 * Eigen::MatrixXd::Identity(n, n);
    C.topLeftCorner<3, 3>() = pose_cov;
    return C;
  };
  AssociationResult r;
  for (auto _ : state) {
    associate(w.obs, w.pose, pose_cov, w.map, w.index, cov, p, r);
    benchmark::DoNotOptimize(r.match.data());
  }
  state.counters["observations"] = static_cast<double>(w.obs.size());
  state.counters["paired"] = r.pairings();
  state.counters["candidates"] = static_cast<double>(r.candidates);
}
BENCHMARK(BM_Association)
    ->ArgsProduct({{100, 300, 1000, 3000, 10000}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

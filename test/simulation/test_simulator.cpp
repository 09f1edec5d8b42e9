// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "scanfeat/math.h"
#include "scanfeat/simulation/scenes.h"
#include "scanfeat/simulation/simulator.h"

using namespace scanfeat;
using namespace scanfeat::sim;

TEST(Simulator, RayCastHitsTheNearestSurface) {
  Scene s;
  s.polylines.push_back({{Eigen::Vector2d(2, -1), Eigen::Vector2d(2, 1)}, false});
  s.circles.push_back({Eigen::Vector2d(1, 0), 0.2});
  RayHit h = castRay(s, {0, 0}, 0.0, 8.0);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.range, 0.8, 1e-12);
  EXPECT_EQ(h.primitive, 1);  // the circle comes after the single segment
  h = castRay(s, {0, 0}, deg2rad(20), 8.0);
  EXPECT_NEAR(h.range, 2 / std::cos(deg2rad(20)), 1e-12);
  EXPECT_FALSE(castRay(s, {0, 0}, kPi, 8.0).hit);
}

TEST(Simulator, GroundTruthOfASingleWall) {
  SensorModel sensor;
  sensor.sigma_range = 0;
  Simulator sim(wallScene(), sensor, 1);
  const SimulatedScan s = sim.scan({});
  ASSERT_EQ(s.ranges.size(), 361u);
  ASSERT_EQ(s.truth.visible.lines.size(), 1u);
  const LineSegment& l = s.truth.visible.lines[0];
  // Both ends of the wall, (2, -1.5) and (2.6, 2), satisfy the normal form; d >= 0.
  EXPECT_NEAR(2.0 * std::cos(l.theta) - 1.5 * std::sin(l.theta), l.d, 1e-9);
  EXPECT_NEAR(2.6 * std::cos(l.theta) + 2.0 * std::sin(l.theta), l.d, 1e-9);
  EXPECT_GT(l.d, 0.0);
  for (int i = l.first; i <= l.last; ++i) EXPECT_TRUE(std::isfinite(s.ranges[i]));
  EXPECT_EQ(s.truth.visible.edges.size(), 2u);
  EXPECT_GT(l.cov(0, 0), 0.0);  // predicted covariance for sigma 0 uses a floor, not zero
}

TEST(Simulator, GroundTruthSegmentsBreakWhereTouchingWallsMeetOutOfView) {
  // A wall x = 2 up to y = 0 and, seen past its end, a wall from (2, -1) to (4, 1) that meets
  // it at a T-junction behind it: the readings jump from one to the other with no surface in
  // between, so the ground truth breaks there even though the walls touch. Where the second
  // wall meets the first in view (a corner between the rays) it does not.
  SensorModel sensor;
  sensor.sigma_range = 0;
  auto segmentsOf = [&](const Scene& s) { return Simulator(s, sensor, 1).scan({}).truth.segments; };
  Scene t;
  t.polylines.push_back({{Eigen::Vector2d(2, -2), Eigen::Vector2d(2, 0)}, false});
  t.polylines.push_back({{Eigen::Vector2d(2, -1), Eigen::Vector2d(4, 1)}, false});
  const auto behind = segmentsOf(t);
  ASSERT_EQ(behind.size(), 2u);
  EXPECT_EQ(behind[0].second, 180);  // bearing 0 is the last reading on x = 2
  EXPECT_EQ(behind[1].first, 181);
  Scene c;
  c.polylines.push_back(
      {{Eigen::Vector2d(2, -2), Eigen::Vector2d(2, 0), Eigen::Vector2d(4, 1)}, false});
  const auto corner = segmentsOf(c);
  ASSERT_EQ(corner.size(), 1u);
  EXPECT_EQ(corner[0].first, 90);         // bearing -45 deg: (2, -2)
  EXPECT_EQ(corner[0].second, 180 + 28);  // (4, 1): atan(1 / 4) = 14.04 deg
}

TEST(Simulator, DropoutsAndMixedPixels) {
  SensorModel sensor;
  sensor.dropout_probability = 1.0;
  Simulator drop(laboratoryScene(), sensor, 1);
  const SimulatedScan s = drop.scan(laboratoryScene().trajectory[0]);
  for (double r : s.ranges) EXPECT_TRUE(std::isnan(r));
  EXPECT_TRUE(s.truth.visible.lines.empty());
  sensor.dropout_probability = 0;
  sensor.sigma_range = 0;
  sensor.mixed_pixel_probability = 1.0;
  Simulator mix(virtualCornerScene(), sensor, 1);
  const SimulatedScan m = mix.scan({});
  SensorModel clean;
  clean.sigma_range = 0;
  const SimulatedScan c = Simulator(virtualCornerScene(), clean, 1).scan({});
  int changed = 0;
  for (std::size_t i = 0; i < m.ranges.size(); ++i)
    if (std::isfinite(c.ranges[i]) && std::fabs(m.ranges[i] - c.ranges[i]) > 1e-9) {
      ++changed;
      EXPECT_GT(m.ranges[i], c.ranges[i]);  // between the near surface and what is behind it
    }
  EXPECT_GE(changed, 2);
}

namespace {
// 2 cm of range noise and every beam beside a depth jump mixed; the same without mixed pixels.
SensorModel everyJumpMixed() {
  SensorModel sensor;
  sensor.sigma_range = 0.02;
  sensor.mixed_pixel_probability = 1.0;
  return sensor;
}
SensorModel withoutMixedPixels(SensorModel sensor) {
  sensor.mixed_pixel_probability = 0;
  return sensor;
}
}  // namespace

TEST(Simulator, AMixedPixelWithinTheNoiseOfItsSurfaceStaysOnIt) {
  // Every beam beside a depth jump mixed (probability 1), a range uniformly between its surface
  // and what lies behind: one within 3 sigma of its own surface is a reading of it in the
  // ground truth (its line keeps it), one beyond is on no surface (its line ends before it).
  const SensorModel sensor = everyJumpMixed(), clean = withoutMixedPixels(sensor);
  const Scene scene = corridorScene();
  int ends = 0, kept = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    Simulator mix(scene, sensor, seed), ref(scene, clean, seed);
    for (const auto& pose : scene.trajectory) {
      const SimulatedScan m = mix.scan(pose), c = ref.scan(pose);
      for (const LineSegment& lc : c.truth.visible.lines)
        for (const LineSegment& lm : m.truth.visible.lines) {
          if (std::fabs(lm.theta - lc.theta) > 1e-9 || std::fabs(lm.d - lc.d) > 1e-9 ||
              lm.last < lc.first || lm.first > lc.last)
            continue;  // not the same run
          // The clean line's end beside a jump to a farther surface: mixed in this run.
          for (int e : {lc.first, lc.last}) {
            const int nb = e == lc.first ? e - 1 : e + 1;
            if (nb < 0 || nb >= static_cast<int>(c.ranges.size())) continue;
            if (!(std::isnan(c.ranges[nb]) || c.ranges[nb] > c.ranges[e] + 0.5)) continue;
            ++ends;
            const bool stays = e == lc.first ? lm.first == e : lm.last == e;
            kept += stays;
            // A kept end's reading is its surface's within the bias (3 sigma) and the noise of
            // the two runs' readings (3 sigma each).
            if (stays) EXPECT_LT(std::fabs(m.ranges[e] - c.ranges[e]), 9.0 * sensor.sigma_range);
          }
        }
    }
  }
  EXPECT_GT(ends, 200);
  // 320 of 2547 (12.6 %) here; 133 (5.2 %) when every mixed pixel was on no surface.
  EXPECT_GT(kept, ends / 12);
  EXPECT_LT(kept, ends / 5);
}

TEST(Simulator, AMixedPixelMovesAnEdgeButMakesNone) {
  // Every beam beside a depth jump mixed (probability 1) against the same scans without mixed
  // pixels. A mixed pixel moves an edge onto the last reading left on its surface; whether there
  // is an edge is judged as the scan without it has it. At a step in a wall whose short face one
  // beam sees, or a corner seen along one face (the faces' ranges a beam apart by more than the
  // mixed-pixel jump), the mixed pixel lies between two surfaces that go on into each other:
  // no edge, as without it. Measured: 406 edges, none that the scans without mixed pixels lack
  // (421 and 15 when every mixed pixel made a discontinuity); 8 of theirs are not kept, lines
  // whose end reading became mixed and that fall below the visibility rule.
  const SensorModel sensor = everyJumpMixed(), clean = withoutMixedPixels(sensor);
  int edges = 0, new_edges = 0, lost = 0;
  for (const Scene& scene : {laboratoryScene(), corridorScene()}) {
    Simulator mix(scene, sensor, 1), ref(scene, clean, 1);
    for (const auto& pose : scene.trajectory) {
      const SimulatedScan m = mix.scan(pose), c = ref.scan(pose);
      auto near = [](const Edge& e, const std::vector<Edge>& in) {
        for (const Edge& f : in)
          if (std::abs(e.index - f.index) <= 2) return true;
        return false;
      };
      for (const Edge& e : m.truth.visible.edges) {
        ++edges;
        new_edges += !near(e, c.truth.visible.edges);
      }
      for (const Edge& f : c.truth.visible.edges) lost += !near(f, m.truth.visible.edges);
    }
  }
  EXPECT_GT(edges, 350);
  EXPECT_EQ(new_edges, 0);
  EXPECT_LE(lost, 12);
}

TEST(Simulator, ScenesHaveFiftyPoseTrajectories) {
  for (const auto& name : sceneNames()) {
    Scene s;
    ASSERT_TRUE(sceneByName(name, s)) << name;
    EXPECT_FALSE(s.trajectory.empty());
  }
  EXPECT_EQ(laboratoryScene().trajectory.size(), 50u);
  EXPECT_EQ(corridorScene().trajectory.size(), 50u);
  Scene s;
  EXPECT_FALSE(sceneByName("moon", s));
}

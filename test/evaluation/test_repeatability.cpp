// SPDX-License-Identifier: BSD-3-Clause
// Repeatability: frame changes of landmarks and re-detection across consecutive scans.
#include <cmath>

#include <gtest/gtest.h>

#include "scanfeat/evaluation/repeatability.h"
#include "scanfeat/landmarks/landmark_pipeline.h"
#include "test_helpers.h"

namespace scanfeat {
namespace {

TEST(Repeatability, FrameChangeMovesEveryParameterAndComesBack) {
  Landmarks lm;
  LineSegment l;
  l.theta = 0.3;
  l.d = 2.0;
  l.p0 = 2.0 * Eigen::Vector2d(std::cos(0.3), std::sin(0.3));
  l.p1 = l.p0 + Eigen::Vector2d(-std::sin(0.3), std::cos(0.3));
  l.cov << 1e-4, 2e-5, 2e-5, 3e-4;
  lm.lines.push_back(l);
  Corner c;
  c.x = 1.0, c.y = -1.0, c.alpha = 0.5;
  c.cov = Eigen::Vector3d(1e-4, 2e-4, 1e-3).asDiagonal();
  lm.corners.push_back(c);
  const eval::Pose a{1.0, 2.0, 0.4}, b{-0.5, 3.0, -1.1};
  const Landmarks ab = eval::transformLandmarks(lm, a, b);
  // The line's end-points still lie on it in the new frame.
  const LineSegment& m = ab.lines[0];
  EXPECT_GE(m.d, 0.0);
  for (const auto& p : {m.p0, m.p1})
    EXPECT_NEAR(p.x() * std::cos(m.theta) + p.y() * std::sin(m.theta), m.d, 1e-12);
  // The same world point: corner of `a` in the world equals corner of `b` in the world.
  auto world = [](const eval::Pose& p, double x, double y) {
    return Eigen::Vector2d(p[0] + std::cos(p[2]) * x - std::sin(p[2]) * y,
                           p[1] + std::sin(p[2]) * x + std::cos(p[2]) * y);
  };
  EXPECT_NEAR((world(a, c.x, c.y) - world(b, ab.corners[0].x, ab.corners[0].y)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(wrapAngle(ab.corners[0].alpha - (c.alpha + a[2] - b[2])), 0.0, 1e-12);
  EXPECT_NEAR(ab.corners[0].cov.trace(), c.cov.trace(), 1e-15);  // a rotation keeps the trace
  const Landmarks back = eval::transformLandmarks(ab, b, a);
  EXPECT_NEAR(back.lines[0].theta, l.theta, 1e-12);
  EXPECT_NEAR(back.lines[0].d, l.d, 1e-12);
  EXPECT_NEAR((back.lines[0].cov - l.cov).norm(), 0.0, 1e-15);
  EXPECT_NEAR(back.corners[0].x, c.x, 1e-12);
}

// Two noise-free scans of the laboratory from consecutive poses: what the second scan samples
// of the first's lines and real corners is found again.
TEST(Repeatability, ConsecutiveSimulatedScansFindTheirLandmarksAgain) {
  const sim::Scene scene = sim::laboratoryScene();
  ASSERT_GE(scene.trajectory.size(), 6u);
  LandmarkPipeline pipeline;
  eval::RepeatabilityStats st;
  Landmarks prev;
  eval::Pose prev_pose{};
  for (int k = 0; k < 6; ++k) {
    const sim::Pose2& p = scene.trajectory[k];
    const sim::SimulatedScan s = testing::simulate(scene, 0.0, 1, &p);
    Scan scan;
    ASSERT_TRUE(scanFromRanges(s.ranges, s.angle_min, s.angle_increment, scan).ok());
    Landmarks lm;
    ASSERT_TRUE(pipeline.run(scan, lm).ok());
    const eval::Pose pose{p.x, p.y, p.theta};
    if (k > 0) {
      std::vector<Eigen::Vector2d> pts;
      for (std::size_t i = 0; i < scan.readings(); ++i) pts.emplace_back(scan.x[i], scan.y[i]);
      eval::countRepeated(eval::transformLandmarks(prev, prev_pose, pose), lm, pts,
                          eval::repeatabilityTolerances(), st);
    }
    prev = lm;
    prev_pose = pose;
  }
  EXPECT_EQ(st.pairs, 5);
  EXPECT_GT(st.sampled[eval::kLine], 20);
  EXPECT_GE(st.sampledShare(eval::kLine), 0.9);
  EXPECT_GE(st.sampledShare(eval::kRealCorner), 0.9);
  EXPECT_LE(st.sampled[eval::kLine], st.seen[eval::kLine]);
}

}  // namespace
}  // namespace scanfeat

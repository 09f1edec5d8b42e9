// SPDX-License-Identifier: BSD-3-Clause
// Repeatability: frame changes of landmarks and re-detection across consecutive scans.
#include <cmath>
#include <limits>
#include <vector>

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

// The rule that counts every line: within 3 deg, and within 10 cm of the moved segment's
// midpoint, however far the line's normal foot point is (a short wall seen far off its normal).
TEST(Repeatability, EveryLineRuleMeasuresAtTheSegmentsMidpoint) {
  using testing::segment;
  // A 1 m wall from (8, 2) to (9, 2.2): its normal foot point is far from it.
  const LineSegment prev = segment({8, 2}, {9, 2.2});
  const Eigen::Vector2d mid(8.5, 2.1),
      dir = (Eigen::Vector2d(9, 2.2) - Eigen::Vector2d(8, 2)).normalized();
  auto turned = [&](double deg, double shift) {
    const double a = deg2rad(deg);
    const Eigen::Vector2d u(std::cos(a) * dir.x() - std::sin(a) * dir.y(),
                            std::sin(a) * dir.x() + std::cos(a) * dir.y());
    const Eigen::Vector2d n(-dir.y(), dir.x());
    return segment(mid + shift * n - 0.4 * u, mid + shift * n + 0.4 * u);
  };
  EXPECT_TRUE(eval::lineFoundAgain(prev, {turned(2.5, 0.0)}));   // turned about the midpoint
  EXPECT_TRUE(eval::lineFoundAgain(prev, {turned(0.0, 0.09)}));  // 9 cm off
  EXPECT_FALSE(eval::lineFoundAgain(prev, {turned(0.0, 0.11)}));
  EXPECT_FALSE(eval::lineFoundAgain(prev, {turned(3.5, 0.0)}));
  // Counted over a scan pair: the wall is found again, the other line is not.
  Landmarks a, b;
  a.lines = {prev, segment({0, 3}, {2, 3})};
  b.lines = {turned(2.5, 0.0)};
  Scan next;  // wall at 3 m ahead over 180 deg: the other line's midpoint (1, 3) is seen there
  std::vector<double> ranges(181);
  for (int i = 0; i <= 180; ++i) ranges[i] = 3.0 / std::max(0.05, std::sin(deg2rad(i)));
  ASSERT_TRUE(scanFromRanges(ranges, -kPi / 2, deg2rad(1.0), next).ok());
  eval::LineRuleStats st;
  eval::countLinesByRule(a, b, next, eval::LineRule(), st);
  EXPECT_EQ(st.found, 1);
  EXPECT_EQ(st.not_found, 1);
  EXPECT_DOUBLE_EQ(st.foundPerScan(), 1.0);
  EXPECT_DOUBLE_EQ(st.share(), 0.5);
}

// Why a line is not found again, at its midpoint and the next scan's beam through it.
TEST(Repeatability, ALineNotFoundAgainIsLostForTheFirstReasonThatApplies) {
  using testing::segment;
  // The next scan: 91 beams over -45..45 deg; a wall x = 4 m, a box in front at x = 2 m over
  // beams 60-70 (bearings 15-25 deg), no return at beam 80 (35 deg).
  std::vector<double> ranges(91);
  for (int i = 0; i <= 90; ++i) {
    const double a = deg2rad(i - 45.0);
    ranges[i] = (i >= 60 && i <= 70 ? 2.0 : 4.0) / std::cos(a);
  }
  ranges[80] = std::numeric_limits<double>::quiet_NaN();
  Scan scan;
  ASSERT_TRUE(scanFromRanges(ranges, deg2rad(-45.0), deg2rad(1.0), scan).ok());
  const std::vector<LineSegment> next = {segment({4, -1}, {4, 1})};  // the wall, near the axis
  auto at = [](double bearing_deg, double range) {
    const double a = deg2rad(bearing_deg);
    const Eigen::Vector2d m(range * std::cos(a), range * std::sin(a)), u(-std::sin(a), std::cos(a));
    return segment(m - 0.2 * u, m + 0.2 * u);
  };
  EXPECT_EQ(eval::lineLoss(segment({4, -0.5}, {4, 0.5}), next, scan), eval::LineLoss::found);
  EXPECT_EQ(eval::lineLoss(at(60, 3), next, scan), eval::LineLoss::out_of_view);
  EXPECT_EQ(eval::lineLoss(at(-60, 3), next, scan), eval::LineLoss::out_of_view);
  EXPECT_EQ(eval::lineLoss(at(35, 4 / std::cos(deg2rad(35))), next, scan),
            eval::LineLoss::no_return);
  EXPECT_EQ(eval::lineLoss(at(20, 4 / std::cos(deg2rad(20))), next, scan),
            eval::LineLoss::occluded);
  EXPECT_EQ(eval::lineLoss(at(-30, 3), next, scan), eval::LineLoss::gone);  // the wall is at 4.6 m
  // On the wall at 30 deg, where the next scan has no line; near the axis, across the wall.
  EXPECT_EQ(eval::lineLoss(at(-30, 4 / std::cos(deg2rad(30))), next, scan),
            eval::LineLoss::no_line);
  EXPECT_EQ(eval::lineLoss(segment({3.8, 0.2}, {4.2, 0.2}), next, scan),
            eval::LineLoss::other_angle);
  EXPECT_STREQ(eval::toString(eval::LineLoss::other_angle), "other_angle");
}

TEST(Repeatability, StabilityStatsRankAndBandTheScores) {
  eval::StabilityStats perfect, reversed, tied;
  for (int k = 0; k < 10; ++k) {
    perfect.add(0.05 + 0.1 * k, k >= 5);  // every found line above every lost one
    reversed.add(0.05 + 0.1 * k, k < 5);
    tied.add(0.5, k % 2 == 0);
  }
  EXPECT_DOUBLE_EQ(perfect.auc(), 1.0);
  EXPECT_DOUBLE_EQ(reversed.auc(), 0.0);
  EXPECT_DOUBLE_EQ(tied.auc(), 0.5);
  EXPECT_EQ(perfect.lines(), 10);
  // Bands of 0.2: two scores each; the top two bands hold the found lines, the middle one half.
  for (int b = 0; b < eval::StabilityStats::kBands; ++b) EXPECT_EQ(perfect.bandLines(b), 2);
  EXPECT_DOUBLE_EQ(perfect.bandShare(0), 0.0);
  EXPECT_DOUBLE_EQ(perfect.bandShare(2), 0.5);
  EXPECT_DOUBLE_EQ(perfect.bandShare(4), 1.0);
  EXPECT_NEAR(perfect.bandMeanScore(4), 0.9, 1e-12);
  EXPECT_DOUBLE_EQ(perfect.topShare(0.5), 1.0);
  EXPECT_DOUBLE_EQ(reversed.topShare(0.5), 0.0);
  // One pair out of order among 25: AUC 24/25.
  eval::StabilityStats swapped;
  for (int k = 0; k < 10; ++k) swapped.add(0.05 + 0.1 * k, k == 4 || (k >= 6));
  EXPECT_DOUBLE_EQ(swapped.auc(), 24.0 / 25.0);
}

}  // namespace
}  // namespace scanfeat

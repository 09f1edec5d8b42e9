// SPDX-License-Identifier: BSD-3-Clause
// Pre-processing: median filter, range-bias correction, motion de-skew.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "scanfeat/landmarks/landmark_pipeline.h"
#include "scanfeat/math.h"
#include "scanfeat/preprocessing/preprocess.h"
#include "scanfeat/simulation/scenes.h"

namespace scanfeat {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

Scan polar(const std::vector<double>& r, double inc = deg2rad(1.0)) {
  Scan s;
  EXPECT_TRUE(scanFromRanges(r, 0.0, inc, s).ok());
  return s;
}

TEST(Preprocess, MedianRemovesASpikeAndNeverCrossesNoReturns) {
  PreprocessParams p;
  p.median_window = 5;
  // A spike at beam 2; a no-return at beam 5 separates two runs of different depth.
  Scan in = polar({2.0, 2.0, 9.0, 2.0, 2.0, kNaN, 5.0, 5.0, 5.0});
  Scan out;
  ASSERT_TRUE(preprocessScan(p, in, std::nullopt, 0.0, out).ok());
  ASSERT_EQ(out.readings(), 8u);
  EXPECT_DOUBLE_EQ(out.r[2], 2.0);  // spike gone
  // Beam 4 (last before the gap) and beam 6 (first after) keep their own depth: the
  // window shrinks instead of taking readings from across the gap.
  EXPECT_DOUBLE_EQ(out.r[4], 2.0);
  EXPECT_DOUBLE_EQ(out.r[5], 5.0);
  EXPECT_EQ(out.beam[5], 6);
  // A ramp is kept exactly (the window is symmetric, also near run ends).
  Scan ramp = polar({1.0, 1.1, 1.2, 1.3, 1.4, 1.5});
  ASSERT_TRUE(preprocessScan(p, ramp, std::nullopt, 0.0, out).ok());
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(out.r[k], 1.0 + 0.1 * k, 1e-12);
}

TEST(Preprocess, RangeBiasPolynomialIsSubtracted) {
  PreprocessParams p;
  p.range_bias = {0.01, 0.002};  // bias(r) = 1 cm + 2 mm per metre
  Scan out;
  ASSERT_TRUE(preprocessScan(p, polar({1.0, 5.0, 0.005}), std::nullopt, 0.0, out).ok());
  ASSERT_EQ(out.readings(), 2u);  // 0.005 m corrects to a negative range: dropped
  EXPECT_NEAR(out.r[0], 1.0 - 0.012, 1e-12);
  EXPECT_NEAR(out.r[1], 5.0 - 0.02, 1e-12);
  EXPECT_NEAR(out.x[1], out.r[1] * std::cos(out.phi[1]), 1e-12);
}

TEST(Preprocess, InvalidParametersNameTheField) {
  PreprocessParams p;
  p.median_window = 4;
  EXPECT_NE(p.validate().message.find("preprocess.median_window"), std::string::npos);
  p = PreprocessParams();
  p.range_bias = {kNaN};
  EXPECT_NE(p.validate().message.find("preprocess.range_bias"), std::string::npos);
  p = PreprocessParams();
  p.rotation_period = 0;
  EXPECT_NE(p.validate().message.find("preprocess.rotation_period"), std::string::npos);
}

TEST(Preprocess, TwistFromOdometryInvertsIntegration) {
  const Twist t{0.8, 0.1, -0.6};
  const auto d = integrateTwist(t, 0.5);
  const std::array<double, 3> a{1.0, 2.0, 0.3};
  const double c = std::cos(a[2]), s = std::sin(a[2]);
  const std::array<double, 3> b{a[0] + c * d[0] - s * d[1], a[1] + s * d[0] + c * d[1],
                                a[2] + d[2]};
  const auto back = twistFromOdometry(a, b, 0.5);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->vx, t.vx, 1e-12);
  EXPECT_NEAR(back->vy, t.vy, 1e-12);
  EXPECT_NEAR(back->omega, t.omega, 1e-12);
  EXPECT_FALSE(twistFromOdometry(a, b, 0.0).has_value());
  // A laser 0.2 m ahead of the rotation axis moves sideways when the robot turns.
  const Twist m = sensorTwist(0.0, 1.0, {0.2, 0.0, 0.0});
  EXPECT_NEAR(m.vx, 0.0, 1e-12);
  EXPECT_NEAR(m.vy, 0.2, 1e-12);
}

// A robot driving and turning while it scans the corner scene: every beam is cast from the
// pose the robot has at that beam's time. De-skew must put the corner back where the robot
// saw it at the first beam; without it the corner is centimetres off.
TEST(Preprocess, DeskewPutsAMovingRobotsCornerWhereAStillRobotSeesIt) {
  const sim::Scene scene = sim::cornerScene();  // corner at (3, 1) in the first beam's frame
  const int n = 361;
  const double inc = kPi / (n - 1), amin = -kPi / 2, beam_time = 0.05 / (n - 1);  // 50 ms sweep
  const Twist twist{1.0, 0.0, 1.0};
  std::vector<double> ranges(n, kNaN);
  for (int i = 0; i < n; ++i) {
    const auto d = integrateTwist(twist, i * beam_time);
    const sim::RayHit h =
        sim::castRay(scene, Eigen::Vector2d(d[0], d[1]), d[2] + amin + i * inc, 8.0);
    if (h.hit) ranges[i] = h.range;
  }
  Scan raw, fixed;
  ASSERT_TRUE(scanFromRanges(ranges, amin, inc, raw).ok());
  PreprocessParams p;
  p.deskew = true;
  ASSERT_TRUE(preprocessScan(p, raw, twist, beam_time, fixed).ok());
  LandmarkParams lp;
  lp.noise.sigma_range = 0.005;
  LandmarkPipeline pipeline(lp);
  auto cornerError = [&](const Scan& s) {
    Landmarks lm;
    EXPECT_TRUE(pipeline.run(s, lm).ok());
    double best = 1e9;
    for (const auto& c : lm.corners)
      if (c.type == CornerType::real) best = std::min(best, std::hypot(c.x - 3.0, c.y - 1.0));
    return best;
  };
  const double before = cornerError(raw), after = cornerError(fixed);
  EXPECT_GT(before, 0.05) << before;  // 9.4 cm
  EXPECT_LT(after, 0.001) << after;
  // Without a twist, de-skew leaves the scan as it is.
  Scan same;
  ASSERT_TRUE(preprocessScan(p, raw, std::nullopt, beam_time, same).ok());
  EXPECT_EQ(same.r, raw.r);
}

}  // namespace
}  // namespace scanfeat

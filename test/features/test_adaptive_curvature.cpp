// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <pcl/point_types.h>

#include "scanfeat/features/adaptive_curvature.h"
#include "scanfeat/math.h"
#include "scanfeat/features/curvature_segmentation.h"

using namespace scanfeat;

namespace {
// Points along a polyline p0 -> corner -> p1 with the given spacing, as a Scan.
Scan polylineScan(const std::vector<Eigen::Vector2d>& pts) {
  std::vector<double> x, y;
  for (const auto& p : pts) {
    x.push_back(p.x());
    y.push_back(p.y());
  }
  Scan s;
  // Bearings are irregular here; build the compact arrays directly.
  s.reset(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    s.valid[i] = 1;
    s.beam.push_back(static_cast<int>(i));
    s.x.push_back(x[i]);
    s.y.push_back(y[i]);
    s.r.push_back(std::hypot(x[i], y[i]));
    s.phi.push_back(std::atan2(y[i], x[i]));
  }
  s.finalize();
  return s;
}
std::vector<Eigen::Vector2d> corner(double turn_deg, int n_each, double step) {
  std::vector<Eigen::Vector2d> p;
  const Eigen::Vector2d c(3.0, 0.0);
  const Eigen::Vector2d d1(0, 1), d2(-std::sin(deg2rad(turn_deg)), std::cos(deg2rad(turn_deg)));
  for (int i = n_each; i > 0; --i) p.push_back(c - d1 * step * i);
  p.push_back(c);
  for (int i = 1; i <= n_each; ++i) p.push_back(c + d2 * step * i);
  return p;
}
}  // namespace

TEST(AdaptiveCurvature, StraightLineHasZeroCurvatureAndFullWindows) {
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 50; ++i) pts.emplace_back(2.0, -1.0 + 0.04 * i);
  const Scan s = polylineScan(pts);
  CurvatureProfile prof;
  CurvatureParams p;
  computeAdaptiveCurvature(s, {{0, 49}}, p, prof);
  for (int i = p.k_max; i < 50 - p.k_max; ++i) {
    EXPECT_EQ(prof.kf[i], p.k_max);
    EXPECT_EQ(prof.kb[i], p.k_max);
    EXPECT_NEAR(prof.kappa[i], 0.0, 1e-12);
  }
  // Windows never cross the cluster ends.
  EXPECT_EQ(prof.kf[49], 0);
  EXPECT_EQ(prof.kb[0], 0);
  EXPECT_EQ(prof.kf[47], 2);
}

TEST(AdaptiveCurvature, CornerValueIsSinSquaredOfHalfTurn) {
  for (double turn : {30.0, 60.0, 90.0, 120.0}) {
    const Scan s = polylineScan(corner(turn, 20, 0.05));
    CurvatureProfile prof;
    computeAdaptiveCurvature(s, {{0, 40}}, CurvatureParams(), prof);
    // On exact data both windows of the corner reading lie on straight arms: the angle is exact.
    const double expect = std::pow(std::sin(deg2rad(turn) / 2), 2);
    EXPECT_NEAR(std::fabs(prof.kappa[20]), expect, 1e-9) << "turn " << turn;
    std::vector<int> corners;
    CurvatureSegmentationParams sp;
    findCurvatureCorners(prof, {0, 40}, 3, sp, corners);
    if (expect > sp.corner_threshold) {
      ASSERT_EQ(corners.size(), 1u) << "turn " << turn;
      EXPECT_EQ(corners[0], 20);
    }
  }
}

TEST(AdaptiveCurvature, WindowsShrinkAtTheCorner) {
  const Scan s = polylineScan(corner(90, 20, 0.05));
  CurvatureProfile prof;
  CurvatureParams p;
  p.u_k = 0.01;
  computeAdaptiveCurvature(s, {{0, 40}}, p, prof);
  // Reading 15 sees the corner 5 readings ahead: the forward window cannot pass it by much.
  EXPECT_LE(prof.kf[15], 6);
  EXPECT_EQ(prof.kb[15], p.k_max);
}

TEST(AdaptiveCurvature, DuplicatePointsGiveZeroCurvature) {
  std::vector<Eigen::Vector2d> pts(10, Eigen::Vector2d(1, 1));
  const Scan s = polylineScan(pts);
  CurvatureProfile prof;
  computeAdaptiveCurvature(s, {{0, 9}}, CurvatureParams(), prof);
  for (double k : prof.kappa) EXPECT_EQ(k, 0.0);
}

TEST(CurvatureSegmentation, NonMaximumSuppressionKeepsTheLargestPeak) {
  CurvatureProfile prof;
  prof.kappa = {0, 0, 0, 0.3, 0.1, 0.5, 0.1, 0, 0, 0, 0, 0, 0, 0.4, 0, 0, 0, 0, 0, 0};
  std::vector<int> corners;
  findCurvatureCorners(prof, {0, 19}, 3, CurvatureSegmentationParams(), corners);
  ASSERT_EQ(corners.size(), 2u);
  EXPECT_EQ(corners[0], 5);
  EXPECT_EQ(corners[1], 13);
}

// The one-pass suppression keeps what resolving the leftmost close pair again and again
// keeps (the rule as first written, quadratic in the peaks), on random profiles with plateaus
// and ties.
TEST(CurvatureSegmentation, NonMaximumSuppressionMatchesPairwiseResolution) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> level(0, 6);
  const CurvatureSegmentationParams sp;
  for (int trial = 0; trial < 300; ++trial) {
    CurvatureProfile prof;
    const int n = 20 + trial % 180;
    for (int i = 0; i < n; ++i) prof.kappa.push_back(0.05 * level(rng));
    std::vector<int> corners;
    const int k_min = 1 + trial % 4;
    findCurvatureCorners(prof, {0, n - 1}, k_min, sp, corners);
    // Reference: the candidates, then the leftmost pair within the radius, again and again.
    std::vector<int> ref;
    for (int i = k_min; i <= n - 1 - k_min; ++i) {
      const double a = std::fabs(prof.kappa[i]);
      if (a <= sp.corner_threshold) continue;
      if (i > 0 && a < std::fabs(prof.kappa[i - 1])) continue;
      if (i < n - 1 && a <= std::fabs(prof.kappa[i + 1])) continue;
      ref.push_back(i);
    }
    const int radius = sp.nms_radius > 0 ? sp.nms_radius : k_min;
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t j = 0; j + 1 < ref.size(); ++j)
        if (ref[j + 1] - ref[j] <= radius) {
          const bool drop_left = std::fabs(prof.kappa[ref[j]]) < std::fabs(prof.kappa[ref[j + 1]]);
          ref.erase(ref.begin() + static_cast<long>(drop_left ? j : j + 1));
          changed = true;
          break;
        }
    }
    ASSERT_EQ(corners, ref) << "trial " << trial;
  }
}

TEST(CurvatureSegmentation, CurveTestFollowsThePaper) {
  CurvatureProfile prof;
  CurvatureSegmentationParams p;
  prof.kappa.assign(20, 0.05);  // flat, non-zero: a curve
  EXPECT_TRUE(isCurvePiece(prof, 0, 19, p));
  prof.kappa.assign(20, 0.001);  // flat, near zero: a line
  EXPECT_FALSE(isCurvePiece(prof, 0, 19, p));
  prof.kappa.assign(20, 0.0);
  prof.kappa[10] = 0.9;  // one peak: not flat
  EXPECT_FALSE(isCurvePiece(prof, 0, 19, p));
}

TEST(AdaptiveCurvatureEstimation, PclInterfaceFillsEveryBeam) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 100; ++i) {
    const double ph = deg2rad(-25 + 0.5 * i);
    const double r = 2.0 / std::cos(ph);
    cloud->push_back(pcl::PointXYZ(static_cast<float>(r * std::cos(ph)),
                                   static_cast<float>(r * std::sin(ph)), 0.f));
  }
  AdaptiveCurvatureEstimation<pcl::PointXYZ> est;
  est.setInputCloud(cloud);
  CurvatureFeatures f;
  ASSERT_TRUE(est.compute(f));
  ASSERT_EQ(f.curvature.size(), 100u);
  for (int i = 15; i < 85; ++i) EXPECT_NEAR(f.curvature[i], 0.0, 1e-5);
  CurvatureParams bad;
  bad.k_max = 1;
  bad.k_min = 3;
  est.setParams(bad);
  EXPECT_FALSE(est.compute(f));
  EXPECT_NE(est.lastStatus().message.find("curvature.k_max"), std::string::npos);
}

TEST(AdaptiveCurvatureEstimation, IndicesSelectTheReadings) {
  // A wall at x = 2 over 100 beams; indices keep beams 20-79: the rest are no-returns.
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 100; ++i) {
    const double ph = deg2rad(-25 + 0.5 * i);
    const double r = 2.0 / std::cos(ph);
    cloud->push_back(pcl::PointXYZ(static_cast<float>(r * std::cos(ph)),
                                   static_cast<float>(r * std::sin(ph)), 0.f));
  }
  pcl::IndicesPtr idx(new pcl::Indices);
  for (int i = 20; i < 80; ++i) idx->push_back(i);
  AdaptiveCurvatureEstimation<pcl::PointXYZ> est;
  est.setInputCloud(cloud);
  est.setIndices(idx);
  CurvatureFeatures f;
  ASSERT_TRUE(est.compute(f)) << est.lastStatus().message;
  ASSERT_EQ(f.curvature.size(), 100u);
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(std::isnan(f.curvature[i])) << i;
  for (int i = 80; i < 100; ++i) EXPECT_TRUE(std::isnan(f.curvature[i])) << i;
  for (int i = 30; i < 70; ++i) EXPECT_NEAR(f.curvature[i], 0.0, 1e-5) << i;
}

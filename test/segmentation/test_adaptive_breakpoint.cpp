// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <pcl/point_types.h>

#include "scanfeat/math.h"
#include "scanfeat/segmentation/adaptive_breakpoint_segmentation.h"
#include "test_helpers.h"

using namespace scanfeat;
using scanfeat::testing::wallRanges;

namespace {
BreakpointSegmentation run(const std::vector<double>& r, double inc, double sigma = 0.01) {
  Scan s;
  EXPECT_TRUE(scanFromRanges(r, deg2rad(-90), inc, s).ok());
  NoiseModel n;
  n.sigma_range = sigma;
  BreakpointSegmentation out;
  segmentAdaptiveBreakpoints(s, BreakpointParams(), n, out);
  return out;
}
}  // namespace

TEST(AdaptiveBreakpoint, ThresholdMatchesFormula) {
  // LMS200, 0.5 deg, sigma 5 mm, lambda 10 deg: 0.068 / 0.121 / 0.226 / 0.438 m at 1 / 2 / 4 / 8 m.
  const double dphi = deg2rad(0.5), lam = deg2rad(10);
  EXPECT_NEAR(adaptiveBreakpointThreshold(1, dphi, lam, 0.005), 0.068, 1e-3);
  EXPECT_NEAR(adaptiveBreakpointThreshold(2, dphi, lam, 0.005), 0.121, 1e-3);
  EXPECT_NEAR(adaptiveBreakpointThreshold(4, dphi, lam, 0.005), 0.226, 1e-3);
  EXPECT_NEAR(adaptiveBreakpointThreshold(8, dphi, lam, 0.005), 0.438, 1e-3);
  EXPECT_NEAR(adaptiveBreakpointThreshold(3, dphi, lam, 0.01),
              3 * std::sin(dphi) / std::sin(lam - dphi) + 0.03, 1e-15);
}

TEST(AdaptiveBreakpoint, SplitsWallsAtDifferentDepths) {
  const double inc = deg2rad(0.5);
  std::vector<double> r(200, 2.0);
  for (int i = 100; i < 200; ++i) r[i] = 3.0;
  const auto out = run(r, inc);
  ASSERT_EQ(out.clusters.size(), 2u);
  EXPECT_EQ(out.clusters[0].last, 99);
  EXPECT_EQ(out.clusters[1].first, 100);
  ASSERT_EQ(out.breakpoints.size(), 1u);
  EXPECT_EQ(out.breakpoints[0].nearer, Breakpoint::Nearer::left);
}

TEST(AdaptiveBreakpoint, WallAtSixtyDegreesIncidenceIsOneCluster) {
  // Wall x = 2 seen between 50 and 70 deg: incidence 50-70 deg to the normal.
  const double inc = deg2rad(0.5);
  const auto r = wallRanges(0.0, 2.0, 41, deg2rad(50), deg2rad(70), 0.01, 3);
  Scan s;
  ASSERT_TRUE(scanFromRanges(r, deg2rad(50), inc, s).ok());
  BreakpointSegmentation out;
  segmentAdaptiveBreakpoints(s, BreakpointParams(), NoiseModel(), out);
  EXPECT_EQ(out.clusters.size(), 1u);
  EXPECT_TRUE(out.breakpoints.empty());
}

TEST(AdaptiveBreakpoint, SingleDropoutDoesNotSplitButTwoDo) {
  const double inc = deg2rad(0.5);
  auto r = wallRanges(0.0, 2.0, 181, deg2rad(-45), deg2rad(45));
  r[90] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(run(r, inc).clusters.size(), 1u);
  r[91] = std::numeric_limits<double>::quiet_NaN();
  const auto out = run(r, inc);
  ASSERT_EQ(out.clusters.size(), 2u);
  EXPECT_EQ(out.breakpoints[0].gap_beams, 2);
}

TEST(AdaptiveBreakpoint, IsolatedReadingsAreRejected) {
  const double inc = deg2rad(0.5);
  std::vector<double> r(100, 2.0);
  r[50] = 4.0;  // a lone reading far behind
  r[51] = 3.0;
  const auto out = run(r, inc);
  ASSERT_EQ(out.clusters.size(), 2u);
  EXPECT_EQ(out.clusters[0].last, 49);
  EXPECT_EQ(out.clusters[1].first, 52);
  EXPECT_EQ(out.breakpoints.size(), 3u);
}

TEST(AdaptiveBreakpoint, ParametersAreValidated) {
  BreakpointParams p;
  p.lambda = deg2rad(0.5);
  const Status s = p.validate(deg2rad(0.5));
  EXPECT_EQ(s.code, StatusCode::invalid_parameter);
  EXPECT_NE(s.message.find("breakpoints.lambda"), std::string::npos);
  p = BreakpointParams();
  p.min_cluster_points = 0;
  EXPECT_NE(p.validate(0.01).message.find("min_cluster_points"), std::string::npos);
}

TEST(AdaptiveBreakpointSegmentation, PclInterfaceReturnsBeamIndices) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  const int n = 120;
  for (int i = 0; i < n; ++i) {
    const double ph = deg2rad(-30 + 0.5 * i), r = i < 60 ? 2.0 : 3.0;
    cloud->push_back(pcl::PointXYZ(static_cast<float>(r * std::cos(ph)),
                                   static_cast<float>(r * std::sin(ph)), 0.f));
  }
  (*cloud)[10].x = (*cloud)[10].y = std::numeric_limits<float>::quiet_NaN();
  AdaptiveBreakpointSegmentation<pcl::PointXYZ> abd;
  abd.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  ASSERT_TRUE(abd.segment(clusters));
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].indices.size(), 59u);  // beam 10 is a no-return
  EXPECT_EQ(clusters[0].indices.front(), 0);
  EXPECT_EQ(clusters[1].indices.front(), 60);
  EXPECT_EQ(clusters[1].indices.back(), n - 1);
  // Indices restrict the readings: beams 0..39 only.
  pcl::IndicesPtr idx(new pcl::Indices);
  for (int i = 0; i < 40; ++i) idx->push_back(i);
  abd.setIndices(idx);
  ASSERT_TRUE(abd.segment(clusters));
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].indices.back(), 39);
  // An empty cloud is reported, not a crash.
  abd.setInputCloud(pcl::PointCloud<pcl::PointXYZ>::Ptr(new pcl::PointCloud<pcl::PointXYZ>));
  abd.setIndices(pcl::IndicesPtr());
  EXPECT_FALSE(abd.segment(clusters));
  EXPECT_EQ(abd.lastStatus().code, StatusCode::invalid_input);
}

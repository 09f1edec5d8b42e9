// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <pcl/point_types.h>

#include "scanfeat/math.h"
#include "scanfeat/point_types.h"
#include "scanfeat/scan.h"

using namespace scanfeat;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(NoiseModel, PointCovarianceMatchesJacobianFormula) {
  NoiseModel n;
  n.sigma_range = 0.02;
  n.sigma_bearing = 0.01;
  const double r = 3.0, phi = 0.7;
  Eigen::Matrix2d J;
  J << std::cos(phi), -r * std::sin(phi), std::sin(phi), r * std::cos(phi);
  const Eigen::Matrix2d expect =
      J * Eigen::Vector2d(0.02 * 0.02, 0.01 * 0.01).asDiagonal() * J.transpose();
  EXPECT_TRUE(n.pointCovariance(r, phi).isApprox(expect, 1e-12));
  // Variance along a unit direction is the quadratic form.
  const Eigen::Vector2d u(std::cos(0.3), std::sin(0.3));
  EXPECT_NEAR(n.varianceAlong(r, phi, u.x(), u.y()), u.dot(expect * u), 1e-15);
}

TEST(NoiseModel, ValidateNamesTheField) {
  NoiseModel n;
  n.sigma_range = -1;
  EXPECT_NE(n.validate().message.find("noise.sigma_range"), std::string::npos);
  n.sigma_range = 0.01;
  n.sigma_bearing = -0.1;
  EXPECT_NE(n.validate().message.find("noise.sigma_bearing"), std::string::npos);
}

TEST(Scan, FromRangesKeepsValidReadingsAndPrefixSums) {
  Scan s;
  ASSERT_TRUE(scanFromRanges({1.0, kNaN, 2.0, -1.0, 3.0}, -0.1, 0.05, s).ok());
  EXPECT_EQ(s.beams(), 5u);
  ASSERT_EQ(s.readings(), 3u);
  EXPECT_EQ(s.beam[1], 2);
  EXPECT_NEAR(s.phi[2], -0.1 + 4 * 0.05, 1e-15);
  EXPECT_NEAR(s.x[1], 2.0 * std::cos(0.0), 1e-15);
  EXPECT_NEAR(s.sx[3], s.x[0] + s.x[1] + s.x[2], 1e-12);
  EXPECT_NEAR(s.sxx[3] + s.syy[3], 1 + 4 + 9, 1e-12);  // the sum of z = x^2 + y^2
  EXPECT_NEAR(s.szz[3], 1 + 16 + 81, 1e-10);
}

TEST(Scan, RejectsUnusableInput) {
  Scan s;
  EXPECT_EQ(scanFromRanges({}, 0, 0.01, s).code, StatusCode::invalid_input);
  EXPECT_EQ(scanFromRanges({kNaN, kNaN}, 0, 0.01, s).code, StatusCode::invalid_input);
  std::vector<double> x = {1, 1, 1}, y = {0.0, 0.1, 0.1};
  const Status dup = scanFromPoints(x.data(), y.data(), nullptr, 3, s);
  EXPECT_EQ(dup.code, StatusCode::invalid_input);
  EXPECT_NE(dup.message.find("duplicate"), std::string::npos);
  std::vector<double> xb = {1, 1, 1}, yb = {0.0, 0.2, 0.1};
  const Status nm = scanFromPoints(xb.data(), yb.data(), nullptr, 3, s);
  EXPECT_NE(nm.message.find("non-monotonic"), std::string::npos);
  std::vector<double> b = {0.0, 0.2, 0.1};
  std::vector<double> xc = {1, 0.98, 0.99}, yc = {0.0, 0.2, 0.1};
  EXPECT_NE(scanFromPoints(xc.data(), yc.data(), b.data(), 3, s).message.find("non-monotonic"),
            std::string::npos);
  // Beams 0, 1 and 3 at 0, 0.1 and 0.5 rad: 0.5 is not on the grid of step 0.1.
  std::vector<double> xi = {1, std::cos(0.1), kNaN, std::cos(0.5)},
                      yi = {0, std::sin(0.1), kNaN, std::sin(0.5)};
  EXPECT_NE(scanFromPoints(xi.data(), yi.data(), nullptr, 4, s).message.find("irregular"),
            std::string::npos);
  EXPECT_EQ(scanFromRanges({1.0, 1.0}, 0, -0.01, s).code, StatusCode::invalid_input);
}

TEST(Scan, EstimatesTheAngularGridFromPoints) {
  // Beams every 0.5 deg from -90 deg, two no-returns.
  const int n = 20;
  std::vector<double> x(n), y(n);
  for (int i = 0; i < n; ++i) {
    const double ph = deg2rad(-90 + 0.5 * i);
    x[i] = 2 * std::cos(ph);
    y[i] = 2 * std::sin(ph);
  }
  x[3] = y[3] = x[4] = y[4] = kNaN;
  Scan s;
  ASSERT_TRUE(scanFromPoints(x.data(), y.data(), nullptr, n, s).ok());
  EXPECT_NEAR(s.angle_increment, deg2rad(0.5), 1e-12);
  EXPECT_NEAR(s.angle_min, deg2rad(-90), 1e-12);
  EXPECT_EQ(s.readings(), static_cast<std::size_t>(n - 2));
}

TEST(Scan, UnwrapsBearingsPastPi) {
  // A 360-degree sensor starting at 170 deg: atan2 jumps from +pi to -pi.
  const int n = 10;
  std::vector<double> x(n), y(n);
  for (int i = 0; i < n; ++i) {
    const double ph = deg2rad(170 + 5 * i);
    x[i] = std::cos(ph);
    y[i] = std::sin(ph);
  }
  Scan s;
  ASSERT_TRUE(scanFromPoints(x.data(), y.data(), nullptr, n, s).ok());
  EXPECT_NEAR(s.angle_increment, deg2rad(5), 1e-12);
  EXPECT_NEAR(s.phi[n - 1], deg2rad(170 + 45), 1e-12);
}

template <typename PointT>
class CloudToScan : public ::testing::Test {};
using PointTypes = ::testing::Types<pcl::PointXYZ, pcl::PointXYZI, scanfeat::PointLaser>;
TYPED_TEST_SUITE(CloudToScan, PointTypes);

TYPED_TEST(CloudToScan, ConvertsOrganisedCloudsAndHonoursIndices) {
  pcl::PointCloud<TypeParam> cloud;
  const int n = 11;
  cloud.resize(n);
  for (int i = 0; i < n; ++i) {
    const double ph = deg2rad(-10 + 2 * i);
    auto& p = cloud[i];
    p.x = static_cast<float>(3 * std::cos(ph));
    p.y = static_cast<float>(3 * std::sin(ph));
    p.z = 0;
    if constexpr (std::is_same_v<TypeParam, PointLaser>) {
      p.range = 3;
      p.bearing = static_cast<float>(ph);
    }
  }
  cloud[5].x = cloud[5].y = std::numeric_limits<float>::quiet_NaN();
  Scan s;
  ASSERT_TRUE(scanFromCloud(cloud, s).ok());
  EXPECT_EQ(s.readings(), 10u);
  EXPECT_NEAR(s.angle_increment, deg2rad(2), 1e-6);
  std::vector<int> idx = {0, 1, 2, 8};
  ASSERT_TRUE(scanFromCloud(cloud, s, &idx).ok());
  EXPECT_EQ(s.readings(), 4u);
  EXPECT_EQ(s.beam[3], 8);
}

TEST(Math, ChiSquareQuantiles) {
  EXPECT_NEAR(chiSquareQuantile(1, 0.05), 3.841, 2e-3);
  EXPECT_NEAR(chiSquareQuantile(2, 0.01), 9.210, 2e-3);
  EXPECT_NEAR(chiSquareQuantile(10, 0.05), 18.307, 0.1);
  EXPECT_NEAR(chiSquareQuantile(100, 0.001), 149.449, 0.5);
  EXPECT_NEAR(normalUpperQuantile(0.025), 1.959964, 1e-6);
}

TEST(Math, AnglesWrapAndCompare) {
  EXPECT_NEAR(wrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(lineDirectionDifference(0.1, 0.1 + kPi), 0.0, 1e-12);
  EXPECT_NEAR(lineDirectionDifference(0.0, deg2rad(100)), deg2rad(100), 1e-12);
}

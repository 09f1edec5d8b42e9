// SPDX-License-Identifier: BSD-3-Clause
// The library's extraction path: records and clouds, pre-processing, validating constructors.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "scanfeat/landmarks/landmark_extractor.h"
#include "scanfeat/landmarks/scan_extractor.h"
#include "scanfeat/preprocessing/motion.h"
#include "test_helpers.h"

namespace scanfeat {
namespace {

using testing::simulate;

LaserScanRecord recordOf(const sim::SimulatedScan& s) {
  LaserScanRecord rec;
  rec.ranges = s.ranges;
  rec.angle_min = s.angle_min;
  rec.angle_increment = s.angle_increment;
  return rec;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr cloudOf(const LaserScanRecord& rec) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (std::size_t i = 0; i < rec.ranges.size(); ++i) {
    const double ph = rec.angle_min + rec.angle_increment * i, r = rec.ranges[i];
    cloud->push_back(pcl::PointXYZ(static_cast<float>(r * std::cos(ph)),
                                   static_cast<float>(r * std::sin(ph)), 0.f));
  }
  return cloud;
}

void expectSameLandmarks(const Landmarks& a, const Landmarks& b, double tol) {
  ASSERT_EQ(a.lines.size(), b.lines.size());
  ASSERT_EQ(a.corners.size(), b.corners.size());
  ASSERT_EQ(a.circles.size(), b.circles.size());
  for (std::size_t i = 0; i < a.lines.size(); ++i) {
    EXPECT_NEAR(a.lines[i].theta, b.lines[i].theta, tol);
    EXPECT_NEAR(a.lines[i].d, b.lines[i].d, tol);
  }
}

TEST(ScanExtractor, ConstructorsValidateTheParameters) {
  LandmarkParams bad;
  bad.lines.min_points = 1;
  EXPECT_THROW(ScanExtractor{bad}, std::invalid_argument);
  EXPECT_THROW(LandmarkPipeline{bad}, std::invalid_argument);
  EXPECT_THROW(LandmarkExtractor<pcl::PointXYZ>{bad}, std::invalid_argument);
  try {
    ScanExtractor e(bad);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lines.min_points"), std::string::npos);
  }
  ScanExtractor ok;
  EXPECT_FALSE(ok.setParams(bad).ok());
  EXPECT_EQ(ok.params().lines.min_points, LandmarkParams().lines.min_points);  // kept
}

TEST(ScanExtractor, RecordAndCloudGiveTheSameLandmarks) {
  const auto s = simulate(sim::laboratoryScene(), 0.01, 7);
  const LaserScanRecord rec = recordOf(s);
  ScanExtractor ex;
  Landmarks from_record, from_cloud;
  ASSERT_TRUE(ex.extract(rec, std::nullopt, from_record).ok());
  EXPECT_GT(ex.lastTimeUs(), 0.0);
  ASSERT_TRUE(ex.extract(*cloudOf(rec), std::nullopt, from_cloud).ok());
  EXPECT_GT(from_record.lines.size(), 3u);
  // The cloud is single precision: the same landmarks within float round-off.
  expectSameLandmarks(from_record, from_cloud, 1e-4);
}

TEST(ScanExtractor, PreprocessingIsAppliedOnBothPathsAndByLandmarkExtractor) {
  auto s = simulate(sim::wallScene(), 0.0, 1);
  // A spike on one beam: the median filter removes it, and the wall stays one line.
  LaserScanRecord rec = recordOf(s);
  const std::size_t spike = rec.ranges.size() / 2;
  rec.ranges[spike] *= 0.5;
  LandmarkParams p;
  p.preprocess.median_window = 3;
  ScanExtractor filtered(p), plain;
  Landmarks lf, lp, lc;
  ASSERT_TRUE(filtered.extract(rec, std::nullopt, lf).ok());
  ASSERT_TRUE(plain.extract(rec, std::nullopt, lp).ok());
  EXPECT_NE(filtered.scan().r.size(), 0u);
  EXPECT_EQ(lf.lines.size(), 1u);
  EXPECT_GT(lp.lines.size(), lf.lines.size());  // the spike splits the wall without the filter
  LandmarkExtractor<pcl::PointXYZ> le(p);
  le.setInputCloud(cloudOf(rec));
  ASSERT_TRUE(le.extract(lc)) << le.lastStatus().message;
  expectSameLandmarks(lf, lc, 1e-4);
}

TEST(MotionTracker, TwistFromOdometryWithinOneSourceOnly) {
  PreprocessParams p;
  p.deskew = true;
  p.motion = PreprocessParams::Motion::odometry;
  LaserScanRecord a, b;
  a.odometry = std::array<double, 3>{0.0, 0.0, 0.0};
  a.stamp = 10.0;
  b.odometry = std::array<double, 3>{0.5, 0.0, 0.1};
  b.stamp = 10.5;
  MotionTracker m;
  EXPECT_FALSE(m.update("log", a, p).has_value());  // nothing before the first record
  const auto t = m.update("log", b, p);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(t->omega, 0.2, 1e-12);
  EXPECT_FALSE(m.update("other", a, p).has_value());  // another source starts afresh
  p.deskew = false;
  EXPECT_FALSE(m.update("other", b, p).has_value());
}

TEST(MotionTracker, RobotLaserVelocitiesMoveToTheSensorMount) {
  LaserScanRecord rec;
  rec.type = "ROBOTLASER1";
  rec.velocity = std::array<double, 2>{0.0, 1.0};  // turning on the spot
  rec.odometry = std::array<double, 3>{1.0, 2.0, 0.0};
  rec.pose = std::array<double, 3>{1.3, 2.0, 0.0};  // sensor 0.3 m ahead of the robot's centre
  const auto t = velocityTwist(rec);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(t->omega, 1.0, 1e-12);
  EXPECT_NEAR(std::hypot(t->vx, t->vy), 0.3, 1e-12);  // |v| = omega x lever arm
}

}  // namespace
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
// The library's extraction path: records and clouds, pre-processing, validating constructors,
// 360-degree scans joined at their seam.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

#include "scanfeat/landmarks/landmark_extractor.h"
#include "scanfeat/landmarks/landmark_pipeline.h"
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

// A LaserScan message upside down (negative increment) gives the landmarks of the same scan
// the right way up, with the same beam indices counted from the message's last beam.
TEST(ScanExtractor, AnUpsideDownLaserScanGivesTheSameLandmarks) {
  const LaserScanRecord rec = recordOf(simulate(sim::laboratoryScene(), 0.01, 7));
  const std::size_t n = rec.ranges.size();
  LaserScan up, down;
  up.angle_min = rec.angle_min;
  up.angle_increment = rec.angle_increment;
  up.range_min = 0.05;
  up.range_max = 30.0;
  for (double r : rec.ranges) up.ranges.push_back(static_cast<float>(r));
  down = up;
  down.angle_min = rec.angle_min + rec.angle_increment * (n - 1);
  down.angle_increment = -rec.angle_increment;
  std::reverse(down.ranges.begin(), down.ranges.end());
  ScanExtractor ex;
  Landmarks a, b;
  ASSERT_TRUE(ex.extract(up, std::nullopt, a).ok());
  ASSERT_TRUE(ex.extract(down, std::nullopt, b).ok());
  EXPECT_GT(ex.lastTimeUs(), 0.0);
  expectSameLandmarks(a, b, 1e-9);
  for (std::size_t i = 0; i < a.lines.size(); ++i) EXPECT_EQ(a.lines[i].first, b.lines[i].first);
  down.angle_increment = 0;
  EXPECT_FALSE(ex.extract(down, std::nullopt, b).ok());
}

// ---- 360-degree scans: the seam is joined ----

// A room x in [-4, 5], y in [-3, 3] with round posts, seen by a 720-beam scanner at the origin
// whose first beam is `seam` + half a step (the seam lies between the last and the first beam).
struct Post {
  double x, y, r;
};
std::vector<double> ringRanges(double seam, const std::vector<Post>& posts, double sigma,
                               std::mt19937* rng, double& angle_min, double& inc) {
  const int n = 720;
  inc = 2.0 * kPi / n;
  angle_min = seam + 0.5 * inc;
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> r(n);
  for (int i = 0; i < n; ++i) {
    const double ph = angle_min + inc * i, c = std::cos(ph), s = std::sin(ph);
    double t = 1e9;
    if (c > 1e-12) t = std::min(t, 5.0 / c);
    if (c < -1e-12) t = std::min(t, -4.0 / c);
    if (s > 1e-12) t = std::min(t, 3.0 / s);
    if (s < -1e-12) t = std::min(t, -3.0 / s);
    for (const Post& p : posts) {
      const double b = p.x * c + p.y * s, q = b * b - (p.x * p.x + p.y * p.y - p.r * p.r);
      if (q >= 0 && b - std::sqrt(q) > 0) t = std::min(t, b - std::sqrt(q));
    }
    r[i] = t + (rng ? noise(*rng) : 0.0);
  }
  return r;
}

const LineSegment* lineNear(const Landmarks& lm, double theta, double d) {
  for (const auto& l : lm.lines)
    if (std::fabs(wrapAngle(l.theta - theta)) < 0.05 && std::fabs(l.d - d) < 0.05) return &l;
  return nullptr;
}
int linesNear(const Landmarks& lm, double theta, double d) {
  int k = 0;
  for (const auto& l : lm.lines)
    if (std::fabs(wrapAngle(l.theta - theta)) < 0.05 && std::fabs(l.d - d) < 0.05) ++k;
  return k;
}

TEST(FullCircle, AWallAcrossTheSeamIsOneLine) {
  double a0, inc;
  const std::vector<Post> front = {{2.0, 0.5, 0.3}};  // parts the readings: a break to cut at
  const auto r = ringRanges(kPi, front, 0.0, nullptr, a0, inc);
  ScanExtractor ex;
  Landmarks lm;
  ASSERT_TRUE(ex.extract(r.data(), r.size(), a0, inc, 0.0, std::nullopt, lm).ok());
  EXPECT_TRUE(coversFullCircle(ex.scan()));
  EXPECT_NE(ex.scan().beam_offset, 0);
  // The back wall x = -4 (theta pi, d 4) is one line, its beams from the end round to the start.
  EXPECT_EQ(linesNear(lm, kPi, 4.0), 1);
  const LineSegment* back = lineNear(lm, kPi, 4.0);
  ASSERT_NE(back, nullptr);
  EXPECT_GT(back->first, back->last);
  EXPECT_NEAR(back->p0.x(), -4.0, 1e-6);
  EXPECT_NEAR(back->p1.x(), -4.0, 1e-6);
  EXPECT_GT(std::fabs(back->p0.y() - back->p1.y()), 5.0);  // nearly corner to corner (6 m)
  // Without the join the pipeline cuts it in two at the seam.
  Scan plain;
  ASSERT_TRUE(scanFromRanges(r.data(), r.size(), a0, inc, plain).ok());
  LandmarkPipeline pipe;
  Landmarks cut;
  ASSERT_TRUE(pipe.run(plain, cut).ok());
  EXPECT_EQ(linesNear(cut, kPi, 4.0), 2);
  // The other landmarks are those of the same room with its seam elsewhere (the side wall).
  double b0, binc;
  const auto r2 = ringRanges(-kPi / 2 + 0.3, front, 0.0, nullptr, b0, binc);
  Landmarks lm2;
  ASSERT_TRUE(ex.extract(r2.data(), r2.size(), b0, binc, 0.0, std::nullopt, lm2).ok());
  EXPECT_EQ(lm.lines.size(), lm2.lines.size());
  EXPECT_EQ(lm.corners.size(), lm2.corners.size());
  EXPECT_EQ(lm.circles.size(), lm2.circles.size());
  EXPECT_EQ(lm.edges.size(), lm2.edges.size());
}

TEST(FullCircle, APostAndACornerAcrossTheSeamAreFound) {
  double a0, inc;
  // A post behind the scanner, centred on the seam, and a post in front for a break.
  const auto r = ringRanges(kPi, {{2.0, 0.5, 0.3}, {-2.5, 0.0, 0.3}}, 0.0, nullptr, a0, inc);
  ScanExtractor ex;
  Landmarks lm;
  ASSERT_TRUE(ex.extract(r.data(), r.size(), a0, inc, 0.0, std::nullopt, lm).ok());
  int behind = 0;
  for (const auto& c : lm.circles)
    if (std::hypot(c.xc + 2.5, c.yc) < 0.01 && std::fabs(c.rho - 0.3) < 0.01) {
      ++behind;
      EXPECT_GT(c.first, c.last);
    }
  EXPECT_EQ(behind, 1);
  // The room alone (one closed loop of readings, no break) with its seam at the corner (-4, 3):
  // the cut goes to the sharpest turn, and every wall is one line.
  const auto room = ringRanges(std::atan2(3.0, -4.0), {}, 0.0, nullptr, a0, inc);
  ASSERT_TRUE(ex.extract(room.data(), room.size(), a0, inc, 0.0, std::nullopt, lm).ok());
  EXPECT_EQ(linesNear(lm, kPi, 4.0), 1);
  EXPECT_EQ(linesNear(lm, 0.0, 5.0), 1);
  EXPECT_EQ(linesNear(lm, kPi / 2, 3.0), 1);
  EXPECT_EQ(linesNear(lm, -kPi / 2, 3.0), 1);
  int corners = 0;
  for (const auto& c : lm.corners)
    if (c.type == CornerType::real) ++corners;
  // Four corners; the one at the cut has no line after it in the scan, so three at least.
  EXPECT_GE(corners, 3);
}

// The line across the seam is as honest as any other: NEES of (theta, d) over 400 noisy scans.
TEST(FullCircle, TheJoinedLineHasTheNeesOfAnyOther) {
  std::mt19937 rng(20261215);
  const std::vector<Post> front = {{2.0, 0.5, 0.3}};
  double nees_back = 0, nees_side = 0;
  int n_back = 0, n_side = 0;
  ScanExtractor ex;
  Landmarks lm;
  auto nees = [](const LineSegment& l, double theta, double d) {
    const Eigen::Vector2d e(wrapAngle(l.theta - theta), l.d - d);
    return e.dot(l.cov.inverse() * e);
  };
  for (int t = 0; t < 400; ++t) {
    double a0, inc;
    const auto r = ringRanges(kPi, front, 0.01, &rng, a0, inc);
    ASSERT_TRUE(ex.extract(r.data(), r.size(), a0, inc, 0.0, std::nullopt, lm).ok());
    if (const LineSegment* b = lineNear(lm, kPi, 4.0); b && linesNear(lm, kPi, 4.0) == 1)
      nees_back += nees(*b, kPi, 4.0), ++n_back;
    if (const LineSegment* s = lineNear(lm, kPi / 2, 3.0); s)
      nees_side += nees(*s, kPi / 2, 3.0), ++n_side;
  }
  EXPECT_GE(n_back, 390);
  EXPECT_GE(n_side, 390);
  const double back = nees_back / n_back / 2, side = nees_side / n_side / 2;
  EXPECT_GT(back, 0.8);
  EXPECT_LT(back, 1.25);
  EXPECT_GT(side, 0.8);
  EXPECT_LT(side, 1.25);
  RecordProperty("nees_back", std::to_string(back));
  RecordProperty("nees_side", std::to_string(side));
  std::printf("NEES/dof: line across the seam %.3f, side wall %.3f (%d, %d scans)\n", back, side,
              n_back, n_side);
}

// ---- clouds as PCL pipelines leave them ----

TEST(Clouds, ANanFreeCloudIsPutBackOnItsBeamGrid) {
  const LaserScanRecord rec = recordOf(simulate(sim::laboratoryScene(), 0.01, 7));
  const auto organised = cloudOf(rec);
  // Returns lost here and there, and a run of four (bridged only as a breakpoint test).
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 5; i < organised->size(); i += 37)
    (*organised)[i].x = (*organised)[i].y = nan;
  for (std::size_t i = 200; i < 204; ++i) (*organised)[i].x = (*organised)[i].y = nan;
  ScanExtractor ex;
  Landmarks want, got;
  ASSERT_TRUE(ex.extract(*organised, std::nullopt, want).ok());
  const int beams = static_cast<int>(ex.scan().beams());
  // pcl::removeNaNFromPointCloud's result: the no-return points are gone. Its first point is
  // the organised cloud's beam `first`.
  pcl::PointCloud<pcl::PointXYZ> dense;
  int first = -1, dropped = 0;
  for (std::size_t i = 0; i < organised->size(); ++i) {
    if (!std::isfinite((*organised)[i].x)) {
      ++dropped;
      continue;
    }
    if (first < 0) first = static_cast<int>(i);
    dense.push_back((*organised)[i]);
  }
  ASSERT_GT(dropped, 5);  // gaps to re-grid across
  ASSERT_TRUE(ex.extract(dense, std::nullopt, got).ok())
      << ex.extract(dense, std::nullopt, got).message;
  EXPECT_LE(static_cast<int>(ex.scan().beams()), beams);
  ASSERT_EQ(got.lines.size(), want.lines.size());
  ASSERT_EQ(got.corners.size(), want.corners.size());
  ASSERT_EQ(got.circles.size(), want.circles.size());
  for (std::size_t i = 0; i < got.lines.size(); ++i) {
    EXPECT_NEAR(got.lines[i].theta, want.lines[i].theta, 1e-6);
    EXPECT_NEAR(got.lines[i].d, want.lines[i].d, 1e-6);
    EXPECT_EQ(got.lines[i].first + first, want.lines[i].first);  // grid steps from the first point
  }
  // A given step gives the same grid.
  LandmarkParams p;
  p.cloud.angle_increment = rec.angle_increment;
  ScanExtractor given(p);
  Landmarks g;
  ASSERT_TRUE(given.extract(dense, std::nullopt, g).ok());
  EXPECT_EQ(g.lines.size(), want.lines.size());
}

TEST(Clouds, ACloudInTheBaseFrameIsMovedBackByItsSensorPose) {
  const LaserScanRecord rec = recordOf(simulate(sim::laboratoryScene(), 0.01, 7));
  const auto sensor = cloudOf(rec);
  ScanExtractor ex;
  Landmarks want;
  ASSERT_TRUE(ex.extract(*sensor, std::nullopt, want).ok());
  // The sensor mounted 0.3 m ahead of the base, turned by 10 degrees: the points in the base frame.
  const double tx = 0.3, ty = -0.05, th = deg2rad(10.0);
  pcl::PointCloud<pcl::PointXYZ> base = *sensor;
  for (auto& q : base) {
    if (!std::isfinite(q.x)) continue;
    const double x = q.x, y = q.y;
    q.x = static_cast<float>(tx + std::cos(th) * x - std::sin(th) * y);
    q.y = static_cast<float>(ty + std::sin(th) * x + std::cos(th) * y);
  }
  Landmarks got;
  // As it is, the cloud is refused with what to do.
  LandmarkParams none;
  none.cloud.use_viewpoint = false;
  ScanExtractor plain(none);
  const Status refused = plain.extract(base, std::nullopt, got);
  if (!refused.ok()) EXPECT_NE(refused.message.find("sensor frame"), std::string::npos);
  // With the pose given, and with the pose as the cloud's viewpoint, the landmarks come back.
  LandmarkParams p;
  p.cloud.sensor_pose = std::array<double, 3>{tx, ty, th};
  ScanExtractor posed(p);
  pcl::PointCloud<pcl::PointXYZ> viewpoint = base;
  viewpoint.sensor_origin_ = Eigen::Vector4f(tx, ty, 0, 0);
  viewpoint.sensor_orientation_ =
      Eigen::Quaternionf(Eigen::AngleAxisf(th, Eigen::Vector3f::UnitZ()));
  for (auto* run : {&posed, &ex}) {
    ASSERT_TRUE(run->extract(run == &posed ? base : viewpoint, std::nullopt, got).ok());
    ASSERT_EQ(got.lines.size(), want.lines.size());
    for (std::size_t i = 0; i < got.lines.size(); ++i) {
      EXPECT_NEAR(got.lines[i].theta, want.lines[i].theta, 1e-5);
      EXPECT_NEAR(got.lines[i].d, want.lines[i].d, 1e-5);
    }
  }
  // A viewpoint that tilts the sensor is refused with what to do.
  viewpoint.sensor_orientation_ =
      Eigen::Quaternionf(Eigen::AngleAxisf(deg2rad(20.0), Eigen::Vector3f::UnitX()));
  const Status tilted = ex.extract(viewpoint, std::nullopt, got);
  EXPECT_FALSE(tilted.ok());
  EXPECT_NE(tilted.message.find("--sensor-pose"), std::string::npos) << tilted.message;
}

}  // namespace
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <pcl/point_types.h>

#include "scanfeat/evaluation/segmentation_evaluator.h"
#include "scanfeat/math.h"
#include "scanfeat/segmentation/adaptive_breakpoint_segmentation.h"
#include "scanfeat/segmentation/method_segmentation.h"
#include "scanfeat/segmentation/segmenters.h"
#include "test_helpers.h"

using namespace scanfeat;
using K = SegmenterParams::Kind;

namespace {
BreakpointSegmentation run(K kind, const Scan& s, double sigma = 0.01) {
  SegmenterParams p;
  p.kind = kind;
  NoiseModel n;
  n.sigma_range = sigma;
  EXPECT_TRUE(p.validate(s.angle_increment).ok()) << toString(kind);
  BreakpointSegmentation out;
  runSegmenter(s, p, n, out);
  return out;
}
Scan fromRanges(const std::vector<double>& r, double amin, double inc) {
  Scan s;
  EXPECT_TRUE(scanFromRanges(r, amin, inc, s).ok());
  return s;
}
// Ranges of a scene from the origin, 0.5 deg beams from -90 deg, noise sigma.
Scan sceneScan(const sim::Scene& scene, double sigma, unsigned seed) {
  sim::SensorModel sensor;
  sensor.sigma_range = sigma;
  sim::Simulator simulator(scene, sensor, seed);
  const auto sc = simulator.scan({});
  return fromRanges(sc.ranges, sc.angle_min, sc.angle_increment);
}
}  // namespace

TEST(Segmenters, ThresholdsMatchTheirFormulas) {
  const double d = deg2rad(0.5);
  DietmayerParams dp;
  dp.c0 = 0.05;
  EXPECT_NEAR(std::sqrt(2 * (1 - std::cos(d))), 0.00873, 1e-5);  // C1 at 0.5 deg
  EXPECT_NEAR(dietmayerThreshold(2.0, 3.0, d, dp), 0.05 + std::sqrt(2 * (1 - std::cos(d))) * 2.0,
              1e-15);
  SantosParams sp;
  sp.c0 = 0.05;
  sp.beta = deg2rad(30);
  const double c1 = std::sqrt(2 * (1 - std::cos(d)));
  EXPECT_NEAR(santosThreshold(4.0, 5.0, d, sp),
              0.05 + c1 * 4.0 / ((1 / std::tan(deg2rad(30))) * (std::cos(d / 2) - std::sin(d / 2))),
              1e-15);
  EXPECT_NEAR(leeRatio(2.0, 3.0), 0.2, 1e-15);  // |2 - 3| / (2 + 3): dimensionless
  EXPECT_NEAR(leeRatio(3.0, 2.0), 0.2, 1e-15);
}

TEST(Segmenters, NamesRoundTrip) {
  for (K k : allKinds<SegmenterKind>()) {
    K back;
    ASSERT_TRUE(fromString(toString(k), back));
    EXPECT_EQ(back, k);
  }
  K k;
  EXPECT_FALSE(fromString("magic", k));
}

TEST(Segmenters, EveryMethodSplitsTwoWallsAtDifferentDepths) {
  std::vector<double> r(200, 2.0);
  for (int i = 100; i < 200; ++i) r[i] = 3.0;
  const Scan s = fromRanges(r, deg2rad(-50), deg2rad(0.5));
  for (K k : allKinds<SegmenterKind>()) {
    const auto out = run(k, s);
    ASSERT_EQ(out.clusters.size(), 2u) << toString(k);
    EXPECT_EQ(s.beam[out.clusters[0].last], 99) << toString(k);
    EXPECT_EQ(out.breakpoints.at(0).nearer, Breakpoint::Nearer::left);
  }
}

TEST(Segmenters, WallAtSixtyDegreesIsNotSplitByTheAdaptiveAndKalmanMethods) {
  const auto r = scanfeat::testing::wallRanges(0.0, 2.0, 41, deg2rad(50), deg2rad(70), 0.01, 3);
  const Scan s = fromRanges(r, deg2rad(50), deg2rad(0.5));
  for (K k : {K::abd, K::kf, K::segments, K::ada})
    EXPECT_EQ(run(k, s).clusters.size(), 1u) << toString(k);
}

TEST(Segmenters, ExactPlanarPredictionFollowsAWallAtGrazingIncidence) {
  // A noise-free wall seen from 75 to 85 deg incidence: ranges grow fast, the plane model is exact.
  const auto r = scanfeat::testing::wallRanges(0.0, 1.0, 21, deg2rad(75), deg2rad(85));
  const Scan s = fromRanges(r, deg2rad(75), deg2rad(0.5));
  for (K k : {K::segments, K::ada}) {
    const auto out = run(k, s, 0.001);
    EXPECT_EQ(out.clusters.size(), 1u) << toString(k);
    EXPECT_TRUE(out.breakpoints.empty()) << toString(k);
  }
}

TEST(Segmenters, APersonsTwoLegsAreTwoSegments) {
  sim::Scene scene;
  scene.polylines.push_back({{Eigen::Vector2d(6, -4), Eigen::Vector2d(6, 4)}, false});
  scene.addPerson(2.0, 0.0, kPi);  // facing the sensor: legs side by side at y = -0.15 and 0.15
  scene.trajectory.push_back({});
  const Scan s = sceneScan(scene, 0.01, 5);
  for (K k : allKinds<SegmenterKind>()) {
    const auto out = run(k, s);
    int legs = 0;
    for (const auto& c : out.clusters)
      if (s.r[c.first] < 3.0 && s.r[c.last] < 3.0) ++legs;
    EXPECT_EQ(legs, 2) << toString(k);
  }
}

TEST(Segmenters, ASingleDropoutDoesNotSplitAWall) {
  auto r = scanfeat::testing::wallRanges(0.0, 2.0, 181, deg2rad(-45), deg2rad(45), 0.01, 7);
  r[90] = std::numeric_limits<double>::quiet_NaN();
  const Scan s = fromRanges(r, deg2rad(-45), deg2rad(0.5));
  for (K k : allKinds<SegmenterKind>()) EXPECT_EQ(run(k, s).clusters.size(), 1u) << toString(k);
}

TEST(Segmenters, KalmanGateFalseAlarmRateIsCloseToAlpha) {
  // A long straight wall at 3 m, 2001 beams over 60 deg, sigma 1 cm, alpha = 0.01.
  SegmenterParams p;
  p.kind = K::kf;
  p.kf.alpha = 0.01;
  p.breakpoints.min_cluster_points = 1;
  NoiseModel n;
  long alarms = 0, tests = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto r =
        scanfeat::testing::wallRanges(0.0, 3.0, 2001, deg2rad(-30), deg2rad(30), 0.01, seed);
    const Scan s = fromRanges(r, deg2rad(-30), deg2rad(60) / 2000);
    BreakpointSegmentation out;
    runSegmenter(s, p, n, out);
    alarms += static_cast<long>(out.breakpoints.size());
    tests += 2000;
  }
  const double rate = double(alarms) / tests;
  std::cout << "KF false-alarm rate " << rate << " at alpha 0.01\n";
  EXPECT_GT(rate, 0.006);
  EXPECT_LT(rate, 0.014);
}

TEST(Segmenters, InvalidParametersAreRejectedByName) {
  const double inc = deg2rad(0.5);
  SegmenterParams p;
  p.kind = K::santos;
  p.santos.beta = deg2rad(95);
  EXPECT_NE(p.validate(inc).message.find("santos.beta_deg"), std::string::npos);
  p.kind = K::lee;
  p.lee.threshold = 1.5;
  EXPECT_NE(p.validate(inc).message.find("lee.threshold"), std::string::npos);
  p.kind = K::dietmayer;
  p.dietmayer.c0 = -1;
  EXPECT_NE(p.validate(inc).message.find("dietmayer.c0"), std::string::npos);
  p.kind = K::kf;
  p.kf.alpha = 0;
  EXPECT_NE(p.validate(inc).message.find("kf.alpha"), std::string::npos);
  p.kind = K::segments;
  p.segments.q_angle = -1;
  EXPECT_NE(p.validate(inc).message.find("segments.q_angle"), std::string::npos);
  p.kind = K::ada;
  p.ada.q_slope = std::numeric_limits<double>::infinity();
  EXPECT_NE(p.validate(inc).message.find("ada.q_slope"), std::string::npos);
  p.kind = K::abd;
  p.breakpoints.lambda = deg2rad(0.4);  // lambda <= the angular step
  EXPECT_NE(p.validate(inc).message.find("breakpoints.lambda"), std::string::npos);
}

TEST(MethodSegmentation, PclInterface) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 120; ++i) {
    const double ph = deg2rad(-30 + 0.5 * i), r = i < 60 ? 2.0 : 3.0;
    cloud->push_back(pcl::PointXYZ(static_cast<float>(r * std::cos(ph)),
                                   static_cast<float>(r * std::sin(ph)), 0.f));
  }
  KalmanBreakpointSegmentation<pcl::PointXYZ> kf;
  kf.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  ASSERT_TRUE(kf.segment(clusters)) << kf.lastStatus().message;
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[1].indices.front(), 60);
  LeeParams bad;
  bad.threshold = 2;
  LeeSegmentation<pcl::PointXYZ> lee(bad);
  lee.setInputCloud(cloud);
  EXPECT_FALSE(lee.segment(clusters));
  EXPECT_NE(lee.lastStatus().message.find("lee.threshold"), std::string::npos);
}

TEST(Segmenters, SimulatedScenesAtOneCentimetre) {
  // sigma_r = 1 cm: the adaptive detector and the Kalman methods recover >= 95 % of the
  // ground-truth segments with under-segmentation <= 2 % in the laboratory and the hall; the
  // Kalman methods also in the corridor (the ABD's lambda splits its grazing walls and it
  // merges a column standing 5 cm in front of one); on the street all four within 15 m
  // (beyond, beams are 13-26 cm apart; docs/segmentation.md).
  struct Case {
    sim::Scene scene;
    std::vector<K> methods;
    bool near_only;
  };
  const std::vector<Case> cases = {
      {sim::laboratoryScene(), {K::abd, K::kf, K::segments, K::ada}, false},
      {sim::hallScene(), {K::abd, K::kf, K::segments, K::ada}, false},
      {sim::corridorScene(), {K::kf, K::segments, K::ada}, false},
      {sim::streetScene(), {K::abd, K::kf, K::segments, K::ada}, true}};
  for (const Case& c : cases) {
    sim::SensorModel sensor;
    sensor.max_range = c.scene.max_range;
    sim::Simulator simulator(c.scene, sensor, 3);
    std::vector<eval::SegmentationEvaluation> ev(c.methods.size());
    for (const auto& pose : c.scene.trajectory) {
      const auto sc = simulator.scan(pose);
      const Scan s = fromRanges(sc.ranges, sc.angle_min, sc.angle_increment);
      for (std::size_t m = 0; m < ev.size(); ++m)
        ev[m].add(s, sc.truth.segments, run(c.methods[m], s), 0.0);
    }
    for (std::size_t m = 0; m < ev.size(); ++m) {
      const double recovered = c.near_only ? ev[m].recoveredNear() : ev[m].recovered();
      EXPECT_GE(recovered, 0.95) << c.scene.name << " " << toString(c.methods[m]);
      EXPECT_LE(ev[m].underSegmented(), 0.02) << c.scene.name << " " << toString(c.methods[m]);
    }
  }
}

TEST(Segmenters, InterleavedKalmanPassesGiveTheSegmentsOfOnePass) {
  // Every pose of the four scenes at two noise levels, a round room (one segment: the passes
  // never meet) and random clutter with dropouts and isolated readings.
  std::vector<Scan> scans;
  for (const sim::Scene& scene :
       {sim::laboratoryScene(), sim::corridorScene(), sim::hallScene(), sim::streetScene()})
    for (double sigma : {0.01, 0.03}) {
      sim::SensorModel sensor;
      sensor.sigma_range = sigma;
      sensor.dropout_probability = 0.02;
      sensor.max_range = scene.max_range;
      sim::Simulator simulator(scene, sensor, 7);
      for (const auto& pose : scene.trajectory) {
        const auto sc = simulator.scan(pose);
        scans.push_back(fromRanges(sc.ranges, sc.angle_min, sc.angle_increment));
      }
    }
  scans.push_back(sceneScan(sim::wallScene(), 0.01, 1));
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0, 0.005);
  std::vector<double> round(361);
  for (auto& v : round)
    v = 3.0 + g(rng);  // inside a round room: one segment, no restart to meet at
  scans.push_back(fromRanges(round, -kPi / 2, kPi / 360));
  std::uniform_real_distribution<double> u(0.5, 8.0), coin(0, 1);
  for (int t = 0; t < 50; ++t) {
    std::vector<double> r(361);
    double level = u(rng);
    for (auto& v : r) {
      if (coin(rng) < 0.05) level = u(rng);
      v = coin(rng) < 0.05 ? std::numeric_limits<double>::quiet_NaN()
                           : level + 0.01 * (coin(rng) - 0.5);
    }
    scans.push_back(fromRanges(r, -kPi / 2, kPi / 360));
  }
  auto same = [](const BreakpointSegmentation& a, const BreakpointSegmentation& b) {
    if (a.clusters.size() != b.clusters.size() || a.breakpoints.size() != b.breakpoints.size())
      return false;
    for (std::size_t i = 0; i < a.clusters.size(); ++i)
      if (a.clusters[i].first != b.clusters[i].first || a.clusters[i].last != b.clusters[i].last)
        return false;
    for (std::size_t i = 0; i < a.breakpoints.size(); ++i)
      if (a.breakpoints[i].left != b.breakpoints[i].left ||
          a.breakpoints[i].gap_beams != b.breakpoints[i].gap_beams ||
          a.breakpoints[i].nearer != b.breakpoints[i].nearer)
        return false;
    return true;
  };
  for (K k : {K::kf, K::segments, K::ada}) {
    int differ = 0;
    for (const Scan& s : scans) {
      const BreakpointSegmentation two = run(k, s);
      setInterleavedKalmanPasses(false);
      const BreakpointSegmentation one = run(k, s);
      setInterleavedKalmanPasses(true);
      if (!same(one, two)) ++differ;
    }
    EXPECT_EQ(differ, 0) << toString(k) << " over " << scans.size() << " scans";
  }
}

TEST(SegmentationEvaluation, ScoresAgainstKnownSegmentsAndSplitsThemByRange) {
  // Three ground-truth segments of ten readings: at 2 m, 20 m and 2 m.
  std::vector<double> r(30, 2.0);
  for (int i = 10; i < 20; ++i) r[i] = 20.0;
  const Scan s = fromRanges(r, 0.0, deg2rad(0.5));
  const std::vector<std::pair<int, int>> truth = {{0, 9}, {10, 19}, {20, 29}};
  BreakpointSegmentation det;
  det.clusters = {{0, 9}, {10, 14}, {15, 19}, {20, 29}};  // the far one cut in two
  eval::SegmentationEvaluation e;
  e.add(s, truth, det, 1.0);
  EXPECT_EQ(e.truthSegments(), 3);
  EXPECT_EQ(e.truthSegmentsFar(), 1);
  EXPECT_NEAR(e.recovered(), 2.0 / 3, 1e-12);
  EXPECT_NEAR(e.recoveredNear(), 1.0, 1e-12);
  EXPECT_NEAR(e.recoveredFar(), 0.0, 1e-12);
  EXPECT_NEAR(e.overSegmented(), 1.0 / 3, 1e-12);
  EXPECT_NEAR(e.underSegmented(), 0.0, 1e-12);
  eval::SegmentationEvaluation merged;
  det.clusters = {{0, 19}, {20, 29}};  // the first two taken as one
  merged.add(s, truth, det, 1.0);
  EXPECT_NEAR(merged.recovered(), 1.0 / 3, 1e-12);
  EXPECT_NEAR(merged.underSegmented(), 2.0 / 3, 1e-12);
  EXPECT_TRUE(std::isnan(eval::SegmentationEvaluation().recoveredFar()));
}

TEST(MethodSegmentation, IndicesSelectTheReadings) {
  // Walls at 2 m (beams 0-59) and 3 m (60-119); indices keep beams 70-119: one segment.
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 120; ++i) {
    const double ph = deg2rad(-30 + 0.5 * i), r = i < 60 ? 2.0 : 3.0;
    cloud->push_back(pcl::PointXYZ(static_cast<float>(r * std::cos(ph)),
                                   static_cast<float>(r * std::sin(ph)), 0.f));
  }
  pcl::IndicesPtr idx(new pcl::Indices);
  for (int i = 70; i < 120; ++i) idx->push_back(i);
  KalmanBreakpointSegmentation<pcl::PointXYZ> kf;
  AdaptiveBreakpointSegmentation<pcl::PointXYZ> abd;
  for (ScanSegmentation<pcl::PointXYZ>* s : {static_cast<ScanSegmentation<pcl::PointXYZ>*>(&kf),
                                             static_cast<ScanSegmentation<pcl::PointXYZ>*>(&abd)}) {
    s->setInputCloud(cloud);
    s->setIndices(idx);
    std::vector<pcl::PointIndices> clusters;
    ASSERT_TRUE(s->segment(clusters)) << s->lastStatus().message;
    ASSERT_EQ(clusters.size(), 1u);
    EXPECT_EQ(clusters[0].indices.front(), 70);
    EXPECT_EQ(clusters[0].indices.back(), 119);
  }
}

// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <pcl/point_types.h>

#include "scanfeat/evaluation/evaluator.h"
#include "scanfeat/landmarks/corners.h"
#include "scanfeat/landmarks/landmark_extractor.h"
#include "scanfeat/landmarks/landmark_pipeline.h"
#include "scanfeat/landmarks/scan_extractor.h"
#include "scanfeat/math.h"
#include "test_helpers.h"

using namespace scanfeat;
using scanfeat::testing::simulate;
using scanfeat::testing::toScan;

namespace {
Landmarks extract(const sim::SimulatedScan& s, LandmarkPipeline& p) {
  const Scan scan = toScan(s);
  Landmarks lm;
  EXPECT_TRUE(p.run(scan, lm).ok());
  return lm;
}
// Parameters whose noise model is the 2 cm of range noise that the scans below are made with.
LandmarkParams twoCentimetres() {
  LandmarkParams p;
  p.noise.sigma_range = 0.02;
  return p;
}
// The street scene as a 1081-beam, 270 deg scanner sees it (scripts/evaluate.sh's far posts).
sim::SensorModel streetSensor(const sim::Scene& scene, double sigma, double mixed, double dropout) {
  sim::SensorModel sensor;
  sensor.beams = 1081;
  sensor.fov = deg2rad(270.0);
  sensor.max_range = scene.max_range;
  sensor.sigma_range = sigma;
  sensor.mixed_pixel_probability = mixed;
  sensor.dropout_probability = dropout;
  return sensor;
}
// The scene's trajectory simulated (seed 1) and extracted with the parameters; only landmarks
// from min_range to max_range from the sensor are scored, if given.
eval::Evaluation evaluateScene(const sim::Scene& scene, const sim::SensorModel& sensor,
                               const LandmarkParams& params, double min_range = -1,
                               double max_range = -1) {
  sim::Simulator simulator(scene, sensor, 1);
  LandmarkPipeline p(params);
  eval::Evaluation ev;
  for (const auto& pose : scene.trajectory) {
    auto sc = simulator.scan(pose);
    Landmarks lm = extract(sc, p);
    if (max_range > 0) {
      eval::keepWithinRange(lm, min_range, max_range);
      eval::keepWithinRange(sc.truth, min_range, max_range);
    }
    ev.add(sc.truth, lm);
  }
  return ev;
}
// Nearest detection to a reference, by a distance function.
template <typename T, typename F>
const T* nearest(const std::vector<T>& v, F dist, double tol) {
  const T* best = nullptr;
  double bd = tol;
  for (const T& x : v)
    if (dist(x) < bd) {
      bd = dist(x);
      best = &x;
    }
  return best;
}
}  // namespace

TEST(LandmarkPipeline, NoiseFreeWallIsRecoveredExactly) {
  LandmarkPipeline p;
  const auto s = simulate(sim::wallScene(), 0.0, 1);
  const Landmarks lm = extract(s, p);
  ASSERT_EQ(lm.lines.size(), 1u);
  const LineSegment& g = s.truth.visible.lines.at(0);
  EXPECT_NEAR(wrapAngle(lm.lines[0].theta - g.theta), 0, 1e-9);
  EXPECT_NEAR(lm.lines[0].d, g.d, 1e-9);
  EXPECT_EQ(lm.lines[0].first, g.first);
  EXPECT_EQ(lm.lines[0].last, g.last);
  EXPECT_TRUE(lm.circles.empty());
  EXPECT_TRUE(lm.corners.empty());
  // Both wall ends are next to no-return beams, inside the field of view: two edges.
  EXPECT_EQ(lm.edges.size(), 2u);
}

TEST(LandmarkPipeline, NoiseFreeCornerCircleAndVirtualCorner) {
  LandmarkPipeline p;
  {
    const auto s = simulate(sim::cornerScene(), 0.0, 1);
    const Landmarks lm = extract(s, p);
    ASSERT_EQ(lm.lines.size(), 2u);
    ASSERT_EQ(lm.corners.size(), 1u);
    EXPECT_EQ(lm.corners[0].type, CornerType::real);
    EXPECT_NEAR(lm.corners[0].x, 3.0, 1e-6);
    EXPECT_NEAR(lm.corners[0].y, 1.0, 1e-6);
    EXPECT_NEAR(lm.corners[0].alpha, s.truth.visible.corners.at(0).alpha, 1e-6);
  }
  {
    const auto s = simulate(sim::circleScene(), 0.0, 1);
    const Landmarks lm = extract(s, p);
    ASSERT_EQ(lm.circles.size(), 1u);
    EXPECT_NEAR(lm.circles[0].xc, 2.5, 1e-6);
    EXPECT_NEAR(lm.circles[0].yc, 0.4, 1e-6);
    EXPECT_NEAR(lm.circles[0].rho, 0.3, 1e-6);
    EXPECT_TRUE(lm.lines.empty());
  }
  {
    const auto s = simulate(sim::virtualCornerScene(), 0.0, 1);
    const Landmarks lm = extract(s, p);
    ASSERT_EQ(lm.lines.size(), 2u);
    ASSERT_EQ(lm.corners.size(), 1u);
    EXPECT_EQ(lm.corners[0].type, CornerType::virtual_corner);
    // Line x = 3 meets the line through (2.6, 1.0) and (0.5, 2.4).
    const double y = 1.0 + (2.4 - 1.0) / (0.5 - 2.6) * (3.0 - 2.6);
    EXPECT_NEAR(lm.corners[0].x, 3.0, 1e-6);
    EXPECT_NEAR(lm.corners[0].y, y, 1e-6);
  }
  {
    // A near wall x = 2 (|y| <= 0.5) in front of a far wall x = 4 (|y| <= 3): the near wall's
    // ends are edges; the far wall's readings next to them are occluded, not edges (its own
    // ends, next to no-return beams, are).
    sim::Scene scene;
    scene.polylines.push_back({{Eigen::Vector2d(2, -0.5), Eigen::Vector2d(2, 0.5)}, false});
    scene.polylines.push_back({{Eigen::Vector2d(4, -3), Eigen::Vector2d(4, 3)}, false});
    scene.trajectory.push_back({});
    const auto s = simulate(scene, 0.0, 1);
    const Landmarks lm = extract(s, p);
    ASSERT_EQ(lm.lines.size(), 3u);
    int near = 0;
    for (const Edge& e : lm.edges) {
      if (e.x > 3.0) EXPECT_GT(std::fabs(e.y), 2.9) << "edge on the occluded far wall at " << e.y;
      near += std::fabs(e.x - 2.0) < 0.01 && std::fabs(std::fabs(e.y) - 0.5) < 0.02;
    }
    EXPECT_EQ(near, 2);
  }
}

// Mean NEES / dof of one landmark over Monte Carlo runs of the whole pipeline.
struct NeesCase {
  const char* name;
  sim::Scene (*scene)();
  int dof;
};

class PipelineMonteCarlo : public ::testing::TestWithParam<NeesCase> {};

TEST_P(PipelineMonteCarlo, MeanNeesPerDofIsCalibrated) {
  const NeesCase c = GetParam();
  const sim::Scene scene = c.scene();
  sim::SensorModel sensor;
  sensor.sigma_range = 0.01;
  sim::Simulator simulator(scene, sensor, 12345);
  LandmarkPipeline p;
  double nees = 0, bias = 0;
  int samples = 0;
  const int trials = 1000;
  for (int t = 0; t < trials; ++t) {
    const auto s = simulator.scan(scene.trajectory.front());
    const Landmarks lm = extract(s, p);
    Eigen::VectorXd e;
    Eigen::MatrixXd C;
    if (std::string(c.name) == "wall") {
      const auto& g = s.truth.visible.lines.at(0);
      ASSERT_EQ(lm.lines.size(), 1u);
      e = Eigen::Vector2d(wrapAngle(lm.lines[0].theta - g.theta), lm.lines[0].d - g.d);
      C = lm.lines[0].cov;
      bias += e[1];
    } else if (std::string(c.name) == "circle") {
      ASSERT_EQ(lm.circles.size(), 1u);
      const auto& g = s.truth.visible.circles.at(0);
      e = Eigen::Vector3d(lm.circles[0].xc - g.xc, lm.circles[0].yc - g.yc,
                          lm.circles[0].rho - g.rho);
      C = lm.circles[0].cov;
      bias += e[2];
    } else {
      const auto& g = s.truth.visible.corners.at(0);
      const Corner* d = nearest(
          lm.corners, [&](const Corner& x) { return std::hypot(x.x - g.x, x.y - g.y); }, 0.1);
      ASSERT_NE(d, nullptr);
      ASSERT_EQ(d->type, g.type);
      e = Eigen::Vector3d(d->x - g.x, d->y - g.y, wrapAngle(d->alpha - g.alpha));
      C = d->cov;
      bias += e[0];
    }
    nees += e.dot(C.ldlt().solve(e)) / c.dof;
    ++samples;
  }
  nees /= samples;
  RecordProperty("mean_nees_per_dof", std::to_string(nees));
  std::cout << c.name << ": mean NEES/dof over " << samples << " scans = " << nees << "\n";
  EXPECT_GE(nees, 0.8);
  EXPECT_LE(nees, 1.25);
  EXPECT_LT(std::fabs(bias / samples), 2e-3);
}

INSTANTIATE_TEST_SUITE_P(Landmarks, PipelineMonteCarlo,
                         ::testing::Values(NeesCase{"wall", sim::wallScene, 2},
                                           NeesCase{"circle", sim::circleScene, 3},
                                           NeesCase{"corner", sim::cornerScene, 3},
                                           NeesCase{"virtual", sim::virtualCornerScene, 3}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(LandmarkPipeline, SimulatedScenesMeetTheRobustnessTargets) {
  // sigma_r = 1 cm, fixed seed, the project's robustness targets on the landmarks observable within
  // tolerance.
  for (const sim::Scene& scene : {sim::laboratoryScene(), sim::corridorScene()}) {
    sim::SensorModel sensor;
    sim::Simulator simulator(scene, sensor, 1);
    LandmarkPipeline p;
    eval::Evaluation ev;
    for (const auto& pose : scene.trajectory) {
      const auto s = simulator.scan(pose);
      ev.add(s.truth, extract(s, p));
    }
    SCOPED_TRACE(scene.name + "\n" + ev.table());
    EXPECT_GE(ev.observableRobustness(eval::kLine), 0.98);
    EXPECT_GE(ev.observableRobustness(eval::kCircle), 0.90);
    EXPECT_GE(ev.observableRobustness(eval::kRealCorner), 0.95);
    EXPECT_GE(ev.observableRobustness(eval::kVirtualCorner), 0.98);
    EXPECT_GE(ev.observableRobustness(eval::kEdge), 0.98);
    for (int t = 0; t < eval::kTypes; ++t) {
      EXPECT_LE(ev.falsePositiveShare(t), 0.05) << eval::typeName(t);
      EXPECT_LE(ev.perScan(ev.stats(t).multiple), 0.02) << eval::typeName(t);
    }
  }
}

TEST(LandmarkPipeline, AWallAtGrazingIncidenceIsOneLineOverAllItsReadings) {
  // The long corridor's walls, seen from 5 to 30 m ahead at 31 to 5 deg: their far readings lie
  // metres apart, each across a breakpoint from the last. With lines.extend_grazing each wall
  // is one line holding at least 90 % of its readings out to the farthest, with a calibrated
  // covariance.
  const sim::Scene scene = sim::longCorridorScene();
  for (double sigma : {0.01, 0.02}) {
    sim::SensorModel sensor;
    sensor.sigma_range = sigma;
    sensor.max_range = scene.max_range;
    sim::Simulator simulator(scene, sensor, 3);
    LandmarkParams params;
    params.noise.sigma_range = sigma;
    params.lines.extend_grazing = true;
    LandmarkPipeline p(params);
    double nees = 0;
    int walls = 0;
    for (const auto& pose : scene.trajectory) {
      const auto sc = simulator.scan(pose);
      const Scan scan = toScan(sc);
      const Landmarks lm = extract(sc, p);
      std::vector<std::pair<double, double>> seen;  // (theta, d) of each wall in view
      for (const auto& t : sc.truth.visible.lines) {
        bool known = false;
        for (const auto& w : seen)
          known |=
              std::fabs(wrapAngle(w.first - t.theta)) < 1e-6 && std::fabs(w.second - t.d) < 1e-6;
        if (!known) seen.emplace_back(t.theta, t.d);
      }
      for (const auto& [th, d] : seen) {
        int on = 0;
        double far = 0;
        for (std::size_t k = 0; k < scan.readings(); ++k)
          if (std::fabs(scan.x[k] * std::cos(th) + scan.y[k] * std::sin(th) - d) < 5 * sigma) {
            ++on;
            far = std::max(far, scan.r[k]);
          }
        std::vector<const LineSegment*> lines;
        for (const auto& l : lm.lines)
          if (std::fabs(wrapAngle(l.theta - th)) < deg2rad(3.0) && std::fabs(l.d - d) < 0.1)
            lines.push_back(&l);
        SCOPED_TRACE("sigma " + std::to_string(sigma) + ", wall d " + std::to_string(d));
        ASSERT_EQ(lines.size(), 1u);
        const LineSegment& l = *lines[0];
        EXPECT_GE(l.n, 0.9 * on);
        EXPECT_GE(std::max(l.p0.norm(), l.p1.norm()), far - 0.5);
        EXPECT_GT(far, 25.0);
        const Eigen::Vector2d e(wrapAngle(l.theta - th), l.d - d);
        nees += e.dot(l.cov.inverse() * e) / 2;
        ++walls;
      }
    }
    ASSERT_GE(walls, 90);
    EXPECT_GT(nees / walls, 0.8) << sigma;
    EXPECT_LT(nees / walls, 1.25) << sigma;
  }
}

// A virtual corner is reported only where its lines fix it to within corners.virtual_max_sigma
// (the larger semi-axis of its position's 1-sigma ellipse); 0 reports it however poorly.
TEST(LandmarkPipeline, AVirtualCornerItsLinesFixPoorlyIsNotReported) {
  const auto s = simulate(sim::virtualCornerScene(), 0.0, 1);
  LandmarkParams params;
  params.noise.sigma_range = 0.02;
  params.corners.virtual_max_sigma = 0.0;
  LandmarkPipeline p(params);
  const Landmarks all = extract(s, p);
  ASSERT_EQ(all.corners.size(), 1u);
  ASSERT_EQ(all.corners[0].type, CornerType::virtual_corner);
  const double sigma = positionSigma(all.corners[0]);
  EXPECT_GT(sigma, 0.0);
  for (const double limit : {1.01 * sigma, 0.99 * sigma}) {
    params.corners.virtual_max_sigma = limit;
    LandmarkPipeline q(params);
    const Landmarks lm = extract(s, q);
    EXPECT_EQ(lm.corners.size(), limit > sigma ? 1u : 0u) << "limit " << limit;
    EXPECT_EQ(lm.lines.size(), all.lines.size());
  }
  // The ground truth applies the same limit to the corners it requires (by their covariance
  // under the sensor's noise), not to the ones it accepts.
  sim::SensorModel sensor;
  sensor.sigma_range = 0.02;
  for (const double limit : {2.0 * sigma, 0.5 * sigma}) {
    params.corners.virtual_max_sigma = limit;
    sim::Simulator simulator(sim::virtualCornerScene(), sensor, 1);
    simulator.setRules(sim::VisibilityRules::fromParams(params));
    const auto t = simulator.scan(sim::virtualCornerScene().trajectory.front());
    auto virtuals = [](const std::vector<Corner>& v) {
      return std::count_if(v.begin(), v.end(),
                           [](const Corner& c) { return c.type == CornerType::virtual_corner; });
    };
    EXPECT_EQ(virtuals(t.truth.visible.corners), limit > sigma ? 1 : 0) << "limit " << limit;
    EXPECT_EQ(virtuals(t.truth.acceptable.corners), 1) << "limit " << limit;
  }
}

TEST(LandmarkPipeline, TooFewReadingsIsAnError) {
  Scan s;
  ASSERT_TRUE(scanFromRanges({1.0, 1.0, 1.0, 1.0}, 0.0, 0.01, s).ok());
  LandmarkPipeline p;
  Landmarks lm;
  const Status st = p.run(s, lm);
  EXPECT_EQ(st.code, StatusCode::invalid_input);
  EXPECT_NE(st.message.find("too few valid readings"), std::string::npos);
}

TEST(LandmarkPipeline, InvalidParametersAreRejectedByName) {
  LandmarkPipeline p;
  LandmarkParams bad;
  bad.lines.min_points = 1;
  EXPECT_NE(p.setParams(bad).message.find("lines.min_points"), std::string::npos);
  bad = LandmarkParams();
  bad.corners.min_angle = deg2rad(160);
  EXPECT_NE(p.setParams(bad).message.find("corners.min_angle"), std::string::npos);
  bad = LandmarkParams();
  bad.circles.max_radius = 0.01;
  EXPECT_NE(p.setParams(bad).message.find("circles.max_radius"), std::string::npos);
  // A lambda below the scan's angular step is caught when the scan is processed.
  bad = LandmarkParams();
  bad.segmenter.breakpoints.lambda = deg2rad(0.5);
  ASSERT_TRUE(p.setParams(bad).ok());
  const auto s = simulate(sim::wallScene(), 0.0, 1);
  Landmarks lm;
  EXPECT_NE(p.run(toScan(s), lm).message.find("breakpoints.lambda"), std::string::npos);
}

template <typename PointT>
class ExtractorTypes : public ::testing::Test {};
using PointTypes = ::testing::Types<pcl::PointXYZ, pcl::PointXYZI, scanfeat::PointLaser>;
TYPED_TEST_SUITE(ExtractorTypes, PointTypes);

TYPED_TEST(ExtractorTypes, SameLandmarksFromEveryPointType) {
  const auto s = simulate(sim::cornerScene(), 0.005, 3);
  typename pcl::PointCloud<TypeParam>::Ptr cloud(new pcl::PointCloud<TypeParam>);
  for (std::size_t i = 0; i < s.ranges.size(); ++i) {
    TypeParam p;
    const double ph = s.angle_min + s.angle_increment * i, r = s.ranges[i];
    p.x = static_cast<float>(r * std::cos(ph));
    p.y = static_cast<float>(r * std::sin(ph));
    p.z = 0;
    if constexpr (std::is_same_v<TypeParam, PointLaser>) {
      p.range = static_cast<float>(r);
      p.bearing = static_cast<float>(ph);
    }
    cloud->push_back(p);
  }
  LandmarkExtractor<TypeParam> ex;
  ex.setInputCloud(cloud);
  Landmarks lm;
  ASSERT_TRUE(ex.extract(lm)) << ex.lastStatus().message;
  ASSERT_EQ(lm.corners.size(), 1u);
  EXPECT_NEAR(lm.corners[0].x, 3.0, 0.02);
  EXPECT_NEAR(lm.corners[0].y, 1.0, 0.02);
  // Restricting the beams with indices removes the corner.
  pcl::IndicesPtr idx(new pcl::Indices);
  for (int i = 0; i < 150; ++i) idx->push_back(i);
  ex.setIndices(idx);
  ASSERT_TRUE(ex.extract(lm));
  EXPECT_TRUE(lm.corners.empty());
}

TEST(LandmarkPipeline, OtherFittersCarryPropagatedCovariances) {
  // A line fitter without a closed-form covariance (LRM) and Gander's geometric circle fit:
  // the covariance propagated through the fitter is calibrated in a Monte Carlo run.
  for (int which = 0; which < 2; ++which) {
    const sim::Scene scene = which == 0 ? sim::wallScene() : sim::circleScene();
    sim::SensorModel sensor;
    sim::Simulator simulator(scene, sensor, 77);
    LandmarkParams params;
    params.lines.method = LineRules::Method::lrm;
    params.circles.method = CircleRules::Method::gander_geometric;
    LandmarkPipeline p(params);
    double nees = 0;
    const int trials = 300;
    for (int t = 0; t < trials; ++t) {
      const auto s = simulator.scan(scene.trajectory.front());
      const Landmarks lm = extract(s, p);
      if (which == 0) {
        ASSERT_EQ(lm.lines.size(), 1u);
        const auto& g = s.truth.visible.lines.at(0);
        const Eigen::Vector2d e(wrapAngle(lm.lines[0].theta - g.theta), lm.lines[0].d - g.d);
        nees += e.dot(lm.lines[0].cov.inverse() * e) / 2 / trials;
      } else {
        ASSERT_EQ(lm.circles.size(), 1u);
        const auto& g = s.truth.visible.circles.at(0);
        const Eigen::Vector3d e(lm.circles[0].xc - g.xc, lm.circles[0].yc - g.yc,
                                lm.circles[0].rho - g.rho);
        nees += e.dot(lm.circles[0].cov.inverse() * e) / 3 / trials;
      }
    }
    EXPECT_GE(nees, 0.8) << (which == 0 ? "lrm" : "gander-geometric");
    EXPECT_LE(nees, 1.25) << (which == 0 ? "lrm" : "gander-geometric");
  }
}

TEST(LandmarkPipeline, EveryClassifierFindsANoiseFreeCircle) {
  using C = CurvatureSegmentationParams::Classifier;
  for (C c : {C::fit, C::curvature, C::iav}) {
    LandmarkParams params;
    params.segmentation.classifier = c;
    LandmarkPipeline p(params);
    const auto s = simulate(sim::circleScene(), 0.0, 1);
    const Landmarks lm = extract(s, p);
    ASSERT_EQ(lm.circles.size(), 1u) << int(c);
    EXPECT_NEAR(lm.circles[0].rho, 0.3, 1e-6) << int(c);
    const auto w = simulate(sim::wallScene(), 0.0, 1);
    const Landmarks lw = extract(w, p);
    EXPECT_EQ(lw.lines.size(), 1u) << int(c);
    EXPECT_TRUE(lw.circles.empty()) << int(c);
  }
}

namespace {
// An elliptic column (semi-axes 0.5 and 0.25 m, axis at 20 deg) centred at (2.5, 0.2) m,
// ray-cast analytically for n beams from -90 deg, range noise sigma.
constexpr double kColXc = 2.5, kColYc = 0.2, kColA = 0.5, kColB = 0.25, kColPhiDeg = 20;
std::vector<double> ellipticColumn(int n, double step_deg, double sigma, unsigned seed) {
  const double xc = kColXc, yc = kColYc, a = kColA, b = kColB, ph = deg2rad(kColPhiDeg);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, sigma);
  std::vector<double> ranges(n, std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < n; ++i) {
    const double t = deg2rad(-90 + step_deg * i), ux = std::cos(t), uy = std::sin(t);
    // Ray o + s u in the ellipse's frame: ((s ux' - cx')/a)^2 + ((s uy' - cy')/b)^2 = 1.
    const double c = std::cos(ph), sn = std::sin(ph);
    const double dx = c * ux + sn * uy, dy = -sn * ux + c * uy, ox = -(c * xc + sn * yc),
                 oy = -(-sn * xc + c * yc);
    const double A = dx * dx / (a * a) + dy * dy / (b * b),
                 B = 2 * (ox * dx / (a * a) + oy * dy / (b * b));
    const double C = ox * ox / (a * a) + oy * oy / (b * b) - 1, disc = B * B - 4 * A * C;
    if (disc > 0) ranges[i] = (-B - std::sqrt(disc)) / (2 * A) + g(rng);
  }
  return ranges;
}
}  // namespace

TEST(LandmarkPipeline, EllipsesWhenTheyExplainACurveBetter) {
  // The column with 361 beams at 0.5 deg, sigma 2 mm.
  const double xc = kColXc, yc = kColYc, a = kColA, b = kColB, ph = deg2rad(kColPhiDeg);
  const std::vector<double> ranges = ellipticColumn(361, 0.5, 0.002, 4);
  Scan scan;
  ASSERT_TRUE(scanFromRanges(ranges, deg2rad(-90), deg2rad(0.5), scan).ok());
  LandmarkParams params;
  params.noise.sigma_range = 0.002;
  params.circles.max_radius = 2.0;
  params.circles.ellipses = true;
  using EM = CircleRules::EllipseMethod;
  // (Gander's geometric fit leaves a semi-axis uncertain by more than 4 % on the 25 readings the
  // pipeline keeps - the 26th, at the rim, is left out as an outlier - so it reports none here.)
  for (auto em : {EM::halir_flusser, EM::range}) {
    params.circles.ellipse_method = em;
    LandmarkPipeline p(params);
    Landmarks lm;
    ASSERT_TRUE(p.run(scan, lm).ok());
    ASSERT_EQ(lm.ellipses.size(), 1u) << static_cast<int>(em);
    EXPECT_TRUE(lm.circles.empty());
    const EllipseSegment& e = lm.ellipses[0];
    EXPECT_NEAR(e.xc, xc, 0.02);
    EXPECT_NEAR(e.yc, yc, 0.02);
    EXPECT_NEAR(e.a, a, 0.03);
    EXPECT_NEAR(e.b, b, 0.02);
    EXPECT_NEAR(e.phi, ph, deg2rad(3));
    EXPECT_GT(e.cov(0, 0), 0.0);
  }
  params.circles.ellipse_method = EM::halir_flusser;
  // A circle stays a circle (the BIC does not pay for two more parameters) in nearly every scan
  // (sigma_r = 1 cm, the pipeline told so).
  sim::SensorModel sensor;
  sim::Simulator simulator(sim::circleScene(), sensor, 9);
  params.noise.sigma_range = sensor.sigma_range;
  LandmarkPipeline pc(params);
  int circles = 0, ellipses = 0;
  for (int t = 0; t < 100; ++t) {
    const Landmarks l = extract(simulator.scan({}), pc);
    circles += static_cast<int>(l.circles.size());
    ellipses += static_cast<int>(l.ellipses.size());
  }
  EXPECT_GE(circles, 95);
  EXPECT_LE(ellipses, 5);
}

// A dense scan (the column seen by 2 730 of 40 000 beams over 180 deg, sigma 0.2 mm): the
// ellipse tests of runs beyond 2 048 readings use an even sample of them, and the result is
// the column still.
TEST(LandmarkPipeline, EllipseOnADenseScan) {
  const int n = 40000;
  const double step = 180.0 / (n - 1);
  const std::vector<double> ranges = ellipticColumn(n, step, 0.0002, 8);
  int hits = 0;
  for (double r : ranges) hits += std::isfinite(r) ? 1 : 0;
  EXPECT_GT(hits, 2048);
  Scan scan;
  ASSERT_TRUE(scanFromRanges(ranges, deg2rad(-90), deg2rad(step), scan).ok());
  LandmarkParams params;
  params.noise.sigma_range = 0.0002;
  params.circles.ellipses = true;
  LandmarkPipeline p(params);
  Landmarks lm;
  ASSERT_TRUE(p.run(scan, lm).ok());
  ASSERT_EQ(lm.ellipses.size(), 1u);
  const EllipseSegment& e = lm.ellipses[0];
  EXPECT_NEAR(e.xc, kColXc, 0.01);
  EXPECT_NEAR(e.yc, kColYc, 0.01);
  EXPECT_NEAR(e.a, kColA, 0.01);
  EXPECT_NEAR(e.b, kColB, 0.01);
  EXPECT_NEAR(e.phi, deg2rad(kColPhiDeg), deg2rad(1));
  EXPECT_GT(e.last - e.first + 1, 2048);
}

namespace {

// A 270-degree, 1081-beam scan (0.25 degree steps) of one object 20 m ahead with nothing behind
// it (no returns): a post of 0.25 m radius, or a flat panel as wide, facing the sensor.
std::vector<double> farObjectScan(bool post, double sigma, std::mt19937_64& rng) {
  const double step = deg2rad(0.25), start = -deg2rad(135.0), dist = 20.0, radius = 0.25;
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> r(1081, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double a = start + step * static_cast<double>(i), c = std::cos(a), s = std::sin(a);
    double hit = -1;
    if (post) {
      // Ray (c, s) t against the circle centred at (dist, 0).
      const double b = dist * c, disc = b * b - (dist * dist - radius * radius);
      if (disc >= 0) hit = b - std::sqrt(disc);
    } else if (c > 0) {
      const double t = (dist - radius) / c, y = t * s;
      if (std::fabs(y) <= radius) hit = t;
    }
    if (hit > 0) r[i] = hit + noise(rng);
  }
  return r;
}

}  // namespace

TEST(LandmarkPipeline, AFarPostSeenByAFewReadingsIsACircleAndAFlatPanelIsNot) {
  // At 20 m a 0.25 m post gives 5-6 readings whose arc is 5-8 cm deep: at 2 cm range noise they
  // often pass the line test, and circles.small_objects tells the post from a panel. The
  // circles' covariance is overconfident from so few readings (NEES/dof about 2.6).
  const double sigma = 0.02;
  for (bool on : {true, false}) {
    LandmarkParams params;
    params.noise.sigma_range = sigma;
    params.circles.small_objects = on;
    ScanExtractor ex;
    ASSERT_TRUE(ex.setParams(params).ok());
    std::mt19937_64 rng(5);
    int posts = 0, panels = 0;
    const int n = 300;
    double nees = 0;
    for (int k = 0; k < n; ++k) {
      Landmarks lm;
      for (bool post : {true, false}) {
        const std::vector<double> r = farObjectScan(post, sigma, rng);
        ASSERT_TRUE(
            ex.extract(r.data(), r.size(), -deg2rad(135.0), deg2rad(0.25), 0.0, std::nullopt, lm)
                .ok());
        for (const auto& c : lm.circles) {
          if (!post) {
            ++panels;
            continue;
          }
          ++posts;
          const Eigen::Vector3d e(c.xc - 20.0, c.yc, c.rho - 0.25);
          nees += e.dot(c.cov.ldlt().solve(e)) / 3.0;
        }
      }
    }
    SCOPED_TRACE(on ? "small_objects on" : "small_objects off");
    if (on) {
      EXPECT_GT(posts, 0.7 * n);
      EXPECT_LT(nees / posts, 3.0);
    } else {
      EXPECT_LT(posts, 0.35 * n);
    }
    EXPECT_LT(panels, 0.02 * n);
  }
}

namespace {

// 361 beams over 180 deg from -90 deg, range noise sigma: a bin of radius `rho` centred at
// (cx, cy), where the scan's first beams see it (cut by the field of view), before a wall along
// y = -3.5 m; no return elsewhere. Or, with `bin` false, a box's edge there instead: two faces
// that meet at 160 deg at (0.06, -2.75), the vertex towards the sensor, the box ending 0.1 m
// past it.
std::vector<double> viewEdgeScan(bool bin, double cx, double cy, double rho, double sigma,
                                 std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> r(361, std::numeric_limits<double>::quiet_NaN());
  const double vx = 0.06, vy = -2.75, tilt = deg2rad(10.0);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double a = deg2rad(-90.0 + 0.5 * static_cast<double>(i)), c = std::cos(a),
                 s = std::sin(a);
    double hit = s < -0.05 ? -3.5 / s : -1;
    if (bin) {
      const double b = cx * c + cy * s, disc = b * b - (cx * cx + cy * cy - rho * rho);
      if (disc >= 0 && b - std::sqrt(disc) > 0) hit = b - std::sqrt(disc);
    } else {
      // The face on the beam's side of the vertex, its normal turned away from the vertex.
      const double side = c * vy - s * vx > 0 ? 1.0 : -1.0;
      const double nx = -std::sin(side * tilt), ny = std::cos(side * tilt);
      const double t = (nx * vx + ny * vy) / (nx * c + ny * s);
      if (t > 0 && t * c <= vx + 0.1) hit = t;
    }
    if (hit > 0 && hit < 8) r[i] = hit + noise(rng);
  }
  return r;
}

}  // namespace

TEST(LandmarkPipeline, ABinCutByTheFieldOfViewIsACircleAndACornerThereIsNot) {
  // The laboratory's bin 0.6 m away at the view's edge (0.2 m radius, some 55 readings at 2 cm):
  // nothing is known of what lies beyond the first beam, but the readings beside its other
  // rim are farther and the circle explains them far better than a line, which passes the line
  // test only by the model-error floor and is too short to report. A box's edge seen there by
  // 5-8 readings at 1 cm, which a circle may explain better than a line as well, is too few
  // readings to tell a corner cut by the view from a round object: no circle. Where the bin's
  // readings fail the line test, circles.fitted_selection finds more of them: its algebraic
  // circle, biased small, often loses to two lines where the fitted one wins.
  struct Case {
    bool small, fitted;
    int min_bins, max_bins;  // of 200
  };
  // Measured: 87, 4, 151 and 32 of 200.
  for (const Case& k : {Case{true, false, 70, 200}, Case{false, false, 0, 9},
                        Case{true, true, 130, 200}, Case{false, true, 20, 50}}) {
    LandmarkParams params = twoCentimetres();
    params.circles.small_objects = k.small;
    params.circles.fitted_selection = k.fitted;
    ScanExtractor ex;
    ASSERT_TRUE(ex.setParams(params).ok());
    std::mt19937_64 rng(11);
    int bins = 0;
    const int n = 200;
    for (int i = 0; i < n; ++i) {
      const std::vector<double> r = viewEdgeScan(true, 0.1, -0.6, 0.2, 0.02, rng);
      Landmarks lm;
      ASSERT_TRUE(
          ex.extract(r.data(), r.size(), -kPi / 2, deg2rad(0.5), 0.0, std::nullopt, lm).ok());
      for (const auto& c : lm.circles)
        bins += std::hypot(c.xc - 0.1, c.yc + 0.6) < 0.1 && std::fabs(c.rho - 0.2) < 0.06;
    }
    SCOPED_TRACE(std::string("small_objects ") + (k.small ? "on" : "off") + ", fitted_selection " +
                 (k.fitted ? "on" : "off"));
    EXPECT_GE(bins, k.min_bins);
    EXPECT_LE(bins, k.max_bins);
  }
  LandmarkParams params;
  ScanExtractor ex;
  ASSERT_TRUE(ex.setParams(params).ok());
  std::mt19937_64 rng(12);
  int circles = 0, glimpses = 0;
  for (int k = 0; k < 400; ++k) {
    const std::vector<double> r = viewEdgeScan(false, 0, 0, 0, 0.01, rng);
    int first = 0;
    while (first < 361 && !(r[first] < 3.2)) ++first;
    int last = first;
    while (last + 1 < 361 && r[last + 1] < 3.2) ++last;
    glimpses += first == 0 && last - first + 1 >= 5 && last - first + 1 <= 8;
    Landmarks lm;
    ASSERT_TRUE(ex.extract(r.data(), r.size(), -kPi / 2, deg2rad(0.5), 0.0, std::nullopt, lm).ok());
    circles += static_cast<int>(lm.circles.size());
  }
  EXPECT_EQ(glimpses, 400);  // the corner is seen by 5-8 readings from the first beam
  EXPECT_LE(circles, 4);     // 0; 18 if any number of readings were enough there
}

TEST(LandmarkPipeline, ACircleIsSeenOnItsNearHalfOnly) {
  // A 0.4 m post and a niche as round (the far half of the same circle, open towards the
  // sensor), centred 3 m ahead, 1 cm noise. The post's readings face the sensor from the centre
  // and it is a circle; the niche's face away (cosine -1 at its middle), and it is one only
  // when circles.min_facing_cosine is -1 (no test).
  const double step = deg2rad(0.5), start = -deg2rad(90.0), dist = 3.0, radius = 0.4;
  auto scan = [&](bool post, std::mt19937_64& rng) {
    std::normal_distribution<double> noise(0.0, 0.01);
    std::vector<double> r(361, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double a = start + step * static_cast<double>(i), c = std::cos(a);
      const double b = dist * c, disc = b * b - (dist * dist - radius * radius);
      if (disc >= 0) r[i] = (post ? b - std::sqrt(disc) : b + std::sqrt(disc)) + noise(rng);
    }
    return r;
  };
  for (double min_cos : {-0.5, -1.0}) {
    LandmarkParams params;
    params.circles.min_facing_cosine = min_cos;
    ScanExtractor ex;
    ASSERT_TRUE(ex.setParams(params).ok());
    std::mt19937_64 rng(3);
    int posts = 0, niches = 0;
    for (int k = 0; k < 50; ++k)
      for (bool post : {true, false}) {
        const std::vector<double> r = scan(post, rng);
        Landmarks lm;
        ASSERT_TRUE(ex.extract(r.data(), r.size(), start, step, 0.0, std::nullopt, lm).ok());
        for (const auto& c : lm.circles) {
          if (std::hypot(c.xc - dist, c.yc) > 0.05 || std::fabs(c.rho - radius) > 0.05) continue;
          (post ? posts : niches) += 1;
        }
      }
    SCOPED_TRACE(min_cos);
    EXPECT_EQ(posts, 50);
    if (min_cos > -1.0)
      EXPECT_EQ(niches, 0);
    else
      EXPECT_GT(niches, 40);
  }
  LandmarkParams bad;
  bad.circles.min_facing_cosine = 1.5;
  EXPECT_FALSE(bad.validate().ok());
}

TEST(LandmarkPipeline, ACirclesCovarianceIsHonestFromEnoughReadings) {
  // A 0.25 m post from 2 to 20 m (50 down to 5 readings at 0.25 degree steps), 400 scans at
  // each range: the circles' NEES/dof, from 7 readings on and below. At 1 cm it is honest from 5
  // readings on (1.02; 1.04 at first order). At 2 cm: 1.12 from 7 readings on (1.18 at first
  // order); the 5-reading circles' first-order covariance is too small (1.71) and averaged over
  // their uncertainty much less so (1.18 in this draw; their mean is carried by a few fits, 1.6
  // in another).
  for (double sigma : {0.01, 0.02}) {
    SCOPED_TRACE("sigma " + std::to_string(sigma));
    double few[2] = {0, 0}, enough[2] = {0, 0};
    int n_few[2] = {0, 0}, n_enough[2] = {0, 0};
    for (int second : {0, 1}) {
      LandmarkParams params;
      params.noise.sigma_range = sigma;
      params.circles.second_order_covariance = second == 1;
      ScanExtractor ex;
      ASSERT_TRUE(ex.setParams(params).ok());
      std::mt19937_64 rng(9);
      for (double dist : {2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 14.0, 17.0, 20.0}) {
        for (int k = 0; k < 400; ++k) {
          const double step = deg2rad(0.25), start = -deg2rad(135.0), radius = 0.25;
          std::normal_distribution<double> noise(0.0, sigma);
          std::vector<double> r(1081, std::numeric_limits<double>::quiet_NaN());
          for (std::size_t i = 0; i < r.size(); ++i) {
            const double c = std::cos(start + step * static_cast<double>(i));
            const double b = dist * c, disc = b * b - (dist * dist - radius * radius);
            if (disc >= 0 && b > 0) r[i] = b - std::sqrt(disc) + noise(rng);
          }
          Landmarks lm;
          ASSERT_TRUE(ex.extract(r.data(), r.size(), start, step, 0.0, std::nullopt, lm).ok());
          for (const auto& c : lm.circles) {
            const Eigen::Vector3d e(c.xc - dist, c.yc, c.rho - radius);
            const double nees = e.dot(c.cov.ldlt().solve(e)) / 3.0;
            if (c.n >= 7)
              enough[second] += nees, ++n_enough[second];
            else
              few[second] += nees, ++n_few[second];
          }
        }
      }
      ASSERT_GT(n_enough[second], 3000);
      enough[second] /= n_enough[second];
      if (n_few[second] > 0) few[second] /= n_few[second];
    }
    EXPECT_GT(enough[1], 0.8);
    EXPECT_LT(enough[1], 1.25);
    EXPECT_LE(enough[1], enough[0]);
    if (sigma > 0.015) {
      ASSERT_GT(n_few[1], 200);
      EXPECT_GT(few[0], 1.3);  // first order: overconfident
      EXPECT_LT(few[1], 0.8 * few[0]);
      EXPECT_GT(few[1], 0.8);
    }
  }
}

namespace {

// Mean NEES/dof of the circles of 9 readings or more that a 0.25 m post 3 to 6 m away gives
// (19 down to 10 readings), with a wall `gap` behind it, 0.5 degree steps at 2 cm, 300 scans at
// each range; each rim reading (the post's outermost on either side) is a mixed pixel with
// probability `mixed`, a range uniformly between the post and the wall.
double postCircleNees(double prior, double mixed, double gap) {
  LandmarkParams params;
  params.noise.sigma_range = 0.02;
  params.noise.mixed_pixel_probability = prior;
  ScanExtractor ex;
  EXPECT_TRUE(ex.setParams(params).ok());
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  double sum = 0;
  int count = 0;
  const double step = deg2rad(0.5), start = -deg2rad(90.0), radius = 0.25;
  for (double dist : {3.0, 4.0, 5.0, 6.0}) {
    const double wall = dist + gap;
    for (int k = 0; k < 300; ++k) {
      std::vector<double> r(361), bg(361);
      std::vector<bool> post(361, false);
      for (std::size_t i = 0; i < r.size(); ++i) {
        const double c = std::cos(start + step * static_cast<double>(i));
        const double b = dist * c, disc = b * b - (dist * dist - radius * radius);
        post[i] = disc >= 0 && b > 0;
        bg[i] = wall / c;
        r[i] = post[i] ? b - std::sqrt(disc) : bg[i];
      }
      for (std::size_t i = 1; i + 1 < r.size(); ++i) {
        const bool rim = post[i] && (!post[i - 1] || !post[i + 1]);
        if (rim && uni(rng) < mixed) r[i] += uni(rng) * (bg[i] - r[i]);
      }
      for (std::size_t i = 0; i < r.size(); ++i) {
        r[i] += noise(rng);
        if (!(std::fabs(start + step * static_cast<double>(i)) < deg2rad(80.0)))
          r[i] = std::numeric_limits<double>::quiet_NaN();
      }
      Landmarks lm;
      EXPECT_TRUE(ex.extract(r.data(), r.size(), start, step, 0.0, std::nullopt, lm).ok());
      for (const auto& c : lm.circles) {
        const Eigen::Vector3d e(c.xc - dist, c.yc, c.rho - radius);
        if (e.head<2>().norm() > 0.5 || c.n < 9) continue;
        sum += e.dot(c.cov.ldlt().solve(e)) / 3.0;
        ++count;
      }
    }
  }
  EXPECT_GT(count, 1000);
  return sum / count;
}

// With a wall `gap` behind the post: the circles' NEES/dof honest without mixed pixels and with
// them weighed, and above `taken_min` with every reading taken as true.
void expectRimWeighingHonest(double gap, double taken_min) {
  const double clean = postCircleNees(0.3, 0.0, gap), weighed = postCircleNees(0.3, 0.3, gap),
               taken = postCircleNees(0.0, 0.3, gap);
  SCOPED_TRACE("NEES/dof: no mixed pixels " + std::to_string(clean) + ", weighed " +
               std::to_string(weighed) + ", taken as true " + std::to_string(taken));
  EXPECT_GT(clean, 0.8);
  EXPECT_LT(clean, 1.25);
  EXPECT_GT(weighed, 0.8);
  EXPECT_LT(weighed, 1.25);
  EXPECT_GT(taken, taken_min);
}

}  // namespace

TEST(LandmarkPipeline, ACirclesRimMixedPixelWidensItsCovariance) {
  // The post 1.5 m before the wall, each rim reading mixed with probability 0.3. Weighing the rim
  // readings by that prior (NoiseModel::mixed_pixel_probability) keeps the circles' NEES/dof where
  // it is without mixed pixels; taking every reading as true leaves it overconfident. Circles of 9
  // readings or more, clear of the few-reading circles whose covariance is least accurate at 2 cm
  // (ACirclesCovarianceIsHonestFromEnoughReadings).
  expectRimWeighingHonest(1.5, 1.4);
}

TEST(LandmarkPipeline, ACirclesRimMixedPixelBesideACloseWallWidensItsCovariance) {
  // The post 0.4 m before the wall: the step from its rim to the wall is not always a
  // breakpoint at 2 cm, so the rim's farther neighbour may be in the post's cluster; its rim
  // readings are weighed all the same (weighing only a cluster's ends gave 1.24 here; with the
  // wall 0.15-0.3 m behind, the post's readings join the wall's and fewer than 1000 circles of
  // 9 readings are found).
  expectRimWeighingHonest(0.4, 1.25);
}

TEST(LandmarkPipeline, AWallThatGoesOnAcrossNoReturnsHasNoEdgeThere) {
  // A straight wall 4 m ahead, 0.5 degree steps at 2 cm, with 12 beams in its middle that return
  // nothing (a window, or a surface too dark for the sensor): the wall goes on across them, so
  // neither end of the gap is an edge (as the simulator's ground truth has it). With the other
  // side's distance to the line tested against 5 cm alone, 6 of the 400 ends were edges (the
  // line's own uncertainty 12 beams on); within 3 sigma of the line's prediction, 1.
  ScanExtractor ex;
  ASSERT_TRUE(ex.setParams(twoCentimetres()).ok());
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.02);
  const double step = deg2rad(0.5), start = deg2rad(60.0);
  int edges = 0, scans = 0;
  for (int k = 0; k < 200; ++k) {
    std::vector<double> r(121);
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double a = start + step * static_cast<double>(i);
      r[i] = (i >= 54 && i < 66) ? std::numeric_limits<double>::quiet_NaN()
                                 : 4.0 / std::sin(a) + noise(rng);
    }
    Landmarks lm;
    ASSERT_TRUE(ex.extract(r.data(), r.size(), start, step, 0.0, std::nullopt, lm).ok());
    for (const Edge& e : lm.edges) edges += e.index >= 50 && e.index <= 70;
    ++scans;
  }
  EXPECT_EQ(scans, 200);
  EXPECT_LE(edges, 2);
}

TEST(LandmarkPipeline, AWallThatGoesOnAcrossNoReturnsBetweenMixedPixelsHasNoEdgeThere) {
  // The wall above, with the beam on each side of the 12 no-returns a mixed pixel (between the
  // wall and 0.3-2.5 m behind it): the test whether the wall goes on looks past such readings
  // that no piece holds. Measured: 1 edge at the gap's 400 ends (400 when only the reading next
  // to the line was tested). Where the wall does not go on (beyond the gap a parallel wall 1 m
  // farther), the nearer wall's end is an edge in 198 scans of 200 (198 before) and the farther
  // wall's first reading in 181 (194 before: a mixed pixel that falls on the farther wall).
  auto gapEdges = [](bool goes_on, int& near_end, int& far_end) {
    ScanExtractor ex;
    ASSERT_TRUE(ex.setParams(twoCentimetres()).ok());
    std::mt19937_64 rng(goes_on ? 12 : 13);
    std::normal_distribution<double> noise(0.0, 0.02);
    std::uniform_real_distribution<double> behind(0.3, 2.5);
    const double step = deg2rad(0.5), start = deg2rad(60.0);
    near_end = far_end = 0;
    for (int k = 0; k < 200; ++k) {
      std::vector<double> r(121);
      for (std::size_t i = 0; i < r.size(); ++i) {
        const double a = start + step * static_cast<double>(i);
        const double wall = (!goes_on && i >= 66 ? 5.0 : 4.0) / std::sin(a);
        r[i] = (i >= 54 && i < 66) ? std::numeric_limits<double>::quiet_NaN() : wall + noise(rng);
        if (i == 53 || i == 66) r[i] = wall + behind(rng);
      }
      Landmarks lm;
      ASSERT_TRUE(ex.extract(r.data(), r.size(), start, step, 0.0, std::nullopt, lm).ok());
      for (const Edge& e : lm.edges) {
        near_end += e.index >= 50 && e.index <= 53;
        far_end += e.index >= 66 && e.index <= 70;
      }
    }
  };
  int near_end, far_end;
  gapEdges(true, near_end, far_end);
  EXPECT_LE(near_end + far_end, 8);
  gapEdges(false, near_end, far_end);
  EXPECT_GE(near_end, 190);
  EXPECT_GE(far_end, 170);
}

TEST(LandmarkPipeline, AMixedPixelAtADepthJumpLeavesTheEdgeAtTheWallsLastReading) {
  // A wall 4 m ahead ends at 2 deg; 0.5 or 1.5 m behind it another; 0.5 deg steps at 2 cm, 300
  // scans each. The beam past the wall's last reading returns a mixed pixel, uniformly between
  // the two. Where it lies within the breakpoint test of the wall, it and the wall share a
  // cluster (a breakpoint follows it, or for the small jump none does when it splits the jump
  // into two steps each too small), and the wall's line does not reach a breakpoint. The edge
  // is the wall's last reading all the same. Measured: an edge there in 248 and 278 scans of 300
  // (126 and 251 with noise.mixed_pixel_probability 0, as before the rule); one at the mixed
  // pixel, where it lies within the noise of the wall, in 33 and 17 (46 and 21 with
  // edges.skip_mixed_end false, where the line holds a mixed pixel 2.6-4 sigma beyond the wall).
  // Without the mixed pixel: 300 and 300.
  auto wallEnd = [](double behind, bool mixed, double prior, int& at_end, int& at_mixed,
                    bool skip = true) {
    LandmarkParams p = twoCentimetres();
    p.noise.mixed_pixel_probability = prior;
    p.edges.skip_mixed_end = skip;
    ScanExtractor ex;
    ASSERT_TRUE(ex.setParams(p).ok());
    std::mt19937_64 rng(mixed ? 31 : 32);
    std::normal_distribution<double> noise(0.0, 0.02);
    std::uniform_real_distribution<double> fraction(0.0, 1.0);
    const double step = deg2rad(0.5), start = -deg2rad(10.0);
    at_end = at_mixed = 0;
    for (int k = 0; k < 300; ++k) {
      std::vector<double> r(41);
      for (std::size_t i = 0; i < r.size(); ++i) {
        const double c = std::cos(start + step * static_cast<double>(i));
        const double near = 4.0 / c, far = (4.0 + behind) / c;
        r[i] = (i <= 24            ? near
                : i == 25 && mixed ? near + fraction(rng) * (far - near)
                                   : far) +
               noise(rng);
      }
      Landmarks lm;
      ASSERT_TRUE(ex.extract(r.data(), r.size(), start, step, 0.0, std::nullopt, lm).ok());
      bool end = false, at = false;
      for (const Edge& e : lm.edges) {
        end = end || e.index == 24;
        at = at || e.index == 25;
      }
      at_end += end;
      at_mixed += at;
    }
  };
  const int want[2] = {240, 272}, without[2] = {140, 260}, mixed_pixel[2] = {40, 20};
  for (int j = 0; j < 2; ++j) {
    const double behind = j == 0 ? 0.5 : 1.5;
    int at_end, at_mixed;
    wallEnd(behind, true, 0.3, at_end, at_mixed);
    EXPECT_GE(at_end, want[j]) << behind;
    EXPECT_LE(at_mixed, mixed_pixel[j]) << behind;
    int at_end_kept, at_mixed_kept;
    wallEnd(behind, true, 0.3, at_end_kept, at_mixed_kept, false);
    EXPECT_GE(at_mixed_kept, at_mixed + 4) << behind;
    wallEnd(behind, true, 0.0, at_end, at_mixed);
    EXPECT_LE(at_end, without[j]) << behind;
    wallEnd(behind, false, 0.3, at_end, at_mixed);
    EXPECT_EQ(at_end, 300) << behind;
    EXPECT_EQ(at_mixed, 0) << behind;
  }
}

TEST(LandmarkPipeline, AWallsEndReadingThatIsLikelierMixedMovesTheEdgeToTheReadingBefore) {
  // The wall above without noise, its last reading (beam 25) some sigma beyond the wall, then
  // the far wall 1.5 m behind or no returns. The line's end test keeps a reading under 4 sigma
  // off; beside the jump, one 3.5 sigma beyond is likelier a mixed pixel (prior 0.3) and the
  // edge is beam 24; one 1 sigma beyond is the wall's, and so is any reading before no-returns,
  // where there is no second surface to mix with.
  auto edgeAt = [](double sigmas, bool far_wall, bool skip) {
    LandmarkParams p = twoCentimetres();
    p.edges.skip_mixed_end = skip;
    ScanExtractor ex;
    EXPECT_TRUE(ex.setParams(p).ok());
    const double step = deg2rad(0.5), start = -deg2rad(10.0);
    std::vector<double> r(41);
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double c = std::cos(start + step * static_cast<double>(i));
      r[i] = i <= 24    ? 4.0 / c
             : i == 25  ? 4.0 / c + sigmas * 0.02
             : far_wall ? 5.5 / c
                        : std::numeric_limits<double>::quiet_NaN();
    }
    Landmarks lm;
    EXPECT_TRUE(ex.extract(r.data(), r.size(), start, step, 0.0, std::nullopt, lm).ok());
    int at = -1;
    for (const Edge& e : lm.edges)
      if (e.index >= 20 && e.index <= 30) at = e.index;
    EXPECT_EQ(lm.lines.size(), far_wall ? 2u : 1u);
    return at;
  };
  EXPECT_EQ(edgeAt(3.5, true, true), 24);
  EXPECT_EQ(edgeAt(3.5, true, false), 25);
  EXPECT_EQ(edgeAt(1.0, true, true), 25);
  EXPECT_EQ(edgeAt(3.5, false, true), 25);
}

namespace {

// Noise-free ranges of `n` beams from bearing `start` in steps of `step`: a wall at x = `wall` up
// to the corner on the beam of bearing `corner_bearing`, then a face that leaves the corner at
// `away_deg` to that beam, turning away from the sensor.
std::vector<double> wallThenFace(double wall, double corner_bearing, double away_deg, double start,
                                 double step, std::size_t n) {
  const Eigen::Vector2d corner(wall, wall * std::tan(corner_bearing));
  const double away = corner_bearing + deg2rad(away_deg);
  const Eigen::Vector2d u(std::cos(away), std::sin(away));
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = start + step * static_cast<double>(i);
    const Eigen::Vector2d b(std::cos(a), std::sin(a));
    // Past the corner, b t = corner + u s, solved by the 2-D cross product.
    r[i] = a <= corner_bearing
               ? wall / b.x()
               : (corner.x() * u.y() - corner.y() * u.x()) / (b.x() * u.y() - b.y() * u.x());
  }
  return r;
}

}  // namespace

TEST(LandmarkPipeline, AWallThatTurnsAwayFromTheBeamsAtAConvexCornerHasNoEdgeThere) {
  // A wall 4 m ahead up to 2 deg, where a second wall turns away from the sensor at 12-20 deg
  // to the beams (seen at grazing incidence, its readings too far apart for a line): its ranges
  // go on growing by like steps, no depth jump that a mixed pixel split. Also with the third
  // beam past the corner a no-return. 0.5 deg steps at 2 cm, 300 scans each. Measured: an edge
  // at the corner at 12, 16 and 20 deg in 0, 0 and 0 scans, and with the no-return in 0, 0 and 0
  // (3, 0, 1 and 44, 7, 0 when the range past the face's second reading had only to stay within
  // half the jump, and the no-return ended the test); 0 throughout with
  // noise.mixed_pixel_probability 0, as before the rule that looks past a mixed pixel.
  auto cornerEdges = [](double prior, double to_beams_deg, bool no_return) {
    LandmarkParams p = twoCentimetres();
    p.noise.mixed_pixel_probability = prior;
    ScanExtractor ex;
    EXPECT_TRUE(ex.setParams(p).ok());
    std::mt19937_64 rng(33);
    std::normal_distribution<double> noise(0.0, 0.02);
    const double step = deg2rad(0.5), start = -deg2rad(10.0);
    // The corner on beam 24, at 2 deg.
    const std::vector<double> clean =
        wallThenFace(4.0, start + 24 * step, to_beams_deg, start, step, 31);
    int at_corner = 0;
    for (int k = 0; k < 300; ++k) {
      std::vector<double> r = clean;
      for (double& x : r) x += noise(rng);
      if (no_return) r[27] = std::numeric_limits<double>::quiet_NaN();
      Landmarks lm;
      EXPECT_TRUE(ex.extract(r.data(), r.size(), start, step, 0.0, std::nullopt, lm).ok());
      for (const Edge& e : lm.edges) at_corner += e.index >= 23 && e.index <= 26;
    }
    return at_corner;
  };
  for (double deg : {12.0, 16.0, 20.0}) {
    EXPECT_LE(cornerEdges(0.3, deg, false), 2) << deg;
    EXPECT_LE(cornerEdges(0.3, deg, true), 2) << deg;
    EXPECT_LE(cornerEdges(0.0, deg, false) + cornerEdges(0.0, deg, true), 2) << deg;
  }
}

TEST(LandmarkPipeline, AFaceThatTurnsAwayAtGrazingIncidenceFromAWallsEndReadingIsNoEdge) {
  // A wall 2 m ahead up to a convex corner, where a face turns away at 3 deg to the corner's
  // beam: its readings lie 0.2-0.6 m apart, each across a breakpoint, too sparse for a line.
  // With the corner 0.1 beam before beam 25, beam 25 hits the face 3 cm from the corner, within
  // the noise of the wall: the line takes it, but there is no edge, only a corner. With the
  // corner 0.3 beam past beam 25, beam 25 is the wall's last reading and the face's first lies
  // across a breakpoint: an edge. 0.5 deg steps at 2 cm, 300 scans each; counted are edges at
  // beams 24-25. Measured: 5 and 298 with edges.skip_grazing_faces, 291 and 298 without.
  auto edgesAtCorner = [](double corner_beam, bool skip) {
    LandmarkParams p = twoCentimetres();
    p.edges.skip_grazing_faces = skip;
    ScanExtractor ex;
    EXPECT_TRUE(ex.setParams(p).ok());
    std::mt19937_64 rng(41);
    std::normal_distribution<double> noise(0.0, 0.02);
    const double step = deg2rad(0.5), start = -deg2rad(10.0);
    const std::vector<double> clean =
        wallThenFace(2.0, start + step * corner_beam, 3.0, start, step, 32);
    int edges = 0;
    for (int k = 0; k < 300; ++k) {
      std::vector<double> r = clean;
      for (double& x : r) x += noise(rng);
      Landmarks lm;
      EXPECT_TRUE(ex.extract(r.data(), r.size(), start, step, 0.0, std::nullopt, lm).ok());
      for (const Edge& e : lm.edges) edges += e.index >= 24 && e.index <= 25;
    }
    return edges;
  };
  EXPECT_LE(edgesAtCorner(24.9, true), 10);
  EXPECT_GE(edgesAtCorner(24.9, false), 280);
  EXPECT_GE(edgesAtCorner(25.3, true), 290);
  EXPECT_GE(edgesAtCorner(25.3, false), 290);
}

TEST(LandmarkPipeline, ASmallObjectThatLeansToACircleHasNoEdges) {
  // A 0.2 m post, or a flat board 0.4 m wide facing the sensor, 6 m ahead with a wall 2 m
  // behind, 0.5 degree steps at 2 cm: 7-8 readings, 400 scans each. The post's shallow arc often
  // passes the line test; where a circle explains the readings better than a line by more than
  // Akaike's 2 but not by the 1 % test, the line stays but its ends, most often a round object's
  // rims, are not edges. Measured: the post gives 328 circles and 55 lines, whose ends gave 106
  // edges and now 14; the board keeps its 397 lines and 737 of its 793 edges.
  auto outcomes = [](bool post, int& lines, int& edges, int& circles) {
    ScanExtractor ex;
    ASSERT_TRUE(ex.setParams(twoCentimetres()).ok());
    std::mt19937_64 rng(post ? 21 : 22);
    std::normal_distribution<double> noise(0.0, 0.02);
    const double step = deg2rad(0.5), start = -deg2rad(5.0), dist = 6.0, radius = 0.2;
    lines = edges = circles = 0;
    for (int k = 0; k < 400; ++k) {
      std::vector<double> r(21);
      for (std::size_t i = 0; i < r.size(); ++i) {
        const double a = start + step * static_cast<double>(i);
        const double c = std::cos(a), b = dist * c, disc = b * b - (dist * dist - radius * radius);
        double range = (dist + 2.0) / c;  // the wall
        if (post && disc >= 0) range = b - std::sqrt(disc);
        if (!post && std::fabs((dist - radius) * std::tan(a)) <= 0.2) range = (dist - radius) / c;
        r[i] = range + noise(rng);
      }
      Landmarks lm;
      ASSERT_TRUE(ex.extract(r.data(), r.size(), start, step, 0.0, std::nullopt, lm).ok());
      for (const LineSegment& l : lm.lines) lines += std::fabs(l.d - (dist - radius)) < 0.15;
      for (const Edge& e : lm.edges) edges += std::hypot(e.x - (dist - radius), e.y) < 0.5;
      circles += static_cast<int>(lm.circles.size());
    }
  };
  int post_lines, post_edges, post_circles, board_lines, board_edges, board_circles;
  outcomes(true, post_lines, post_edges, post_circles);
  outcomes(false, board_lines, board_edges, board_circles);
  EXPECT_GE(post_circles, 300);
  EXPECT_LE(post_edges, 30);
  EXPECT_GE(board_lines, 390);
  EXPECT_GE(board_edges, 700);
  EXPECT_LE(board_circles, 5);
}

namespace {

// A 270-degree, 1081-beam scan (0.25 degree steps) with nothing else in view (no returns) of
// either a box 23.6 m ahead, 0.45 m across its front and 4.5 m deep (its front faces the sensor,
// the side nearer the scan's axis is seen at about 5 degrees' incidence, its readings a metre
// apart), or a 0.25 m post where the box's front is.
std::vector<double> boxOrPostScan(bool box, double sigma, std::mt19937_64& rng) {
  const double step = deg2rad(0.25), start = -deg2rad(135.0);
  const double x0 = 23.56, x1 = 28.06, y0 = 2.30, y1 = 2.75;
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> r(1081, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double a = start + step * static_cast<double>(i), c = std::cos(a), s = std::sin(a);
    double hit = -1;
    if (box && c > 0 && s > 0) {
      // The front (x = x0) and the near side (y = y0), the faces that face the sensor.
      const double tf = x0 / c, ts = y0 / s;
      if (tf * s >= y0 && tf * s <= y1) hit = tf;
      if (ts * c >= x0 && ts * c <= x1 && (hit < 0 || ts < hit)) hit = ts;
    } else if (!box) {
      const double cx = x0 + 0.25, cy = 0.5 * (y0 + y1), b = cx * c + cy * s;
      const double disc = b * b - (cx * cx + cy * cy - 0.0625);
      if (disc >= 0) hit = b - std::sqrt(disc);
    }
    if (hit > 0) r[i] = hit + noise(rng);
  }
  return r;
}

}  // namespace

TEST(LandmarkPipeline, ABoxsCornerWhoseSideIsSeenAtGrazingIncidenceIsNoCircle) {
  // The box's front gives 4-5 readings and its side 3-4 more, each across a breakpoint from the
  // next: the corner reading, farther than the front's, looks like a post's rim, and the front
  // with it like a small arc (a car 24 m down the street, scripts/evaluate.sh's far posts).
  // With circles.skip_grazing_faces the corner reading is seen to lie on the side's sparse
  // face, and no circle is reported; the post where the front is stays a circle as often.
  // 300 scans of each at 2 cm.
  auto circles = [](bool box, bool skip) {
    LandmarkParams params = twoCentimetres();
    params.circles.skip_grazing_faces = skip;
    ScanExtractor ex;
    EXPECT_TRUE(ex.setParams(params).ok());
    std::mt19937_64 rng(box ? 31 : 32);
    int found = 0;
    for (int k = 0; k < 300; ++k) {
      const std::vector<double> r = boxOrPostScan(box, 0.02, rng);
      Landmarks lm;
      EXPECT_TRUE(
          ex.extract(r.data(), r.size(), -deg2rad(135.0), deg2rad(0.25), 0.0, std::nullopt, lm)
              .ok());
      found += static_cast<int>(lm.circles.size());
    }
    return found;
  };
  const int box_on = circles(true, true), box_off = circles(true, false);
  const int post_on = circles(false, true), post_off = circles(false, false);
  // Measured: the box gives 3 circles, and 236 without the test; the post 297 either way.
  EXPECT_GE(box_off, 200);
  EXPECT_LE(box_on, 10);
  EXPECT_GE(post_on, 280);
  EXPECT_EQ(post_on, post_off);
}

TEST(LandmarkPipeline, ASmallPostTooShortForALineThatLeansToACircleIsACircle) {
  // A post of 0.1 or 0.12 m, or a flat board as wide facing the sensor, 2.5-4 m ahead with a
  // wall 2 m behind, 0.5 degree steps at 2 cm: 6-11 readings, shorter than the 0.25 m a line
  // needs, 400 scans each. The post's arc often passes the line test; where its circle then
  // explains the readings better than a line by more than chance at 5 %, the circle is reported,
  // as there is no line to report. Measured over the eight cases: 2 252 posts found within the
  // evaluator's tolerance and 77 boards taken for circles; 1 680 and 16 when such a piece stayed
  // a line; 2 512 and 251 at Akaike's 2.
  auto outcomes = [](bool post, double radius, double dist, int& good, int& circles) {
    ScanExtractor ex;
    ASSERT_TRUE(ex.setParams(twoCentimetres()).ok());
    std::mt19937_64 rng(post ? 23 : 24);
    std::normal_distribution<double> noise(0.0, 0.02);
    const double step = deg2rad(0.5), start = -deg2rad(8.0);
    for (int k = 0; k < 400; ++k) {
      std::vector<double> r(33);
      for (std::size_t i = 0; i < r.size(); ++i) {
        const double a = start + step * static_cast<double>(i);
        const double c = std::cos(a), b = dist * c, disc = b * b - (dist * dist - radius * radius);
        double range = (dist + 2.0) / c;  // the wall
        if (post && disc >= 0) range = b - std::sqrt(disc);
        if (!post && std::fabs((dist - radius) * std::tan(a)) <= radius)
          range = (dist - radius) / c;
        r[i] = range + noise(rng);
      }
      Landmarks lm;
      ASSERT_TRUE(ex.extract(r.data(), r.size(), start, step, 0.0, std::nullopt, lm).ok());
      for (const CircleSegment& c : lm.circles) {
        ++circles;
        good += std::hypot(c.xc - dist, c.yc) <= 0.1 && std::fabs(c.rho - radius) <= 0.05;
      }
    }
  };
  int posts = 0, boards = 0, unused = 0;
  for (double radius : {0.1, 0.12})
    for (double dist : {2.5, 3.0, 3.5, 4.0}) {
      outcomes(true, radius, dist, posts, unused);
      outcomes(false, radius, dist, unused, boards);
    }
  EXPECT_GE(posts, 2150);
  EXPECT_LE(boards, 100);
}

TEST(LandmarkPipeline, AFarPostWhoseAlgebraicCircleLosesToTwoLinesIsStillACircle) {
  // The street scene's posts at 10-25 m (scripts/evaluate.sh's far posts) at 2 cm with mixed
  // pixels at 30 % of the depth jumps and 2 % dropouts. A post seen by 9-12 readings whose rim
  // reading is mixed in by a few centimetres is too curved for the line test, and its
  // algebraic circle, biased small on so short an arc, loses to two lines by the BIC: the post
  // gave no landmark. With circles.fitted_selection the fitted circle is compared instead.
  // Measured: 31 posts observable within tolerance, of which 28 found without it and 30 with;
  // 46 visible, 34 and 36. Near the sensor, the laboratory at 1 cm: the same circles bar one
  // more found, and no false positive. A box's corner there, one face head-on and one along
  // the beams, is explained by a 5 cm circle about as well as a post's arc is; the test's
  // condition that the readings lie in front of the readings beside them keeps it two faces.
  struct Result {
    double observable, visible, fp;
  };
  auto run = [](const sim::Scene& scene, double sigma, bool fitted, bool street) {
    sim::SensorModel sensor;
    sensor.sigma_range = sigma;
    if (street) sensor = streetSensor(scene, sigma, 0.3, 0.02);
    LandmarkParams params;
    params.noise.sigma_range = sigma;
    params.circles.fitted_selection = fitted;
    const eval::Evaluation ev = street ? evaluateScene(scene, sensor, params, 10.0, 25.0)
                                       : evaluateScene(scene, sensor, params);
    SCOPED_TRACE(ev.table());
    return Result{ev.observableRobustness(eval::kCircle), ev.robustness(eval::kCircle),
                  ev.falsePositiveShare(eval::kCircle)};
  };
  const Result on = run(sim::streetScene(), 0.02, true, true);
  const Result off = run(sim::streetScene(), 0.02, false, true);
  EXPECT_GE(on.observable, 0.95);
  EXPECT_LE(off.observable, 0.92);
  EXPECT_GE(on.visible, off.visible + 0.04);
  EXPECT_LE(on.fp, 0.05);
  const Result lab_on = run(sim::laboratoryScene(), 0.01, true, false);
  const Result lab_off = run(sim::laboratoryScene(), 0.01, false, false);
  EXPECT_GE(lab_on.visible, lab_off.visible);
  EXPECT_EQ(lab_on.fp, 0.0);
}

TEST(LandmarkPipeline, APostReadAsALineAndARemainderMakesNoVirtualCornerNorEdges) {
  // A 0.3 m post 5 m ahead (14 readings at 0.5 degree steps and 2 cm), a wall 2 m behind it and
  // a side wall's piece 1.2 m to the left, 400 scans; or a flat board as wide instead of the
  // post. Noise now and then makes the post's readings a line and a few readings that no
  // landmark holds, though a circle explains all of them: that line is a round object's, and it
  // makes no virtual corner with the side wall and has no edges. The board's line keeps both.
  auto outcomes = [](bool post, bool mixed, int& lines, int& corners, int& edges) {
    ScanExtractor ex;
    ASSERT_TRUE(ex.setParams(twoCentimetres()).ok());
    std::mt19937_64 rng(post ? (mixed ? 33 : 31) : 32);
    std::normal_distribution<double> noise(0.0, 0.02);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    const double step = deg2rad(0.5), start = -deg2rad(5.0), dist = 5.0, radius = 0.3;
    lines = corners = edges = 0;
    for (int k = 0; k < 400; ++k) {
      std::vector<double> r(51);
      std::vector<char> on_post(r.size(), 0);
      for (std::size_t i = 0; i < r.size(); ++i) {
        const double a = start + step * static_cast<double>(i), c = std::cos(a), s = std::sin(a);
        double range = (dist + 2.0) / c;           // the wall behind
        const double side = s > 0 ? 1.2 / s : -1;  // the side wall's piece, x in [4.5, 6.5]
        if (side > 0 && side * c >= 4.5 && side * c <= 6.5) range = std::min(range, side);
        const double b = dist * c, disc = b * b - (dist * dist - radius * radius);
        if (post && disc >= 0 && b - std::sqrt(disc) < range) {
          range = b - std::sqrt(disc);
          on_post[i] = 1;
        }
        if (!post && std::fabs((dist - radius) * std::tan(a)) <= radius)
          range = std::min(range, (dist - radius) / c);
        r[i] = range + noise(rng);
        // Past the post's last beam: a no-return, then a mixed pixel.
        if (mixed && i >= 2 && on_post[i - 2] && !on_post[i - 1]) {
          r[i - 1] = std::numeric_limits<double>::quiet_NaN();
          r[i] = r[i - 2] + uni(rng) * (range - r[i - 2]);
        }
      }
      Landmarks lm;
      ASSERT_TRUE(ex.extract(r.data(), r.size(), start, step, 0.0, std::nullopt, lm).ok());
      std::vector<int> object_lines;
      for (std::size_t i = 0; i < lm.lines.size(); ++i) {
        const LineSegment& l = lm.lines[i];
        const Eigen::Vector2d mid = 0.5 * (l.p0 + l.p1);
        if (std::hypot(mid.x() - (dist - radius), mid.y()) < 0.3) object_lines.push_back(i);
      }
      lines += static_cast<int>(object_lines.size());
      for (const Corner& c : lm.corners)
        for (int i : object_lines)
          corners += c.type == CornerType::virtual_corner && (c.line_a == i || c.line_b == i);
      for (const Edge& e : lm.edges)
        for (int i : object_lines) edges += e.line == i;
    }
  };
  int post_lines, post_corners, post_edges, board_lines, board_corners, board_edges;
  outcomes(true, false, post_lines, post_corners, post_edges);
  outcomes(false, false, board_lines, board_corners, board_edges);
  int mixed_lines, mixed_corners, mixed_edges;
  outcomes(true, true, mixed_lines, mixed_corners, mixed_edges);

  // Measured: the post gives 21 such lines, with 10 virtual corners and 21 edges before the rule
  // (LandmarkPipeline::markRoundObjectLines) and 0 and 6 with it; the board 400 lines, 395
  // virtual corners and 789 edges either way.
  EXPECT_GE(post_lines, 10);
  EXPECT_EQ(post_corners, 0);
  EXPECT_LE(post_edges, 10);
  EXPECT_GE(board_lines, 390);
  EXPECT_GE(board_corners, 380);
  EXPECT_GE(board_edges, 760);
  // With a no-return past the post's rim and a mixed pixel beyond, in its cluster: that reading
  // is left out of the circle. 18 lines, 4 virtual corners and 5 edges (9 and 10 with no reading
  // left out).
  EXPECT_GE(mixed_lines, 10);
  EXPECT_LE(mixed_corners, 6);
  EXPECT_LE(mixed_edges, 7);
}

namespace {
// Of `scans` scans at noise sigma in 0.5 deg steps from `start`, range(i, cos, sin) of beam i
// before the noise (NaN for no return): those with a real, and those with a virtual, corner
// within `radius` of `at`.
template <typename Range>
void scansWithCornersNear(Range range, double start, std::size_t beams, std::uint64_t seed,
                          const Eigen::Vector2d& at, double radius, int& real, int& virt,
                          double sigma = 0.02, int scans = 300) {
  LandmarkParams params;
  params.noise.sigma_range = sigma;
  ScanExtractor ex;
  ASSERT_TRUE(ex.setParams(params).ok());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  const double step = deg2rad(0.5);
  real = virt = 0;
  for (int k = 0; k < scans; ++k) {
    std::vector<double> r(beams);
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double a = start + step * static_cast<double>(i);
      r[i] = range(i, std::cos(a), std::sin(a)) + noise(rng);
    }
    Landmarks lm;
    ASSERT_TRUE(ex.extract(r.data(), r.size(), start, step, 0.0, std::nullopt, lm).ok());
    bool has_real = false, has_virtual = false;
    for (const Corner& c : lm.corners)
      if (std::hypot(c.x - at.x(), c.y - at.y()) <= radius)
        (c.type == CornerType::real ? has_real : has_virtual) = true;
    real += has_real;
    virt += has_virtual;
  }
}

// Two walls meet at a right-angled corner 3 m ahead (0.5 degree steps, 1 cm), at (0, 3) in the
// sensor frame: walls along y = 3 - x (right) and y = 3 + x (left). Beams `lost` and `lost + 1`
// return nothing. Counts the scans of 100 with a real and with a virtual corner at it.
void cornerAtLostBeams(std::size_t lost, std::uint64_t seed, int& real, int& virt) {
  // Ray (c, s) t meets y = 3 - x at t = 3 / (s + c) for x >= 0, y = 3 + x for x < 0.
  const auto range = [lost](std::size_t i, double c, double s) {
    if (i == lost || i == lost + 1) return std::numeric_limits<double>::quiet_NaN();
    return c >= 0 ? 3.0 / (s + c) : 3.0 / (s - c);
  };
  scansWithCornersNear(range, deg2rad(45.0), 181, seed, {0.0, 3.0}, 0.05, real, virt, 0.01, 100);
}
}  // namespace

TEST(LandmarkPipeline, ACornerWhoseReadingDroppedOutIsStillReal) {
  // The beam on the corner (90) and the one after it return nothing. The walls still meet
  // there, so the corner is real, at the walls' intersection, not a virtual corner of two
  // separate lines.
  int real, virt;
  cornerAtLostBeams(90, 17, real, virt);
  EXPECT_EQ(real, 100);
  EXPECT_EQ(virt, 0);
}

TEST(LandmarkPipeline, ACorridorsEndCornerSeenAlongItsSideWallIsStillReal) {
  // A corridor's side wall 1 m to the right meets the end wall 6 m ahead; beams 57 and 58 on
  // the side wall return nothing, so its last three readings (59-61, at 10.5-9.5 deg to it) are
  // parted from its line, too few for a line of their own. Some are seen at less than the
  // breakpoint test's 10 deg, but where the noise-free readings do not part (their spacing,
  // r sin(dphi) / sin(psi - dphi), within the test's distance with its 3 sigma), so the truth
  // has the corner real. Where the end wall's line takes reading 61 (2 cm from the corner), the
  // side wall's nearest reading is 0.33 m from it, one beam's spacing there. 0.5 deg steps at
  // 2 cm, 300 scans. Measured: real in 299, virtual in 1 (0 and 300 when only readings at more
  // than lambda to their wall were taken and each wall's nearest reading had to lie within
  // corners.real_max_distance of the corner; 171 and 129 with the first change alone).
  // Ray (c, s) t meets y = -1 at t = -1 / s (while x < 6), else x = 6 at t = 6 / c.
  const auto range = [](std::size_t i, double c, double s) {
    if (i == 57 || i == 58) return std::numeric_limits<double>::quiet_NaN();
    return std::min(s < 0 ? -1.0 / s : std::numeric_limits<double>::infinity(), 6.0 / c);
  };
  int real, virt;
  scansWithCornersNear(range, -deg2rad(40.0), 141, 35, {6.0, -1.0}, 0.2, real, virt);
  EXPECT_GE(real, 290);
  EXPECT_LE(virt, 5);
}

TEST(LandmarkPipeline, TheStreetsCornersSeenAtGrazingIncidenceAreReal) {
  // The street scene as a 1081-beam, 270 deg scanner sees it (scripts/evaluate.sh's far posts),
  // at 1 cm and at 2 cm with mixed pixels at 30 % of the depth jumps and 2 % dropouts: its
  // buildings' corners are often seen along one wall at grazing incidence. Across a gap the
  // walls' nearest readings are those past the lines' ends that lie on them; adjacent pieces
  // meet between their junction readings, which along a grazing wall or across a dropout lie
  // more than 0.4 m apart. Measured over the 50 poses: real corners r 0.996 and virtual
  // corners' false positives 10.7 % at 1 cm (0.987 and 16.7 % with the lines' ends taken across
  // a gap); 0.975 and 23.3 % at 2 cm (0.970 and 25.8 % with 0.2 m from the junction readings'
  // midpoint for adjacent pieces too).
  const sim::Scene scene = sim::streetScene();
  struct Case {
    double sigma, mixed, dropout, real_r, virtual_fp;
  };
  for (const Case& k : {Case{0.01, 0.0, 0.0, 0.99, 0.12}, Case{0.02, 0.3, 0.02, 0.974, 0.24}}) {
    LandmarkParams params;
    params.noise.sigma_range = k.sigma;
    const eval::Evaluation ev =
        evaluateScene(scene, streetSensor(scene, k.sigma, k.mixed, k.dropout), params);
    SCOPED_TRACE(ev.table());
    EXPECT_GE(ev.robustness(eval::kRealCorner), k.real_r) << k.sigma;
    EXPECT_LE(ev.falsePositiveShare(eval::kVirtualCorner), k.virtual_fp) << k.sigma;
  }
}

TEST(LandmarkPipeline, AWallsTwoPiecesMeetingTheSameCornerGiveOneCorner) {
  // A wall 6 m ahead, seen from 0.4 m right to 0.1 m left and from 1.0 to 1.5 m left (an
  // opening between, and nothing beyond), meets a side wall 1.5 m to the left at a real corner;
  // 0.5 deg steps at 2 cm, 300 scans. The wall's far piece and the side wall make the real
  // corner; its near piece, 0.5 m long and tilted by the noise, meets the side wall up to a few
  // tenths beside it. That virtual corner is the same point by the two corners' covariances and
  // is dropped. Measured: a virtual corner within 0.4 m of the corner in 1 scan of 300 (84 when
  // only corners nearer than corners.dedup_distance were dropped), the real corner in all.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto range = [nan](std::size_t, double c, double s) {
    const double y_ahead = 6.0 * s / c;  // where the ray meets x = 6
    if (y_ahead <= 1.5) return y_ahead < -0.4 || (y_ahead > 0.1 && y_ahead < 1.0) ? nan : 6.0 / c;
    return 1.5 / s * c >= 3.0 ? 1.5 / s : nan;  // y = 1.5 from x = 6 to 3
  };
  int real, virt;
  scansWithCornersNear(range, -deg2rad(9.0), 73, 37, {6.0, 1.5}, 0.4, real, virt);
  EXPECT_EQ(real, 300);
  EXPECT_LE(virt, 5);
}

TEST(LandmarkPipeline, ACornerPastAFewReadingsOfItsWallIsStillReal) {
  // Two no-returns 5 and 6 beams before the corner: the right wall's last 5 readings are parted
  // from the rest, too few for a line, and lie on it. The walls still meet at the corner, so it
  // is real (100 scans of 100; virtual in all before the readings between were tested against
  // the walls).
  int real, virt;
  cornerAtLostBeams(84, 18, real, virt);
  EXPECT_EQ(real, 100);
  EXPECT_EQ(virt, 0);
}

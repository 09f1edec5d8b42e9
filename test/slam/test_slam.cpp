// SPDX-License-Identifier: BSD-3-Clause
// The SLAM module: motion and measurement Jacobians against finite differences, the k-d tree
// and JCBB against brute force, exact recovery on noise-free simulations, and consistency on
// noisy ones with fixed seeds.
#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "scanfeat/landmarks/line_quality.h"
#include "scanfeat/landmarks/scan_extractor.h"
#include "scanfeat/simulation/scenes.h"
#include "scanfeat/simulation/simulator.h"
#include "scanfeat/slam/association.h"
#include "scanfeat/slam/ekf_slam.h"
#include "scanfeat/slam/landmark_slam.h"
#include "scanfeat/slam/map_quality.h"
#include "scanfeat/slam/odometry.h"
#include "scanfeat/slam/trajectory_error.h"
#include "floor_scans.h"

using namespace scanfeat;
using namespace scanfeat::slam;

namespace {

// Central differences of f: R^n -> R^m at x, with angle outputs wrapped.
template <typename F>
Eigen::MatrixXd numericJacobian(F f, const Eigen::VectorXd& x, int m, std::vector<int> angles) {
  const double h = 1e-6;
  Eigen::MatrixXd J(m, x.size());
  for (int j = 0; j < x.size(); ++j) {
    Eigen::VectorXd a = x, b = x;
    a(j) += h, b(j) -= h;
    Eigen::VectorXd d = f(a) - f(b);
    for (int k : angles) d(k) = wrapAngle(d(k));
    J.col(j) = d / (2 * h);
  }
  return J;
}

const LandmarkClass kClasses[] = {LandmarkClass::line, LandmarkClass::real_corner,
                                  LandmarkClass::circle};

}  // namespace

TEST(Odometry, StepJacobiansMatchFiniteDifferences) {
  const Pose x(1.0, -2.0, 0.7);
  const OdometryStep s{0.2, 0.5, -0.3};
  Eigen::Matrix3d dp, ds;
  applyStep(x, s, &dp, &ds);
  auto fp = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    return applyStep(Pose(v(0), v(1), v(2)), s);
  };
  auto fs = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    return applyStep(x, OdometryStep{v(0), v(1), v(2)});
  };
  EXPECT_LT((dp - numericJacobian(fp, x, 3, {2})).norm(), 1e-6);
  EXPECT_LT((ds - numericJacobian(fs, Eigen::Vector3d(0.2, 0.5, -0.3), 3, {2})).norm(), 1e-6);
}

TEST(Odometry, StepRoundTripsAndBackwardsIsShort) {
  const Pose a(1, 2, 0.3), b(1.5, 2.4, -0.2);
  const OdometryStep s = odometryStep(a, b);
  EXPECT_LT((applyStep(a, s) - b).norm(), 1e-12);
  const Pose back(1 - 0.3 * std::cos(0.3), 2 - 0.3 * std::sin(0.3), 0.3);
  const OdometryStep sb = odometryStep(a, back);
  EXPECT_NEAR(sb.trans, -0.3, 1e-12);
  EXPECT_NEAR(sb.rot1, 0.0, 1e-12);
}

TEST(Odometry, SynthesisedNoiseHasTheModelsVariance) {
  // Straight steps of 0.5 m: translation variance a3 * 0.25, each rotation a2 * 0.25.
  OdometryNoise n;
  OdometrySynthesizer syn(n, 7);
  syn.next(Pose::Zero());
  double st = 0, sr = 0;
  const int N = 20000;
  Pose prev_ref = Pose::Zero(), prev = Pose::Zero();
  for (int k = 1; k <= N; ++k) {
    const Pose ref(0.5 * k, 0, 0);
    const Pose o = syn.next(ref);
    const OdometryStep s = odometryStep(prev, o);
    st += std::pow(s.trans - 0.5, 2);
    sr += std::pow(s.rot1 + s.rot2, 2);
    prev = o, prev_ref = ref;
  }
  EXPECT_NEAR(st / N, n.a3 * 0.25, 0.05 * n.a3 * 0.25);
  EXPECT_NEAR(sr / N, 2 * n.a2 * 0.25, 0.05 * 2 * n.a2 * 0.25);
}

TEST(Odometry, ParsesFourCoefficients) {
  OdometryNoise n;
  EXPECT_TRUE(parseOdometryNoise("0.1,0.2,0.3,0.4", n).ok());
  EXPECT_DOUBLE_EQ(n.a4, 0.4);
  EXPECT_FALSE(parseOdometryNoise("0.1,0.2,0.3", n).ok());
  EXPECT_FALSE(parseOdometryNoise("0.1,0.2,0.3,-1", n).ok());
  EXPECT_FALSE(parseOdometryNoise("a,b,c,d", n).ok());
}

TEST(Observation, MeasurementJacobiansMatchFiniteDifferences) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (LandmarkClass c : kClasses) {
    const int d = dimension(c);
    for (int t = 0; t < 50; ++t) {
      const Pose x(3 * u(rng), 3 * u(rng), kPi * u(rng));
      Eigen::Vector3d l(kPi * u(rng), 4 + 3 * u(rng), 0.3 + 0.1 * u(rng));
      if (c != LandmarkClass::line) l.head<2>() = Eigen::Vector2d(5 * u(rng), 5 * u(rng));
      Eigen::Vector3d h;
      Eigen::Matrix3d hx, hl;
      predictObservation(c, x, l, h, &hx, &hl);
      if (c == LandmarkClass::line && h.y() < 1e-3) continue;  // at the flip
      const std::vector<int> ang =
          c == LandmarkClass::line ? std::vector<int>{0} : std::vector<int>{};
      auto fx = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
        Eigen::Vector3d r;
        predictObservation(c, Pose(v(0), v(1), v(2)), l, r);
        return r.head(d);
      };
      auto fl = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
        Eigen::Vector3d lv = l, r;
        lv.head(d) = v;
        predictObservation(c, x, lv, r);
        return r.head(d);
      };
      EXPECT_LT((hx.topRows(d) - numericJacobian(fx, x, d, ang)).norm(), 1e-5) << toString(c);
      EXPECT_LT((hl.topLeftCorner(d, d) - numericJacobian(fl, l.head(d), d, ang)).norm(), 1e-5)
          << toString(c);
      // The inverse model, and its Jacobians.
      Eigen::Vector3d back, lz;
      Eigen::Matrix3d gx, gz;
      landmarkFromObservation(c, x, h, lz, &gx, &gz);
      predictObservation(c, x, lz, back);
      EXPECT_LT(innovation(c, back, h).norm(), 1e-9);
      auto gxf = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
        Eigen::Vector3d r;
        landmarkFromObservation(c, Pose(v(0), v(1), v(2)), h, r);
        return r.head(d);
      };
      auto gzf = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
        Eigen::Vector3d z = h, r;
        z.head(d) = v;
        landmarkFromObservation(c, x, z, r);
        return r.head(d);
      };
      if (c == LandmarkClass::line && lz.y() < 1e-3) continue;
      EXPECT_LT((gx.topRows(d) - numericJacobian(gxf, x, d, ang)).norm(), 1e-5) << toString(c);
      EXPECT_LT((gz.topLeftCorner(d, d) - numericJacobian(gzf, h.head(d), d, ang)).norm(), 1e-5)
          << toString(c);
    }
  }
}

TEST(Observation, CollinearPiecesOfAWallAreOneObservation) {
  Landmarks lm;
  LineSegment a, b, c;
  a.theta = b.theta = 0.5 * kPi, a.d = 2.0, b.d = 2.004;
  a.cov = b.cov = Eigen::Vector2d(1e-6, 1e-5).asDiagonal();
  a.p0 = {-3, 2}, a.p1 = {-1, 2}, b.p0 = {0, 2.004}, b.p1 = {2, 2.004};
  a.n = b.n = 40;
  c = a;
  c.d = 2.5;  // a parallel wall 0.5 m further
  lm.lines = {a, b, c};
  std::vector<Observation> obs;
  makeObservations(lm, ObservationOptions(), obs);
  ASSERT_EQ(obs.size(), 2u);
  EXPECT_NEAR(obs[0].z.y(), 2.002, 1e-3);
  EXPECT_NEAR(std::min(obs[0].p0.x(), obs[0].p1.x()), -3, 1e-2);
  EXPECT_NEAR(std::max(obs[0].p0.x(), obs[0].p1.x()), 2, 1e-2);
  EXPECT_NEAR(obs[0].R(1, 1), 0.5e-5, 1e-7);
}

TEST(Observation, LinesBelowTheMinimumStabilityAreLeftOut) {
  // A long, well-supported wall and a short, rough one (both pass the length and readings
  // minimums): the stability score (line_quality.h) sets them apart.
  Landmarks lm;
  LineSegment a, b;
  a.theta = 0.5 * kPi, a.d = 2.0, a.p0 = {-3, 2}, a.p1 = {3, 2}, a.n = 200, a.rms = 0.005;
  b.theta = 0.0, b.d = 4.0, b.p0 = {4, -0.2}, b.p1 = {4, 0.2}, b.n = 8, b.rms = 0.02;
  a.cov = b.cov = Eigen::Vector2d(1e-6, 1e-5).asDiagonal();
  lm.lines = {a, b};
  const double sa = lineStability(a), sb = lineStability(b);
  ASSERT_GT(sa, sb);
  ObservationOptions o;
  std::vector<Observation> obs;
  makeObservations(lm, o, obs);
  EXPECT_EQ(obs.size(), 2u);
  o.line_min_stability = 0.5 * (sa + sb);
  makeObservations(lm, o, obs);
  ASSERT_EQ(obs.size(), 1u);
  EXPECT_EQ(obs[0].source, 0);
  o.line_min_stability = sa;  // at the score: kept
  makeObservations(lm, o, obs);
  EXPECT_EQ(obs.size(), 1u);
}

TEST(Association, KdTreeFindsWhatBruteForceFinds) {
  // Queried while the map grows, so that points both in the tree and still waiting for its
  // next rebuild are searched.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 100);
  std::vector<MapLandmark> map;
  LandmarkIndex index(0.5);
  auto check = [&](int queries) {
    for (int q = 0; q < queries; ++q) {
      const Eigen::Vector2d p(u(rng), u(rng));
      std::vector<int> ids;
      index.query({p}, 1.5, ids);
      std::vector<int> brute;
      for (std::size_t k = 0; k < map.size(); ++k) {
        const auto& m = map[k];
        const int n = m.cls == LandmarkClass::line ? 4 : 0;  // 2 m at 0.5 m spacing
        bool near = false;
        for (int i = 0; i <= n; ++i)
          near |= ((m.e0 + (m.e1 - m.e0) * (n ? double(i) / n : 0.0)) - p).norm() <= 1.5;
        if (near) brute.push_back(static_cast<int>(k));
      }
      EXPECT_EQ(ids, brute) << map.size() << " landmarks";
    }
  };
  for (int k = 0; k < 2000; ++k) {
    MapLandmark m;
    m.cls = k % 3 ? LandmarkClass::real_corner : LandmarkClass::line;
    m.mean = Eigen::Vector3d(u(rng), u(rng), 0);
    m.e0 = m.e1 = m.mean.head<2>();
    if (m.cls == LandmarkClass::line) m.e1 += Eigen::Vector2d(2, 0);
    map.push_back(m);
    index.update(k, m);
    if (k % 97 == 0) check(5);
  }
  check(200);
}

namespace {

// A small map of corners with a pose, and observations of some of them (plus clutter).
struct Case {
  std::vector<MapLandmark> map;
  Eigen::MatrixXd C;  // joint covariance of pose and every landmark
  Pose pose;
  std::vector<Observation> obs;
};

Case randomCase(std::mt19937& rng, int landmarks, int observed, int clutter) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> g(0, 1);
  Case c;
  c.pose = Pose(0.1 * u(rng), 0.1 * u(rng), 0.05 * u(rng));
  const int n = 3 + 2 * landmarks;
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n) * 0.03;
  c.C = A * A.transpose() + 1e-3 * Eigen::MatrixXd::Identity(n, n);
  for (int k = 0; k < landmarks; ++k) {
    MapLandmark m;
    m.cls = LandmarkClass::real_corner;
    // Close together, so that several are individually compatible with one observation.
    m.mean = Eigen::Vector3d(2 + 0.15 * k, 0.4 * u(rng), 0);
    m.e0 = m.e1 = m.mean.head<2>();
    c.map.push_back(m);
  }
  for (int k = 0; k < observed + clutter; ++k) {
    Observation o;
    o.cls = LandmarkClass::real_corner;
    o.R.topLeftCorner<2, 2>() = 1e-3 * Eigen::Matrix2d::Identity();
    Eigen::Vector3d h;
    if (k < observed) {
      predictObservation(o.cls, c.pose, c.map[k].mean, h);
      h.head<2>() += Eigen::Vector2d(0.03 * g(rng), 0.03 * g(rng));
    } else {
      h = Eigen::Vector3d(2 + 0.5 * u(rng), 0.5 * u(rng), 0);
    }
    o.z = h;
    o.p0 = o.p1 = h.head<2>();
    c.obs.push_back(o);
  }
  return c;
}

}  // namespace

TEST(Association, JcbbFindsTheBestJointlyCompatibleHypothesis) {
  std::mt19937 rng(11);
  AssociationParams p;
  p.strategy = AssociationStrategy::jcbb;
  p.search_radius = 10.0;
  int ambiguous = 0;
  for (int t = 0; t < 60; ++t) {
    Case c = randomCase(rng, 5, 3, 1);
    LandmarkIndex index;
    for (std::size_t k = 0; k < c.map.size(); ++k) index.update(static_cast<int>(k), c.map[k]);
    auto cov = [&](const std::vector<int>& ids) {
      std::vector<int> idx = {0, 1, 2};
      for (int id : ids) idx.push_back(3 + 2 * id), idx.push_back(4 + 2 * id);
      Eigen::MatrixXd S(idx.size(), idx.size());
      for (std::size_t i = 0; i < idx.size(); ++i)
        for (std::size_t j = 0; j < idx.size(); ++j) S(i, j) = c.C(idx[i], idx[j]);
      return S;
    };
    AssociationResult r;
    associate(c.obs, c.pose, c.C.topLeftCorner<3, 3>(), c.map, index, cov, p, r);
    // Brute force over every assignment (each observation: a landmark or none).
    std::vector<int> all(c.map.size());
    for (std::size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
    const Eigen::MatrixXd full = cov(all);
    const int m = static_cast<int>(c.obs.size()), L = static_cast<int>(c.map.size());
    int best_pairs = 0;
    double best_d2 = 0;
    std::vector<int> a(m, -1);
    std::function<void(int)> rec = [&](int i) {
      if (i == m) {
        std::vector<int> oi, li;
        for (int k = 0; k < m; ++k)
          if (a[k] >= 0) oi.push_back(k), li.push_back(a[k]);
        // Every pair individually compatible, and the whole jointly.
        for (std::size_t k = 0; k < oi.size(); ++k) {
          const Eigen::MatrixXd one = cov({li[k]});
          if (individualDistance(c.obs[oi[k]], c.pose, c.map[li[k]], one) >=
              chiSquareQuantile(2, 1 - p.gate_probability))
            return;
        }
        // Jointly compatible as JCBB builds a hypothesis: every prefix (in observation order)
        // passes the gate of its own dimension, the whole one included.
        double d2 = 0.0;
        for (std::size_t k = 1; k <= oi.size(); ++k) {
          const std::vector<int> po(oi.begin(), oi.begin() + k), pl(li.begin(), li.begin() + k);
          d2 = jointDistance(c.obs, po, pl, c.pose, c.map, all, full);
          if (d2 >= chiSquareQuantile(2 * static_cast<int>(k), 1 - p.gate_probability)) return;
        }
        const int pairs = static_cast<int>(oi.size());
        if (pairs > best_pairs || (pairs == best_pairs && d2 < best_d2))
          best_pairs = pairs, best_d2 = d2;
        return;
      }
      for (int l = -1; l < L; ++l) {
        if (l >= 0 && std::find(a.begin(), a.begin() + i, l) != a.begin() + i) continue;
        a[i] = l;
        rec(i + 1);
      }
      a[i] = -1;
    };
    rec(0);
    EXPECT_EQ(r.pairings(), best_pairs) << "case " << t;
    if (r.pairings() == best_pairs) EXPECT_NEAR(r.joint_d2, best_d2, 1e-6 * (1 + best_d2));
    ambiguous += r.candidates > static_cast<long>(c.obs.size());
  }
  EXPECT_GT(ambiguous, 30);  // the cases test a choice, not a lone candidate
}

namespace {

struct SimRun {
  std::vector<Pose> truth, odometry, estimate, smoothed;
  std::vector<Eigen::Matrix3d> cov;
  std::vector<MapEntry> map;
  int scans_without_landmarks = 0;
};

// The floor scene through the extractor and LandmarkSlam: `sigma` range noise, odometry from the
// true poses with `noise` (all zero: exact), the estimator assuming `model`.
SimRun runFloor(double sigma, const OdometryNoise& noise, const OdometryNoise& model, unsigned seed,
                int scans, BackendKind backend = BackendKind::ekf, bool smooth = false) {
  const scanfeat::testing::FloorScans f = scanfeat::testing::floorScans(sigma, seed, scans);
  SlamParams p;
  p.odometry = model;
  p.backend = backend;
  p.smooth = smooth;
  LandmarkSlam slam(p);
  OdometrySynthesizer synth(noise, seed);
  SimRun r;
  Pose last = Pose::Zero();
  for (std::size_t k = 0; k < f.truth.size(); ++k) {
    const Landmarks& lm = f.landmarks[k];
    const Pose truth = f.truth[k], odo = synth.next(truth);
    ScanUpdate up;
    if (k == 0) {
      slam.start(truth);
      slam.addScan(OdometryStep(), lm, up);
    } else {
      slam.addScan(odometryStep(last, odo), lm, up);
    }
    last = odo;
    r.scans_without_landmarks += up.observations == 0;
    r.truth.push_back(truth);
    r.odometry.push_back(
        compose(r.truth.front(), between(r.odometry.empty() ? odo : r.odometry.front(), odo)));
    if (r.odometry.size() == 1) r.odometry.front() = truth;
    r.cov.push_back(up.cov);
  }
  slam.finish();
  r.estimate = slam.trajectory();
  r.smoothed = slam.smooth();
  r.map = slam.map();
  return r;
}

OdometryNoise exactOdometry() {
  OdometryNoise n;
  n.a1 = n.a2 = n.a3 = n.a4 = 0.0;
  return n;
}

}  // namespace

TEST(LandmarkSlam, RecoversTheTrajectoryAndMapWithoutNoise) {
  // Exact ranges and odometry: the estimate stays on the true poses, and every mapped line lies
  // on the walls of the scene. Not to the micrometre: on noise-free scans the short sides of
  // door recesses (0.3-0.7 m) are fitted with a reading of the next wall and come out up to
  // 5 cm and 2 deg off (the extractor's segmentation at corners), which moves the estimate by
  // millimetres.
  OdometryNoise model;  // the estimator still assumes noise
  const SimRun r = runFloor(0.0, exactOdometry(), model, 1, 200);
  const TrajectoryError e = trajectoryError(r.estimate, r.truth);
  EXPECT_LT(e.ate_position, 0.015);
  EXPECT_LT(e.ate_heading, 1e-3);
  const sim::Scene scene = sim::floorScene();
  int lines = 0;
  for (const auto& m : r.map) {
    if (m.landmark.cls != LandmarkClass::line) continue;
    ++lines;
    // Both ends of the mapped extent on a wall (a merged line spans several wall segments).
    for (const Eigen::Vector2d& p : {m.landmark.e0, m.landmark.e1}) {
      double best = 1e9;
      for (const auto& pl : scene.polylines)
        for (std::size_t s = 0; s < pl.segments(); ++s) {
          const Eigen::Vector2d a = pl.a(s), b = pl.b(s);
          const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
          best = std::min(best, (a + t * (b - a) - p).norm());
        }
      EXPECT_LT(best, 0.03) << m.landmark.mean.transpose();
    }
  }
  EXPECT_GT(lines, 20);
}

TEST(LandmarkSlam, EkfIsConsistentAndBeatsOdometryOnTheFloorScene) {
  // 1 cm range noise, odometry noise (0.01, 0.001, 0.01, 0.001), seed 1, the whole trajectory.
  const OdometryNoise noise;
  const SimRun r = runFloor(0.01, noise, noise, 1, 100000);
  const TrajectoryError e = trajectoryError(r.estimate, r.truth);
  const TrajectoryError o = trajectoryError(r.odometry, r.truth);
  EXPECT_LT(e.ate_position, 0.10);
  EXPECT_LT(e.ate_position, 0.10 * o.ate_position);
  const double nees = poseNees(r.estimate, r.cov, r.truth);
  EXPECT_GT(nees, 0.8);
  EXPECT_LT(nees, 1.5);
  AssociationParams ap;
  EXPECT_LE(countDuplicates(r.map, ap), 0.02 * r.map.size());
}

TEST(LandmarkSlam, TheSmoothedEkfTrajectoryIsCloserToTheTruth) {
  // The floor, seed 2: the filter's ATE is 30 mm and its relative error over 10 scans 6.8 mm;
  // re-estimated from every step and observation, 8.3 and 4.9 mm.
  const OdometryNoise noise;
  const SimRun r = runFloor(0.01, noise, noise, 2, 100000, BackendKind::ekf, true);
  ASSERT_EQ(r.smoothed.size(), r.estimate.size());
  const TrajectoryError f = trajectoryError(r.estimate, r.truth, {10});
  const TrajectoryError s = trajectoryError(r.smoothed, r.truth, {10});
  EXPECT_LT(s.ate_position, 0.015);
  EXPECT_LT(s.ate_position, 0.5 * f.ate_position);
  EXPECT_LT(s.relative[0].trans_mean, f.relative[0].trans_mean);
  EXPECT_LT(s.ate_heading, f.ate_heading);
}

TEST(LandmarkSlam, GraphBackEndBeatsOdometryOnTheFloorScene) {
  const OdometryNoise noise;
  const SimRun r = runFloor(0.01, noise, noise, 1, 100000, BackendKind::graph);
  const TrajectoryError e = trajectoryError(r.estimate, r.truth);
  const TrajectoryError o = trajectoryError(r.odometry, r.truth);
  EXPECT_LT(e.ate_position, 0.10);
  EXPECT_LT(e.ate_position, 0.10 * o.ate_position);
}

TEST(LandmarkSlam, AScanWithoutLandmarksIsAPrediction) {
  LandmarkSlam slam;
  slam.start(Pose(1, 2, 0.5));
  ScanUpdate up;
  slam.addScan(OdometryStep(), Landmarks(), up);
  slam.addScan(OdometryStep{0.1, 1.0, -0.1}, Landmarks(), up);
  EXPECT_EQ(up.observations, 0);
  EXPECT_EQ(slam.mapSize(), 0);
  EXPECT_LT((up.pose - applyStep(Pose(1, 2, 0.5), OdometryStep{0.1, 1.0, -0.1})).norm(), 1e-12);
  EXPECT_GT(up.cov.trace(), 0.0);
  EXPECT_THROW(
      {
        SlamParams bad;
        bad.association.gate_probability = 2.0;
        LandmarkSlam s(bad);
      },
      std::invalid_argument);
}

TEST(TrajectoryError, MeasuresKnownOffsets) {
  std::vector<Pose> ref, est;
  for (int k = 0; k < 20; ++k) {
    ref.emplace_back(k, 0, 0);
    est.emplace_back(k, 0.1, 0);  // 10 cm to the side, no relative error
  }
  const TrajectoryError e = trajectoryError(est, ref);
  EXPECT_NEAR(e.ate_position, 0.1, 1e-12);
  EXPECT_NEAR(e.ate_heading, 0.0, 1e-12);
  EXPECT_NEAR(e.ate_position_aligned, 0.0, 1e-9);  // a shift, taken out by the alignment
  ASSERT_EQ(e.relative.size(), 3u);
  EXPECT_NEAR(e.relative[0].trans_mean, 0.0, 1e-12);
  EXPECT_EQ(e.relative[2].pairs, 10);
  est[10].z() = 0.1;  // one heading off: two 1-pairs see it
  EXPECT_NEAR(trajectoryError(est, ref).relative[0].rot_mean, 2 * 0.1 / 19, 1e-12);
}

TEST(MapQuality, MatchesMapLandmarksToTheTruthAndCountsDuplicates) {
  // A wall from (0, 2) to (4, 2) and a post; the map has the wall a little off, twice, and the
  // post.
  MapLandmark wall;
  wall.cls = LandmarkClass::line;
  wall.mean = Eigen::Vector3d(kPi / 2, 2.0, 0.0);
  wall.e0 = {0, 2}, wall.e1 = {4, 2};
  MapLandmark post;
  post.cls = LandmarkClass::circle;
  post.mean = Eigen::Vector3d(1, -1, 0.2);
  post.e0 = post.e1 = {1, -1};
  std::vector<MapEntry> map(3);
  map[0].landmark = wall;
  map[0].landmark.mean.y() = 2.01;
  map[0].cov = Eigen::Vector2d(1e-4, 1e-4).asDiagonal();
  map[1] = map[0];
  map[1].landmark.e0 = {1, 2.01}, map[1].landmark.e1 = {3, 2.01};
  map[2].landmark = post;
  map[2].landmark.mean.x() = 1.02;
  map[2].cov = 1e-4 * Eigen::Matrix3d::Identity();
  const MapError e = mapError(map, {wall, post});
  const auto& lines = e.per_class[static_cast<int>(LandmarkClass::line)];
  EXPECT_EQ(lines.landmarks, 2);
  EXPECT_EQ(lines.matched, 2);
  EXPECT_NEAR(lines.mean_abs_error(1), 0.01, 1e-12);
  EXPECT_NEAR(lines.nees, 0.01 * 0.01 / 1e-4 / 2, 1e-9);
  const auto& circles = e.per_class[static_cast<int>(LandmarkClass::circle)];
  EXPECT_EQ(circles.matched, 1);
  EXPECT_NEAR(circles.mean_abs_error(0), 0.02, 1e-12);
  EXPECT_EQ(countDuplicates(map, AssociationParams()), 1);  // the second wall
}

TEST(LandmarkSlam, TheEkfMergesTwoLandmarksIntoOne) {
  // A corner entered twice from two sightings 2 cm apart: the joint test sees one landmark,
  // the merge makes both estimates equal, between the two, and more certain than either.
  EkfBackend ekf;
  ekf.start(Pose(0.5, -0.2, 0.3), Eigen::Matrix3d::Zero());
  Observation o;
  o.cls = LandmarkClass::real_corner;
  o.R.topLeftCorner<2, 2>() = 1e-4 * Eigen::Matrix2d::Identity();
  o.z = Eigen::Vector3d(2.0, 0.5, 0.0);
  o.p0 = o.p1 = o.z.head<2>();
  const int a = ekf.add(o);
  o.z.head<2>() += Eigen::Vector2d(0.02, 0.0);
  const int b = ekf.add(o);
  EXPECT_TRUE(ekf.mergesLandmarks());
  EXPECT_NEAR(ekf.landmarkDistance(a, b), 0.02 * 0.02 / 2e-4, 1e-9);  // pose known: R + R
  const Eigen::Vector3d la = ekf.landmark(a), lb = ekf.landmark(b);
  ASSERT_TRUE(ekf.merge(a, b));
  EXPECT_NEAR((ekf.landmark(a) - ekf.landmark(b)).head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR((ekf.landmark(a) - 0.5 * (la + lb)).head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(ekf.landmarkCovariance(a).trace(), 1e-4, 1e-12);  // half of 2e-4
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(ekf.landmarkCovariance(a))
                .eigenvalues()
                .minCoeff(),
            0.0);
}

TEST(LandmarkSlam, TheEkfMergesTwoCirclesIntoOne) {
  // As above with all three of a circle's parameters: centre and radius become the mean of
  // the two, each variance half of one sighting's.
  EkfBackend ekf;
  ekf.start(Pose(0.5, -0.2, 0.3), Eigen::Matrix3d::Zero());
  Observation o;
  o.cls = LandmarkClass::circle;
  o.R = 1e-4 * Eigen::Matrix3d::Identity();
  o.z = Eigen::Vector3d(2.0, 0.5, 0.25);
  o.p0 = o.p1 = o.z.head<2>();
  const int a = ekf.add(o);
  o.z += Eigen::Vector3d(0.02, 0.0, 0.01);
  const int b = ekf.add(o);
  EXPECT_NEAR(ekf.landmarkDistance(a, b), (0.02 * 0.02 + 0.01 * 0.01) / 2e-4, 1e-9);
  const Eigen::Vector3d la = ekf.landmark(a), lb = ekf.landmark(b);
  ASSERT_TRUE(ekf.merge(a, b));
  EXPECT_NEAR((ekf.landmark(a) - ekf.landmark(b)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((ekf.landmark(a) - 0.5 * (la + lb)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(ekf.landmarkCovariance(a).trace(), 1.5e-4, 1e-12);  // 3 x half of 1e-4
  EXPECT_NEAR(ekf.landmarkCovariance(a)(2, 2), 0.5e-4, 1e-12);
}

TEST(LandmarkSlam, TheEkfUpdateIsTheDenseJosephForm) {
  // The filter keeps one triangle of its covariance: after predictions, additions and a joint
  // update of corners and circles, state and covariance equal the textbook EKF's on the full
  // matrices.
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  EkfBackend ekf(false);
  ekf.start(Pose(0.3, -0.1, 0.2), 1e-4 * Eigen::Matrix3d::Identity());
  std::vector<Observation> seen;
  std::vector<int> ids;
  for (int k = 0; k < 7; ++k) {
    Observation o;
    o.cls = k % 3 == 2 ? LandmarkClass::circle : LandmarkClass::real_corner;
    const int dim = o.dim();
    const Eigen::MatrixXd A = Eigen::MatrixXd::Random(dim, dim) * 0.02;
    o.R.topLeftCorner(dim, dim) = A * A.transpose() + 1e-4 * Eigen::MatrixXd::Identity(dim, dim);
    o.z = Eigen::Vector3d(1.0 + k, 0.5 * g(rng), 0.3);
    o.p0 = o.p1 = o.z.head<2>();
    ids.push_back(ekf.add(o));
    seen.push_back(o);
    ekf.predict(OdometryStep{0.05, 0.2, -0.03}, 1e-3 * Eigen::Matrix3d::Identity());
  }
  const Eigen::MatrixXd P = ekf.jointCovariance(ids);
  const Pose pose = ekf.pose();
  const int n = static_cast<int>(P.rows());
  Eigen::VectorXd x(n);
  x.head<3>() = pose;
  int m = 0, r = 3;
  for (int id : ids) {
    const int dim = dimension(seen[id].cls);
    x.segment(r, dim) = ekf.landmark(id).head(dim);
    r += dim, m += dim;
  }
  // Observe every landmark again, a little off its prediction.
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, n), R = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd v(m);
  std::vector<Observation> again = seen;
  r = 0;
  int col = 3;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    Observation& o = again[k];
    const int dim = o.dim();
    Eigen::Vector3d h;
    Eigen::Matrix3d hx, hl;
    predictObservation(o.cls, pose, ekf.landmark(ids[k]), h, &hx, &hl);
    o.z = h;
    o.z.head(dim) += Eigen::Vector3d(0.01 * g(rng), 0.01 * g(rng), 0.01 * g(rng)).head(dim);
    v.segment(r, dim) = innovation(o.cls, o.z, h).head(dim);
    H.block(r, 0, dim, 3) = hx.topRows(dim);
    H.block(r, col, dim, dim) = hl.topLeftCorner(dim, dim);
    R.block(r, r, dim, dim) = o.R.topLeftCorner(dim, dim);
    r += dim, col += dim;
  }
  const Eigen::MatrixXd S = H * P * H.transpose() + R;
  const Eigen::MatrixXd K = P * H.transpose() * S.inverse();
  const Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(n, n) - K * H;
  const Eigen::MatrixXd P1 = IKH * P * IKH.transpose() + K * R * K.transpose();
  const Eigen::VectorXd x1 = x + K * v;
  ekf.update(again, ids);
  const Eigen::MatrixXd got = ekf.jointCovariance(ids);
  EXPECT_LT((got - P1).cwiseAbs().maxCoeff(), 1e-12 * P1.cwiseAbs().maxCoeff());
  EXPECT_EQ((got - got.transpose()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((ekf.pose() - x1.head<3>()).norm(), 1e-12);
  r = 3;
  for (int id : ids) {
    const int dim = dimension(seen[id].cls);
    EXPECT_LT((ekf.landmark(id).head(dim) - x1.segment(r, dim)).norm(), 1e-12);
    r += dim;
  }
}

TEST(MapQuality, ADuplicateOverlapsAndAgreesWithinBothCovariances) {
  // The rule by which the map is scored and by which the EKF keeps a landmark it holds out of
  // the map: a wall and pieces of it or of a neighbour, each known to 1 cm and 0.6 deg.
  MapLandmark wall;
  wall.cls = LandmarkClass::line;
  wall.mean = Eigen::Vector3d(kPi / 2, 2.0, 0.0);
  wall.e0 = {0, 2}, wall.e1 = {4, 2};
  const Eigen::MatrixXd C = Eigen::Vector2d(1e-4, 1e-4).asDiagonal();
  auto piece = [&](double d, double x0, double x1) {
    MapLandmark l = wall;
    l.mean.y() = d;
    l.e0 = {x0, d}, l.e1 = {x1, d};
    return l;
  };
  const AssociationParams p;
  const double gate = gateThreshold(2, p.gate_probability);
  // 1 cm off over the same stretch: Mahalanobis 0.01^2 / 2e-4 = 0.5.
  EXPECT_NEAR(duplicateDistance(wall, C, piece(2.01, 1, 3), C, p), 0.5, 1e-9);
  EXPECT_GT(duplicateDistance(wall, C, piece(2.10, 1, 3), C, p), gate);         // a wall 10 cm away
  EXPECT_TRUE(std::isinf(duplicateDistance(wall, C, piece(2.0, 5, 7), C, p)));  // further along
  MapLandmark post;
  post.cls = LandmarkClass::circle;
  post.mean = Eigen::Vector3d(1, 2, 0.2);
  post.e0 = post.e1 = {1, 2};
  EXPECT_TRUE(std::isinf(duplicateDistance(wall, C, post, 1e-4 * Eigen::Matrix3d::Identity(), p)));
}

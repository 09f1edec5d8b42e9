// SPDX-License-Identifier: BSD-3-Clause
// Scan-matched motion: the relative prediction against the odometry model's, the fusion of a
// match with odometry (exact on constructed cases, consistent by Monte Carlo), its gates, ICP on
// simulated scans, and landmark SLAM on the floor scene with ICP as its motion.
#include <cmath>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "scanfeat/landmarks/scan_extractor.h"
#include "scanfeat/simulation/scenes.h"
#include "scanfeat/simulation/simulator.h"
#include "scanfeat/slam/ekf_slam.h"
#include "scanfeat/slam/graph_slam.h"
#include "scanfeat/slam/icp_odometry.h"
#include "scanfeat/slam/landmark_slam.h"
#include "scanfeat/slam/scan_matched_odometry.h"
#include "scanfeat/slam/trajectory_error.h"
#include "floor_scans.h"

using namespace scanfeat;
using namespace scanfeat::slam;

namespace {

// A sample of N(0, cov).
Eigen::Vector3d sample(const Eigen::Matrix3d& cov, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  const Eigen::Matrix3d l = cov.llt().matrixL();
  return l * Eigen::Vector3d(g(rng), g(rng), g(rng));
}

}  // namespace

TEST(ScanMatchedOdometry, ComposeJacobiansMatchFiniteDifferences) {
  const Pose a(1.0, -2.0, 0.7), b(0.4, 0.3, -0.5);
  Eigen::Matrix3d da, db;
  compose(a, b, &da, &db);
  const double h = 1e-6;
  for (int j = 0; j < 3; ++j) {
    Pose a1 = a, a2 = a, b1 = b, b2 = b;
    a1(j) += h, a2(j) -= h, b1(j) += h, b2(j) -= h;
    Eigen::Vector3d ca = compose(a1, b) - compose(a2, b), cb = compose(a, b1) - compose(a, b2);
    ca.z() = wrapAngle(ca.z()), cb.z() = wrapAngle(cb.z());
    EXPECT_LT((da.col(j) - ca / (2 * h)).norm(), 1e-8);
    EXPECT_LT((db.col(j) - cb / (2 * h)).norm(), 1e-8);
  }
}

TEST(ScanMatchedOdometry, TheRelativePredictionIsTheOdometryModelsOnItsOwnTerms) {
  // The same step given as (rot1, trans, rot2) with its covariance, or as a relative pose with
  // that covariance carried over: the same pose and pose covariance from both back ends.
  const OdometryStep step{0.3, 0.8, -0.2};
  const OdometryNoise noise;
  const Pose start(1.0, 2.0, 0.4);
  const Eigen::Matrix3d cov0 = Eigen::Vector3d(0.01, 0.02, 0.003).asDiagonal();
  for (int backend = 0; backend < 2; ++backend) {
    std::unique_ptr<Backend> a, b;
    if (backend == 0)
      a.reset(new EkfBackend()), b.reset(new EkfBackend());
    else
      a.reset(new GraphBackend()), b.reset(new GraphBackend());
    a->start(start, cov0), b->start(start, cov0);
    a->predict(step, stepCovariance(step, noise));
    b->predictRelative(applyStep(Pose::Zero(), step), relativePoseCovariance(step, noise));
    EXPECT_LT((a->pose() - b->pose()).norm(), 1e-12) << backend;
    EXPECT_LT((a->poseCovariance() - b->poseCovariance()).norm(), 1e-12) << backend;
  }
}

TEST(ScanMatchedOdometry, AnAgreeingMatchIsFusedByTheCovariances) {
  const OdometryNoise odo;
  ScanMatchParams p;
  const Pose od(0.5, 0.05, 0.2);
  ScanMatch m;
  m.delta = Pose(0.52, 0.04, 0.19);
  m.converged = true;
  m.inlier_share = 0.9;
  const MotionEstimate e = scanMatchedStep(od, odo, m, p);
  ASSERT_TRUE(e.scan_matched);
  // The information-weighted mean: odometry's covariance is full rank on this step.
  const Eigen::Matrix3d so = relativePoseCovariance(odometryStep(Pose::Zero(), od), odo);
  const Eigen::Matrix3d sm = p.noise.covariance(m.delta);
  const Eigen::Matrix3d sf = (so.inverse() + sm.inverse()).inverse();
  const Eigen::Vector3d xf = sf * (so.inverse() * od + sm.inverse() * m.delta);
  EXPECT_LT((e.delta - xf).norm(), 1e-12);
  EXPECT_LT((e.cov - sf).norm(), 1e-12 * sf.norm());
  // The match is far more certain of the heading than odometry (0.6 against 1.5 degrees): the
  // fused heading is nearly the match's.
  EXPECT_NEAR(e.delta.z(), m.delta.z(), 0.2 * std::abs(m.delta.z() - od.z()));
}

TEST(ScanMatchedOdometry, AMatchOutsideTheGatesIsNotUsed) {
  const OdometryNoise odo;
  ScanMatchParams p;
  const Pose od(0.5, 0.05, 0.2);
  const Eigen::Matrix3d so = relativePoseCovariance(odometryStep(Pose::Zero(), od), odo);
  ScanMatch m;
  m.delta = Pose(0.5, 0.05, 0.2 + deg2rad(30.0));  // odometry cannot have turned 30 deg more
  m.converged = true;
  m.inlier_share = 0.9;
  for (int c = 0; c < 4; ++c) {
    ScanMatch k = m;
    if (c == 1) k.delta.z() = 0.2, k.inlier_share = 0.5;  // agrees, too few inliers
    if (c == 2) k.delta.z() = 0.2, k.converged = false;
    if (c == 3) k.delta.z() = 0.2, k.delta.x() = std::nan("");
    const MotionEstimate e = scanMatchedStep(od, odo, k, p);
    EXPECT_FALSE(e.scan_matched) << c;
    EXPECT_LT((e.delta - od).norm(), 1e-15) << c;
    EXPECT_LT((e.cov - so).norm(), 1e-15) << c;
  }
  // On the spot (no translation), odometry's covariance is singular across the step; a match
  // is still fused, and the result is finite and symmetric.
  ScanMatch spot = m;
  spot.delta = Pose(0.004, -0.003, 0.101);
  const MotionEstimate e = scanMatchedStep(Pose(0.0, 0.0, 0.1), odo, spot, p);
  EXPECT_TRUE(e.scan_matched);
  EXPECT_TRUE(e.cov.allFinite());
  EXPECT_LT((e.cov - e.cov.transpose()).norm(), 1e-15);
}

TEST(ScanMatchedOdometry, TheFusedStepIsConsistent) {
  // Odometry and match drawn from their models around a true step: the fused step's NEES/dof is
  // 1, and it is more certain than either. Both covariances are evaluated at the measured steps,
  // as an estimator must; so that this tests the fusion and not how far the models' variances
  // move with the step, odometry's noise is its constant floor and the step is long and
  // straight.
  OdometryNoise odo;
  odo.a1 = odo.a2 = odo.a3 = odo.a4 = 0.0;
  odo.min_rot_var = std::pow(deg2rad(2.0), 2), odo.min_trans_var = 0.05 * 0.05;
  ScanMatchParams p;
  p.gate_probability = 0.999999;  // keep the gate from trimming the tails
  std::mt19937_64 rng(11);
  const Pose truth(2.0, 0.0, 0.0);
  const Eigen::Matrix3d so = relativePoseCovariance(odometryStep(Pose::Zero(), truth), odo);
  const Eigen::Matrix3d sm = p.noise.covariance(truth);
  double nees = 0.0;
  const int n = 20000;
  int fused = 0;
  for (int k = 0; k < n; ++k) {
    ScanMatch m;
    m.delta = truth + sample(sm, rng);
    m.converged = true, m.inlier_share = 1.0;
    const MotionEstimate e = scanMatchedStep(truth + sample(so, rng), odo, m, p);
    if (!e.scan_matched) continue;  // odometry far out, at a step its model has as shorter
    ++fused;
    Eigen::Vector3d err = e.delta - truth;
    err.z() = wrapAngle(err.z());
    nees += err.dot(e.cov.ldlt().solve(err));
    EXPECT_LT(e.cov.trace(), std::min(so.trace(), sm.trace()));
  }
  EXPECT_GT(fused, n * 0.999);
  EXPECT_NEAR(nees / fused / 3.0, 1.0, 0.05);
}

TEST(ScanMatchedOdometry, NoiseIsParsedAndChecked) {
  ScanMatchNoise n;
  EXPECT_TRUE(parseScanMatchNoise("0.02,0.04,0.5,0.01", n).ok());
  EXPECT_DOUBLE_EQ(n.xy_floor, 0.02);
  EXPECT_DOUBLE_EQ(n.theta_floor, deg2rad(0.5));
  const Eigen::Matrix3d c = n.covariance(Pose(0.3, 0.4, -0.2));
  EXPECT_NEAR(c(0, 0), 0.02 * 0.02 + 0.04 * 0.04 * 0.25, 1e-15);
  EXPECT_NEAR(c(2, 2), std::pow(deg2rad(0.5), 2) + 0.01 * 0.01 * 0.04, 1e-15);
  EXPECT_NEAR(c(0, 1), 0.0, 1e-15);
  for (const char* bad :
       {"0.02,0.04,0.5", "0,0.04,0.5,0.01", "0.02,-1,0.5,0.01", "a,b,c,d", "0.02,0.04,0.5,0.01,3"})
    EXPECT_FALSE(parseScanMatchNoise(bad, n).ok()) << bad;
  ScanMatchParams p;
  EXPECT_TRUE(p.validate().ok());
  p.min_inlier_share = 1.5;
  EXPECT_FALSE(p.validate().ok());
  p.min_inlier_share = 0.6, p.gate_probability = 1.0;
  EXPECT_FALSE(p.validate().ok());
}

using scanfeat::testing::FloorScans;
using scanfeat::testing::floorScans;

TEST(ScanMatchedOdometry, IcpRecoversTheStepsOfNoiseFreeScans) {
  // Noise-free scans of the floor scene, ICP seeded by the true step moved by 5 cm and turned by
  // 2 degrees. The heading comes back to within 0.3 deg on most steps and 0.75 deg on all. The
  // position does not always: along a corridor, whose walls do not fix it, the seed's 5 cm stay.
  const FloorScans f = floorScans(0.0, 1, 60);
  IcpOdometry icp;
  icp.start(f.points[0], f.truth[0]);
  int heading_good = 0;
  double inliers = 0.0;
  for (std::size_t k = 1; k < f.points.size(); ++k) {
    const Pose truth = between(f.truth[k - 1], f.truth[k]);
    icp.next(f.points[k], truth + Pose(0.05, 0.0, deg2rad(2.0)));
    ASSERT_TRUE(icp.lastMatched());
    Eigen::Vector3d e = icp.lastStep() - truth;
    e.z() = wrapAngle(e.z());
    heading_good += std::abs(e.z()) < deg2rad(0.3);
    EXPECT_LT(std::abs(e.z()), deg2rad(0.75)) << k;
    EXPECT_LT(e.head<2>().norm(), 0.06) << k;
    inliers += icp.lastInlierShare();
  }
  const int steps = static_cast<int>(f.points.size()) - 1;
  EXPECT_GE(heading_good, 0.85 * steps);
  EXPECT_GT(inliers / steps, 0.9);
  // A match stopped short of the alignment (one iteration from 20 degrees off) leaves most
  // points without a partner.
  IcpParams one;
  one.max_iterations = 1;
  IcpOdometry short_match(one);
  short_match.start(f.points[0], f.truth[0]);
  short_match.next(f.points[0], Pose(0.0, 0.0, deg2rad(20.0)));
  EXPECT_LT(short_match.lastInlierShare(), 0.5);
}

TEST(ScanMatchedOdometry, LandmarkSlamOnScanMatchedStepsBeatsOdometryOnTheFloorScene) {
  // 1 cm range noise, odometry noise (0.01, 0.001, 0.01, 0.001), seed 1: ICP's steps fused with
  // odometry as the EKF's motion. The bounds of odometry alone (the acceptance); the
  // pose NEES checks that the match noise's defaults are honest here too.
  const int scans = 554;
  const FloorScans f = floorScans(0.01, 1, scans);
  const OdometryNoise noise;
  OdometrySynthesizer synth(noise, 1);
  LandmarkSlam slam;
  IcpOdometry icp;
  ScanMatchParams match;
  std::vector<Pose> odometry;
  std::vector<Eigen::Matrix3d> cov;
  int fused = 0;
  Pose last = Pose::Zero();
  for (std::size_t k = 0; k < f.points.size(); ++k) {
    const Pose odo = synth.next(f.truth[k]);
    ScanUpdate up;
    if (k == 0) {
      slam.start(f.truth[0]);
      slam.addScan(OdometryStep(), f.landmarks[0], up);
      icp.start(f.points[0], f.truth[0]);
    } else {
      const Pose delta = between(last, odo);
      icp.next(f.points[k], delta);
      const MotionEstimate e = scanMatchedStep(delta, noise, lastMatch(icp), match);
      fused += e.scan_matched;
      slam.addScan(e.delta, e.cov, f.landmarks[k], up);
    }
    last = odo;
    odometry.push_back(odo);
    cov.push_back(up.cov);
  }
  slam.finish();
  const std::vector<Pose> est = slam.trajectory();
  const TrajectoryError e = trajectoryError(est, f.truth);
  const TrajectoryError o = trajectoryError(odometry, f.truth);
  EXPECT_GT(fused, 0.9 * (f.points.size() - 1));
  EXPECT_LT(e.ate_position, 0.10);
  EXPECT_LT(e.ate_position, 0.10 * o.ate_position);
  const double nees = poseNees(est, cov, f.truth);
  EXPECT_GT(nees, 0.5);
  EXPECT_LT(nees, 1.5);
}

// SPDX-License-Identifier: BSD-3-Clause
// The trajectory smoother: exact recovery from a drifted start on noise-free steps and
// observations, a merged landmark's observations counted as the kept one's, a wrong pairing
// outweighed by the robust loss, and parameter validation.
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "scanfeat/slam/trajectory_error.h"
#include "scanfeat/slam/trajectory_smoother.h"

using namespace scanfeat;
using namespace scanfeat::slam;

namespace {

// A loop around a 6 x 4 m room: poses every 0.5 m along its middle, the room's four walls as
// lines and its corners and two posts as points.
struct Room {
  std::vector<Pose> poses;
  std::vector<Eigen::Vector3d> landmarks;
  std::vector<LandmarkClass> classes;
};

Room room() {
  Room r;
  const double xs[] = {1, 5, 5, 1}, ys[] = {1, 1, 3, 3};
  for (int side = 0; side < 4; ++side) {
    const Eigen::Vector2d a(xs[side], ys[side]), b(xs[(side + 1) % 4], ys[(side + 1) % 4]);
    const double heading = std::atan2(b.y() - a.y(), b.x() - a.x());
    const int steps = static_cast<int>(std::lround((b - a).norm() / 0.5));
    for (int k = 0; k < steps; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / steps);
      r.poses.emplace_back(p.x(), p.y(), heading);
    }
  }
  // Walls x = 0, x = 6, y = 0, y = 4 in the world form (theta, d >= 0).
  r.landmarks = {Eigen::Vector3d(kPi, 0, 0), Eigen::Vector3d(0, 6, 0),
                 Eigen::Vector3d(-kPi / 2, 0, 0), Eigen::Vector3d(kPi / 2, 4, 0)};
  r.landmarks[0] = normaliseLine(r.landmarks[0]);
  r.landmarks[2] = normaliseLine(r.landmarks[2]);
  for (int k = 0; k < 4; ++k) r.classes.push_back(LandmarkClass::line);
  const double px[] = {0, 6, 6, 0, 2.5, 3.5}, py[] = {0, 0, 4, 4, 2, 2};
  for (int k = 0; k < 6; ++k) {
    r.landmarks.emplace_back(px[k], py[k], 0);
    r.classes.push_back(k < 4 ? LandmarkClass::real_corner : LandmarkClass::edge);
  }
  return r;
}

Observation observe(const Room& r, int pose, int id) {
  Observation o;
  o.cls = r.classes[id];
  predictObservation(o.cls, r.poses[pose], r.landmarks[id], o.z);
  o.R = Eigen::Matrix3d::Zero();
  o.R.topLeftCorner<2, 2>() = o.cls == LandmarkClass::line
                                  ? Eigen::Vector2d(1e-4, 1e-4).asDiagonal().toDenseMatrix()
                                  : Eigen::Vector2d(4e-4, 4e-4).asDiagonal().toDenseMatrix();
  return o;
}

// Every step and every landmark seen from every pose, exactly; `observe_as[id]` names the id an
// observation of landmark id is paired with.
void record(const Room& r, TrajectorySmoother& s, const std::vector<int>& observe_as) {
  s.start();
  for (std::size_t k = 0; k < r.poses.size(); ++k) {
    if (k > 0)
      s.addMotion(between(r.poses[k - 1], r.poses[k]),
                  Eigen::Vector3d(4e-4, 4e-4, 1e-4).asDiagonal());
    for (std::size_t id = 0; id < r.landmarks.size(); ++id)
      s.addObservation(observe(r, static_cast<int>(k), static_cast<int>(id)), observe_as[id]);
  }
}

// The true poses drifted as a filter's would be before a loop closes: a heading error that grows
// along the path, and the landmarks off by centimetres.
std::vector<Pose> drifted(const Room& r) {
  std::vector<Pose> out;
  Pose p = r.poses.front();
  out.push_back(p);
  for (std::size_t k = 1; k < r.poses.size(); ++k) {
    Pose step = between(r.poses[k - 1], r.poses[k]);
    step.z() += 0.01;
    step.x() *= 1.03;
    p = compose(p, step);
    out.push_back(p);
  }
  return out;
}

std::vector<Eigen::Vector3d> offLandmarks(const Room& r) {
  std::vector<Eigen::Vector3d> out = r.landmarks;
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].x() += 0.02 * std::cos(static_cast<double>(k));
    out[k].y() += 0.03 * std::sin(static_cast<double>(k));
  }
  return out;
}

std::vector<int> identity(std::size_t n) {
  std::vector<int> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = static_cast<int>(k);
  return v;
}

}  // namespace

TEST(TrajectorySmoother, RecoversTheTrueTrajectoryFromADriftedStart) {
  const Room r = room();
  TrajectorySmoother s;
  record(r, s, identity(r.landmarks.size()));
  ASSERT_EQ(s.poses(), static_cast<int>(r.poses.size()));
  const std::vector<Pose> start = drifted(r);
  ASSERT_GT(trajectoryError(start, r.poses).ate_position, 0.2);
  const std::vector<Pose> out = s.solve(start, offLandmarks(r), r.classes);
  ASSERT_EQ(out.size(), r.poses.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    EXPECT_LT((out[k].head<2>() - r.poses[k].head<2>()).norm(), 1e-6) << k;
    EXPECT_LT(std::fabs(wrapAngle(out[k].z() - r.poses[k].z())), 1e-6) << k;
  }
}

TEST(TrajectorySmoother, AMergedLandmarksObservationsAreTheKeptOnes) {
  // Landmark 7 (a corner) observed as a second landmark, 10, which the filter later merged into
  // 7: the same solution as when it was always 7, whatever the dropped landmark's estimate.
  const Room r = room();
  std::vector<int> as = identity(r.landmarks.size());
  TrajectorySmoother direct;
  record(r, direct, as);
  as[7] = 10;
  TrajectorySmoother merged;
  record(r, merged, as);
  merged.mergeLandmarks(7, 10);
  const std::vector<Pose> start = drifted(r);
  std::vector<Eigen::Vector3d> lm = offLandmarks(r);
  std::vector<LandmarkClass> cls = r.classes;
  const std::vector<Pose> a = direct.solve(start, lm, cls);
  lm.emplace_back(40.0, -30.0, 0.0);  // landmark 10, far from anything
  cls.push_back(LandmarkClass::real_corner);
  const std::vector<Pose> b = merged.solve(start, lm, cls);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_LT((a[k] - b[k]).norm(), 1e-9) << k;
}

TEST(TrajectorySmoother, AnObservationGivenLaterCountsAtItsPose) {
  // A landmark's sightings reach the smoother when the filter confirms it, scans later: the
  // same problem, and the same solution, as when each came with its pose.
  const Room r = room();
  TrajectorySmoother direct;
  record(r, direct, identity(r.landmarks.size()));
  TrajectorySmoother late;
  late.start();
  for (std::size_t k = 1; k < r.poses.size(); ++k)
    late.addMotion(between(r.poses[k - 1], r.poses[k]),
                   Eigen::Vector3d(4e-4, 4e-4, 1e-4).asDiagonal());
  for (std::size_t k = 0; k < r.poses.size(); ++k)
    for (std::size_t id = 0; id < r.landmarks.size(); ++id)
      late.addObservation(observe(r, static_cast<int>(k), static_cast<int>(id)),
                          static_cast<int>(id), static_cast<int>(k));
  late.addObservation(observe(r, 0, 0), 0, late.poses());  // a pose not yet there: ignored
  const std::vector<Pose> a = direct.solve(drifted(r), offLandmarks(r), r.classes);
  const std::vector<Pose> b = late.solve(drifted(r), offLandmarks(r), r.classes);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_LT((a[k] - b[k]).norm(), 1e-9) << k;
}

TEST(TrajectorySmoother, TheRobustLossOutweighsAWrongPairing) {
  // From one pose a post is paired with the other post, 1 m away. Without a robust loss that
  // pulls the trajectory off by centimetres; with the default Cauchy loss it stays within 2 mm.
  const Room r = room();
  auto run = [&](const SmootherParams& p) {
    TrajectorySmoother s(p);
    s.start();
    for (std::size_t k = 0; k < r.poses.size(); ++k) {
      if (k > 0)
        s.addMotion(between(r.poses[k - 1], r.poses[k]),
                    Eigen::Vector3d(4e-4, 4e-4, 1e-4).asDiagonal());
      for (std::size_t id = 0; id < r.landmarks.size(); ++id) {
        int as = static_cast<int>(id);
        if (k == 6 && id == 8) as = 9;  // the wrong pairing
        s.addObservation(observe(r, static_cast<int>(k), static_cast<int>(id)), as);
      }
    }
    return trajectoryError(s.solve(drifted(r), offLandmarks(r), r.classes), r.poses);
  };
  SmootherParams none;
  none.loss = "none";
  EXPECT_GT(run(none).ate_position, 0.01);
  EXPECT_LT(run(SmootherParams()).ate_position, 0.002);
}

TEST(TrajectorySmoother, RefusesInvalidParameters) {
  SmootherParams p;
  p.loss = "tukey";
  EXPECT_THROW(TrajectorySmoother{p}, std::invalid_argument);
  p = SmootherParams();
  p.loss_scale = 0;
  EXPECT_FALSE(p.validate().ok());
  p = SmootherParams();
  p.max_iterations = 0;
  EXPECT_FALSE(p.validate().ok());
}

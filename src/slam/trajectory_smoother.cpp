// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/slam/trajectory_smoother.h"

#include <algorithm>
#include <array>
#include <stdexcept>

#include <ceres/ceres.h>

#include "graph_residuals.h"

namespace scanfeat {
namespace slam {

Status SmootherParams::validate() const {
  auto bad = [](const char* what) { return Status::error(StatusCode::invalid_parameter, what); };
  if (const Status l = residuals::checkLoss(loss, loss_scale, "smoother"); !l.ok()) return l;
  if (max_iterations < 1) return bad("smoother: max_iterations must be >= 1");
  return Status::success();
}

TrajectorySmoother::TrajectorySmoother(const SmootherParams& params) : params_(params) {
  const Status s = params.validate();
  if (!s.ok()) throw std::invalid_argument(s.message);
}

void TrajectorySmoother::start() {
  motion_.clear();
  sightings_.clear();
  alias_.clear();
}

void TrajectorySmoother::addMotion(const Pose& delta, const Eigen::Matrix3d& delta_cov) {
  motion_.push_back({delta, delta_cov});
}

void TrajectorySmoother::addObservation(const Observation& obs, int landmark, int pose) {
  if (landmark < 0 || pose >= poses()) return;
  if (landmark >= static_cast<int>(alias_.size())) {
    const int old = static_cast<int>(alias_.size());
    alias_.resize(landmark + 1);
    for (int k = old; k <= landmark; ++k) alias_[k] = k;
  }
  sightings_.push_back({pose < 0 ? poses() - 1 : pose, landmark, obs});
}

void TrajectorySmoother::mergeLandmarks(int keep, int drop) {
  const int n = static_cast<int>(alias_.size());
  if (keep < 0 || drop < 0 || keep >= n || drop >= n || keep == drop) return;
  alias_[drop] = keep;
}

int TrajectorySmoother::resolve(int id) const {
  // Merges form chains (a kept landmark merged later into another); each step points at a
  // landmark merged after it, so the chain ends.
  while (alias_[id] != id) id = alias_[id];
  return id;
}

std::vector<Pose> TrajectorySmoother::solve(const std::vector<Pose>& initial,
                                            const std::vector<Eigen::Vector3d>& landmarks,
                                            const std::vector<LandmarkClass>& classes) const {
  const int n = std::min(poses(), static_cast<int>(initial.size()));
  if (n < 2) return std::vector<Pose>(initial.begin(), initial.begin() + n);
  ceres::Problem::Options po;
  po.enable_fast_removal = false;
  ceres::Problem problem(po);
  std::vector<std::array<double, 3>> x(n), l(landmarks.size());
  for (int k = 0; k < n; ++k) x[k] = {initial[k].x(), initial[k].y(), initial[k].z()};
  for (std::size_t k = 0; k < landmarks.size(); ++k)
    l[k] = {landmarks[k].x(), landmarks[k].y(), landmarks[k].z()};
  problem.AddParameterBlock(x[0].data(), 3);
  problem.SetParameterBlockConstant(x[0].data());  // the map's frame
  for (int k = 1; k < n; ++k)
    residuals::addOdometry(problem, x[k - 1].data(), x[k].data(), motion_[k - 1].delta,
                           motion_[k - 1].cov);
  const int m = static_cast<int>(std::min(landmarks.size(), classes.size()));
  for (const Sighting& s : sightings_) {
    const int id = resolve(s.landmark);
    if (s.pose >= n || id >= m || classes[id] != s.obs.cls) continue;
    residuals::addObservation(problem, s.obs, x[s.pose].data(), l[id].data(),
                              residuals::lossByName(params_.loss, params_.loss_scale));
  }
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  opt.max_num_iterations = params_.max_iterations;
  opt.num_threads = 1;
  opt.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);
  std::vector<Pose> out(n);
  for (int k = 0; k < n; ++k) out[k] = Pose(x[k][0], x[k][1], wrapAngle(x[k][2]));
  return out;
}

}  // namespace slam
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/slam/graph_slam.h"

#include <array>
#include <cmath>
#include <deque>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>

#include "graph_residuals.h"

namespace scanfeat {
namespace slam {

Status GraphParams::validate() const {
  auto bad = [](const char* what) { return Status::error(StatusCode::invalid_parameter, what); };
  if (optimise_every < 1) return bad("graph: optimise_every must be >= 1");
  if (window < 0) return bad("graph: window must be >= 0 (0 = all poses)");
  if (const Status l = residuals::checkLoss(loss, loss_scale, "graph"); !l.ok()) return l;
  if (max_iterations < 1) return bad("graph: max_iterations must be >= 1");
  return Status::success();
}

using residuals::wrap;

struct GraphBackend::Impl {
  GraphParams p;
  std::unique_ptr<ceres::Problem> problem;
  std::deque<std::array<double, 3>> poses, lms;  // parameter blocks (stable addresses)
  std::vector<LandmarkClass> cls;
  std::vector<Eigen::Matrix3d> lm_cov;
  std::vector<char> constant;
  Eigen::Matrix3d pose_cov = Eigen::Matrix3d::Zero();
  int since_solve = 0, solves = 0;
  double last_cost = 0.0;

  Pose pose(std::size_t k) const { return Pose(poses[k][0], poses[k][1], poses[k][2]); }
  // A new pose `next` after the last: its covariance moved by the motion Jacobian `fx` plus the
  // motion's `noise` (world frame), and the odometry factor of `delta` (the new pose in the last
  // one's frame) with covariance `rel`.
  void append(const Pose& next, const Eigen::Matrix3d& fx, const Eigen::Matrix3d& noise,
              const Pose& delta, const Eigen::Matrix3d& rel) {
    pose_cov = fx * pose_cov * fx.transpose() + noise;
    poses.push_back({next.x(), next.y(), next.z()});
    constant.push_back(0);
    residuals::addOdometry(*problem, poses[poses.size() - 2].data(), poses.back().data(), delta,
                           rel);
  }
  Eigen::Vector3d landmark(std::size_t k) const {
    Eigen::Vector3d l(lms[k][0], lms[k][1], lms[k][2]);
    return cls[k] == LandmarkClass::line ? normaliseLine(l) : l;
  }

  void observe(const Observation& o, int id) {
    residuals::addObservation(*problem, o, poses.back().data(), lms[id].data(),
                              residuals::lossByName(p.loss, p.loss_scale));
  }

  void solve(int iterations) {
    if (poses.size() < 2) return;
    if (p.window > 0) {
      const std::size_t first_free =
          poses.size() > static_cast<std::size_t>(p.window) ? poses.size() - p.window : 1;
      for (std::size_t k = 1; k < first_free; ++k)
        if (!constant[k]) problem->SetParameterBlockConstant(poses[k].data()), constant[k] = 1;
    }
    ceres::Solver::Options opt;
    opt.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    opt.max_num_iterations = iterations;
    opt.num_threads = 1;
    opt.logging_type = ceres::SILENT;
    opt.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(opt, problem.get(), &summary);
    last_cost = summary.final_cost;
    ++solves;
    for (std::size_t k = 0; k < lms.size(); ++k)
      if (cls[k] == LandmarkClass::line) lms[k][0] = wrap(lms[k][0]);
    for (auto& x : poses) x[2] = wrap(x[2]);
  }
};

GraphBackend::GraphBackend(const GraphParams& params) : impl_(new Impl) {
  const Status s = params.validate();
  if (!s.ok()) throw std::invalid_argument(s.message);
  impl_->p = params;
  start(Pose::Zero(), Eigen::Matrix3d::Zero());
}

GraphBackend::~GraphBackend() = default;

void GraphBackend::start(const Pose& pose, const Eigen::Matrix3d& cov) {
  Impl& im = *impl_;
  ceres::Problem::Options po;
  po.enable_fast_removal = false;
  im.problem.reset(new ceres::Problem(po));
  im.poses.clear(), im.lms.clear(), im.cls.clear(), im.lm_cov.clear(), im.constant.clear();
  im.poses.push_back({pose.x(), pose.y(), pose.z()});
  im.problem->AddParameterBlock(im.poses.back().data(), 3);
  im.problem->SetParameterBlockConstant(im.poses.back().data());  // the map's frame
  im.constant.push_back(1);
  im.pose_cov = cov;
  im.since_solve = im.solves = 0;
}

void GraphBackend::predict(const OdometryStep& step, const Eigen::Matrix3d& step_cov) {
  Impl& im = *impl_;
  Eigen::Matrix3d fx, fu;
  const Pose next = applyStep(im.pose(im.poses.size() - 1), step, &fx, &fu);
  Eigen::Matrix3d j;
  const Pose delta = applyStep(Pose::Zero(), step, nullptr, &j);
  im.append(next, fx, fu * step_cov * fu.transpose(), delta, j * step_cov * j.transpose());
}

void GraphBackend::predictRelative(const Pose& delta, const Eigen::Matrix3d& delta_cov) {
  Impl& im = *impl_;
  Eigen::Matrix3d fx, fd;
  const Pose next = compose(im.pose(im.poses.size() - 1), delta, &fx, &fd);
  im.append(next, fx, fd * delta_cov * fd.transpose(), delta, delta_cov);
}

Pose GraphBackend::pose() const { return impl_->pose(impl_->poses.size() - 1); }
Eigen::Matrix3d GraphBackend::poseCovariance() const { return impl_->pose_cov; }
Eigen::Vector3d GraphBackend::landmark(int id) const { return impl_->landmark(id); }
int GraphBackend::landmarks() const { return static_cast<int>(impl_->lms.size()); }
int GraphBackend::solves() const { return impl_->solves; }
double GraphBackend::lastCost() const { return impl_->last_cost; }

Eigen::MatrixXd GraphBackend::landmarkCovariance(int id) const {
  const int dim = dimension(impl_->cls[id]);
  return impl_->lm_cov[id].topLeftCorner(dim, dim);
}

Eigen::MatrixXd GraphBackend::jointCovariance(const std::vector<int>& ids) const {
  int n = 3;
  for (int id : ids) n += dimension(impl_->cls[id]);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  C.topLeftCorner<3, 3>() = impl_->pose_cov;
  int o = 3;
  for (int id : ids) {
    const int dim = dimension(impl_->cls[id]);
    C.block(o, o, dim, dim) = impl_->lm_cov[id].topLeftCorner(dim, dim);
    o += dim;
  }
  return C;
}

void GraphBackend::update(const std::vector<Observation>& obs, const std::vector<int>& ids) {
  Impl& im = *impl_;
  if (obs.empty()) return;
  for (std::size_t k = 0; k < obs.size(); ++k) im.observe(obs[k], ids[k]);
  // The latest pose, corrected by its observations with the map held where it is (the map's
  // uncertainty counted as noise), until the next solve.
  int m = 0;
  for (const auto& o : obs) m += o.dim();
  Eigen::MatrixXd H(m, 3), N = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd v(m);
  const Pose x = pose();
  int r = 0;
  for (std::size_t k = 0; k < obs.size(); ++k) {
    const Observation& o = obs[k];
    const int dim = o.dim();
    Eigen::Vector3d h;
    Eigen::Matrix3d hx, hl;
    predictObservation(o.cls, x, im.landmark(ids[k]), h, &hx, &hl);
    const Eigen::MatrixXd Hl = hl.topLeftCorner(dim, dim);
    H.middleRows(r, dim) = hx.topRows(dim);
    N.block(r, r, dim, dim) = o.R.topLeftCorner(dim, dim) +
                              Hl * im.lm_cov[ids[k]].topLeftCorner(dim, dim) * Hl.transpose();
    v.segment(r, dim) = innovation(o.cls, o.z, h).head(dim);
    // The landmark's covariance, fused with this sighting's (pose uncertainty included).
    const Eigen::MatrixXd sight = sightingCovariance(o, x, im.pose_cov).topLeftCorner(dim, dim);
    const Eigen::MatrixXd fused =
        (im.lm_cov[ids[k]].topLeftCorner(dim, dim).inverse() + sight.inverse()).inverse();
    if (fused.allFinite()) im.lm_cov[ids[k]].topLeftCorner(dim, dim) = fused;
    r += dim;
  }
  const Eigen::MatrixXd S = H * im.pose_cov * H.transpose() + N;
  Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return;
  const Eigen::MatrixXd K = llt.solve(H * im.pose_cov).transpose();  // 3 x m
  const Eigen::Vector3d dx = K * v;
  auto& last = im.poses.back();
  last[0] += dx.x(), last[1] += dx.y(), last[2] = wrapAngle(last[2] + dx.z());
  const Eigen::Matrix3d IKH = Eigen::Matrix3d::Identity() - K * H;
  im.pose_cov = IKH * im.pose_cov * IKH.transpose() + K * N * K.transpose();
}

bool GraphBackend::revisesObservations() const { return impl_->p.loss != "none"; }

int GraphBackend::add(const Observation& o) {
  Impl& im = *impl_;
  const int dim = o.dim();
  Eigen::Vector3d l;
  const Eigen::Matrix3d cov = sightingCovariance(o, pose(), im.pose_cov, &l);
  im.lms.push_back({l.x(), l.y(), l.z()});
  im.cls.push_back(o.cls);
  im.lm_cov.push_back(cov);
  const int id = static_cast<int>(im.lms.size()) - 1;
  im.problem->AddParameterBlock(im.lms.back().data(), dim);
  im.observe(o, id);
  return id;
}

bool GraphBackend::endScan() {
  Impl& im = *impl_;
  if (++im.since_solve < im.p.optimise_every) return false;
  im.since_solve = 0;
  im.solve(im.p.max_iterations);
  return true;
}

void GraphBackend::finish() { impl_->solve(5 * impl_->p.max_iterations); }

std::vector<Pose> GraphBackend::trajectory() const {
  std::vector<Pose> out;
  out.reserve(impl_->poses.size());
  for (std::size_t k = 0; k < impl_->poses.size(); ++k) out.push_back(impl_->pose(k));
  return out;
}

}  // namespace slam
}  // namespace scanfeat

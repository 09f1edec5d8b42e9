// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/slam/graph_slam.h"

#include <array>
#include <cmath>
#include <deque>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>

namespace scanfeat {
namespace slam {

Status GraphParams::validate() const {
  auto bad = [](const char* what) { return Status::error(StatusCode::invalid_parameter, what); };
  if (optimise_every < 1) return bad("graph: optimise_every must be >= 1");
  if (window < 0) return bad("graph: window must be >= 0 (0 = all poses)");
  if (loss != "none" && loss != "huber" && loss != "cauchy")
    return bad("graph: loss must be none, huber or cauchy");
  if (!(loss_scale > 0.0 && loss_scale < 1e3)) return bad("graph: loss scale must be in (0, 1000)");
  if (max_iterations < 1) return bad("graph: max_iterations must be >= 1");
  return Status::success();
}

namespace {

template <typename T>
T wrap(const T& a) {
  using std::atan2, std::cos, std::sin;
  return atan2(sin(a), cos(a));
}

// Odometry between consecutive poses: the relative pose in the first one's frame, whitened.
struct OdometryResidual {
  Eigen::Vector3d delta;
  Eigen::Matrix3d sqrt_info;
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    using std::cos, std::sin;
    const T c = cos(a[2]), s = sin(a[2]);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    Eigen::Matrix<T, 3, 1> e(c * dx + s * dy - T(delta.x()), -s * dx + c * dy - T(delta.y()),
                             wrap(b[2] - a[2] - T(delta.z())));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> out(r);
    out = sqrt_info.cast<T>() * e;
    return true;
  }
};

// An observation of a landmark from a pose, whitened by the observation's covariance; the same
// model as predictObservation (observation.h).
template <int D>
struct ObservationResidual {
  LandmarkClass cls;
  Eigen::Vector3d z;
  Eigen::Matrix<double, D, D> sqrt_info;
  template <typename T>
  bool operator()(const T* x, const T* l, T* r) const {
    using std::cos, std::sin;
    Eigen::Matrix<T, D, 1> e = Eigen::Matrix<T, D, 1>::Zero();
    if (cls == LandmarkClass::line) {
      T th = l[0] - x[2];
      T d = l[1] - x[0] * cos(l[0]) - x[1] * sin(l[0]);
      if (d < T(0)) th += T(kPi), d = -d;
      e(0) = wrap(T(z.x()) - th);
      e(1) = T(z.y()) - d;
    } else {
      const T c = cos(x[2]), s = sin(x[2]);
      const T dx = l[0] - x[0], dy = l[1] - x[1];
      e(0) = T(z.x()) - (c * dx + s * dy);
      e(1) = T(z.y()) - (-s * dx + c * dy);
      if constexpr (D == 3) e(2) = T(z.z()) - l[2];
    }
    Eigen::Map<Eigen::Matrix<T, D, 1>> out(r);
    out = sqrt_info.template cast<T>() * e;
    return true;
  }
};

// L^T with L L^T = cov^-1: r = L^T e has |r|^2 = e^T cov^-1 e.
template <int D>
Eigen::Matrix<double, D, D> sqrtInformation(const Eigen::Matrix<double, D, D>& cov) {
  const Eigen::Matrix<double, D, D> info = cov.inverse();
  Eigen::LLT<Eigen::Matrix<double, D, D>> llt(0.5 * (info + info.transpose()));
  return llt.matrixL().transpose();
}

}  // namespace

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
    // A step with no translation leaves its relative covariance singular: a small floor.
    auto* f =
        new OdometryResidual{delta, sqrtInformation<3>(rel + 1e-9 * Eigen::Matrix3d::Identity())};
    problem->AddResidualBlock(new ceres::AutoDiffCostFunction<OdometryResidual, 3, 3, 3>(f),
                              nullptr, poses[poses.size() - 2].data(), poses.back().data());
  }
  Eigen::Vector3d landmark(std::size_t k) const {
    Eigen::Vector3d l(lms[k][0], lms[k][1], lms[k][2]);
    return cls[k] == LandmarkClass::line ? normaliseLine(l) : l;
  }

  ceres::LossFunction* loss() const {
    if (p.loss == "huber") return new ceres::HuberLoss(p.loss_scale);
    if (p.loss == "cauchy") return new ceres::CauchyLoss(p.loss_scale);
    return nullptr;
  }

  void observe(const Observation& o, int id) {
    double* x = poses.back().data();
    double* l = lms[id].data();
    if (o.cls == LandmarkClass::circle) {
      auto* f = new ObservationResidual<3>{o.cls, o.z, sqrtInformation<3>(o.R)};
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<ObservationResidual<3>, 3, 3, 3>(f),
                                loss(), x, l);
    } else {
      const Eigen::Matrix2d r = o.R.topLeftCorner<2, 2>();
      auto* f = new ObservationResidual<2>{o.cls, o.z, sqrtInformation<2>(r)};
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<ObservationResidual<2>, 2, 3, 2>(f),
                                loss(), x, l);
    }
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

// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/slam/ekf_slam.h"

#include <Eigen/Cholesky>

namespace scanfeat {
namespace slam {

bool backendFromName(const std::string& name, BackendKind& out) {
  if (name == "ekf") return out = BackendKind::ekf, true;
  if (name == "graph") return out = BackendKind::graph, true;
  return false;
}

const char* toString(BackendKind k) { return k == BackendKind::graph ? "graph" : "ekf"; }

EkfBackend::EkfBackend() { start(Pose::Zero(), Eigen::Matrix3d::Zero()); }

void EkfBackend::start(const Pose& pose, const Eigen::Matrix3d& cov) {
  x_ = Eigen::VectorXd::Zero(64);
  x_.head<3>() = pose;
  buf_ = Eigen::MatrixXd::Zero(64, 64);
  n_ = 3;
  P() = Eigen::MatrixXd::Zero(3, 3);
  buf_.topLeftCorner<3, 3>() = cov;
  cls_.clear(), offset_.clear();
  trajectory_.assign(1, pose);
}

void EkfBackend::reserve(int n) {
  if (buf_.rows() >= n) return;
  const int cap = std::max<int>(n, 2 * static_cast<int>(buf_.rows()));
  Eigen::MatrixXd grown = Eigen::MatrixXd::Zero(cap, cap);
  grown.topLeftCorner(n_, n_) = P();
  buf_.swap(grown);
  x_.conservativeResize(cap);
}

void EkfBackend::predict(const OdometryStep& step, const Eigen::Matrix3d& step_cov) {
  Eigen::Matrix3d fx, fu;
  x_.head<3>() = applyStep(x_.head<3>(), step, &fx, &fu);
  auto P = this->P();
  const int m = n_ - 3;
  const Eigen::Matrix3d pxx = P.topLeftCorner<3, 3>();
  P.topLeftCorner<3, 3>() = fx * pxx * fx.transpose() + fu * step_cov * fu.transpose();
  if (m > 0) {
    const Eigen::MatrixXd pxl = fx * P.topRightCorner(3, m);
    P.topRightCorner(3, m) = pxl;
    P.bottomLeftCorner(m, 3) = pxl.transpose();
  }
  trajectory_.push_back(x_.head<3>());
}

Eigen::Vector3d EkfBackend::landmark(int id) const {
  Eigen::Vector3d l = Eigen::Vector3d::Zero();
  const int dim = dimension(cls_[id]);
  l.head(dim) = x_.segment(offset_[id], dim);
  return l;
}

Eigen::MatrixXd EkfBackend::landmarkCovariance(int id) const {
  const int dim = dimension(cls_[id]), o = offset_[id];
  return P().block(o, o, dim, dim);
}

Eigen::MatrixXd EkfBackend::jointCovariance(const std::vector<int>& ids) const {
  std::vector<int> idx = {0, 1, 2};
  for (int id : ids)
    for (int k = 0; k < dimension(cls_[id]); ++k) idx.push_back(offset_[id] + k);
  const int n = static_cast<int>(idx.size());
  const auto P = this->P();
  Eigen::MatrixXd C(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) C(i, j) = P(idx[i], idx[j]);
  return C;
}

void EkfBackend::update(const std::vector<Observation>& obs, const std::vector<int>& ids) {
  if (obs.empty()) return;
  int m = 0;
  for (const auto& o : obs) m += o.dim();
  auto P = this->P();
  const Pose pose = x_.head<3>();
  // H is zero but for the pose's columns and each landmark's: P H^T and H P H^T from blocks.
  Eigen::MatrixXd PHt = Eigen::MatrixXd::Zero(n_, m);
  Eigen::VectorXd v(m);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(m, m);
  std::vector<Eigen::Matrix3d> hxs(obs.size()), hls(obs.size());
  int r = 0;
  for (std::size_t k = 0; k < obs.size(); ++k) {
    const Observation& o = obs[k];
    const int dim = o.dim(), off = offset_[ids[k]];
    Eigen::Vector3d h;
    predictObservation(o.cls, pose, landmark(ids[k]), h, &hxs[k], &hls[k]);
    v.segment(r, dim) = innovation(o.cls, o.z, h).head(dim);
    R.block(r, r, dim, dim) = o.R.topLeftCorner(dim, dim);
    PHt.middleCols(r, dim).noalias() = P.leftCols(3) * hxs[k].topRows(dim).transpose();
    PHt.middleCols(r, dim).noalias() +=
        P.middleCols(off, dim) * hls[k].topLeftCorner(dim, dim).transpose();
    r += dim;
  }
  Eigen::MatrixXd S = R;
  r = 0;
  for (std::size_t k = 0; k < obs.size(); ++k) {
    const int dim = obs[k].dim(), off = offset_[ids[k]];
    S.middleRows(r, dim).noalias() += hxs[k].topRows(dim) * PHt.topRows(3);
    S.middleRows(r, dim).noalias() += hls[k].topLeftCorner(dim, dim) * PHt.middleRows(off, dim);
    r += dim;
  }
  S = 0.5 * (S + S.transpose()).eval();
  Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return;  // not an update a covariance can take
  const Eigen::MatrixXd K = llt.solve(PHt.transpose()).transpose();  // n x m
  x_.head(n_).noalias() += K * v;
  // Joseph form (I - KH) P (I - KH)^T + K R K^T, expanded with H P = PHt^T and
  // H P H^T + R = S: P + K A^T + A K^T with A = K S / 2 - P H^T. It stays symmetric and
  // positive semi-definite whatever the rounding in K.
  const Eigen::MatrixXd A = 0.5 * K * S - PHt;
  P.noalias() += K * A.transpose();
  P.noalias() += A * K.transpose();
  x_(2) = wrapAngle(x_(2));
  // A line keeps d >= 0 (theta turned by pi otherwise), and its angle wrapped.
  for (std::size_t id = 0; id < cls_.size(); ++id) {
    if (cls_[id] != LandmarkClass::line) continue;
    const int o = offset_[id];
    if (x_(o + 1) < 0.0) {
      x_(o) += kPi;
      x_(o + 1) = -x_(o + 1);
      P.row(o + 1) *= -1.0;
      P.col(o + 1) *= -1.0;
    }
    x_(o) = wrapAngle(x_(o));
  }
  trajectory_.back() = x_.head<3>();
}

int EkfBackend::add(const Observation& o) {
  const int dim = o.dim();
  Eigen::Vector3d l;
  Eigen::Matrix3d gx, gz;
  landmarkFromObservation(o.cls, x_.head<3>(), o.z, l, &gx, &gz);
  reserve(n_ + dim);
  const int off = n_;
  const Eigen::MatrixXd G = gx.topRows(dim);
  const Eigen::MatrixXd Gz = gz.topLeftCorner(dim, dim);
  // Cross-covariance with everything: G times the pose's rows.
  const Eigen::MatrixXd cross = G * buf_.topLeftCorner(3, n_);
  buf_.block(off, 0, dim, n_) = cross;
  buf_.block(0, off, n_, dim) = cross.transpose();
  buf_.block(off, off, dim, dim) = G * buf_.topLeftCorner(3, 3) * G.transpose() +
                                   Gz * o.R.topLeftCorner(dim, dim) * Gz.transpose();
  x_.segment(off, dim) = l.head(dim);
  n_ += dim;
  cls_.push_back(o.cls);
  offset_.push_back(off);
  return static_cast<int>(cls_.size()) - 1;
}

}  // namespace slam
}  // namespace scanfeat

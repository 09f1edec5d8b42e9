// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/slam/ekf_slam.h"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace scanfeat {
namespace slam {

bool backendFromName(const std::string& name, BackendKind& out) {
  if (name == "ekf") return out = BackendKind::ekf, true;
  if (name == "graph") return out = BackendKind::graph, true;
  return false;
}

const char* toString(BackendKind k) { return k == BackendKind::graph ? "graph" : "ekf"; }

EkfBackend::EkfBackend(bool first_estimates) : first_estimates_(first_estimates) {
  start(Pose::Zero(), Eigen::Matrix3d::Zero());
}

void EkfBackend::start(const Pose& pose, const Eigen::Matrix3d& cov) {
  x_ = Eigen::VectorXd::Zero(64);
  x_.head<3>() = pose;
  buf_ = Eigen::MatrixXd::Zero(64, 64);
  n_ = 3;
  P() = Eigen::MatrixXd::Zero(3, 3);
  buf_.topLeftCorner<3, 3>() = cov;
  cls_.clear(), offset_.clear(), first_.clear(), anchor_.clear();
  predicted_ = pose;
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

Eigen::MatrixXd EkfBackend::block(int r, int c, int dim) const {
  if (r == c) return buf_.block(r, r, dim, dim).selfadjointView<Eigen::Lower>();
  if (r > c) return buf_.block(r, c, dim, dim);
  return buf_.block(c, r, dim, dim).transpose();
}

Eigen::MatrixXd EkfBackend::columns(int c, int dim) const {
  Eigen::MatrixXd out(n_, dim);
  out.topRows(c) = buf_.block(c, 0, dim, c).transpose();
  out.middleRows(c, dim) = block(c, c, dim);
  const int below = n_ - c - dim;
  out.bottomRows(below) = buf_.block(c + dim, c, below, dim);
  return out;
}

void EkfBackend::predict(const OdometryStep& step, const Eigen::Matrix3d& step_cov) {
  Eigen::Matrix3d fx, fu;
  const Pose next = applyStep(x_.head<3>(), step, &fx, &fu);
  propagate(next, fx, fu * step_cov * fu.transpose());
}

void EkfBackend::predictRelative(const Pose& delta, const Eigen::Matrix3d& delta_cov) {
  Eigen::Matrix3d fx, fd;
  const Pose next = compose(Pose(x_.head<3>()), delta, &fx, &fd);
  propagate(next, fx, fd * delta_cov * fd.transpose());
}

void EkfBackend::propagate(const Pose& next, Eigen::Matrix3d fx, const Eigen::Matrix3d& noise) {
  if (first_estimates_) {
    // First-estimates Jacobian: the heading column from the two predicted positions, not from
    // the updated one, so that the filter gains no heading information it does not have.
    fx(0, 2) = -(next.y() - predicted_.y());
    fx(1, 2) = next.x() - predicted_.x();
  }
  predicted_ = next;
  x_.head<3>() = next;
  auto P = this->P();
  const int m = n_ - 3;
  const Eigen::Matrix3d pxx = block(0, 0, 3);
  P.topLeftCorner<3, 3>() = fx * pxx * fx.transpose() + noise;
  if (m > 0) P.bottomLeftCorner(m, 3) = P.bottomLeftCorner(m, 3) * fx.transpose();
  trajectory_.push_back(x_.head<3>());
}

Eigen::Vector3d EkfBackend::worldForm(int id, Eigen::Matrix2d* jacobian) const {
  Eigen::Vector3d l = Eigen::Vector3d::Zero();
  const int dim = dimension(cls_[id]);
  l.head(dim) = x_.segment(offset_[id], dim);
  if (jacobian) jacobian->setIdentity();
  if (cls_[id] != LandmarkClass::line) return l;
  // d = rho + n(theta) . anchor; then d >= 0.
  const Eigen::Vector2d& a = anchor_[id];
  const double c = std::cos(l.x()), s = std::sin(l.x());
  l.y() += c * a.x() + s * a.y();
  if (jacobian) (*jacobian)(1, 0) = -s * a.x() + c * a.y();
  bool flipped = false;
  l = normaliseLine(l, &flipped);
  if (flipped && jacobian) jacobian->row(1) *= -1.0;
  return l;
}

Eigen::Vector3d EkfBackend::landmark(int id) const { return worldForm(id); }

Eigen::MatrixXd EkfBackend::landmarkCovariance(int id) const {
  const int dim = dimension(cls_[id]), o = offset_[id];
  if (cls_[id] != LandmarkClass::line) return block(o, o, dim);
  Eigen::Matrix2d j;
  worldForm(id, &j);
  return j * block(o, o, 2) * j.transpose();
}

Eigen::MatrixXd EkfBackend::jointCovariance(const std::vector<int>& ids) const {
  std::vector<int> idx = {0, 1, 2};
  for (int id : ids)
    for (int k = 0; k < dimension(cls_[id]); ++k) idx.push_back(offset_[id] + k);
  const int n = static_cast<int>(idx.size());
  Eigen::MatrixXd C(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) C(i, j) = cov(idx[i], idx[j]);
  // Lines to their world form: T C T^T with T the identity but for each line's 2 x 2 block.
  int r = 3;
  for (int id : ids) {
    const int dim = dimension(cls_[id]);
    if (cls_[id] == LandmarkClass::line) {
      Eigen::Matrix2d j;
      worldForm(id, &j);
      C.middleRows(r, 2) = (j * C.middleRows(r, 2)).eval();
      C.middleCols(r, 2) = (C.middleCols(r, 2) * j.transpose()).eval();
    }
    r += dim;
  }
  return C;
}

void EkfBackend::update(const std::vector<Observation>& obs, const std::vector<int>& ids) {
  if (obs.empty()) return;
  int m = 0;
  for (const auto& o : obs) m += o.dim();
  const Eigen::MatrixXd pose_cols = columns(0, 3);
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
    Eigen::Vector3d h, l = Eigen::Vector3d::Zero();
    l.head(dim) = x_.segment(off, dim);
    const Eigen::Vector2d& a = anchor_[ids[k]];
    predictObservation(o.cls, pose, l, h, &hxs[k], &hls[k], a);
    if (first_estimates_) {
      // Jacobians at the predicted pose and the landmark's first estimate, on the same side of
      // the line as the prediction.
      Eigen::Vector3d hf;
      predictObservation(o.cls, predicted_, first_[ids[k]], hf, &hxs[k], &hls[k], a);
      if (o.cls == LandmarkClass::line && std::abs(wrapAngle(hf.x() - h.x())) > kPi / 2) {
        hxs[k].row(1) *= -1.0;
        hls[k].row(1) *= -1.0;
      }
    }
    v.segment(r, dim) = innovation(o.cls, o.z, h).head(dim);
    R.block(r, r, dim, dim) = o.R.topLeftCorner(dim, dim);
    PHt.middleCols(r, dim).noalias() = pose_cols * hxs[k].topRows(dim).transpose();
    PHt.middleCols(r, dim).noalias() +=
        columns(off, dim) * hls[k].topLeftCorner(dim, dim).transpose();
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
  applyUpdate(v, PHt, S);
}

bool EkfBackend::applyUpdate(const Eigen::VectorXd& v, const Eigen::MatrixXd& PHt,
                             const Eigen::MatrixXd& S) {
  Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return false;  // not an update a covariance can take
  const Eigen::MatrixXd K = llt.solve(PHt.transpose()).transpose();  // n x m
  x_.head(n_).noalias() += K * v;
  // Joseph form (I - KH) P (I - KH)^T + K R K^T, expanded with H P = PHt^T and
  // H P H^T + R = S: P + K A^T + A K^T with A = K S / 2 - P H^T. It stays symmetric and
  // positive semi-definite whatever the rounding in K.
  auto P = this->P();
  const Eigen::MatrixXd A = 0.5 * K * S - PHt;
  P.triangularView<Eigen::Lower>() += K * A.transpose();
  P.triangularView<Eigen::Lower>() += A * K.transpose();
  x_(2) = wrapAngle(x_(2));
  // A line's angle stays wrapped (its anchored offset may take either sign).
  for (std::size_t id = 0; id < cls_.size(); ++id)
    if (cls_[id] == LandmarkClass::line) x_(offset_[id]) = wrapAngle(x_(offset_[id]));
  trajectory_.back() = x_.head<3>();
  return true;
}

// The constraint h = world(drop) - world(keep) = 0: its innovation 0 - h, its Jacobians on the
// two landmarks' states (the rest of H is zero), and H P H^T from the four blocks of P.
void EkfBackend::differenceModel(int keep, int drop, Eigen::VectorXd& v, Eigen::MatrixXd& jk,
                                 Eigen::MatrixXd& jd, Eigen::MatrixXd& S) const {
  const int dim = dimension(cls_[keep]), ok = offset_[keep], od = offset_[drop];
  Eigen::Matrix2d jk2, jd2;
  const Eigen::Vector3d wk = worldForm(keep, &jk2), wd = worldForm(drop, &jd2);
  // Only a line's world form differs from its state (a circle has three parameters, beyond
  // the 2 x 2 Jacobian).
  jk = Eigen::MatrixXd::Identity(dim, dim);
  jd = Eigen::MatrixXd::Identity(dim, dim);
  if (cls_[keep] == LandmarkClass::line) jk = jk2, jd = jd2;
  v = (wk - wd).head(dim);
  if (cls_[keep] == LandmarkClass::line) v(0) = wrapAngle(v(0));
  const Eigen::MatrixXd Pkd = block(ok, od, dim);
  S = jd * block(od, od, dim) * jd.transpose() + jk * block(ok, ok, dim) * jk.transpose() -
      jd * Pkd.transpose() * jk.transpose() - jk * Pkd * jd.transpose();
  S = 0.5 * (S + S.transpose()).eval();
}

double EkfBackend::landmarkDistance(int a, int b) const {
  if (cls_[a] != cls_[b]) return std::numeric_limits<double>::infinity();
  Eigen::VectorXd v;
  Eigen::MatrixXd ja, jb, S;
  differenceModel(a, b, v, ja, jb, S);
  Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return v.dot(llt.solve(v));
}

bool EkfBackend::merge(int keep, int drop) {
  if (keep == drop || cls_[keep] != cls_[drop]) return false;
  Eigen::VectorXd v;
  Eigen::MatrixXd jk, jd, S;
  differenceModel(keep, drop, v, jk, jd, S);
  const int dim = dimension(cls_[keep]);
  const Eigen::MatrixXd PHt =
      columns(offset_[drop], dim) * jd.transpose() - columns(offset_[keep], dim) * jk.transpose();
  // An update by the exact constraint (no measurement noise).
  return applyUpdate(v, PHt, S);
}

int EkfBackend::add(const Observation& o) {
  const int dim = o.dim();
  Eigen::Vector3d l;
  Eigen::Matrix3d gx, gz;
  landmarkFromObservation(o.cls, x_.head<3>(), o.z, l, &gx, &gz);
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();
  Eigen::Matrix3d t = Eigen::Matrix3d::Identity();
  if (o.cls == LandmarkClass::line) {
    // The anchor: the foot point of the segment's middle on the line; rho = d - n . anchor.
    const Eigen::Vector2d n(std::cos(l.x()), std::sin(l.x())), u(-n.y(), n.x());
    anchor = footOnLine(l, toParent(x_.head<3>(), 0.5 * (o.p0 + o.p1)));
    l.y() -= n.dot(anchor);
    t(1, 0) = -u.dot(anchor);  // d rho / d theta = -(dn/dtheta) . anchor
  }
  gx = t * gx;
  gz = t * gz;
  reserve(n_ + dim);
  const int off = n_;
  const Eigen::MatrixXd G = gx.topRows(dim);
  const Eigen::MatrixXd Gz = gz.topLeftCorner(dim, dim);
  // Cross-covariance with everything: G times the pose's rows.
  buf_.block(off, 0, dim, n_) = G * columns(0, 3).transpose();
  buf_.block(off, off, dim, dim) =
      G * block(0, 0, 3) * G.transpose() + Gz * o.R.topLeftCorner(dim, dim) * Gz.transpose();
  x_.segment(off, dim) = l.head(dim);
  first_.push_back(l);
  anchor_.push_back(anchor);
  n_ += dim;
  cls_.push_back(o.cls);
  offset_.push_back(off);
  return static_cast<int>(cls_.size()) - 1;
}

}  // namespace slam
}  // namespace scanfeat

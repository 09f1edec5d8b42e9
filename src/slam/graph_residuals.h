// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The residuals of a pose-and-landmark least-squares problem (Ceres), shared by the graph back
// end and the trajectory smoother.
#include <cmath>
#include <string>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "scanfeat/slam/observation.h"
#include "scanfeat/status.h"

namespace scanfeat {
namespace slam {
namespace residuals {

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

// Whether lossByName knows `name` and `scale` is usable; the messages begin with `who`.
inline Status checkLoss(const std::string& name, double scale, const std::string& who) {
  if (name != "none" && name != "huber" && name != "cauchy")
    return Status::error(StatusCode::invalid_parameter,
                         who + ": loss must be none, huber or cauchy");
  if (!(scale > 0.0 && scale < 1e3))
    return Status::error(StatusCode::invalid_parameter, who + ": loss scale must be in (0, 1000)");
  return Status::success();
}

// The robust loss by name ("none", "huber", "cauchy") at `scale` whitened units; nullptr for
// none (Ceres takes ownership of the others).
inline ceres::LossFunction* lossByName(const std::string& name, double scale) {
  if (name == "huber") return new ceres::HuberLoss(scale);
  if (name == "cauchy") return new ceres::CauchyLoss(scale);
  return nullptr;
}

// The odometry factor between poses a and b: `delta` (b in a's frame) with covariance `rel`. A
// step with no translation leaves its relative covariance singular: a small floor.
inline void addOdometry(ceres::Problem& problem, double* a, double* b, const Eigen::Vector3d& delta,
                        const Eigen::Matrix3d& rel) {
  auto* f =
      new OdometryResidual{delta, sqrtInformation<3>(rel + 1e-9 * Eigen::Matrix3d::Identity())};
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<OdometryResidual, 3, 3, 3>(f), nullptr,
                           a, b);
}

// Observation `o` of landmark block `l` from pose block `x`, with `loss` (may be nullptr).
inline void addObservation(ceres::Problem& problem, const Observation& o, double* x, double* l,
                           ceres::LossFunction* loss) {
  if (o.cls == LandmarkClass::circle) {
    auto* f = new ObservationResidual<3>{o.cls, o.z, sqrtInformation<3>(o.R)};
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ObservationResidual<3>, 3, 3, 3>(f),
                             loss, x, l);
  } else {
    const Eigen::Matrix2d r = o.R.topLeftCorner<2, 2>();
    auto* f = new ObservationResidual<2>{o.cls, o.z, sqrtInformation<2>(r)};
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ObservationResidual<2>, 2, 3, 2>(f),
                             loss, x, l);
  }
}

}  // namespace residuals
}  // namespace slam
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
#include <cmath>
#include <limits>

#include "scanfeat/fitting/sac_models.h"

namespace scanfeat {

namespace detail {
// Compact arrays of the inliers (x, y, and polar form for the covariance).
template <typename PointT>
void gather(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& idx, std::vector<double>& x,
            std::vector<double>& y, std::vector<double>& r, std::vector<double>& phi) {
  x.clear(), y.clear(), r.clear(), phi.clear();
  for (auto i : idx) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    x.push_back(p.x);
    y.push_back(p.y);
    r.push_back(std::hypot(x.back(), y.back()));
    phi.push_back(std::atan2(y.back(), x.back()));
  }
}
}  // namespace detail

// ---- shared ----

template <typename PointT, typename Derived>
SampleConsensusModelScan2D<PointT, Derived>::SampleConsensusModelScan2D(
    const typename Base::PointCloudConstPtr& cloud, bool random, const char* name, unsigned size,
    unsigned coefficients)
    : Base(random) {
  this->model_name_ = name;
  this->sample_size_ = size;
  this->model_size_ = coefficients ? coefficients : size;
  this->setInputCloud(cloud);
}

template <typename PointT, typename Derived>
void SampleConsensusModelScan2D<PointT, Derived>::getModelCoefficients(
    const Eigen::VectorXf& c, pcl::ModelCoefficients& out) const {
  out.header = input_ ? input_->header : pcl::PCLHeader();
  out.values.assign(c.data(), c.data() + c.size());
}

template <typename PointT, typename Derived>
bool SampleConsensusModelScan2D<PointT, Derived>::setModelCoefficients(
    const pcl::ModelCoefficients& in, Eigen::VectorXf& c) const {
  if (in.values.size() != this->model_size_) return false;
  c = Eigen::Map<const Eigen::VectorXf>(in.values.data(),
                                        static_cast<Eigen::Index>(in.values.size()));
  return true;
}

// As PCL's models: an invalid model (wrong size, radius outside the limits) has no inliers.
template <typename PointT, typename Derived>
void SampleConsensusModelScan2D<PointT, Derived>::getDistancesToModel(
    const Eigen::VectorXf& c, std::vector<double>& d) const {
  if (!this->isModelValid(c)) {
    d.clear();
    return;
  }
  d.resize(indices_->size());
  for (std::size_t k = 0; k < indices_->size(); ++k)
    d[k] = self().distance((*input_)[(*indices_)[k]], c);
}

template <typename PointT, typename Derived>
void SampleConsensusModelScan2D<PointT, Derived>::selectWithinDistance(const Eigen::VectorXf& c,
                                                                       double t, pcl::Indices& in) {
  in.clear();
  if (!this->isModelValid(c)) return;
  for (auto i : *indices_)
    if (self().distance((*input_)[i], c) < t) in.push_back(i);
}

template <typename PointT, typename Derived>
std::size_t SampleConsensusModelScan2D<PointT, Derived>::countWithinDistance(
    const Eigen::VectorXf& c, double t) const {
  if (!this->isModelValid(c)) return 0;
  std::size_t n = 0;
  for (auto i : *indices_) n += self().distance((*input_)[i], c) < t;
  return n;
}

template <typename PointT, typename Derived>
bool SampleConsensusModelScan2D<PointT, Derived>::doSamplesVerifyModel(
    const std::set<pcl::index_t>& idx, const Eigen::VectorXf& c, double t) const {
  if (!this->isModelValid(c)) return false;
  for (auto i : idx)
    if (self().distance((*input_)[i], c) > t) return false;
  return true;
}

// ---- line ----

template <typename PointT>
bool SampleConsensusModelLine2D<PointT>::isSampleGood(const pcl::Indices& s) const {
  const auto &a = (*input_)[s[0]], &b = (*input_)[s[1]];
  return std::hypot(a.x - b.x, a.y - b.y) > 1e-6f;
}

template <typename PointT>
bool SampleConsensusModelLine2D<PointT>::computeModelCoefficients(const pcl::Indices& s,
                                                                  Eigen::VectorXf& c) const {
  if (s.size() != 2 || !isSampleGood(s)) return false;
  const auto &a = (*input_)[s[0]], &b = (*input_)[s[1]];
  double theta = std::atan2(-(b.x - a.x), b.y - a.y);  // normal of the chord
  double d = a.x * std::cos(theta) + a.y * std::sin(theta);
  toNormalForm(theta, d);
  c.resize(2);
  c << static_cast<float>(theta), static_cast<float>(d);
  return true;
}

template <typename PointT>
double SampleConsensusModelLine2D<PointT>::distance(const PointT& p,
                                                    const Eigen::VectorXf& c) const {
  return std::fabs(p.x * std::cos(c[0]) + p.y * std::sin(c[0]) - c[1]);
}

template <typename PointT>
LineFit SampleConsensusModelLine2D<PointT>::fitInliers(const pcl::Indices& inliers,
                                                       const NoiseModel& noise) const {
  std::vector<double> x, y, r, phi;
  detail::gather(*input_, inliers, x, y, r, phi);
  return fitLineWithCovariance(fitter_, x.data(), y.data(), r.data(), phi.data(),
                               static_cast<int>(x.size()), noise);
}

template <typename PointT>
void SampleConsensusModelLine2D<PointT>::optimizeModelCoefficients(const pcl::Indices& inliers,
                                                                   const Eigen::VectorXf& c,
                                                                   Eigen::VectorXf& out) const {
  out = c;
  std::vector<double> x, y, r, phi;
  detail::gather(*input_, inliers, x, y, r, phi);
  const LineFit f = fitLineBy(fitter_, x.data(), y.data(), r.data(), phi.data(),
                              static_cast<int>(x.size()), NoiseModel());
  if (f.status.ok()) out << static_cast<float>(f.theta), static_cast<float>(f.d);
}

template <typename PointT>
void SampleConsensusModelLine2D<PointT>::projectPoints(const pcl::Indices& inliers,
                                                       const Eigen::VectorXf& c,
                                                       pcl::PointCloud<PointT>& out,
                                                       bool copy_data_fields) const {
  if (copy_data_fields)
    out = *input_;
  else
    out.resize(inliers.size());
  for (std::size_t k = 0; k < inliers.size(); ++k) {
    const PointT& p = (*input_)[inliers[k]];
    const Eigen::Vector2d q = projectOntoLine(c[0], c[1], p.x, p.y);
    PointT& o = copy_data_fields ? out[inliers[k]] : out[k];
    if (!copy_data_fields) o = p;
    o.x = static_cast<float>(q.x());
    o.y = static_cast<float>(q.y());
  }
}

// ---- circle ----

template <typename PointT>
bool SampleConsensusModelCircleLM<PointT>::isSampleGood(const pcl::Indices& s) const {
  double xc, yc, rho;
  const auto &a = (*input_)[s[0]], &b = (*input_)[s[1]], &c = (*input_)[s[2]];
  return circleThroughThreePoints({a.x, a.y}, {b.x, b.y}, {c.x, c.y}, xc, yc, rho);
}

template <typename PointT>
bool SampleConsensusModelCircleLM<PointT>::computeModelCoefficients(const pcl::Indices& s,
                                                                    Eigen::VectorXf& c) const {
  if (s.size() != 3) return false;
  double xc, yc, rho;
  const auto &a = (*input_)[s[0]], &b = (*input_)[s[1]], &d = (*input_)[s[2]];
  if (!circleThroughThreePoints({a.x, a.y}, {b.x, b.y}, {d.x, d.y}, xc, yc, rho)) return false;
  c.resize(3);
  c << static_cast<float>(xc), static_cast<float>(yc), static_cast<float>(rho);
  return true;
}

template <typename PointT>
bool SampleConsensusModelCircleLM<PointT>::isModelValid(const Eigen::VectorXf& c) const {
  if (!pcl::SampleConsensusModel<PointT>::isModelValid(c)) return false;
  return c[2] >= this->radius_min_ && c[2] <= this->radius_max_;
}

template <typename PointT>
double SampleConsensusModelCircleLM<PointT>::distance(const PointT& p,
                                                      const Eigen::VectorXf& c) const {
  return std::fabs(std::hypot(p.x - c[0], p.y - c[1]) - c[2]);
}

template <typename PointT>
CircleFit SampleConsensusModelCircleLM<PointT>::fitInliers(const pcl::Indices& inliers,
                                                           const NoiseModel& noise) const {
  std::vector<double> x, y, r, phi;
  detail::gather(*input_, inliers, x, y, r, phi);
  return fitCircleWithCovariance(fitter_, x.data(), y.data(), r.data(), phi.data(),
                                 static_cast<int>(x.size()), noise);
}

template <typename PointT>
void SampleConsensusModelCircleLM<PointT>::optimizeModelCoefficients(const pcl::Indices& inliers,
                                                                     const Eigen::VectorXf& c,
                                                                     Eigen::VectorXf& out) const {
  out = c;
  std::vector<double> x, y, r, phi;
  detail::gather(*input_, inliers, x, y, r, phi);
  const CircleFit f = fitCircleBy(fitter_, x.data(), y.data(), r.data(), phi.data(),
                                  static_cast<int>(x.size()), NoiseModel());
  if (f.status.ok())
    out << static_cast<float>(f.xc), static_cast<float>(f.yc), static_cast<float>(f.rho);
}

template <typename PointT>
void SampleConsensusModelCircleLM<PointT>::projectPoints(const pcl::Indices& inliers,
                                                         const Eigen::VectorXf& c,
                                                         pcl::PointCloud<PointT>& out,
                                                         bool copy_data_fields) const {
  if (copy_data_fields)
    out = *input_;
  else
    out.resize(inliers.size());
  for (std::size_t k = 0; k < inliers.size(); ++k) {
    const PointT& p = (*input_)[inliers[k]];
    const double dx = p.x - c[0], dy = p.y - c[1], dist = std::hypot(dx, dy);
    PointT& o = copy_data_fields ? out[inliers[k]] : out[k];
    if (!copy_data_fields) o = p;
    if (dist > 0) {
      o.x = static_cast<float>(c[0] + dx * c[2] / dist);
      o.y = static_cast<float>(c[1] + dy * c[2] / dist);
    }
  }
}

// ---- ellipse ----

template <typename PointT>
bool SampleConsensusModelEllipse2D<PointT>::isModelValid(const Eigen::VectorXf& c) const {
  if (!pcl::SampleConsensusModel<PointT>::isModelValid(c)) return false;
  const double lo = this->radius_min_, hi = this->radius_max_;
  return c[2] >= lo && c[2] <= hi && c[3] >= lo && c[3] <= hi;
}

template <typename PointT>
bool SampleConsensusModelEllipse2D<PointT>::isSampleGood(const pcl::Indices& s) const {
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      const auto &a = (*input_)[s[i]], &b = (*input_)[s[j]];
      if (std::hypot(a.x - b.x, a.y - b.y) <= 1e-6f) return false;
    }
  return true;
}

template <typename PointT>
bool SampleConsensusModelEllipse2D<PointT>::computeModelCoefficients(const pcl::Indices& s,
                                                                     Eigen::VectorXf& c) const {
  if (s.size() != 6 || !isSampleGood(s)) return false;
  std::vector<double> x, y, r, phi;
  detail::gather(*input_, s, x, y, r, phi);
  if (x.size() != 6) return false;
  const EllipseFit f = fitEllipseHalirFlusser(x.data(), y.data(), 6);
  if (!f.status.ok() || !std::isfinite(f.a) || !(f.b > 0)) return false;
  c.resize(5);
  c << static_cast<float>(f.xc), static_cast<float>(f.yc), static_cast<float>(f.a),
      static_cast<float>(f.b), static_cast<float>(f.phi);
  return true;
}

template <typename PointT>
double SampleConsensusModelEllipse2D<PointT>::distance(const PointT& p,
                                                       const Eigen::VectorXf& c) const {
  // In the ellipse's frame, Q = (u/a)^2 + (v/b)^2 - 1 and the Sampson distance |Q| / |grad Q|.
  const double cp = std::cos(c[4]), sp = std::sin(c[4]), dx = p.x - c[0], dy = p.y - c[1];
  const double u = cp * dx + sp * dy, v = -sp * dx + cp * dy, a2 = double(c[2]) * c[2],
               b2 = double(c[3]) * c[3];
  const double Q = u * u / a2 + v * v / b2 - 1.0;
  const double g = 2.0 * std::sqrt(u * u / (a2 * a2) + v * v / (b2 * b2));
  return g > 0 ? std::fabs(Q) / g : std::numeric_limits<double>::infinity();
}

template <typename PointT>
EllipseFit SampleConsensusModelEllipse2D<PointT>::fitInliers(const pcl::Indices& inliers,
                                                             const NoiseModel& noise) const {
  std::vector<double> x, y, r, phi;
  detail::gather(*input_, inliers, x, y, r, phi);
  return fitEllipseWithCovariance(fitter_, x.data(), y.data(), r.data(), phi.data(),
                                  static_cast<int>(x.size()), noise);
}

template <typename PointT>
void SampleConsensusModelEllipse2D<PointT>::optimizeModelCoefficients(const pcl::Indices& inliers,
                                                                      const Eigen::VectorXf& c,
                                                                      Eigen::VectorXf& out) const {
  out = c;
  std::vector<double> x, y, r, phi;
  detail::gather(*input_, inliers, x, y, r, phi);
  const EllipseFit f =
      fitEllipseBy(fitter_, x.data(), y.data(), r.data(), phi.data(), static_cast<int>(x.size()));
  if (f.status.ok())
    out << static_cast<float>(f.xc), static_cast<float>(f.yc), static_cast<float>(f.a),
        static_cast<float>(f.b), static_cast<float>(f.phi);
}

template <typename PointT>
void SampleConsensusModelEllipse2D<PointT>::projectPoints(const pcl::Indices& inliers,
                                                          const Eigen::VectorXf& c,
                                                          pcl::PointCloud<PointT>& out,
                                                          bool copy_data_fields) const {
  if (copy_data_fields)
    out = *input_;
  else
    out.resize(inliers.size());
  const double cp = std::cos(c[4]), sp = std::sin(c[4]);
  for (std::size_t k = 0; k < inliers.size(); ++k) {
    const PointT& p = (*input_)[inliers[k]];
    // Along the ray from the centre in the ellipse's normalised frame (exact on a circle).
    const double dx = p.x - c[0], dy = p.y - c[1];
    const double u = cp * dx + sp * dy, v = -sp * dx + cp * dy;
    const double s = std::sqrt(u * u / (double(c[2]) * c[2]) + v * v / (double(c[3]) * c[3]));
    const double pu = s > 0 ? u / s : c[2], pv = s > 0 ? v / s : 0.0;
    PointT& o = copy_data_fields ? out[inliers[k]] : out[k];
    if (!copy_data_fields) o = p;
    o.x = static_cast<float>(c[0] + cp * pu - sp * pv);
    o.y = static_cast<float>(c[1] + sp * pu + cp * pv);
  }
}

}  // namespace scanfeat

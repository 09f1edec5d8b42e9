// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file sac_models.h
/// pcl::SampleConsensusModel subclasses for the scan fitters, so that
/// pcl::RandomSampleConsensus and pcl::LeastMedianSquares can run them on a 2D scan cloud
/// (z is ignored):
/// \code
///   auto model = std::make_shared<scanfeat::SampleConsensusModelLine2D<pcl::PointXYZ>>(cloud);
///   pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, 0.03);
///   ransac.computeModel();
///   Eigen::VectorXf coefficients;  // (theta, d), refined by the TLS fit
///   ransac.getModelCoefficients(coefficients);
/// \endcode
#include <pcl/ModelCoefficients.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/sample_consensus/sac_model.h>

#include "scanfeat/fitting/circle_fit.h"
#include "scanfeat/fitting/ellipse_fit.h"
#include "scanfeat/fitting/fit_by_method.h"
#include "scanfeat/fitting/line_fit.h"
#include "scanfeat/point_types.h"

namespace scanfeat {

/// Model types of the 2D models that PCL has no value for, reported by getModelType(). They lie
/// above PCL 1.13's last value (SACMODEL_ELLIPSE3D = 18) and within the range of pcl::SacModel.
/// The circle model is PCL's SACMODEL_CIRCLE2D (x, y, radius).
constexpr pcl::SacModel kSacModelLine2D = static_cast<pcl::SacModel>(30);  ///< (theta, d)
constexpr pcl::SacModel kSacModelEllipse2D =
    static_cast<pcl::SacModel>(31);  ///< (xc, yc, a, b, phi)

/// Shared part of the scan models: selection, counting and verification from the derived
/// model's point distance (`double distance(const PointT&, const Eigen::VectorXf&) const`).
template <typename PointT, typename Derived>
class SampleConsensusModelScan2D : public pcl::SampleConsensusModel<PointT> {
 public:
  using Base = pcl::SampleConsensusModel<PointT>;
  void getDistancesToModel(const Eigen::VectorXf& coefficients,
                           std::vector<double>& distances) const override;
  void selectWithinDistance(const Eigen::VectorXf& coefficients, double threshold,
                            pcl::Indices& inliers) override;
  std::size_t countWithinDistance(const Eigen::VectorXf& coefficients,
                                  double threshold) const override;
  bool doSamplesVerifyModel(const std::set<pcl::index_t>& indices,
                            const Eigen::VectorXf& coefficients, double threshold) const override;

  /// The coefficients as PCL's message type (the input cloud's header, getModelSize() values).
  void getModelCoefficients(const Eigen::VectorXf& coefficients, pcl::ModelCoefficients& out) const;
  /// Coefficients from PCL's message type; false when their count is not getModelSize().
  bool setModelCoefficients(const pcl::ModelCoefficients& in, Eigen::VectorXf& coefficients) const;

 protected:
  /// `size` points per sample; `coefficients` model coefficients (default: as many).
  SampleConsensusModelScan2D(const typename Base::PointCloudConstPtr& cloud, bool random,
                             const char* name, unsigned size, unsigned coefficients = 0);
  const Derived& self() const { return static_cast<const Derived&>(*this); }
  using Base::indices_;
  using Base::input_;
};

/// Line x cos(theta) + y sin(theta) = d: coefficients (theta, d), 2-point samples, refined by
/// the total-least-squares fit of line_fit.h or, with setFitter, any line fitter of the study
/// (LRM, Siadat, LSM by SVD or QR).
template <typename PointT>
class SampleConsensusModelLine2D
    : public SampleConsensusModelScan2D<PointT, SampleConsensusModelLine2D<PointT>> {
 public:
  using Base = SampleConsensusModelScan2D<PointT, SampleConsensusModelLine2D<PointT>>;
  using Ptr = std::shared_ptr<SampleConsensusModelLine2D<PointT>>;
  explicit SampleConsensusModelLine2D(const typename pcl::PointCloud<PointT>::ConstPtr& cloud,
                                      bool random = false)
      : Base(cloud, random, "SampleConsensusModelLine2D", 2) {}

  bool computeModelCoefficients(const pcl::Indices& samples,
                                Eigen::VectorXf& coefficients) const override;
  void optimizeModelCoefficients(const pcl::Indices& inliers, const Eigen::VectorXf& coefficients,
                                 Eigen::VectorXf& optimized) const override;
  void projectPoints(const pcl::Indices& inliers, const Eigen::VectorXf& coefficients,
                     pcl::PointCloud<PointT>& projected,
                     bool copy_data_fields = true) const override;
  pcl::SacModel getModelType() const override { return kSacModelLine2D; }
  /// The fitter that refines the model and fits the inliers (default TLS).
  void setFitter(LineFitter method) { fitter_ = method; }
  LineFitter getFitter() const { return fitter_; }
  /// The chosen fit of the inliers (in index order) with its covariance under `noise`.
  LineFit fitInliers(const pcl::Indices& inliers, const NoiseModel& noise) const;
  double distance(const PointT& p, const Eigen::VectorXf& c) const;

 protected:
  bool isSampleGood(const pcl::Indices& samples) const override;
  using Base::input_;
  LineFitter fitter_ = LineFitter::tls;
};

/// Circle (xc, yc, rho): 3-point samples (eq. 11), refined by the Levenberg-Marquardt fit of
/// circle_fit.h or, with setFitter, any circle fitter of the study (Gander algebraic and
/// geometric, Vandorpe, Guivant).
template <typename PointT>
class SampleConsensusModelCircleLM
    : public SampleConsensusModelScan2D<PointT, SampleConsensusModelCircleLM<PointT>> {
 public:
  using Base = SampleConsensusModelScan2D<PointT, SampleConsensusModelCircleLM<PointT>>;
  using Ptr = std::shared_ptr<SampleConsensusModelCircleLM<PointT>>;
  explicit SampleConsensusModelCircleLM(const typename pcl::PointCloud<PointT>::ConstPtr& cloud,
                                        bool random = false)
      : Base(cloud, random, "SampleConsensusModelCircleLM", 3) {}

  bool computeModelCoefficients(const pcl::Indices& samples,
                                Eigen::VectorXf& coefficients) const override;
  void optimizeModelCoefficients(const pcl::Indices& inliers, const Eigen::VectorXf& coefficients,
                                 Eigen::VectorXf& optimized) const override;
  void projectPoints(const pcl::Indices& inliers, const Eigen::VectorXf& coefficients,
                     pcl::PointCloud<PointT>& projected,
                     bool copy_data_fields = true) const override;
  pcl::SacModel getModelType() const override { return pcl::SACMODEL_CIRCLE2D; }
  /// The fitter that refines the model and fits the inliers (default LM).
  void setFitter(CircleFitter method) { fitter_ = method; }
  CircleFitter getFitter() const { return fitter_; }
  /// The chosen fit of the inliers (in index order) with its covariance under `noise`.
  CircleFit fitInliers(const pcl::Indices& inliers, const NoiseModel& noise) const;
  double distance(const PointT& p, const Eigen::VectorXf& c) const;

 protected:
  /// Also enforces the radius limits (setRadiusLimits).
  bool isModelValid(const Eigen::VectorXf& coefficients) const override;
  bool isSampleGood(const pcl::Indices& samples) const override;
  using Base::input_;
  CircleFitter fitter_ = CircleFitter::lm;
};

/// Ellipse (xc, yc, a, b, phi), a >= b, phi the major axis in (-pi/2, pi/2]: 6-point samples
/// fitted by Halir-Flusser, distances to the model by the first-order (Sampson) distance,
/// refined by Halir-Flusser or, with setFitter, Gander's geometric fit.
template <typename PointT>
class SampleConsensusModelEllipse2D
    : public SampleConsensusModelScan2D<PointT, SampleConsensusModelEllipse2D<PointT>> {
 public:
  using Base = SampleConsensusModelScan2D<PointT, SampleConsensusModelEllipse2D<PointT>>;
  using Ptr = std::shared_ptr<SampleConsensusModelEllipse2D<PointT>>;
  explicit SampleConsensusModelEllipse2D(const typename pcl::PointCloud<PointT>::ConstPtr& cloud,
                                         bool random = false)
      : Base(cloud, random, "SampleConsensusModelEllipse2D", 6, 5) {}

  bool computeModelCoefficients(const pcl::Indices& samples,
                                Eigen::VectorXf& coefficients) const override;
  void optimizeModelCoefficients(const pcl::Indices& inliers, const Eigen::VectorXf& coefficients,
                                 Eigen::VectorXf& optimized) const override;
  void projectPoints(const pcl::Indices& inliers, const Eigen::VectorXf& coefficients,
                     pcl::PointCloud<PointT>& projected,
                     bool copy_data_fields = true) const override;
  pcl::SacModel getModelType() const override { return kSacModelEllipse2D; }
  void setFitter(EllipseFitter method) { fitter_ = method; }
  EllipseFitter getFitter() const { return fitter_; }
  /// The chosen fit of the inliers (in index order) with its covariance under `noise`.
  EllipseFit fitInliers(const pcl::Indices& inliers, const NoiseModel& noise) const;
  double distance(const PointT& p, const Eigen::VectorXf& c) const;

 protected:
  /// Also enforces the radius limits (setRadiusLimits) on both semi-axes.
  bool isModelValid(const Eigen::VectorXf& coefficients) const override;
  bool isSampleGood(const pcl::Indices& samples) const override;
  using Base::input_;
  EllipseFitter fitter_ = EllipseFitter::halir_flusser;
};

}  // namespace scanfeat

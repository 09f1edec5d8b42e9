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
#include <pcl/sample_consensus/model_types.h>
#include <pcl/sample_consensus/sac_model.h>

#include "scanfeat/fitting/circle_fit.h"
#include "scanfeat/fitting/line_fit.h"
#include "scanfeat/point_types.h"

namespace scanfeat {

/// Line x cos(theta) + y sin(theta) = d: coefficients (theta, d), 2-point samples, refined by
/// the total-least-squares fit of line_fit.h.
template <typename PointT>
class SampleConsensusModelLine2D : public pcl::SampleConsensusModel<PointT> {
 public:
  using Base = pcl::SampleConsensusModel<PointT>;
  using Ptr = std::shared_ptr<SampleConsensusModelLine2D<PointT>>;
  explicit SampleConsensusModelLine2D(const typename Base::PointCloudConstPtr& cloud, bool random = false);

  bool computeModelCoefficients(const pcl::Indices& samples, Eigen::VectorXf& coefficients) const override;
  void optimizeModelCoefficients(const pcl::Indices& inliers, const Eigen::VectorXf& coefficients,
                                 Eigen::VectorXf& optimized) const override;
  void getDistancesToModel(const Eigen::VectorXf& coefficients, std::vector<double>& distances) const override;
  void selectWithinDistance(const Eigen::VectorXf& coefficients, double threshold, pcl::Indices& inliers) override;
  std::size_t countWithinDistance(const Eigen::VectorXf& coefficients, double threshold) const override;
  void projectPoints(const pcl::Indices& inliers, const Eigen::VectorXf& coefficients, pcl::PointCloud<PointT>& projected,
                     bool copy_data_fields = true) const override;
  bool doSamplesVerifyModel(const std::set<pcl::index_t>& indices, const Eigen::VectorXf& coefficients,
                            double threshold) const override;
  pcl::SacModel getModelType() const override { return pcl::SACMODEL_LINE; }

  /// The TLS fit of the inliers with its covariance under `noise`.
  LineFit fitInliers(const pcl::Indices& inliers, const NoiseModel& noise) const;

 protected:
  bool isSampleGood(const pcl::Indices& samples) const override;
  double distance(const PointT& p, const Eigen::VectorXf& c) const;
  using Base::indices_;
  using Base::input_;
};

/// Circle (xc, yc, rho): 3-point samples (eq. 11), refined by the Levenberg-Marquardt fit of
/// circle_fit.h.
template <typename PointT>
class SampleConsensusModelCircleLM : public pcl::SampleConsensusModel<PointT> {
 public:
  using Base = pcl::SampleConsensusModel<PointT>;
  using Ptr = std::shared_ptr<SampleConsensusModelCircleLM<PointT>>;
  explicit SampleConsensusModelCircleLM(const typename Base::PointCloudConstPtr& cloud, bool random = false);

  bool computeModelCoefficients(const pcl::Indices& samples, Eigen::VectorXf& coefficients) const override;
  void optimizeModelCoefficients(const pcl::Indices& inliers, const Eigen::VectorXf& coefficients,
                                 Eigen::VectorXf& optimized) const override;
  void getDistancesToModel(const Eigen::VectorXf& coefficients, std::vector<double>& distances) const override;
  void selectWithinDistance(const Eigen::VectorXf& coefficients, double threshold, pcl::Indices& inliers) override;
  std::size_t countWithinDistance(const Eigen::VectorXf& coefficients, double threshold) const override;
  void projectPoints(const pcl::Indices& inliers, const Eigen::VectorXf& coefficients, pcl::PointCloud<PointT>& projected,
                     bool copy_data_fields = true) const override;
  bool doSamplesVerifyModel(const std::set<pcl::index_t>& indices, const Eigen::VectorXf& coefficients,
                            double threshold) const override;
  pcl::SacModel getModelType() const override { return pcl::SACMODEL_CIRCLE2D; }

  /// The Levenberg-Marquardt fit of the inliers with its covariance under `noise`.
  CircleFit fitInliers(const pcl::Indices& inliers, const NoiseModel& noise) const;

 protected:
  bool isSampleGood(const pcl::Indices& samples) const override;
  double distance(const PointT& p, const Eigen::VectorXf& c) const;
  using Base::indices_;
  using Base::input_;
};

}  // namespace scanfeat

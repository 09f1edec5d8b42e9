// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file adaptive_curvature.h
/// Adaptive curvature function (Nunez et al. 2006/2008, angle formulation): per reading a
/// forward and a backward window that grow while the scan stays straight, and a signed
/// curvature in [-1, 1] from the angle between the two window vectors.
#include <memory>
#include <vector>

#include <pcl/pcl_base.h>

#include "scanfeat/scan.h"
#include "scanfeat/segmentation/adaptive_breakpoint.h"

namespace scanfeat {

struct CurvatureParams {
  int k_min = 3;                 ///< smallest window (readings); never tested
  int k_max = 10;                ///< largest window (readings)
  double u_k = 0.03;             ///< [m] tolerated excess of path length over chord inside a window
  double smoothing_sigma = 0.0;  ///< [readings] Gaussian smoothing of the curvature, 0 = off
  Status validate() const;
};

/// Per compact reading of a Scan: windows and curvature (0 where undefined, i.e. in
/// clusters' first and last reading, and for readings outside every cluster).
struct CurvatureProfile {
  std::vector<int> kf, kb;
  std::vector<double> kappa;
  std::vector<double> arc;  ///< path length from reading 0 (scratch, reused)
  std::vector<double> tmp;  ///< smoothing scratch
};

/// Compute the adaptive windows and the curvature inside each cluster. Windows never cross a
/// cluster's ends; near the ends they are truncated.
void computeAdaptiveCurvature(const Scan& scan, const std::vector<Cluster>& clusters,
                              const CurvatureParams& params, CurvatureProfile& out);

/// Per-beam output of AdaptiveCurvatureEstimation (size = cloud size; NaN / 0 for beams with
/// no value).
struct CurvatureFeatures {
  std::vector<float> curvature;
  std::vector<int> kf, kb;
};

/// pcl::Feature-shaped front end: setInputCloud, compute(output) -> computeFeature.
/// Clusters come from the adaptive breakpoint detector run with the given parameters.
/// Indices (setIndices) select the beams that count as readings; the others are no-returns.
template <typename PointT>
class AdaptiveCurvatureEstimation : public pcl::PCLBase<PointT> {
 public:
  using Ptr = std::shared_ptr<AdaptiveCurvatureEstimation<PointT>>;
  using ConstPtr = std::shared_ptr<const AdaptiveCurvatureEstimation<PointT>>;

  explicit AdaptiveCurvatureEstimation(const CurvatureParams& params = {}) : params_(params) {}
  void setParams(const CurvatureParams& p) { params_ = p; }
  const CurvatureParams& getParams() const { return params_; }
  void setBreakpointParams(const BreakpointParams& p) { breakpoint_params_ = p; }
  void setNoiseModel(const NoiseModel& n) { noise_ = n; }

  /// Returns false if the input or the parameters are unusable (see lastStatus()).
  bool compute(CurvatureFeatures& output);
  const Status& lastStatus() const { return status_; }

 protected:
  void computeFeature(CurvatureFeatures& output);

  CurvatureParams params_;
  BreakpointParams breakpoint_params_;
  NoiseModel noise_;
  Scan scan_;
  BreakpointSegmentation segmentation_;
  CurvatureProfile profile_;
  Status status_;
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;
  using pcl::PCLBase<PointT>::use_indices_;
  using pcl::PCLBase<PointT>::fake_indices_;
};

}  // namespace scanfeat

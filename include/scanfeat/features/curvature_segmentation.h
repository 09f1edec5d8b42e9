// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file curvature_segmentation.h
/// Curvature segmentation: corners at curvature peaks (with non-maximum suppression) and the
/// curvature test that tells curve pieces from straight ones (Nunez et al., section IV).
#include <vector>

#include "scanfeat/features/adaptive_curvature.h"
#include "scanfeat/kinds.h"

namespace scanfeat {

struct CurvatureSegmentationParams {
  /// What decides that a piece is a curve (a circle) rather than a line: `fit` (default) a
  /// circle must explain the readings better than two lines (BIC) and pass its chi-square test;
  /// `curvature` the paper's curve test on the curvature samples (isCurvePiece); `iav` the
  /// inscribed angle variance (inscribed_angle.h) says arc. The circle fit must pass its
  /// chi-square test in every case.
  using Classifier = PieceClassifier;  ///< names in kinds.h
  Classifier classifier = Classifier::fit;
  /// |kappa| above which a local maximum is a corner candidate. |kappa| = sin^2(psi / 2) for a
  /// turn psi: 0.06 is about 28 deg, below the 30 deg that a real corner needs.
  double corner_threshold = 0.06;
  int nms_radius = 0;             ///< keep the largest peak within +-radius readings; 0 = k_min
  double curve_mean_min = 0.02;   ///< curve test: |mean kappa| above this
  double curve_ss_max = 0.10;     ///< curve test: sum of squared deviations below this
  double curve_ratio_min = 0.10;  ///< curve test: |mean| / max |kappa| above this
  Status validate() const;
};

/// Corner candidates of one cluster (compact indices, increasing). Only readings with at
/// least k_min readings on each side inside the cluster are considered.
void findCurvatureCorners(const CurvatureProfile& profile, const Cluster& cluster, int k_min,
                          const CurvatureSegmentationParams& params, std::vector<int>& corners);

/// The paper's curve test on the curvature samples of readings [first, last].
bool isCurvePiece(const CurvatureProfile& profile, int first, int last,
                  const CurvatureSegmentationParams& params);

}  // namespace scanfeat

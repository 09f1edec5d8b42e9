// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file line_quality.h
/// A line's quality figure: what the scan tells of it (readings, extent, residual, precision,
/// range, incidence) and a stability score, the predicted probability that the next scan finds
/// the same wall again, for a SLAM front end that keeps the lines most likely to persist.
#include <array>

#include "scanfeat/landmarks/landmarks.h"

namespace scanfeat {

struct LineQuality {
  int readings = 0;
  double extent = 0.0;        ///< [m] between the end-points
  double residual = 0.0;      ///< [m] RMS orthogonal residual of the fit
  double sigma_theta = 0.0;   ///< [rad] standard deviation of theta
  double sigma_offset = 0.0;  ///< [m] of the line's offset at the segment's midpoint
  double range = 0.0;         ///< [m] from the sensor to the midpoint
  double incidence = 0.0;     ///< [rad] between the beam to the midpoint and the line's normal
  /// In [0, 1]: the probability that a line of the next scan lies within 3 deg of this one and
  /// passes within 10 cm of its midpoint (the repeatability command's --rule all), by a
  /// logistic model of the figures above fitted on the shared real logs (docs/real-data.md).
  double stability = 0.0;
};

/// The model's inputs, in the order of kLineStabilityWeights after its intercept: log readings,
/// log extent, log residual. The precision, range and incidence are left out: the standard
/// deviations follow the configured noise model, and with them the fit on two logs predicted
/// half the found-again share of two others (docs/real-data.md).
std::array<double, 3> lineStabilityInputs(const LineQuality& q);
/// Intercept, then one weight per input (scripts/fit-stability.py prints them).
extern const std::array<double, 4> kLineStabilityWeights;

/// The figure of one line (its stability from kLineStabilityWeights).
LineQuality lineQuality(const LineSegment& line);
/// Its stability score alone (LineQuality::stability), without the other figures.
double lineStability(const LineSegment& line);

}  // namespace scanfeat

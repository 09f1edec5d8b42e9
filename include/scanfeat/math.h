// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file math.h
/// Small numeric helpers shared by the algorithms.
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

namespace scanfeat {

constexpr double kPi = 3.14159265358979323846;

inline double deg2rad(double d) { return d * kPi / 180.0; }
inline double rad2deg(double r) { return r * 180.0 / kPi; }

/// Wrap an angle to (-pi, pi].
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

/// Acute-or-obtuse angle between two undirected lines with normal angles a and b, in [0, pi).
inline double lineDirectionDifference(double a, double b) {
  double d = std::fmod(std::fabs(a - b), kPi);
  return d < 0 ? d + kPi : d;
}

/// Distance from p to the segment from a to b (to a where the segment has no length).
inline double distanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

/// The unit beam directions (c, s) = (x, y) / r of n readings, without trigonometry (zero for a
/// reading at range 0).
inline void beamDirections(const double* x, const double* y, const double* r, int n,
                           std::vector<double>& c, std::vector<double>& s) {
  c.resize(n), s.resize(n);
  for (int i = 0; i < n; ++i) {
    const double ir = r[i] > 0 ? 1.0 / r[i] : 0.0;
    c[i] = x[i] * ir, s[i] = y[i] * ir;
  }
}

/// Upper quantile of the chi-square distribution with k degrees of freedom:
/// returns q with P(X > q) = alpha. Exact table for k = 1, 2 at common alphas,
/// Wilson-Hilferty otherwise (relative error < 1 % for k >= 3).
double chiSquareQuantile(int k, double alpha);

/// Standard normal upper quantile z with P(Z > z) = alpha (Acklam's rational approximation).
double normalUpperQuantile(double alpha);

}  // namespace scanfeat

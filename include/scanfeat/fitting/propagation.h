// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file propagation.h
/// First-order covariance of any fitter's parameters from the readings' polar noise, by
/// central differences of the fit with respect to each reading's range and bearing: the
/// covariance of fitters that have no closed form (O(n) refits).
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "scanfeat/scan.h"

namespace scanfeat {

/// fit(x, y, r, phi, n, params) fills the P parameters and returns false if the fit fails.
/// Angles among the parameters are differenced as given (keep them away from +-pi wraps, or
/// wrap inside `fit`).
template <int P, typename Fit>
bool propagateCovariance(const double* x, const double* y, const double* r, const double* phi,
                         int n, const NoiseModel& noise, Fit fit,
                         Eigen::Matrix<double, P, P>& cov) {
  thread_local std::vector<double> px, py, pr, pp;
  px.assign(x, x + n);
  py.assign(y, y + n);
  pr.assign(r, r + n);
  pp.assign(phi, phi + n);
  Eigen::Matrix<double, P, 1> base, plus, minus;
  if (!fit(px.data(), py.data(), pr.data(), pp.data(), n, base)) return false;
  cov.setZero();
  const double sr = noise.sigma_range, sp = noise.sigma_bearing;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 2; ++k) {
      const double sigma = k == 0 ? sr : sp;
      if (!(sigma > 0)) continue;
      const double h = k == 0 ? 1e-6 : 1e-7;
      Eigen::Matrix<double, P, 1> col;
      for (int s = 0; s < 2; ++s) {
        const double step = s == 0 ? h : -h;
        const double ri = r[i] + (k == 0 ? step : 0), fi = phi[i] + (k == 1 ? step : 0);
        pr[i] = ri;
        pp[i] = fi;
        px[i] = ri * std::cos(fi);
        py[i] = ri * std::sin(fi);
        if (!fit(px.data(), py.data(), pr.data(), pp.data(), n, s == 0 ? plus : minus))
          return false;
      }
      pr[i] = r[i], pp[i] = phi[i], px[i] = x[i], py[i] = y[i];
      col = (plus - minus) / (2 * h);
      cov.noalias() += sigma * sigma * col * col.transpose();
    }
  }
  return true;
}

}  // namespace scanfeat

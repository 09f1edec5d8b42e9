#pragma once
/// \file fit_by_method.h
/// Run the line or circle fitter named by the parameters (LineRules::Method,
/// CircleRules::Method) and give its covariance: closed-form for TLS and the LM circle fit,
/// first-order propagation through the fitter itself for the others.
#include "scanfeat/fitting/circle_fit.h"
#include "scanfeat/fitting/line_fit.h"
#include "scanfeat/landmarks/landmark_params.h"

namespace scanfeat {

/// The chosen line fitter on points (normal form with d >= 0); its covariance is set only by
/// the fitters that have one (TLS).
LineFit fitLineBy(LineRules::Method method, const double* x, const double* y, const double* r, const double* phi,
                  int n, const NoiseModel& noise);
/// The chosen circle fitter; covariance only from the fitters that have one.
CircleFit fitCircleBy(CircleRules::Method method, const double* x, const double* y, const double* r,
                      const double* phi, int n, const NoiseModel& noise, const CircleFitOptions& options = {});

/// As fitLineBy, with the covariance of every method (propagated where there is no closed form).
LineFit fitLineWithCovariance(LineRules::Method method, const double* x, const double* y, const double* r,
                              const double* phi, int n, const NoiseModel& noise);
/// As fitCircleBy, with the covariance of every method (propagated where there is no closed form).
CircleFit fitCircleWithCovariance(CircleRules::Method method, const double* x, const double* y, const double* r,
                                  const double* phi, int n, const NoiseModel& noise,
                                  const CircleFitOptions& options = {});

}  // namespace scanfeat

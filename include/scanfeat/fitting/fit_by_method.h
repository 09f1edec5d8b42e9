// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file fit_by_method.h
/// Run the line, circle or ellipse fitter named by the parameters (kinds.h: LineFitter,
/// CircleFitter, EllipseFitter) and give its covariance: closed form for TLS,
/// the LM circle fit and the geometric ellipse fit, first-order propagation through the fitter for
/// the other line fitters, and the mean squared error about the range-residual (maximum-likelihood)
/// fit for the biased circle and ellipse fitters.
#include "scanfeat/fitting/circle_fit.h"
#include "scanfeat/fitting/ellipse_fit.h"
#include "scanfeat/fitting/line_fit.h"
#include "scanfeat/kinds.h"

namespace scanfeat {

/// The chosen line fitter on points (normal form with d >= 0); its covariance is set only by
/// the fitters that have one (TLS).
LineFit fitLineBy(LineFitter method, const double* x, const double* y, const double* r,
                  const double* phi, int n, const NoiseModel& noise);
/// The chosen circle fitter; covariance only from the fitters that have one.
CircleFit fitCircleBy(CircleFitter method, const double* x, const double* y, const double* r,
                      const double* phi, int n, const NoiseModel& noise,
                      const CircleFitOptions& options = {});

/// As fitLineBy, with the covariance of every method (propagated where there is no closed form).
LineFit fitLineWithCovariance(LineFitter method, const double* x, const double* y, const double* r,
                              const double* phi, int n, const NoiseModel& noise);
/// As fitCircleBy, with a covariance for every method: the LM fit's own; for the biased fitters
/// (Vandorpe, Guivant, Gander algebraic, and Gander geometric, whose orthogonal distances are
/// biased under range noise) their mean squared error given the readings, the covariance of
/// the range-residual LM fit plus d d^T with d their difference from it. Fails (status) where
/// that fit fails.
CircleFit fitCircleWithCovariance(CircleFitter method, const double* x, const double* y,
                                  const double* r, const double* phi, int n,
                                  const NoiseModel& noise, const CircleFitOptions& options = {});

/// The chosen ellipse fitter (Halir-Flusser, Gander geometric or range residuals), without
/// covariance.
EllipseFit fitEllipseBy(EllipseFitter method, const double* x, const double* y, const double* r,
                        const double* phi, int n);
/// As fitEllipseBy, with the covariance: the geometric and range-residual fits' sandwiches, or for
/// Halir-Flusser its mean squared error about the range-residual fit (see ellipse_fit.h).
EllipseFit fitEllipseWithCovariance(EllipseFitter method, const double* x, const double* y,
                                    const double* r, const double* phi, int n,
                                    const NoiseModel& noise);

}  // namespace scanfeat

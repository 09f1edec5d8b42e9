#pragma once
/// \file circle_fit.h
/// Circle fit by Levenberg-Marquardt (Nunez eq. 8-12) with a first-order covariance of
/// (xc, yc, rho) propagated from the per-reading polar noise.
#include <Eigen/Core>

#include "scanfeat/scan.h"
#include "scanfeat/status.h"

namespace scanfeat {

struct CircleFit {
  Status status;
  double xc = 0.0, yc = 0.0;  ///< [m] centre
  double rho = 0.0;           ///< [m] radius
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();  ///< over (xc, yc, rho)
  double rms = 0.0;           ///< [m] RMS geometric residual | |p - c| - rho |
  int n = 0;
  int iterations = 0;
};

struct CircleFitOptions {
  /// Residual minimised. geometric: |p - c| - rho (unbiased, default). algebraic: the
  /// paper's eq. 8 residual |p - c|^2 - rho^2, which shrinks the radius on short arcs.
  enum class Residual { geometric, algebraic };
  Residual residual = Residual::geometric;
  /// Covariance: propagated (first-order, from the noise model through the fit) or
  /// three_point (the paper's appendix: the three initial points propagated through eq. 11).
  enum class Covariance { propagated, three_point };
  Covariance covariance = Covariance::propagated;
  /// Initial guess: the circle through the first, middle and last points (eq. 11, the
  /// paper's choice) or the algebraic circle of all points (closer, so fewer iterations).
  enum class Initial { three_point, algebraic };
  Initial initial = Initial::three_point;
  int max_iterations = 50;
  /// Relative step size that stops the iteration: 1e-7 of (1 + |centre, radius|) is well under a
  /// micrometre at scan ranges, a thousandth of the noise, and saves a pass over the points.
  double tolerance = 1e-7;
};

/// Circle through three points (eq. 11-12). Returns false if they are (nearly) collinear.
bool circleThroughThreePoints(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                              const Eigen::Vector2d& p3, double& xc, double& yc, double& rho);

/// Algebraic (Kasa) circle from moments in O(1): minimises sum (x^2 + y^2 + D x + E y + F)^2.
/// Returns false if the moments do not determine a circle. rss_geometric approximates the
/// geometric residual sum of squares as the algebraic one over (2 rho)^2.
bool circleFromMoments(double n, double sx, double sy, double sxx, double sxy, double syy, double sz,
                       double szx, double szy, double szz, double& xc, double& yc, double& rho,
                       double& rss_geometric);
/// Same over the Scan's readings [first, last].
bool circleFromScan(const Scan& scan, int first, int last, double& xc, double& yc, double& rho,
                    double& rss_geometric);

/// Fit n >= 3 points (Cartesian and polar form) from the chosen initial guess; the
/// three-point guess falls back to the algebraic circle if those points are collinear.
CircleFit fitCircleLM(const double* x, const double* y, const double* r, const double* phi, int n,
                      const NoiseModel& noise, const CircleFitOptions& options = {});
CircleFit fitCircleLM(const Scan& scan, int first, int last, const NoiseModel& noise,
                      const CircleFitOptions& options = {});

}  // namespace scanfeat

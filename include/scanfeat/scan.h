// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file scan.h
/// Scan model: an ordered 2D scan in beam order, its angular geometry and the noise model.
#include <cstddef>
#include <cstdint>
#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include "scanfeat/status.h"

namespace scanfeat {

/// Range/bearing noise of the sensor: independent, zero-mean Gaussian.
struct NoiseModel {
  double sigma_range = 0.01;   ///< [m] range standard deviation
  double sigma_bearing = 0.0;  ///< [rad] bearing standard deviation
  /// Prior probability that a reading at a depth jump (the last before a farther reading) is a
  /// mixed pixel: a range between the two surfaces, of neither. Weighed, at a circle's rim,
  /// against how the reading lies on the circle (docs/method.md); where a line ends inside its
  /// cluster before such a reading, its edge is the wall's last reading, as where the line's
  /// own end reading at a breakpoint is the likelier mixed (EdgeRules::skip_mixed_end); 0 =
  /// every reading is taken as true.
  double mixed_pixel_probability = 0.3;

  /// Covariance of the Cartesian point of a reading (r, phi): J diag(sr^2, sp^2) J^T.
  Eigen::Matrix2d pointCovariance(double range, double bearing) const;
  /// Same with the bearing given by its cosine and sine (no trigonometry in hot loops).
  Eigen::Matrix2d pointCovarianceCS(double range, double c, double s) const {
    const double vr = sigma_range * sigma_range, vp = range * range * sigma_bearing * sigma_bearing;
    Eigen::Matrix2d C;
    C(0, 0) = vr * c * c + vp * s * s;
    C(1, 1) = vr * s * s + vp * c * c;
    C(0, 1) = C(1, 0) = (vr - vp) * s * c;
    return C;
  }
  /// Variance of the reading's displacement along the unit direction (nx, ny).
  double varianceAlong(double range, double bearing, double nx, double ny) const;
  /// Same with the bearing's cosine and sine.
  double varianceAlongCS(double range, double c, double s, double nx, double ny) const {
    const double radial = c * nx + s * ny, tangential = -s * nx + c * ny;
    return sigma_range * sigma_range * radial * radial +
           range * range * sigma_bearing * sigma_bearing * tangential * tangential;
  }
  Status validate() const;
};

/// A scan as contiguous arrays. Beam i has bearing angle_min + i * angle_increment.
/// The compact arrays hold the valid readings only, in beam order, so that every
/// algorithm can run over contiguous memory without branches on validity.
struct Scan {
  // Per beam (size N).
  std::vector<std::uint8_t> valid;
  double angle_min = 0.0;        ///< [rad] bearing of beam 0
  double angle_increment = 0.0;  ///< [rad] step between beams (> 0)

  // Per valid reading (size M <= N), in beam order.
  std::vector<int> beam;  ///< beam index of each valid reading
  std::vector<double> r, phi, x, y;

  // Prefix sums over the valid readings for O(1) line fits on any range:
  // entry k holds the sum over readings [0, k).
  std::vector<double> sx, sy, sxx, sxy, syy;
  // ... and of cos^2(phi), sin(phi)cos(phi), for the mean noise variance along a line's normal
  // (the range-noise part of the chi-square line test; sin^2 sums to the count minus scc).
  std::vector<double> scc, scs;
  // ... and of z = x^2 + y^2 times x, y, z, for O(1) algebraic circle fits (the sum of z is
  // sxx + syy).
  std::vector<double> szx, szy, szz;

  /// Beam b here is beam (b + beam_offset) mod beams() of the input: a scan that covers the
  /// full circle is started at a break (rotateScan), so that nothing is cut at its seam.
  int beam_offset = 0;

  std::size_t beams() const { return valid.size(); }
  std::size_t readings() const { return r.size(); }
  /// The input's index of beam b.
  int inputBeam(int b) const {
    if (beam_offset == 0) return b;
    const int n = static_cast<int>(beams());
    return (b + beam_offset) % n;
  }

  /// Reset to n beams with no readings (keeps capacity).
  void reset(std::size_t n);
  /// Append a valid reading for beam b (beams must be added in increasing order).
  void addReading(int b, double range, double bearing);
  /// Compute the prefix sums; call after the last addReading.
  void finalize();
};

/// Readings outside [kMinRange, kMaxRange] are no-returns: below a millimetre nothing is
/// measured, and beyond 10 km a value is a corrupt or sentinel number, not a range (the
/// covariances would overflow).
constexpr double kMinRange = 1e-3;  ///< [m]
/// Bounds of the noise model and the bearings: no sensor is meant beyond them, and covariances or
/// trigonometry would lose all precision (NoiseModel::validate, scanFromRanges).
constexpr double kMaxSigmaRange = 10.0;                       ///< [m]
constexpr double kMaxSigmaBearing = 0.5;                      ///< [rad]
constexpr double kMaxBearing = 4.0 * 3.14159265358979323846;  ///< [rad] |bearing| of any beam
constexpr double kMaxRange = 1e4;                             ///< [m]
/// The most beams a scan may have (every reader checks it before allocating; scanFromRanges and
/// scanFromPoints refuse larger scans). About 2 000 times a 2D scanner's; processing one such
/// scan takes ~170 MB (bytes per beam: docs/reliability.md).
constexpr std::size_t kMaxScanBeams = 1000000;
/// Buffers grown for a scan of more beams than this are given back once it is done (by the
/// readers, the scan builders and ScanExtractor::releaseLargeBuffers) instead of being kept for
/// the next scan: a warm pipeline keeps ~150 bytes a beam.
constexpr std::size_t kReuseBeams = std::size_t{1} << 16;
inline bool usableRange(double r) { return r >= kMinRange && r <= kMaxRange; }

/// Build a scan from polar readings (NaN, infinite, or outside [kMinRange, kMaxRange] = no return).
/// Checks: non-empty, at least one valid reading, positive increment.
Status scanFromRanges(const double* ranges, std::size_t n, double angle_min, double angle_increment,
                      Scan& scan);
inline Status scanFromRanges(const std::vector<double>& ranges, double angle_min,
                             double angle_increment, Scan& scan) {
  return scanFromRanges(ranges.data(), ranges.size(), angle_min, angle_increment, scan);
}

/// How a cloud becomes a scan, for clouds as PCL pipelines leave them.
struct CloudOptions {
  /// The sensor's pose (x [m], y [m], theta [rad]) in the cloud's frame, for a cloud that was
  /// moved out of the sensor frame (into a robot's base frame, say): its points are moved back
  /// first. Unset: the cloud's own sensor pose (PCD VIEWPOINT, pcl::PointCloud::sensor_origin_
  /// and sensor_orientation_) when `use_viewpoint` and it is not the identity.
  std::optional<std::array<double, 3>> sensor_pose;
  bool use_viewpoint = true;
  /// [rad] the beams' angular step, for a cloud whose no-return points were removed (a NaN-free
  /// cloud): its points are put on the beams of that grid. 0 = estimated from the points.
  double angle_increment = 0.0;
  Status validate() const;
};

/// Build a scan from an organised cloud in beam order (NaN = no return). The range and
/// bearing fields are used when the point type has them; otherwise they are computed from
/// x, y and the angular step is estimated from the valid beams. If indices is non-null,
/// beams not listed are treated as no-returns.
/// A cloud whose no-return points were removed (bearings with gaps of whole steps) is put on
/// its beam grid: the scan then has the grid's beams, and beam indices count grid steps from the
/// first point, not points. With `options`, a cloud is first moved into the sensor frame.
/// Rejects: an empty cloud, a cloud without valid readings, bearings that do not increase
/// with the beam index, repeated points (zero angular step) and bearings on no regular grid.
template <typename PointT>
Status scanFromCloud(const pcl::PointCloud<PointT>& cloud, Scan& scan,
                     const pcl::Indices* indices = nullptr, const CloudOptions* options = nullptr);

/// Lower-level form used by scanFromCloud: n beams with x, y (NaN = no return) and
/// optional per-beam bearings (null, or NaN entries, to estimate them from x, y).
Status scanFromPoints(const double* px, const double* py, const double* bearings, std::size_t n,
                      Scan& scan);

/// Whether the beams cover the full circle once: n increments make 2 pi within half of one (a
/// 360-degree scanner; the beam after the last would be the first).
bool coversFullCircle(const Scan& scan);
/// The scan started at beam s (0 <= s < beams), in place: beam b becomes beam (b - s) mod n,
/// the bearings of the beams before s move on by 2 pi so that they keep increasing, and
/// beam_offset records the shift. For a scan that covers the full circle.
void rotateScan(Scan& scan, int s);

namespace detail {
/// scanFromPoints without the prefix sums (Scan::finalize is left to the caller), so that a
/// caller can free its input arrays first.
Status collectPoints(const double* px, const double* py, const double* bearings, std::size_t n,
                     Scan& scan, double grid_step = 0.0);
/// The sensor pose (x, y, theta) in the cloud's frame that options and the cloud's viewpoint
/// (origin, orientation quaternion w, x, y, z) give; nullopt for none (the identity). An error
/// for a viewpoint that is not level (a 2D scan's sensor turns about z only).
Status cloudSensorPose(const CloudOptions* options, const double origin[3], const double q[4],
                       std::optional<std::array<double, 3>>& pose);
}  // namespace detail

}  // namespace scanfeat

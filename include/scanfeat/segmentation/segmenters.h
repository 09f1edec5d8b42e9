// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file segmenters.h
/// The scan segmenters of the comparative study (Premebida & Nunes, §2): distance-based
/// (Dietmayer, Santos, Lee, the adaptive breakpoint detector) and Kalman-based (the KF
/// breakpoint detector, SEGMENTS, ADA). Each turns a Scan into clusters and breakpoints;
/// any of them can be the first stage of the landmark pipeline.
#include <string>
#include <vector>

#include "scanfeat/math.h"
#include "scanfeat/scan.h"
#include "scanfeat/kinds.h"
#include "scanfeat/segmentation/adaptive_breakpoint.h"

namespace scanfeat {

/// A configuration key of a segmenter's parameters (its section is the segmenter's name):
/// the member it sets, in degrees where `degrees` (the member holds radians).
template <typename Params>
struct ParamField {
  const char* key;
  double Params::*member;
  bool degrees = false;
};

// The members every registered segmenter's parameter struct declares (kinds.h,
// SCANFEAT_SEGMENTERS): its configuration keys, its check and its run.
#define SCANFEAT_SEGMENTER_MEMBERS(Params)                                                \
  static const std::vector<ParamField<Params>>& fields();                                 \
  Status validate(double angle_increment) const;                                          \
  void segment(const Scan& scan, const BreakpointParams& common, const NoiseModel& noise, \
               BreakpointSegmentation& out) const;

/// Dietmayer et al. 2001 (eq. 3-4): split if D > C0 + C1 min(r_i, r_i+1), C1 = sqrt(2(1 - cos da)).
struct DietmayerParams {
  static constexpr const char* name = "dietmayer";
  double c0 = 0.1;  ///< [m] noise allowance
  SCANFEAT_SEGMENTER_MEMBERS(DietmayerParams)
};
/// The threshold for two readings at ranges ri, rj, dphi apart.
double dietmayerThreshold(double ri, double rj, double dphi, const DietmayerParams& p);

/// Santos et al. 2003 (eq. 5): D > C0 + C1 min(r) / (cot(beta) [cos(da/2) - sin(da/2)]), with
/// beta a fixed parameter (not recomputed from each pair, unlike a common implementation).
struct SantosParams {
  static constexpr const char* name = "santos";
  double c0 = 0.1;              ///< [m]
  double beta = deg2rad(60.0);  ///< [rad] auxiliary angle, (0, 90) deg
  SCANFEAT_SEGMENTER_MEMBERS(SantosParams)
};
double santosThreshold(double ri, double rj, double dphi, const SantosParams& p);

/// Lee 2001 (eq. 6): split if |r_i - r_i+1| / (r_i + r_i+1) > T, a dimensionless ratio against a
/// dimensionless threshold (a common implementation compares the ratio with a distance).
struct LeeParams {
  static constexpr const char* name = "lee";
  double threshold = 0.05;  ///< dimensionless
  SCANFEAT_SEGMENTER_MEMBERS(LeeParams)
};
double leeRatio(double ri, double rj);

/// Kalman-filter breakpoint detector (Borges & Aldon 2004; eq. 10-12): state [r, dr/dphi],
/// constant-velocity model in angle, chi-square validation gate.
struct KalmanBreakpointParams {
  static constexpr const char* name = "kf";
  double q = 300.0;     ///< [1/rad^3] white-noise acceleration density of r(phi), relative to r^2
  double alpha = 1e-4;  ///< gate false-alarm probability
  SCANFEAT_SEGMENTER_MEMBERS(KalmanBreakpointParams)
};

/// SEGMENTS (Roumeliotis & Bekey 2000, Table 1): EKF with state [r, phi], phi the angle
/// between the wall and the ray at the last reading; exact for planar surfaces.
struct SegmentsParams {
  static constexpr const char* name = "segments";
  double q_range = 1e-6;  ///< [m^2] process noise of r per step (surface roughness)
  double q_angle = 3.0;   ///< process noise of cot(phi) per step (corners, curvature)
  double alpha = 1e-4;
  SCANFEAT_SEGMENTER_MEMBERS(SegmentsParams)
};

/// ADA (Adams 2001, eq. 13): the exact planar prediction r_{k+2} = r_k r_{k+1} /
/// (2 r_k cos da - r_{k+1}), run as a Kalman filter on the inverse range u = 1/r, where it is
/// linear (u_{k+2} = 2 cos(da) u_{k+1} - u_k); eq. 13's garbled correction terms are replaced
/// by the Kalman update.
struct AdaParams {
  static constexpr const char* name = "ada";
  double q_slope = 3e-4;  ///< process noise of u per step, relative to u^2
  double alpha = 1e-4;
  SCANFEAT_SEGMENTER_MEMBERS(AdaParams)
};

// Each segmenter: clusters of at least `common.min_cluster_points` readings; a gap of at most
// `common.max_gap_beams` no-returns is bridged (tested across its true angle, or predicted
// through by the filters). The ABD's own parameters live in BreakpointParams.
void segmentDietmayer(const Scan& scan, const DietmayerParams& p, const BreakpointParams& common,
                      const NoiseModel& noise, BreakpointSegmentation& out);
void segmentSantos(const Scan& scan, const SantosParams& p, const BreakpointParams& common,
                   const NoiseModel& noise, BreakpointSegmentation& out);
void segmentLee(const Scan& scan, const LeeParams& p, const BreakpointParams& common,
                const NoiseModel& noise, BreakpointSegmentation& out);
/// The Kalman segmenters (kf, segments, ada) run a scan of 64 readings or more as two
/// interleaved passes, which gives the same segments as one pass in about two thirds of the
/// time (bench/RESULTS.md). `false` makes this thread's calls run one pass: for the tests and
/// benchmarks that compare the two.
void setInterleavedKalmanPasses(bool on);

void segmentKalman(const Scan& scan, const KalmanBreakpointParams& p,
                   const BreakpointParams& common, const NoiseModel& noise,
                   BreakpointSegmentation& out);
void segmentSegments(const Scan& scan, const SegmentsParams& p, const BreakpointParams& common,
                     const NoiseModel& noise, BreakpointSegmentation& out);
void segmentAda(const Scan& scan, const AdaParams& p, const BreakpointParams& common,
                const NoiseModel& noise, BreakpointSegmentation& out);

/// A segmenter chosen by name, with every method's parameters.
struct SegmenterParams {
  using Kind = SegmenterKind;  ///< names in kinds.h
  Kind kind = Kind::abd;
  BreakpointParams breakpoints;  ///< ABD parameters, and min_cluster_points / max_gap_beams for all
#define SCANFEAT_SEGMENTER_MEMBER(id, Params) Params id;
  SCANFEAT_SEGMENTERS(SCANFEAT_SEGMENTER_MEMBER)  // dietmayer, santos, lee, kf, segments, ada
#undef SCANFEAT_SEGMENTER_MEMBER
  Status validate(double angle_increment) const;
};

/// Run the chosen segmenter.
void runSegmenter(const Scan& scan, const SegmenterParams& params, const NoiseModel& noise,
                  BreakpointSegmentation& out);

}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file simulator.h
/// Ray-cast laser scans of a Scene with an LMS200-like sensor, and the ground truth of the
/// landmarks that are visible in each scan (sensor frame).
#include <random>
#include <vector>

#include "scanfeat/landmarks/landmark_params.h"
#include "scanfeat/landmarks/landmarks.h"
#include "scanfeat/simulation/scene.h"

namespace scanfeat {
namespace sim {

struct SensorModel {
  int beams = 361;
  double fov = kPi;                      ///< [rad] beams span [-fov/2, fov/2]
  double max_range = 8.0;                ///< [m]
  double sigma_range = 0.01;             ///< [m] Gaussian range noise
  double sigma_bearing = 0.0;            ///< [rad] Gaussian bearing jitter
  double dropout_probability = 0.0;      ///< a return is lost at random
  double mixed_pixel_probability = 0.0;  ///< at a depth jump, the beam returns a range in between
  double mixed_pixel_jump =
      0.1;  ///< [m] depth difference that makes a beam a mixed-pixel candidate
  double angleIncrement() const { return fov / (beams - 1); }
  double angleMin() const { return -fov / 2; }
};

/// Ground truth of one scan. Visible landmarks obey the detection rules (readings, length,
/// no breakpoint); `acceptable` ones are true features seen too briefly to be required:
/// detecting them is neither a hit nor a false positive.
struct GroundTruth {
  Landmarks visible;
  Landmarks acceptable;
  /// Per visible edge: 1 if a breakpoint test that makes the edge is within 3 sigma of its
  /// threshold (between any two of the line's last min_points readings, or the jump to the
  /// other side), so that noise decides whether the edge exists at that reading.
  std::vector<std::uint8_t> marginal_edges;
  /// Segments: runs of readings on one object with no real discontinuity (beam indices,
  /// inclusive): the same wall segment, walls that touch, or one circle; a single dropout is
  /// bridged; a mixed pixel belongs to no segment. Grazing incidence does not split a segment.
  std::vector<std::pair<int, int>> segments;
};

struct SimulatedScan {
  std::vector<double> ranges;  ///< NaN = no return
  double angle_min = 0.0, angle_increment = 0.0;
  Pose2 pose;
  GroundTruth truth;
};

/// Rules used to decide visibility (the detector's defaults).
struct VisibilityRules {
  int line_min_points = 6;
  double line_min_length = 0.25;
  int circle_min_points = 5;
  double corner_min_angle = deg2rad(30.0), corner_max_angle = deg2rad(150.0);
  double virtual_max_distance = 2.0;
  double dedup_distance = 0.1;
  double virtual_max_sigma = 0.1;  ///< [m] 0 = no limit
  double lambda = deg2rad(10.0);   ///< ABD lambda used for the no-breakpoint test
  int max_gap_beams = 1;
  static VisibilityRules fromParams(const LandmarkParams& p);
};

class Simulator {
 public:
  Simulator(const Scene& scene, const SensorModel& sensor, unsigned seed = 1);
  void setRules(const VisibilityRules& rules) { rules_ = rules; }
  /// Simulate one scan from the pose (sensor frame = pose).
  SimulatedScan scan(const Pose2& pose);

 private:
  void groundTruthSegments(const std::vector<RayHit>& hits,
                           const std::vector<std::uint8_t>& on_surface, const Pose2& pose,
                           double angle_min, double inc,
                           std::vector<std::pair<int, int>>& out) const;
  /// `hits` as returned (mixed pixels, dropouts), `unmixed` the rays' hits before mixed pixels.
  void groundTruth(const std::vector<RayHit>& hits, const std::vector<RayHit>& unmixed,
                   const std::vector<std::uint8_t>& on_surface, const Pose2& pose, double angle_min,
                   double inc, int min_line, double min_len, int min_circle, Landmarks& out,
                   std::vector<std::uint8_t>* marginal, bool join_grazing = false,
                   bool every_virtual_corner = false) const;
  Scene scene_;
  std::vector<std::vector<std::uint8_t>> touching_;    ///< segment primitives that touch
  std::vector<std::vector<Eigen::Vector2d>> contact_;  ///< where they touch (world frame)
  SensorModel sensor_;
  VisibilityRules rules_;
  std::mt19937_64 rng_;
};

}  // namespace sim
}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/preprocessing/motion.h"

#include <cmath>

#include "scanfeat/math.h"

namespace scanfeat {

std::optional<Twist> velocityTwist(const LaserScanRecord& rec) {
  if (!rec.velocity) return std::nullopt;
  std::array<double, 3> mount{0.0, 0.0, 0.0};
  if (rec.pose && rec.odometry && rec.type.rfind("ROBOTLASER", 0) == 0) {
    const auto& l = *rec.pose;
    const auto& r = *rec.odometry;
    const double c = std::cos(r[2]), s = std::sin(r[2]);
    mount = {c * (l[0] - r[0]) + s * (l[1] - r[1]), -s * (l[0] - r[0]) + c * (l[1] - r[1]),
             wrapAngle(l[2] - r[2])};
  }
  return sensorTwist((*rec.velocity)[0], (*rec.velocity)[1], mount);
}

std::optional<Twist> MotionTracker::update(const std::string& source, const LaserScanRecord& rec,
                                           const PreprocessParams& p) {
  if (!p.deskew) return std::nullopt;
  std::optional<Twist> t;
  if (p.motion != PreprocessParams::Motion::odometry) t = velocityTwist(rec);
  if (!t && p.motion != PreprocessParams::Motion::velocity && rec.odometry && rec.stamp && odom_ &&
      source_ == source)
    t = twistFromOdometry(*odom_, *rec.odometry, *rec.stamp - stamp_);
  source_ = source;
  odom_ = rec.odometry;
  stamp_ = rec.stamp.value_or(0.0);
  return t;
}

}  // namespace scanfeat

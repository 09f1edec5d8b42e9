// SPDX-License-Identifier: BSD-3-Clause
#pragma once
#include <cmath>
#include <type_traits>
#include <vector>

#include "scanfeat/point_types.h"
#include "scanfeat/scan.h"

namespace scanfeat {

template <typename PointT>
Status scanFromCloud(const pcl::PointCloud<PointT>& cloud, Scan& scan, const pcl::Indices* indices,
                     const CloudOptions* options) {
  // Scratch buffers are reused across calls (no per-scan allocation once warm).
  thread_local std::vector<double> px, py, pb;
  const std::size_t n = cloud.size();
  px.resize(n);
  py.resize(n);
  // Beam bearings are known for PointLaser clouds (also for no-return beams); for other
  // point types they are estimated from x, y.
  constexpr bool has_bearing = std::is_same_v<PointT, PointLaser>;
  if (has_bearing) pb.resize(n);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    px[i] = cloud[i].x;
    py[i] = cloud[i].y;
    if constexpr (has_bearing) pb[i] = cloud[i].bearing;
  }
  // Into the sensor frame: p_sensor = R(-theta) (p - t).
  std::optional<std::array<double, 3>> pose;
  const double origin[3] = {cloud.sensor_origin_.x(), cloud.sensor_origin_.y(),
                            cloud.sensor_origin_.z()};
  const double q[4] = {cloud.sensor_orientation_.w(), cloud.sensor_orientation_.x(),
                       cloud.sensor_orientation_.y(), cloud.sensor_orientation_.z()};
  if (Status p = detail::cloudSensorPose(options, origin, q, pose); !p.ok()) return p;
  if (pose) {
    const double c = std::cos((*pose)[2]), sn = std::sin((*pose)[2]);
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = px[i] - (*pose)[0], dy = py[i] - (*pose)[1];
      px[i] = c * dx + sn * dy;
      py[i] = -sn * dx + c * dy;
    }
  }
  if (indices) {
    thread_local std::vector<std::uint8_t> keep;
    keep.assign(n, 0);
    for (int idx : *indices)
      if (idx >= 0 && static_cast<std::size_t>(idx) < n) keep[idx] = 1;
    for (std::size_t i = 0; i < n; ++i)
      if (!keep[i]) px[i] = py[i] = nan;
  }
  const Status s = detail::collectPoints(px.data(), py.data(), has_bearing ? pb.data() : nullptr, n,
                                         scan, options ? options->angle_increment : 0.0);
  // A huge cloud's scratch goes before the prefix sums are made (and would otherwise stay for
  // the thread's life).
  if (n > kReuseBeams) {
    std::vector<double>().swap(px);
    std::vector<double>().swap(py);
    std::vector<double>().swap(pb);
  }
  if (s.ok()) scan.finalize();
  return s;
}

}  // namespace scanfeat

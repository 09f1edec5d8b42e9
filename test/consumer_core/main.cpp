// SPDX-License-Identifier: BSD-3-Clause
// The real corner of two simulated walls through scanfeat::core alone.
#include <cmath>
#include <iostream>

#include <scanfeat/landmarks/landmark_extractor.h>

int main() {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  // Walls x = 3 and y = 1 seen from the origin, 0.5 deg beams over 180 deg.
  for (int i = 0; i < 361; ++i) {
    const double ph = (-90 + 0.5 * i) * M_PI / 180;
    const double c = std::cos(ph), s = std::sin(ph);
    double r = 1e9;
    if (c > 1e-9) r = std::min(r, 3.0 / c);
    if (s > 1e-9) r = std::min(r, 1.0 / s);
    if (r > 8) r = NAN;
    cloud->push_back(pcl::PointXYZ(static_cast<float>(r * c), static_cast<float>(r * s), 0.f));
  }
  scanfeat::LandmarkExtractor<pcl::PointXYZ> extractor;
  extractor.setInputCloud(cloud);
  scanfeat::Landmarks lm;
  if (!extractor.extract(lm)) {
    std::cerr << extractor.lastStatus().message << "\n";
    return 1;
  }
  for (const auto& c : lm.corners)
    if (c.type == scanfeat::CornerType::real && std::hypot(c.x - 3, c.y - 1) < 1e-3) {
      std::cout << "corner at " << c.x << " " << c.y << "\n";
      return 0;
    }
  std::cerr << "corner not found\n";
  return 1;
}

// SPDX-License-Identifier: BSD-3-Clause
// A point type the library is not compiled for (pcl::PointXYZRGB): including the impl headers
// compiles the templates here, as PCL_NO_PRECOMPILE does for PCL's own.
#include <cmath>
#include <iostream>

#include <pcl/point_types.h>
#include <scanfeat/landmarks/impl/landmark_extractor.hpp>

int main() {
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZRGB>);
  // The wall x = 2 seen from the origin over +-45 deg, 0.5 deg beams.
  for (int i = 0; i <= 180; ++i) {
    const double ph = (-45 + 0.5 * i) * M_PI / 180, r = 2.0 / std::cos(ph);
    pcl::PointXYZRGB p;
    p.x = static_cast<float>(r * std::cos(ph));
    p.y = static_cast<float>(r * std::sin(ph));
    p.z = 0.f;
    p.r = 255;
    cloud->push_back(p);
  }
  scanfeat::LandmarkExtractor<pcl::PointXYZRGB> extractor;
  extractor.setInputCloud(cloud);
  scanfeat::Landmarks lm;
  if (!extractor.extract(lm) || lm.lines.size() != 1 || std::fabs(lm.lines[0].d - 2.0) > 1e-5 ||
      std::fabs(lm.lines[0].theta) > 1e-5) {
    std::cerr << "expected one line x = 2: " << extractor.lastStatus().message << "\n";
    return 1;
  }
  std::cout << "PointXYZRGB: line d = " << lm.lines[0].d << "\n";
  return 0;
}

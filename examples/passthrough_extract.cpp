// SPDX-License-Identifier: BSD-3-Clause
// A PCL pipeline: read a scan, keep the readings within 5 m with pcl::PassThrough (organised,
// so filtered beams become no-returns and the beam order survives), extract landmarks, and
// draw them off-screen into a PNG if a third argument names one.
//
//   example_passthrough_extract data/real/intel_0100.pcd 5 near.png
#include <iostream>

#include <pcl/filters/passthrough.h>
#include <pcl/io/pcd_io.h>

#include <scanfeat/io/pcd.h>
#include <scanfeat/landmarks/landmark_extractor.h>
#include <scanfeat/visualization/landmark_renderer.h>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: " << argv[0] << " SCAN.pcd [MAX_RANGE_M [OUT.png]]\n";
    return 2;
  }
  const double max_range = argc > 2 ? std::atof(argv[2]) : 5.0;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  if (pcl::io::loadPCDFile(argv[1], *cloud) < 0) {
    std::cerr << argv[1] << ": cannot read\n";
    return 2;
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr near(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PassThrough<pcl::PointXYZ> pass;
  pass.setInputCloud(cloud);
  pass.setFilterFieldName("x");
  pass.setFilterLimits(static_cast<float>(-max_range), static_cast<float>(max_range));
  pass.setKeepOrganized(true);  // removed points become NaN: the scan stays 1xN in beam order
  pass.filter(*near);

  scanfeat::LandmarkParams params;
  params.noise.sigma_range = 0.01;
  scanfeat::LandmarkExtractor<pcl::PointXYZ> extractor(params);
  extractor.setInputCloud(near);
  scanfeat::Landmarks lm;
  if (!extractor.extract(lm)) {
    std::cerr << argv[1] << ": " << extractor.lastStatus().message << "\n";
    return 2;
  }
  std::cout << lm.lines.size() << " lines, " << lm.circles.size() << " circles, "
            << lm.corners.size() << " corners, " << lm.edges.size()
            << " edges within |x| <= " << max_range << " m\n";
  for (const auto& l : lm.lines)
    std::cout << "  line theta=" << l.theta << " rad d=" << l.d
              << " m, sigma_theta=" << std::sqrt(l.cov(0, 0))
              << " rad, sigma_d=" << std::sqrt(l.cov(1, 1)) << " m, beams " << l.first << "-"
              << l.last << "\n";
  if (argc > 3) {
    // The extractor keeps its scan and segmentation: a ScanView is all the renderer needs.
    scanfeat::ScanView view;
    scanfeat::makeScanView(extractor.scan(), extractor.pipeline().segmentation(), lm, view);
    view.title = std::string(argv[1]) + " within " + argv[2] + " m";
    scanfeat::LandmarkRenderer renderer;  // starts Xvfb itself when there is no display
    const scanfeat::Status s = renderer.render(view, argv[3]);
    if (!s.ok()) {
      std::cerr << argv[3] << ": " << s.message << "\n";
      return 2;
    }
    std::cout << "picture in " << argv[3] << "\n";
  }
  return 0;
}

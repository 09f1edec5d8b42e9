// SPDX-License-Identifier: BSD-3-Clause
// PCD reader (header checks before PCL) and the pipeline on the cloud it returns.
#include "fuzz_common.h"
#include "scanfeat/impl/scan.hpp"
#include "scanfeat/io/pcd.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace scanfeat;
  const std::string path = fuzz::asFile(data, size, ".pcd");
  pcl::PointCloud<PointLaser> cloud;
  if (!io::readScanPcd(path, cloud).ok() || cloud.size() > 20000) return 0;
  Scan scan;
  if (!scanFromCloud(cloud, scan).ok()) return 0;
  static LandmarkPipeline pipeline;
  Landmarks lm;
  if (pipeline.run(scan, lm).ok()) fuzz::checkLandmarks(lm);
  return 0;
}

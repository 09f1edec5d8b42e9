// SPDX-License-Identifier: BSD-3-Clause
// pcd_compress IN OUT: rewrites a PCD file as PCL's own writer writes binary_compressed data
// (LZF), so that the reader is tested on files it did not write.
#include <iostream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: pcd_compress IN OUT\n";
    return 2;
  }
  pcl::PCLPointCloud2 cloud;
  pcl::PCDReader reader;
  if (reader.read(argv[1], cloud) < 0) return 1;
  pcl::PCDWriter writer;
  return writer.writeBinaryCompressed(argv[2], cloud) == 0 ? 0 : 1;
}

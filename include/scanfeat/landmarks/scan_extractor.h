// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file scan_extractor.h
/// The library's extraction path, as every command and LandmarkExtractor run it: a scan record
/// (ranges, bearings, beam timing, the sensor's twist) or an ordered cloud becomes a Scan, the
/// configured pre-processing (range bias, median filter, de-skew) is applied, and the landmark
/// pipeline runs on the result. Buffers are reused from one scan to the next.
#include <optional>

#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include "scanfeat/laser_scan.h"
#include "scanfeat/laser_scan_record.h"
#include "scanfeat/landmarks/landmark_pipeline.h"
#include "scanfeat/preprocessing/preprocess.h"
#include "scanfeat/scan.h"

namespace scanfeat {

class ScanExtractor {
 public:
  /// Default parameters.
  ScanExtractor();
  /// Throws std::invalid_argument, naming the bad key, when `params` do not validate.
  explicit ScanExtractor(const LandmarkParams& params);

  /// Validates and takes `params`; on an error the previous parameters stay.
  Status setParams(const LandmarkParams& params);
  const LandmarkParams& params() const { return params_; }

  /// Landmarks of a polar scan. The beam time for de-skew is PreprocessParams::beam_time, else
  /// the record's time_increment, else the rotation period's share of one beam.
  Status extract(const LaserScanRecord& record, const std::optional<Twist>& twist, Landmarks& out);
  /// Landmarks of a ROS-shaped message (laser_scan.h: range limits, a negative increment, ...).
  Status extract(const LaserScan& message, const std::optional<Twist>& twist, Landmarks& out);
  /// Landmarks of n ranges [m] on the bearings angle_min + i * angle_increment (NaN, infinite or
  /// out of [kMinRange, kMaxRange] = no return), read in place; time_increment [s] between
  /// beams for de-skew (0 = unknown).
  Status extract(const double* ranges, std::size_t n, double angle_min, double angle_increment,
                 double time_increment, const std::optional<Twist>& twist, Landmarks& out);
  /// Landmarks of an ordered 1xN cloud (NaN = no return); `indices`, when given, keeps only
  /// those points (the others count as no-returns).
  template <typename PointT>
  Status extract(const pcl::PointCloud<PointT>& cloud, const std::optional<Twist>& twist,
                 Landmarks& out, const pcl::Indices* indices = nullptr);

  /// Only build the scan (with pre-processing), for the segmenters alone.
  Status buildScan(const LaserScanRecord& record, const std::optional<Twist>& twist);
  Status buildScan(const double* ranges, std::size_t n, double angle_min, double angle_increment,
                   double time_increment, const std::optional<Twist>& twist);
  template <typename PointT>
  Status buildScan(const pcl::PointCloud<PointT>& cloud, const std::optional<Twist>& twist,
                   const pcl::Indices* indices = nullptr);

  /// The landmarks of the scan the last buildScan() built (it returned `built`): extract() in
  /// two steps, so that a caller can free a large input in between. lastTimeUs() covers both.
  Status extractBuilt(const Status& built, Landmarks& out);

  /// The scan of the last call (after pre-processing). A scan that covers the full circle
  /// (coversFullCircle) starts at a break (Scan::beam_offset says where): the landmarks' beam
  /// indices are the input's, and one across the seam has first > last.
  const Scan& scan() const { return *current_; }
  const LandmarkPipeline& pipeline() const { return pipeline_; }
  /// [us] building the scan and the pipeline in the last extract() (reading excluded).
  double lastTimeUs() const { return time_us_; }

  /// Give back the buffers the last scan grew if it had more than `keep_beams` beams (a warm
  /// extractor keeps them, about 200 bytes a beam, so as not to allocate for the next scan).
  /// scan() and pipeline() are empty afterwards; the parameters stay.
  void releaseLargeBuffers(std::size_t keep_beams = kReuseBeams);

 private:
  Status preprocess(const Status& built, double input_beam_time, const std::optional<Twist>& twist);
  /// A scan that covers the full circle, started at a break (in place), so that a wall, a corner or
  /// a circle across the first and last beams is seen whole.
  void joinSeam();

  LandmarkParams params_;
  LandmarkPipeline pipeline_;
  Scan raw_, pre_;
  BreakpointSegmentation seam_segmentation_;
  LaserScanRecord message_;  ///< the last LaserScan message, converted
  const Scan* current_ = &raw_;
  double time_us_ = 0.0;
  double build_t0_ = 0.0;  ///< [us] start of the last buildScan()
};

}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/landmarks/scan_extractor.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "scanfeat/landmarks/impl/scan_extractor.hpp"
#include "scanfeat/math.h"

namespace scanfeat {

namespace detail {
double steadyMicroseconds() {
  return std::chrono::duration<double, std::micro>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace detail

ScanExtractor::ScanExtractor() : ScanExtractor(LandmarkParams()) {}

ScanExtractor::ScanExtractor(const LandmarkParams& params) {
  const Status s = setParams(params);
  if (!s.ok()) throw std::invalid_argument(s.message);
}

Status ScanExtractor::setParams(const LandmarkParams& p) {
  Status s = pipeline_.setParams(p);
  if (s.ok()) params_ = p;
  return s;
}

void ScanExtractor::releaseLargeBuffers(std::size_t keep_beams) {
  if (raw_.beam.capacity() <= keep_beams && pre_.beam.capacity() <= keep_beams) return;
  raw_ = Scan();
  pre_ = Scan();
  current_ = &raw_;
  pipeline_ = LandmarkPipeline(params_);
}

Status ScanExtractor::preprocess(const Status& built, double input_beam_time,
                                 const std::optional<Twist>& twist) {
  current_ = &raw_;
  if (!built.ok() || !params_.preprocess.enabled()) return built;
  const PreprocessParams& p = params_.preprocess;
  double beam_time = p.beam_time;
  if (!(beam_time > 0)) beam_time = std::isfinite(input_beam_time) ? input_beam_time : 0.0;
  if (beam_time == 0) beam_time = p.rotation_period * raw_.angle_increment / (2.0 * kPi);
  Status s = preprocessScan(p, raw_, twist, beam_time, pre_);
  if (s.ok()) current_ = &pre_;
  return s;
}

Status ScanExtractor::buildScan(const LaserScanRecord& rec, const std::optional<Twist>& twist) {
  return buildScan(rec.ranges.data(), rec.ranges.size(), rec.angle_min, rec.angle_increment,
                   rec.time_increment, twist);
}

Status ScanExtractor::buildScan(const double* ranges, std::size_t n, double angle_min,
                                double angle_increment, double time_increment,
                                const std::optional<Twist>& twist) {
  build_t0_ = detail::steadyMicroseconds();
  return preprocess(scanFromRanges(ranges, n, angle_min, angle_increment, raw_), time_increment,
                    twist);
}

Status ScanExtractor::extract(const double* ranges, std::size_t n, double angle_min,
                              double angle_increment, double time_increment,
                              const std::optional<Twist>& twist, Landmarks& out) {
  return extractBuilt(buildScan(ranges, n, angle_min, angle_increment, time_increment, twist), out);
}

// The time covers the build too: it runs from the start of the last buildScan().
Status ScanExtractor::extractBuilt(const Status& built, Landmarks& out) {
  out.clear();
  const Status s = built.ok() ? pipeline_.run(*current_, out) : built;
  time_us_ = detail::steadyMicroseconds() - build_t0_;
  return s;
}

Status ScanExtractor::extract(const LaserScanRecord& rec, const std::optional<Twist>& twist,
                              Landmarks& out) {
  return extractBuilt(buildScan(rec, twist), out);
}

}  // namespace scanfeat

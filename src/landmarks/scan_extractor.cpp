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
  if (message_.ranges.capacity() > keep_beams) message_ = LaserScanRecord();
  if (raw_.beam.capacity() <= keep_beams && pre_.beam.capacity() <= keep_beams) return;
  raw_ = Scan();
  pre_ = Scan();
  seam_segmentation_ = BreakpointSegmentation();
  current_ = &raw_;
  pipeline_ = LandmarkPipeline(params_);
}

Status ScanExtractor::preprocess(const Status& built, double input_beam_time,
                                 const std::optional<Twist>& twist) {
  current_ = &raw_;
  Status s = built;
  if (built.ok() && params_.preprocess.enabled()) {
    const PreprocessParams& p = params_.preprocess;
    double beam_time = p.beam_time;
    if (!(beam_time > 0)) beam_time = std::isfinite(input_beam_time) ? input_beam_time : 0.0;
    if (beam_time == 0) beam_time = p.rotation_period * raw_.angle_increment / (2.0 * kPi);
    s = preprocessScan(p, raw_, twist, beam_time, pre_);
    if (s.ok()) current_ = &pre_;
  }
  if (s.ok()) joinSeam();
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

namespace {

// The reading where a closed loop of readings turns most sharply (the smallest angle at a
// reading between the chords to the readings 3 before and after it, around the circle): a
// corner, where a cut splits no line.
std::size_t sharpestTurn(const Scan& s) {
  const std::size_t m = s.readings();
  constexpr std::size_t k = 3;
  std::size_t best = 0;
  double best_cos = -2.0;
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t a = (i + m - k % m) % m, b = (i + k) % m;
    const double ax = s.x[a] - s.x[i], ay = s.y[a] - s.y[i];
    const double bx = s.x[b] - s.x[i], by = s.y[b] - s.y[i];
    const double nn = (ax * ax + ay * ay) * (bx * bx + by * by);
    if (!(nn > 0)) continue;
    const double c = (ax * bx + ay * by) / std::sqrt(nn);
    if (c > best_cos) best_cos = c, best = i;
  }
  return best;
}

}  // namespace

void ScanExtractor::joinSeam() {
  Scan& in = current_ == &raw_ ? raw_ : pre_;
  if (!coversFullCircle(in) || in.readings() < 2) return;
  // Where the scan's own segmentation breaks: the first break inside the scan, else (one cluster
  // over every reading) the seam itself if the no-returns there are not bridged, else the
  // sharpest turn of the closed loop.
  runSegmenter(in, params_.segmenter, params_.noise, seam_segmentation_);
  const auto& cl = seam_segmentation_.clusters;
  const int m = static_cast<int>(in.readings()), n = static_cast<int>(in.beams());
  int cut = -1;  // reading that starts the rotated scan
  if (cl.empty()) return;
  if (cl.front().first > 0)
    cut = cl.front().first;
  else if (cl.front().last < m - 1)
    cut = cl.front().last + 1;
  else if (n - 1 - in.beam[m - 1] + in.beam[0] > params_.segmenter.breakpoints.max_gap_beams)
    return;  // the no-returns at the seam already part the ends
  else
    cut = static_cast<int>(sharpestTurn(in));
  if (cut <= 0) return;
  rotateScan(in, in.beam[cut]);
}

namespace {
// The input's beam indices of the landmarks of a scan started at its seam.
void toInputBeams(const Scan& s, Landmarks& out) {
  if (s.beam_offset == 0) return;
  for (auto& l : out.lines) l.first = s.inputBeam(l.first), l.last = s.inputBeam(l.last);
  for (auto& c : out.circles) c.first = s.inputBeam(c.first), c.last = s.inputBeam(c.last);
  for (auto& e : out.ellipses) e.first = s.inputBeam(e.first), e.last = s.inputBeam(e.last);
  for (auto& e : out.edges) e.index = s.inputBeam(e.index);
}
}  // namespace

Status ScanExtractor::extract(const double* ranges, std::size_t n, double angle_min,
                              double angle_increment, double time_increment,
                              const std::optional<Twist>& twist, Landmarks& out) {
  return extractBuilt(buildScan(ranges, n, angle_min, angle_increment, time_increment, twist), out);
}

// The time covers the build too: it runs from the start of the last buildScan().
Status ScanExtractor::extractBuilt(const Status& built, Landmarks& out) {
  out.clear();
  const Status s = built.ok() ? pipeline_.run(*current_, out) : built;
  if (s.ok()) toInputBeams(*current_, out);
  time_us_ = detail::steadyMicroseconds() - build_t0_;
  return s;
}

Status ScanExtractor::extract(const LaserScanRecord& rec, const std::optional<Twist>& twist,
                              Landmarks& out) {
  return extractBuilt(buildScan(rec, twist), out);
}

Status ScanExtractor::extract(const LaserScan& message, const std::optional<Twist>& twist,
                              Landmarks& out) {
  const double t0 = detail::steadyMicroseconds();
  Status s = laserScanToRecord(message, message_);
  if (!s.ok()) {
    out.clear();
    return s;
  }
  s = extractBuilt(buildScan(message_, twist), out);
  time_us_ += build_t0_ - t0;  // the conversion is part of the build
  return s;
}

}  // namespace scanfeat

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file landmark_renderer.h
/// Off-screen pictures of a scan and its landmarks (VTK), in the style of Nunez et al.'s
/// Fig. 3b: readings coloured by segment, lines with end-points, circles, ellipses, real and
/// virtual corners, edges, 95 % covariance ellipses, corner orientations, a metric grid, a
/// scale bar and a legend.
#include <memory>
#include <string>

#include <Eigen/Core>

#include "scanfeat/status.h"
#include "scanfeat/visualization/scan_view.h"

namespace scanfeat {

struct RenderOptions {
  int width = 1200, height = 900;  ///< [px]
  double confidence = 0.95;        ///< of the covariance ellipses and line bands
  /// Covariance ellipses are drawn this many times larger than they are (1 = true size;
  /// the legend says so when it is not 1).
  double covariance_scale = 1.0;
  bool legend = true, grid = true, covariances = true;
  double margin = 0.5;  ///< [m] around the readings
};

/// Colours (RGB in [0, 1]) of the landmark types, for legends and image tests.
struct LandmarkColors {
  static Eigen::Vector3d line() { return {0.05, 0.25, 0.85}; }
  static Eigen::Vector3d circle() { return {0.0, 0.6, 0.15}; }
  static Eigen::Vector3d ellipse() { return {0.0, 0.55, 0.55}; }
  static Eigen::Vector3d realCorner() { return {0.85, 0.0, 0.0}; }
  static Eigen::Vector3d virtualCorner() { return {0.75, 0.0, 0.75}; }
  static Eigen::Vector3d edge() { return {1.0, 0.5, 0.0}; }
};

/// Renders ScanViews to PNG files. One renderer keeps its VTK window across pictures; it is
/// not thread-safe (use one per thread, or render from one thread).
class LandmarkRenderer {
 public:
  explicit LandmarkRenderer(const RenderOptions& options = {});
  ~LandmarkRenderer();
  LandmarkRenderer(const LandmarkRenderer&) = delete;
  LandmarkRenderer& operator=(const LandmarkRenderer&) = delete;

  /// Draw the view and write it as a PNG. Starts an X display if needed (ensureDisplay).
  Status render(const ScanView& view, const std::string& png_path);

  /// Pixel (column, row from the top) of a point in the sensor frame, in the last picture.
  Eigen::Vector2d toPixel(const Eigen::Vector2d& p) const;

  const RenderOptions& options() const { return options_; }

 private:
  struct Impl;
  struct Frame;
  // The layers of a picture, in drawing order, then the off-screen capture.
  void drawGrid(const Frame& f);
  void drawReadings(const ScanView& view);
  bool drawFarReadings(const ScanView& view, const Frame& f);
  void drawLines(const Landmarks& lm, const Frame& f);
  void drawCurves(const Landmarks& lm, const Frame& f);
  void drawPointLandmarks(const Landmarks& lm, const Frame& f);
  void drawOverlays(const ScanView& view, const Frame& f);
  void drawLegend(const ScanView& view);
  Status capture(const std::string& png_path);
  RenderOptions options_;
  std::unique_ptr<Impl> impl_;
  bool far_readings_ = false;  ///< the picture being drawn has readings off the view
};

}  // namespace scanfeat

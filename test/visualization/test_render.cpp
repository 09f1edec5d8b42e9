// SPDX-License-Identifier: BSD-3-Clause
// Off-screen pictures: size, content, and the landmark colours where the landmarks are.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkSmartPointer.h>

#include "scanfeat/landmarks/landmark_pipeline.h"
#include "scanfeat/simulation/scenes.h"
#include "scanfeat/visualization/charts.h"
#include "scanfeat/visualization/landmark_renderer.h"
#include "test_helpers.h"

namespace scanfeat {
namespace {

namespace fs = std::filesystem;

struct Image {
  int w = 0, h = 0;
  vtkSmartPointer<vtkImageData> data;
  // Pixel by column and row from the top (PNG rows are stored bottom-up by VTK).
  Eigen::Vector3d at(int col, int row) const {
    const auto* p = static_cast<unsigned char*>(data->GetScalarPointer(col, h - 1 - row, 0));
    return Eigen::Vector3d(p[0], p[1], p[2]) / 255.0;
  }
  // True if a pixel within `radius` of (col, row) has colour c (each channel within tol).
  bool near(const Eigen::Vector2d& px, const Eigen::Vector3d& c, int radius = 3,
            double tol = 0.12) const {
    for (int dr = -radius; dr <= radius; ++dr)
      for (int dc = -radius; dc <= radius; ++dc) {
        const int col = static_cast<int>(std::lround(px.x())) + dc,
                  row = static_cast<int>(std::lround(px.y())) + dr;
        if (col < 0 || row < 0 || col >= w || row >= h) continue;
        if ((at(col, row) - c).cwiseAbs().maxCoeff() < tol) return true;
      }
    return false;
  }
  double nonWhiteShare() const {
    long n = 0;
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        if (at(c, r).minCoeff() < 0.95) ++n;
    return static_cast<double>(n) / (w * h);
  }
};

Image load(const std::string& path) {
  vtkNew<vtkPNGReader> r;
  r->SetFileName(path.c_str());
  r->Update();
  Image im;
  im.data = r->GetOutput();
  int dims[3];
  im.data->GetDimensions(dims);
  im.w = dims[0];
  im.h = dims[1];
  return im;
}

ScanView viewOf(const sim::Scene& scene, Landmarks& lm) {
  const sim::SimulatedScan s = testing::simulate(scene, 0.0, 1);
  static Scan scan;
  EXPECT_TRUE(scanFromRanges(s.ranges, s.angle_min, s.angle_increment, scan).ok());
  static LandmarkPipeline pipeline;
  EXPECT_TRUE(pipeline.run(scan, lm).ok());
  ScanView v;
  makeScanView(scan, pipeline.segmentation(), lm, v);
  v.title = scene.name;
  return v;
}

TEST(Render, CornerSceneShowsEachLandmarkInItsColourWhereItIs) {
  Landmarks lm;
  const ScanView view = viewOf(sim::cornerScene(), lm);
  ASSERT_EQ(lm.corners.size(), 1u);
  ASSERT_EQ(lm.lines.size(), 2u);
  RenderOptions o;
  o.width = 800;
  o.height = 600;
  LandmarkRenderer r(o);
  const std::string png = (fs::temp_directory_path() / "scanfeat_render_corner.png").string();
  ASSERT_TRUE(r.render(view, png).ok());
  const Image im = load(png);
  EXPECT_EQ(im.w, 800);
  EXPECT_EQ(im.h, 600);
  const double ink = im.nonWhiteShare();
  EXPECT_GT(ink, 0.01);
  EXPECT_LT(ink, 0.5);
  const Corner& c = lm.corners[0];
  EXPECT_TRUE(im.near(r.toPixel({c.x, c.y}), LandmarkColors::realCorner(), 1));
  for (const auto& l : lm.lines) {
    // A quarter of the way along each line, away from the corner marker and the end-points.
    const Eigen::Vector2d q = l.p0 + 0.25 * (l.p1 - l.p0), q2 = l.p0 + 0.75 * (l.p1 - l.p0);
    EXPECT_TRUE(im.near(r.toPixel(q), LandmarkColors::line(), 2) ||
                im.near(r.toPixel(q2), LandmarkColors::line(), 2));
  }
  // The legend (top right) lists the types drawn only: lines and a real corner (and edges
  // where the walls end in free space), no circle, ellipse or virtual corner.
  auto inLegend = [&](const Eigen::Vector3d& colour) {
    for (int row = 0; row < im.h / 3; ++row)
      for (int col = im.w * 3 / 4; col < im.w; ++col)
        if ((im.at(col, row) - colour).cwiseAbs().maxCoeff() < 0.12) return true;
    return false;
  };
  EXPECT_TRUE(inLegend(LandmarkColors::line()));
  EXPECT_TRUE(inLegend(LandmarkColors::realCorner()));
  EXPECT_FALSE(inLegend(LandmarkColors::circle()));
  EXPECT_FALSE(inLegend(LandmarkColors::ellipse()));
  EXPECT_FALSE(inLegend(LandmarkColors::virtualCorner()));
  EXPECT_EQ(inLegend(LandmarkColors::edge()), !lm.edges.empty());
  // ... and the legend sits beside the data, not over them.
  for (const auto& l : lm.lines)
    for (const Eigen::Vector2d& p : {l.p0, l.p1}) EXPECT_LT(r.toPixel(p).x(), 0.78 * im.w);
  // The sensor's marker at the origin; empty space (no landmark) stays white.
  EXPECT_TRUE(im.near(r.toPixel({0.0, 0.0}), {0.1, 0.1, 0.1}, 2));
  EXPECT_FALSE(im.near(r.toPixel({1.5, -1.0}), LandmarkColors::line(), 3));
}

TEST(Render, CirclesEdgesAndVirtualCornersHaveTheirColours) {
  Landmarks lm;
  const ScanView circle = viewOf(sim::circleScene(), lm);
  ASSERT_GE(lm.circles.size(), 1u);
  LandmarkRenderer r;
  const std::string png = (fs::temp_directory_path() / "scanfeat_render_circle.png").string();
  ASSERT_TRUE(r.render(circle, png).ok());
  Image im = load(png);
  const CircleSegment& c = lm.circles[0];
  EXPECT_TRUE(im.near(r.toPixel({c.xc - c.rho, c.yc}), LandmarkColors::circle(),
                      2));  // the ring, on the sensor side

  Landmarks lv;
  const ScanView virt = viewOf(sim::virtualCornerScene(), lv);
  ASSERT_GE(lv.corners.size(), 1u);
  ASSERT_GE(lv.edges.size(), 1u);
  ASSERT_TRUE(r.render(virt, png).ok());
  im = load(png);
  for (const auto& k : lv.corners) {
    ASSERT_EQ(k.type, CornerType::virtual_corner);
    // The diamond is hollow: its outline is 1.3 markers (7 px) from the corner.
    const Eigen::Vector2d p = r.toPixel({k.x, k.y});
    EXPECT_TRUE(im.near(p + Eigen::Vector2d(9, 0), LandmarkColors::virtualCorner(), 2));
  }
  for (const auto& e : lv.edges)
    EXPECT_TRUE(im.near(r.toPixel({e.x, e.y}), LandmarkColors::edge(), 1));
}

// Two far returns (80 m) among 4 m of wall readings leave the wall the scene: it spans most of
// the picture's width instead of a twentieth, and the far readings fall outside.
TEST(Render, FarReturnsDoNotShrinkTheScene) {
  ScanView v;
  for (int i = 0; i <= 100; ++i) v.points.push_back({3.0, -2.0 + 0.04 * i});
  v.points.push_back({80.0, 5.0});
  v.points.push_back({-60.0, 70.0});
  v.segment.assign(v.points.size(), 0);
  RenderOptions o;
  o.width = 800;
  o.height = 600;
  LandmarkRenderer r(o);
  const std::string png = (fs::temp_directory_path() / "scanfeat_render_far.png").string();
  ASSERT_TRUE(r.render(v, png).ok());
  const double span = (r.toPixel({3.0, 2.0}) - r.toPixel({3.0, -2.0})).norm();
  EXPECT_GT(span, 0.6 * o.height);
  const Eigen::Vector2d far = r.toPixel({80.0, 5.0});
  EXPECT_TRUE(far.x() < 0 || far.x() >= o.width || far.y() < 0 || far.y() >= o.height);
  // Each far return is an arrow at the border where its beam leaves the view (left of the
  // legend), in the far readings' colour.
  const Image im = load(png);
  const Eigen::Vector3d arrow(0.55, 0.1, 0.1);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(80.0, 5.0), Eigen::Vector2d(-60.0, 70.0)}) {
    const Eigen::Vector2d a = r.toPixel({0, 0}), b = r.toPixel(p.normalized() * 0.5);
    const Eigen::Vector2d u = (b - a).normalized();
    bool found = false;
    for (double t = 0; !found; t += 1.0) {
      const Eigen::Vector2d q = a + t * u;
      if (q.x() < 0 || q.y() < 0 || q.x() >= 0.78 * o.width || q.y() >= o.height) break;
      found = im.near(q, arrow, 1);
    }
    EXPECT_TRUE(found) << p.transpose();
  }
}

TEST(Render, BadRequestsGiveReasons) {
  LandmarkRenderer r;
  ScanView empty;
  EXPECT_NE(r.render(empty, "/nonexistent-dir/x.png").message.find("does not exist"),
            std::string::npos);
  RenderOptions o;
  o.width = 10;
  LandmarkRenderer small(o);
  EXPECT_FALSE(small.render(empty, (fs::temp_directory_path() / "x.png").string()).ok());
}

// 99 scans of 10-20 us and one of 10 ms: equal bins put the 99 into one; bins of equal ratio
// spread them over several.
TEST(Charts, LogBinsSpreadFastScansBesideASlowOne) {
  std::vector<double> t;
  for (int i = 0; i < 99; ++i) t.push_back(10.0 + 0.1 * i);
  t.push_back(10000.0);
  std::vector<double> centres, counts;
  histogramBins(t, 40, false, centres, counts);
  EXPECT_EQ(counts[0], 99);
  EXPECT_EQ(counts[39], 1);
  histogramBins(t, 40, true, centres, counts);
  int used = 0;
  for (double c : counts) used += c > 0 ? 1 : 0;
  EXPECT_GE(used, 4);
  EXPECT_NEAR(centres[0], std::pow(10.0, 1 + 0.5 * 3 / 40.0), 1e-9);  // 10^(1 + 3 / 80)
  double total = 0;
  for (double c : counts) total += c;
  EXPECT_EQ(total, 100);
}

TEST(Charts, WriteNonBlankPicturesOfTheAskedSize) {
  const std::string dir = fs::temp_directory_path().string();
  ChartOptions o;
  o.title = "test";
  o.width = 500;
  o.height = 300;
  ASSERT_TRUE(lineChart({{"a", {0, 1, 2}, {1, 3, 2}}, {"b", {0, 1, 2}, {2, 2, 0}}}, o,
                        dir + "/scanfeat_line.png")
                  .ok());
  ASSERT_TRUE(histogramChart({1, 2, 2, 3, 3, 3}, 3, o, dir + "/scanfeat_hist.png").ok());
  ASSERT_TRUE(barChart({"x", "y"}, {3, 5}, o, dir + "/scanfeat_bar.png").ok());
  for (const char* f : {"/scanfeat_line.png", "/scanfeat_hist.png", "/scanfeat_bar.png"}) {
    const Image im = load(dir + f);
    EXPECT_EQ(im.w, 500);
    EXPECT_EQ(im.h, 300);
    EXPECT_GT(im.nonWhiteShare(), 0.005) << f;
  }
  EXPECT_FALSE(barChart({"x"}, {1, 2}, o, dir + "/scanfeat_bad.png").ok());
}

}  // namespace
}  // namespace scanfeat

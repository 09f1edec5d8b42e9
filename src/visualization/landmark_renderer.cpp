// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/visualization/landmark_renderer.h"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkLegendBoxActor.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "scanfeat/math.h"
#include "scanfeat/visualization/display.h"

namespace scanfeat {

namespace {
// Share of the picture's width kept for the legend, beside the data rather than over them.
constexpr double kLegendShare = 0.22;
}  // namespace

namespace {

using Color = Eigen::Vector3d;

// Segment colours: distinct, mid-tone, and none of them a landmark colour.
const Color kPalette[] = {{0.55, 0.55, 0.80}, {0.85, 0.60, 0.35}, {0.45, 0.70, 0.55},
                          {0.80, 0.50, 0.65}, {0.55, 0.70, 0.85}, {0.70, 0.65, 0.40},
                          {0.60, 0.45, 0.75}, {0.45, 0.65, 0.65}};
const Color kUnsegmented(0.6, 0.6, 0.6);
const Color kFarReading(0.55, 0.1, 0.1);

// Polylines, polygons and vertices of one colour and style, gathered and drawn as one actor.
struct Shape {
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> lines, polys, verts;
  vtkIdType add(const Eigen::Vector2d& p, double z) {
    return pts->InsertNextPoint(p.x(), p.y(), z);
  }
  void polyline(const std::vector<Eigen::Vector2d>& ps, double z, bool closed = false) {
    if (ps.size() < 2) return;
    std::vector<vtkIdType> ids;
    for (const auto& p : ps) ids.push_back(add(p, z));
    if (closed) ids.push_back(ids.front());
    lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  void polygon(const std::vector<Eigen::Vector2d>& ps, double z) {
    std::vector<vtkIdType> ids;
    for (const auto& p : ps) ids.push_back(add(p, z));
    polys->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  void vertex(const Eigen::Vector2d& p, double z) {
    const vtkIdType id = add(p, z);
    verts->InsertNextCell(1, &id);
  }
  vtkSmartPointer<vtkActor> actor(const Color& c, double line_width, double point_size = 1.0,
                                  double opacity = 1.0) {
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    pd->SetLines(lines);
    pd->SetPolys(polys);
    pd->SetVerts(verts);
    vtkNew<vtkPolyDataMapper> m;
    m->SetInputData(pd);
    auto a = vtkSmartPointer<vtkActor>::New();
    a->SetMapper(m);
    a->GetProperty()->SetColor(c.x(), c.y(), c.z());
    a->GetProperty()->SetLineWidth(static_cast<float>(line_width));
    a->GetProperty()->SetPointSize(static_cast<float>(point_size));
    a->GetProperty()->SetOpacity(opacity);
    a->GetProperty()->SetLighting(false);
    return a;
  }
};

std::vector<Eigen::Vector2d> circlePoints(const Eigen::Vector2d& c, double a, double b, double phi,
                                          int n = 72) {
  std::vector<Eigen::Vector2d> ps;
  const double cp = std::cos(phi), sp = std::sin(phi);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n, x = a * std::cos(t), y = b * std::sin(t);
    ps.emplace_back(c.x() + cp * x - sp * y, c.y() + sp * x + cp * y);
  }
  return ps;
}

// The confidence ellipse of a 2x2 position covariance (false if it is not positive).
bool covEllipse(const Eigen::Matrix2d& cov, double quantile, double& a, double& b, double& phi) {
  if (!cov.allFinite()) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(0.5 * (cov + cov.transpose()));
  const Eigen::Vector2d l = es.eigenvalues();
  if (!(l(1) > 0)) return false;
  a = std::sqrt(l(1) * quantile);
  b = std::sqrt(std::max(0.0, l(0)) * quantile);
  phi = std::atan2(es.eigenvectors()(1, 1), es.eigenvectors()(0, 1));
  return true;
}

// A step of 1, 2 or 5 times a power of ten giving about `target` lines over `span`.
double niceStep(double span, double target) {
  const double raw = span / target, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

std::string metres(double v) {
  char buf[32];
  if (std::fabs(v) >= 1 || v == 0)
    std::snprintf(buf, sizeof buf, "%g m", v);
  else
    std::snprintf(buf, sizeof buf, "%g cm", v * 100);
  return buf;
}

}  // namespace

struct LandmarkRenderer::Impl {
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  bool ready = false;
  Eigen::Vector2d centre{0, 0};
  double scale = 1.0;  // parallel scale: half the picture's height [m]
};

LandmarkRenderer::LandmarkRenderer(const RenderOptions& o)
    : options_(o), impl_(std::make_unique<Impl>()) {}
LandmarkRenderer::~LandmarkRenderer() = default;

Eigen::Vector2d LandmarkRenderer::toPixel(const Eigen::Vector2d& p) const {
  const double k = options_.height / (2.0 * impl_->scale);
  return {options_.width / 2.0 + (p.x() - impl_->centre.x()) * k,
          options_.height / 2.0 - (p.y() - impl_->centre.y()) * k};
}

// The scale of the picture being drawn.
struct LandmarkRenderer::Frame {
  double px = 0.0;            // metres per pixel
  double half_w = 0.0;        // half the width of the view [m]
  double step = 0.0;          // grid step [m]
  double marker = 0.0;        // half size of the markers [m]
  double q1 = 0.0, q2 = 0.0;  // chi-square quantiles of the confidence, 1 and 2 degrees of freedom
  Eigen::Vector2d lo, hi;     // the data's part of the view (the legend's is beside it) [m]
};

Status LandmarkRenderer::render(const ScanView& view, const std::string& png_path) {
  const RenderOptions& o = options_;
  if (o.width < 64 || o.height < 64 || o.width > 8192 || o.height > 8192)
    return Status::error(StatusCode::invalid_parameter,
                         "picture size must lie in [64, 8192] pixels");
  if (!(o.confidence > 0 && o.confidence < 1))
    return Status::error(StatusCode::invalid_parameter, "confidence must lie in (0, 1)");
  if (!(o.covariance_scale > 0) || !std::isfinite(o.covariance_scale))
    return Status::error(StatusCode::invalid_parameter, "covariance scale must be > 0");
  const std::filesystem::path dir = std::filesystem::path(png_path).parent_path();
  std::error_code ec;
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
    return Status::error(StatusCode::io_error, "directory " + dir.string() + " does not exist");
  Status s = ensureDisplay();
  if (!s.ok()) return s;
  Impl& im = *impl_;
  if (!im.ready) {
    im.window->SetOffScreenRendering(1);
    im.window->AddRenderer(im.renderer);
    im.window->SetMultiSamples(0);
    im.renderer->SetBackground(1, 1, 1);
    im.ready = true;
  }
  im.window->SetSize(o.width, o.height);
  im.renderer->RemoveAllViewProps();

  // View: the sensor, every landmark and the readings, with a margin, keeping the aspect
  // ratio. Readings beyond 1.5 times the 95th percentile of the ranges (a few far returns) are
  // left outside, so that they do not shrink the scene.
  Eigen::Vector2d lo(0, 0), hi(0, 0);
  auto extend = [&](const Eigen::Vector2d& p, double r = 0.0) {
    if (!p.allFinite() || !std::isfinite(r)) return;
    const Eigen::Vector2d d(r, r);
    lo = lo.cwiseMin(p - d);
    hi = hi.cwiseMax(p + d);
  };
  std::vector<double> ranges;
  for (const auto& p : view.points)
    if (p.allFinite()) ranges.push_back(p.norm());
  double keep = std::numeric_limits<double>::infinity();
  if (ranges.size() >= 20) {
    const auto q = ranges.begin() + static_cast<long>(0.95 * (ranges.size() - 1));
    std::nth_element(ranges.begin(), q, ranges.end());
    keep = 1.5 * *q;
  }
  for (const auto& p : view.points)
    if (p.allFinite() && p.norm() <= keep) extend(p);
  const Landmarks& lm = view.landmarks;
  for (const auto& l : lm.lines) extend(l.p0), extend(l.p1);
  for (const auto& c : lm.circles) extend({c.xc, c.yc}, c.rho);
  for (const auto& e : lm.ellipses) extend({e.xc, e.yc}, e.a);
  for (const auto& c : lm.corners) extend({c.x, c.y});
  for (const auto& e : lm.edges) extend({e.x, e.y});
  lo.array() -= o.margin;
  hi.array() += o.margin;
  // The legend has the right kLegendShare of the picture to itself: the data fill the rest.
  const double aspect = static_cast<double>(o.width) / o.height;
  const double data_share = o.legend ? 1.0 - kLegendShare : 1.0;
  im.scale = std::max(0.5 * (hi.y() - lo.y()), 0.5 * (hi.x() - lo.x()) / (aspect * data_share));
  im.centre = 0.5 * (lo + hi);
  im.centre.x() += (1.0 - data_share) * im.scale * aspect;  // data centred left of the legend
  const double px = 2.0 * im.scale / o.height;              // metres per pixel
  const double half_w = im.scale * aspect;
  Frame f;
  f.px = px;
  f.half_w = half_w;
  f.step = niceStep(2 * im.scale, 8);
  f.marker = 7 * px;
  f.q1 = chiSquareQuantile(1, 1.0 - o.confidence);
  f.q2 = chiSquareQuantile(2, 1.0 - o.confidence);
  f.lo = {im.centre.x() - half_w, im.centre.y() - im.scale};
  f.hi = {im.centre.x() - half_w + 2.0 * half_w * data_share, im.centre.y() + im.scale};
  if (o.grid) drawGrid(f);
  drawReadings(view);
  far_readings_ = drawFarReadings(view, f);
  drawLines(view.landmarks, f);
  drawCurves(view.landmarks, f);
  drawPointLandmarks(view.landmarks, f);
  drawOverlays(view, f);
  if (o.legend) drawLegend(view);
  return capture(png_path);
}

void LandmarkRenderer::drawGrid(const Frame& f) {
  const RenderOptions& o = options_;
  Impl& im = *impl_;
  const double half_w = f.half_w, step = f.step;
  {
    Shape g;
    const double x0 = std::floor((im.centre.x() - half_w) / step) * step,
                 y0 = std::floor((im.centre.y() - im.scale) / step) * step;
    for (double x = x0; x <= im.centre.x() + half_w; x += step)
      g.polyline({{x, im.centre.y() - im.scale}, {x, im.centre.y() + im.scale}}, -0.5);
    for (double y = y0; y <= im.centre.y() + im.scale; y += step)
      g.polyline({{im.centre.x() - half_w, y}, {im.centre.x() + half_w, y}}, -0.5);
    im.renderer->AddActor(g.actor({0.88, 0.88, 0.88}, 1.0));
    auto label = [&](const std::string& text, double col, double row_from_bottom) {
      vtkNew<vtkTextActor> t;
      t->SetInput(text.c_str());
      t->GetTextProperty()->SetFontSize(13);
      t->GetTextProperty()->SetColor(0.45, 0.45, 0.45);
      t->SetDisplayPosition(static_cast<int>(col), static_cast<int>(row_from_bottom));
      im.renderer->AddActor2D(t);
    };
    char buf[32];
    for (double x = x0 + step; x < im.centre.x() + half_w - step / 2; x += step) {
      std::snprintf(buf, sizeof buf, "%g", std::fabs(x) < 1e-9 ? 0.0 : x);
      label(buf, toPixel({x, 0}).x() + 3, 4);
    }
    for (double y = y0 + step; y < im.centre.y() + im.scale - step / 2; y += step) {
      std::snprintf(buf, sizeof buf, "%g", std::fabs(y) < 1e-9 ? 0.0 : y);
      label(buf, 4, o.height - toPixel({0, y}).y() + 3);
    }
  }
}

void LandmarkRenderer::drawReadings(const ScanView& view) {
  Impl& im = *impl_;
  // Readings coloured by segment.
  {
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> verts;
    vtkNew<vtkUnsignedCharArray> colors;
    colors->SetNumberOfComponents(3);
    colors->SetName("colors");
    for (std::size_t k = 0; k < view.points.size(); ++k) {
      const auto& p = view.points[k];
      if (!p.allFinite()) continue;
      const vtkIdType id = pts->InsertNextPoint(p.x(), p.y(), -0.1);
      verts->InsertNextCell(1, &id);
      const int seg = k < view.segment.size() ? view.segment[k] : -1;
      const Color c = seg >= 0 ? kPalette[seg % 8] : kUnsegmented;
      const unsigned char rgb[3] = {static_cast<unsigned char>(255 * c.x()),
                                    static_cast<unsigned char>(255 * c.y()),
                                    static_cast<unsigned char>(255 * c.z())};
      colors->InsertNextTypedTuple(rgb);
    }
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    pd->SetVerts(verts);
    pd->GetPointData()->SetScalars(colors);
    vtkNew<vtkPolyDataMapper> m;
    m->SetInputData(pd);
    vtkNew<vtkActor> a;
    a->SetMapper(m);
    a->GetProperty()->SetPointSize(4);
    a->GetProperty()->SetLighting(false);
    im.renderer->AddActor(a);
  }
}

// Readings the view leaves out (beyond 1.5 times the 95th percentile of the ranges): an arrow
// at the border where the beam leaves the view, pointing at them, one per degree of bearing.
bool LandmarkRenderer::drawFarReadings(const ScanView& view, const Frame& f) {
  Impl& im = *impl_;
  const double inset = 6 * f.px, len = 22 * f.px, head = 6 * f.px;
  const Eigen::Vector2d lo = f.lo.array() + inset, hi = f.hi.array() - inset;
  std::vector<char> drawn(360, 0);
  Shape arrows;
  bool any = false;
  for (const auto& p : view.points) {
    if (!p.allFinite() || ((p.array() >= f.lo.array()).all() && (p.array() <= f.hi.array()).all()))
      continue;
    const double r = p.norm();
    if (!(r > 0)) continue;
    const Eigen::Vector2d u = p / r;
    int bin = static_cast<int>(std::floor(rad2deg(std::atan2(u.y(), u.x())) + 180.0));
    bin = std::min(359, std::max(0, bin));
    if (drawn[bin]) continue;
    // Where the beam from the sensor (the origin, inside the view) leaves the view.
    double t = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 2; ++a) {
      if (u[a] > 1e-12) t = std::min(t, hi[a] / u[a]);
      if (u[a] < -1e-12) t = std::min(t, lo[a] / u[a]);
    }
    if (!std::isfinite(t) || t <= len) continue;
    drawn[bin] = 1;
    any = true;
    const Eigen::Vector2d tip = t * u, tail = tip - len * u, n(-u.y(), u.x());
    arrows.polyline({tail, tip}, 0.2);
    arrows.polyline({tip - head * u + head * n, tip, tip - head * u - head * n}, 0.2);
  }
  if (any) im.renderer->AddActor(arrows.actor(kFarReading, 2.5));
  return any;
}

void LandmarkRenderer::drawLines(const Landmarks& lm, const Frame& f) {
  const RenderOptions& o = options_;
  Impl& im = *impl_;
  const double q1 = f.q1;
  // Lines with end-points and their confidence bands (offset sigma along the normal).
  Shape lines, ends, bands;
  for (const auto& l : lm.lines) {
    lines.polyline({l.p0, l.p1}, 0.0);
    ends.vertex(l.p0, 0.05);
    ends.vertex(l.p1, 0.05);
    if (!o.covariances) continue;
    const Eigen::Vector2d n(std::cos(l.theta), std::sin(l.theta)), t(-n.y(), n.x());
    const double s0 = l.p0.dot(t), s1 = l.p1.dot(t);
    for (int side : {-1, 1}) {
      std::vector<Eigen::Vector2d> ps;
      for (int i = 0; i <= 20; ++i) {
        const double sv = s0 + (s1 - s0) * i / 20.0;
        // Offset of the line at tangential coordinate s: dd - s dtheta.
        const double var = l.cov(1, 1) - 2 * sv * l.cov(0, 1) + sv * sv * l.cov(0, 0);
        const double off = side * o.covariance_scale * std::sqrt(std::max(0.0, var) * q1);
        ps.push_back(l.d * n + sv * t + off * n);
      }
      bands.polyline(ps, -0.05);
    }
  }
  im.renderer->AddActor(bands.actor(LandmarkColors::line(), 1.0, 1.0, 0.6));
  im.renderer->AddActor(lines.actor(LandmarkColors::line(), 3.0));
  auto end_actor = ends.actor(LandmarkColors::line(), 1.0, 9.0);
  end_actor->GetProperty()->RenderPointsAsSpheresOn();  // round, unlike the corner squares
  im.renderer->AddActor(end_actor);
}

void LandmarkRenderer::drawCurves(const Landmarks& lm, const Frame& f) {
  const RenderOptions& o = options_;
  Impl& im = *impl_;
  const double marker = f.marker, q2 = f.q2;
  // Circles and ellipses, with their centres' confidence ellipses.
  Shape circles, ellipses, cov_c, cov_e;
  double a, b, phi;
  for (const auto& c : lm.circles) {
    circles.polyline(circlePoints({c.xc, c.yc}, c.rho, c.rho, 0.0), 0.0, true);
    circles.polyline({{c.xc - marker / 2, c.yc}, {c.xc + marker / 2, c.yc}}, 0.0);
    circles.polyline({{c.xc, c.yc - marker / 2}, {c.xc, c.yc + marker / 2}}, 0.0);
    if (o.covariances && covEllipse(c.cov.topLeftCorner<2, 2>(), q2, a, b, phi))
      cov_c.polyline(
          circlePoints({c.xc, c.yc}, a * o.covariance_scale, b * o.covariance_scale, phi, 48), 0.05,
          true);
  }
  for (const auto& e : lm.ellipses) {
    ellipses.polyline(circlePoints({e.xc, e.yc}, e.a, e.b, e.phi), 0.0, true);
    if (o.covariances && covEllipse(e.cov.topLeftCorner<2, 2>(), q2, a, b, phi))
      cov_e.polyline(
          circlePoints({e.xc, e.yc}, a * o.covariance_scale, b * o.covariance_scale, phi, 48), 0.05,
          true);
  }
  im.renderer->AddActor(circles.actor(LandmarkColors::circle(), 2.5));
  im.renderer->AddActor(cov_c.actor(LandmarkColors::circle(), 1.2));
  im.renderer->AddActor(ellipses.actor(LandmarkColors::ellipse(), 2.5));
  im.renderer->AddActor(cov_e.actor(LandmarkColors::ellipse(), 1.2));
}

void LandmarkRenderer::drawPointLandmarks(const Landmarks& lm, const Frame& f) {
  const RenderOptions& o = options_;
  Impl& im = *impl_;
  const double marker = f.marker, q2 = f.q2;
  // Corners: filled squares (real) and hollow diamonds (virtual), with their bisector;
  // edges: filled triangles with the surface normal. Each with its position's ellipse.
  Shape real, virt, edges, cov_r, cov_v, cov_x, dirs_r, dirs_v, dirs_x;
  double a, b, phi;
  for (const auto& c : lm.corners) {
    const Eigen::Vector2d p(c.x, c.y), d(std::cos(c.alpha), std::sin(c.alpha));
    const bool is_real = c.type == CornerType::real;
    if (is_real)
      real.polygon({p + Eigen::Vector2d(-marker, -marker), p + Eigen::Vector2d(marker, -marker),
                    p + Eigen::Vector2d(marker, marker), p + Eigen::Vector2d(-marker, marker)},
                   0.2);
    else
      virt.polyline({p + Eigen::Vector2d(0, -1.3 * marker), p + Eigen::Vector2d(1.3 * marker, 0),
                     p + Eigen::Vector2d(0, 1.3 * marker), p + Eigen::Vector2d(-1.3 * marker, 0)},
                    0.2, true);
    (is_real ? dirs_r : dirs_v).polyline({p, p + 4 * marker * d}, 0.15);
    if (o.covariances && covEllipse(c.cov.topLeftCorner<2, 2>(), q2, a, b, phi))
      (is_real ? cov_r : cov_v)
          .polyline(circlePoints(p, a * o.covariance_scale, b * o.covariance_scale, phi, 48), 0.15,
                    true);
  }
  for (const auto& e : lm.edges) {
    const Eigen::Vector2d p(e.x, e.y), d(std::cos(e.alpha), std::sin(e.alpha));
    edges.polygon(
        {p + Eigen::Vector2d(0, 1.2 * marker), p + Eigen::Vector2d(-1.05 * marker, -0.6 * marker),
         p + Eigen::Vector2d(1.05 * marker, -0.6 * marker)},
        0.18);
    dirs_x.polyline({p, p - 3 * marker * d}, 0.14);  // towards the sensor side of the surface
    if (o.covariances && covEllipse(e.cov.topLeftCorner<2, 2>(), q2, a, b, phi))
      cov_x.polyline(circlePoints(p, a * o.covariance_scale, b * o.covariance_scale, phi, 48), 0.14,
                     true);
  }
  im.renderer->AddActor(dirs_x.actor(LandmarkColors::edge(), 1.5));
  im.renderer->AddActor(cov_x.actor(LandmarkColors::edge(), 1.2));
  im.renderer->AddActor(edges.actor(LandmarkColors::edge(), 1.0));
  im.renderer->AddActor(dirs_v.actor(LandmarkColors::virtualCorner(), 1.5));
  im.renderer->AddActor(cov_v.actor(LandmarkColors::virtualCorner(), 1.2));
  im.renderer->AddActor(virt.actor(LandmarkColors::virtualCorner(), 2.5));
  im.renderer->AddActor(dirs_r.actor(LandmarkColors::realCorner(), 1.5));
  im.renderer->AddActor(cov_r.actor(LandmarkColors::realCorner(), 1.2));
  im.renderer->AddActor(real.actor(LandmarkColors::realCorner(), 1.0));
}

void LandmarkRenderer::drawOverlays(const ScanView& view, const Frame& f) {
  const RenderOptions& o = options_;
  Impl& im = *impl_;
  const Landmarks& lm = view.landmarks;
  const double px = f.px, half_w = f.half_w, step = f.step, marker = f.marker;
  // Ghosts: thin black outlines above everything else.
  {
    const Landmarks& g = view.ghosts;
    Shape gh;
    for (const auto& l : g.lines) gh.polyline({l.p0, l.p1}, 0.4);
    for (const auto& c : g.circles)
      gh.polyline(circlePoints({c.xc, c.yc}, c.rho, c.rho, 0.0), 0.4, true);
    for (const auto& e : g.ellipses)
      gh.polyline(circlePoints({e.xc, e.yc}, e.a, e.b, e.phi), 0.4, true);
    for (const auto& c : g.corners)
      gh.polyline(circlePoints({c.x, c.y}, 1.6 * marker, 1.6 * marker, 0.0, 24), 0.4, true);
    for (const auto& e : g.edges)
      gh.polyline(circlePoints({e.x, e.y}, 1.6 * marker, 1.6 * marker, 0.0, 24), 0.4, true);
    im.renderer->AddActor(gh.actor({0, 0, 0}, 1.5));
  }

  // The sensor at the origin, looking along +x.
  Shape sensor;
  sensor.polygon({{2.2 * marker, 0}, {-marker, 1.2 * marker}, {-marker, -1.2 * marker}}, 0.1);
  im.renderer->AddActor(sensor.actor({0.1, 0.1, 0.1}, 1.0));

  // Scale bar at the bottom right.
  {
    const double len = step;
    const Eigen::Vector2d right(im.centre.x() + half_w - 30 * px,
                                im.centre.y() - im.scale + 30 * px);
    Shape bar;
    bar.polyline({right - Eigen::Vector2d(len, 0), right}, 0.3);
    bar.polyline({right - Eigen::Vector2d(len, -4 * px), right - Eigen::Vector2d(len, 4 * px)},
                 0.3);
    bar.polyline({right - Eigen::Vector2d(0, -4 * px), right - Eigen::Vector2d(0, 4 * px)}, 0.3);
    im.renderer->AddActor(bar.actor({0, 0, 0}, 2.0));
    vtkNew<vtkTextActor> t;
    t->SetInput(metres(len).c_str());
    t->GetTextProperty()->SetFontSize(15);
    t->GetTextProperty()->SetColor(0, 0, 0);
    t->GetTextProperty()->SetJustificationToCentered();
    const Eigen::Vector2d c = toPixel(right - Eigen::Vector2d(len / 2, 0));
    t->SetDisplayPosition(static_cast<int>(c.x()), static_cast<int>(o.height - c.y() + 8));
    im.renderer->AddActor2D(t);
  }

  // Title and counts.
  {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "%s\n%zu lines, %zu circles, %zu ellipses, %zu corners, %zu edges",
                  view.title.c_str(), lm.lines.size(), lm.circles.size(), lm.ellipses.size(),
                  lm.corners.size(), lm.edges.size());
    vtkNew<vtkTextActor> t;
    t->SetInput(buf);
    t->GetTextProperty()->SetFontSize(16);
    t->GetTextProperty()->SetColor(0, 0, 0);
    t->GetTextProperty()->SetVerticalJustificationToTop();
    t->SetDisplayPosition(40, o.height - 12);
    im.renderer->AddActor2D(t);
  }
}

void LandmarkRenderer::drawLegend(const ScanView& view) {
  const RenderOptions& o = options_;
  Impl& im = *impl_;
  {
    struct Entry {
      std::string text;
      Color color;
      int kind;  // 0 line, 1 ring, 2 square, 3 diamond, 4 triangle, 5 dot
    };
    // Only the types the picture shows.
    const Landmarks& lm = view.landmarks;
    bool real = false, virt = false;
    for (const Corner& c : lm.corners) (c.type == CornerType::real ? real : virt) = true;
    std::vector<Entry> entries;
    if (!lm.lines.empty()) entries.push_back({"line segment", LandmarkColors::line(), 0});
    if (!lm.circles.empty()) entries.push_back({"circle", LandmarkColors::circle(), 1});
    if (!lm.ellipses.empty()) entries.push_back({"ellipse", LandmarkColors::ellipse(), 1});
    if (real) entries.push_back({"real corner", LandmarkColors::realCorner(), 2});
    if (virt) entries.push_back({"virtual corner", LandmarkColors::virtualCorner(), 3});
    if (!lm.edges.empty()) entries.push_back({"edge", LandmarkColors::edge(), 4});
    // The readings' colours: one per segment (the palette repeats), grey outside every segment.
    bool unsegmented = false;
    for (std::size_t k = 0; k < view.points.size(); ++k)
      if (view.points[k].allFinite() && (k >= view.segment.size() || view.segment[k] < 0))
        unsegmented = true;
    entries.push_back({view.points_label, kPalette[0], 5});
    if (unsegmented) entries.push_back({"readings in no segment", kUnsegmented, 5});
    if (far_readings_) entries.push_back({"far readings (off the view)", kFarReading, 0});
    if (view.ghosts.size() > 0) entries.push_back({view.ghost_label, {0, 0, 0}, 1});
    if (o.covariances && lm.size() > 0) {
      char buf[64];
      if (o.covariance_scale != 1.0)
        std::snprintf(buf, sizeof buf, "%.0f %% confidence (x%g)", 100 * o.confidence,
                      o.covariance_scale);
      else
        std::snprintf(buf, sizeof buf, "%.0f %% confidence", 100 * o.confidence);
      entries.push_back({buf, {0.4, 0.4, 0.4}, 1});
    }
    vtkNew<vtkLegendBoxActor> legend;
    legend->SetNumberOfEntries(static_cast<int>(entries.size()));
    for (std::size_t i = 0; i < entries.size(); ++i) {
      vtkNew<vtkPolyData> sym;
      vtkNew<vtkPoints> pts;
      vtkNew<vtkCellArray> cells;
      std::vector<Eigen::Vector2d> ps;
      switch (entries[i].kind) {
        case 0: ps = {{-1, 0}, {1, 0}}; break;
        case 1: ps = circlePoints({0, 0}, 0.8, 0.8, 0, 24), ps.push_back(ps.front()); break;
        case 2: ps = {{-0.7, -0.7}, {0.7, -0.7}, {0.7, 0.7}, {-0.7, 0.7}}; break;
        case 3: ps = {{0, -0.9}, {0.9, 0}, {0, 0.9}, {-0.9, 0}, {0, -0.9}}; break;
        case 4: ps = {{0, 0.9}, {-0.8, -0.5}, {0.8, -0.5}}; break;
        default: ps = circlePoints({0, 0}, 0.3, 0.3, 0, 12); break;
      }
      std::vector<vtkIdType> ids;
      for (const auto& p : ps) ids.push_back(pts->InsertNextPoint(p.x(), p.y(), 0));
      cells->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
      sym->SetPoints(pts);
      const int k = entries[i].kind;
      if (k == 2 || k == 4 || k == 5)
        sym->SetPolys(cells);
      else
        sym->SetLines(cells);
      const Color& c = entries[i].color;
      double rgb[3] = {c.x(), c.y(), c.z()};
      legend->SetEntry(static_cast<int>(i), sym, entries[i].text.c_str(), rgb);
    }
    legend->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    const double height = 0.035 * entries.size();
    legend->GetPositionCoordinate()->SetValue(1.0 - kLegendShare + 0.005, 0.98 - height);
    legend->GetPosition2Coordinate()->SetCoordinateSystemToNormalizedViewport();
    legend->GetPosition2Coordinate()->SetValue(kLegendShare - 0.015, height);
    legend->UseBackgroundOn();
    legend->SetBackgroundColor(1, 1, 1);
    legend->SetBackgroundOpacity(0.9);
    legend->BorderOn();
    legend->GetEntryTextProperty()->SetColor(0, 0, 0);
    legend->GetEntryTextProperty()->SetFontSize(14);
    im.renderer->AddActor2D(legend);
  }
}

Status LandmarkRenderer::capture(const std::string& png_path) {
  Impl& im = *impl_;
  std::error_code ec;
  vtkCamera* cam = im.renderer->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetFocalPoint(im.centre.x(), im.centre.y(), 0);
  cam->SetPosition(im.centre.x(), im.centre.y(), 10);
  cam->SetViewUp(0, 1, 0);
  cam->SetParallelScale(im.scale);
  cam->SetClippingRange(1, 20);
  im.window->Render();

  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(im.window);
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(png_path.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  if (writer->GetErrorCode() != 0 || !std::filesystem::exists(png_path, ec))
    return Status::error(StatusCode::io_error, "cannot write " + png_path);
  return Status::success();
}

}  // namespace scanfeat

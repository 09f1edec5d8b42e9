// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/visualization/charts.h"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "scanfeat/visualization/display.h"

namespace scanfeat {

namespace {

const unsigned char kColors[][3] = {{31, 119, 180},  {255, 127, 14},  {44, 160, 44},
                                    {214, 39, 40},   {148, 103, 189}, {140, 86, 75},
                                    {227, 119, 194}, {127, 127, 127}};

Status check(const ChartOptions& o, const std::string& path) {
  if (o.width < 64 || o.height < 64 || o.width > 8192 || o.height > 8192)
    return Status::error(StatusCode::invalid_parameter, "chart size must lie in [64, 8192] pixels");
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
    return Status::error(StatusCode::io_error, "directory " + dir.string() + " does not exist");
  return ensureDisplay();
}

// A two-column table (x, y) for a plot.
vtkSmartPointer<vtkTable> xyTable(const char* x_name, const char* y_name,
                                  const std::vector<double>& x, const std::vector<double>& y) {
  auto t = vtkSmartPointer<vtkTable>::New();
  vtkNew<vtkDoubleArray> xs, ys;
  xs->SetName(x_name);
  ys->SetName(y_name);
  t->AddColumn(xs);
  t->AddColumn(ys);
  t->SetNumberOfRows(static_cast<vtkIdType>(x.size()));
  for (std::size_t k = 0; k < x.size(); ++k) {
    t->SetValue(static_cast<vtkIdType>(k), 0, x[k]);
    t->SetValue(static_cast<vtkIdType>(k), 1, y[k]);
  }
  return t;
}

// Draw the chart off-screen and write it.
Status write(vtkContextView* view, vtkChartXY* chart, const ChartOptions& o,
             const std::string& path) {
  chart->SetTitle(o.title);
  chart->GetTitleProperties()->SetFontSize(16);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle(o.x_label);
  chart->GetAxis(vtkAxis::LEFT)->SetTitle(o.y_label);
  view->GetRenderWindow()->SetOffScreenRendering(1);
  view->GetRenderWindow()->SetSize(o.width, o.height);
  view->GetRenderer()->SetBackground(1, 1, 1);
  view->GetRenderWindow()->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(view->GetRenderWindow());
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> w;
  w->SetFileName(path.c_str());
  w->SetInputConnection(grab->GetOutputPort());
  w->Write();
  std::error_code ec;
  if (w->GetErrorCode() != 0 || !std::filesystem::exists(path, ec))
    return Status::error(StatusCode::io_error, "cannot write " + path);
  return Status::success();
}

}  // namespace

Status lineChart(const std::vector<ChartSeries>& series, const ChartOptions& o,
                 const std::string& path) {
  Status s = check(o, path);
  if (!s.ok()) return s;
  vtkNew<vtkContextView> view;
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  std::vector<vtkSmartPointer<vtkTable>> tables;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const ChartSeries& c = series[i];
    if (c.x.size() != c.y.size() || c.x.empty()) continue;
    auto t = xyTable("x", c.name.c_str(), c.x, c.y);
    vtkPlot* p = chart->AddPlot(vtkChart::LINE);
    p->SetInputData(t, 0, 1);
    const unsigned char* col = kColors[i % 8];
    p->SetColor(col[0], col[1], col[2], 255);
    p->SetWidth(2.0);
    tables.push_back(t);
  }
  chart->SetShowLegend(series.size() > 1);
  return write(view, chart, o, path);
}

void histogramBins(const std::vector<double>& values, int bins, bool log_bins,
                   std::vector<double>& centres, std::vector<double>& counts) {
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x) && (!log_bins || x > 0)) v.push_back(log_bins ? std::log10(x) : x);
  double lo = 0, hi = 1;
  if (!v.empty()) {
    lo = *std::min_element(v.begin(), v.end());
    hi = *std::max_element(v.begin(), v.end());
  }
  if (!(hi > lo)) hi = lo + 1;
  counts.assign(bins, 0.0);
  for (double x : v) counts[std::min(bins - 1, static_cast<int>((x - lo) / (hi - lo) * bins))] += 1;
  centres.resize(bins);
  for (int b = 0; b < bins; ++b) {
    centres[b] = lo + (b + 0.5) * (hi - lo) / bins;
    if (log_bins) centres[b] = std::pow(10.0, centres[b]);
  }
}

Status histogramChart(const std::vector<double>& values, int bins, const ChartOptions& o,
                      const std::string& path) {
  if (bins < 1 || bins > 1000)
    return Status::error(StatusCode::invalid_parameter, "bins must lie in [1, 1000]");
  std::vector<double> centres, counts;
  histogramBins(values, bins, o.log_x, centres, counts);
  Status s = check(o, path);
  if (!s.ok()) return s;
  vtkNew<vtkContextView> view;
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  // A log axis is drawn as a linear one over log10 of the values (VTK's bars do not follow a
  // log axis), with ticks at 1, 2, 5 times the powers of ten labelled by their value.
  std::vector<double> xs = centres;
  if (o.log_x) {
    for (double& x : xs) x = std::log10(x);
    vtkNew<vtkDoubleArray> ticks;
    vtkNew<vtkStringArray> labels;
    const double lo = xs.front(), hi = xs.back();
    for (int e = static_cast<int>(std::floor(lo)) - 1; e <= static_cast<int>(std::ceil(hi)); ++e)
      for (double m : {1.0, 2.0, 5.0}) {
        const double t = e + std::log10(m);
        if (t < lo - 0.5 * (hi - lo) / bins || t > hi + 0.5 * (hi - lo) / bins) continue;
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", m * std::pow(10.0, e));
        ticks->InsertNextValue(t);
        labels->InsertNextValue(buf);
      }
    chart->GetAxis(vtkAxis::BOTTOM)->SetCustomTickPositions(ticks, labels);
  }
  const auto t = xyTable("bin", "count", xs, counts);
  vtkPlot* p = chart->AddPlot(vtkChart::BAR);
  p->SetInputData(t, 0, 1);
  p->SetColor(kColors[0][0], kColors[0][1], kColors[0][2], 255);
  chart->SetBarWidthFraction(0.95f);
  return write(view, chart, o, path);
}

Status barChart(const std::vector<std::string>& labels, const std::vector<double>& values,
                const ChartOptions& o, const std::string& path) {
  if (labels.size() != values.size() || labels.empty())
    return Status::error(StatusCode::invalid_parameter, "bar chart needs one value per label");
  Status s = check(o, path);
  if (!s.ok()) return s;
  vtkNew<vtkContextView> view;
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  std::vector<double> index(labels.size());
  vtkNew<vtkDoubleArray> ticks;
  vtkNew<vtkStringArray> names;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    index[i] = static_cast<double>(i);
    ticks->InsertNextValue(index[i]);
    names->InsertNextValue(labels[i]);
  }
  const auto t = xyTable("index", "value", index, values);
  vtkPlot* p = chart->AddPlot(vtkChart::BAR);
  p->SetInputData(t, 0, 1);
  p->SetColor(kColors[0][0], kColors[0][1], kColors[0][2], 255);
  chart->GetAxis(vtkAxis::BOTTOM)->SetCustomTickPositions(ticks, names);
  chart->GetAxis(vtkAxis::BOTTOM)->SetRange(-0.6, labels.size() - 0.4);
  chart->GetAxis(vtkAxis::BOTTOM)->SetBehavior(vtkAxis::FIXED);
  chart->GetAxis(vtkAxis::LEFT)->SetMinimum(0.0);
  return write(view, chart, o, path);
}

}  // namespace scanfeat

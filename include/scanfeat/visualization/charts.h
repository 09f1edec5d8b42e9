// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file charts.h
/// Simple charts for reports, drawn off-screen with VTK's chart classes to PNG.
#include <string>
#include <vector>

#include "scanfeat/status.h"

namespace scanfeat {

struct ChartSeries {
  std::string name;
  std::vector<double> x, y;
};

struct ChartOptions {
  std::string title, x_label, y_label;
  int width = 800, height = 400;
  /// Histograms: bins of equal ratio and a logarithmic x axis (values > 0), so that one slow
  /// scan among fast ones does not put all the others into one bar.
  bool log_x = false;
};

/// Lines through (x, y) of each series, with a legend when there are several.
Status lineChart(const std::vector<ChartSeries>& series, const ChartOptions& options,
                 const std::string& png_path);

/// The bins of a histogram of the finite `values` (with `log_bins`, of the positive ones, in
/// bins of equal ratio) between their minimum and maximum: centres and counts.
void histogramBins(const std::vector<double>& values, int bins, bool log_bins,
                   std::vector<double>& centres, std::vector<double>& counts);

/// A histogram of `values` in `bins` equal bins between their minimum and maximum
/// (options.log_x: bins of equal ratio on a logarithmic axis).
Status histogramChart(const std::vector<double>& values, int bins, const ChartOptions& options,
                      const std::string& png_path);

/// One bar per label.
Status barChart(const std::vector<std::string>& labels, const std::vector<double>& values,
                const ChartOptions& options, const std::string& png_path);

}  // namespace scanfeat

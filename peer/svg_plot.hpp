#pragma once
// A small SVG writer for log-log line plots (the scaling plot of docs/benchmarks.md).
#include <string>
#include <utility>
#include <vector>

namespace sphereguard::peer {

/// One line of the plot: (x, y) points, both > 0 (others are skipped), drawn in `color`.
struct PlotSeries {
  std::string label;
  std::string color = "#1f77b4";
  std::vector<std::pair<double, double>> points;
};

/// A log-log plot: axes span whole decades around the data.
struct LogLogPlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  int width = 720;
  int height = 480;
};

/// The plot as a standalone SVG document (text escaped; decade grid lines and 10^k labels).
std::string render_loglog_svg(const LogLogPlot& plot);

}  // namespace sphereguard::peer

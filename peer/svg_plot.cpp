#include "peer/svg_plot.hpp"

#include "src/report/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace sphereguard::peer {

namespace {

// Text in SVG is escaped as the report's plots do it.
std::string escape(const std::string& text) {
  return internal::xml_escape(text);
}

std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

// "10^k" with a superscript exponent.
std::string decade_label(int k) {
  return "10<tspan dy=\"-6\" font-size=\"10\">" + std::to_string(k) + "</tspan>";
}

}  // namespace

std::string render_loglog_svg(const LogLogPlot& plot) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = 0.0;
  double y_lo = x_lo, y_hi = 0.0;
  for (const PlotSeries& s : plot.series) {
    for (const auto& [x, y] : s.points) {
      if (!(x > 0.0) || !(y > 0.0) || !std::isfinite(x) || !std::isfinite(y)) continue;
      x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
      y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
    }
  }
  if (!(x_hi > 0.0)) x_lo = 1, x_hi = 10, y_lo = 1, y_hi = 10;  // no data: an empty frame
  const int dx_lo = static_cast<int>(std::floor(std::log10(x_lo)));
  const int dx_hi = std::max(dx_lo + 1, static_cast<int>(std::ceil(std::log10(x_hi))));
  const int dy_lo = static_cast<int>(std::floor(std::log10(y_lo)));
  const int dy_hi = std::max(dy_lo + 1, static_cast<int>(std::ceil(std::log10(y_hi))));

  const double left = 80, right = plot.width - 190.0, top = 50, bottom = plot.height - 60.0;
  auto px = [&](double x) {
    return left + (std::log10(x) - dx_lo) / (dx_hi - dx_lo) * (right - left);
  };
  auto py = [&](double y) {
    return bottom - (std::log10(y) - dy_lo) / (dy_hi - dy_lo) * (bottom - top);
  };

  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
                    std::to_string(plot.width) + "\" height=\"" + std::to_string(plot.height) +
                    "\" viewBox=\"0 0 " + std::to_string(plot.width) + " " +
                    std::to_string(plot.height) +
                    "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + num((left + right) / 2) + "\" y=\"28\" text-anchor=\"middle\" " +
         "font-size=\"15\">" + escape(plot.title) + "</text>\n";
  // Decade grid, minor ticks at 2..9 and labels.
  for (int k = dx_lo; k <= dx_hi; ++k) {
    const double x = px(std::pow(10.0, k));
    svg += "<line x1=\"" + num(x) + "\" y1=\"" + num(top) + "\" x2=\"" + num(x) + "\" y2=\"" +
           num(bottom) + "\" stroke=\"#ccc\"/>\n";
    svg += "<text x=\"" + num(x) + "\" y=\"" + num(bottom + 22) + "\" text-anchor=\"middle\">" +
           decade_label(k) + "</text>\n";
    for (int m = 2; m <= 9 && k < dx_hi; ++m) {
      const double xm = px(m * std::pow(10.0, k));
      svg += "<line x1=\"" + num(xm) + "\" y1=\"" + num(bottom) + "\" x2=\"" + num(xm) +
             "\" y2=\"" + num(bottom - 5) + "\" stroke=\"#888\"/>\n";
    }
  }
  for (int k = dy_lo; k <= dy_hi; ++k) {
    const double y = py(std::pow(10.0, k));
    svg += "<line x1=\"" + num(left) + "\" y1=\"" + num(y) + "\" x2=\"" + num(right) + "\" y2=\"" +
           num(y) + "\" stroke=\"#ccc\"/>\n";
    svg += "<text x=\"" + num(left - 8) + "\" y=\"" + num(y + 5) + "\" text-anchor=\"end\">" +
           decade_label(k) + "</text>\n";
    for (int m = 2; m <= 9 && k < dy_hi; ++m) {
      const double ym = py(m * std::pow(10.0, k));
      svg += "<line x1=\"" + num(left) + "\" y1=\"" + num(ym) + "\" x2=\"" + num(left + 5) +
             "\" y2=\"" + num(ym) + "\" stroke=\"#888\"/>\n";
    }
  }
  svg += "<rect x=\"" + num(left) + "\" y=\"" + num(top) + "\" width=\"" + num(right - left) +
         "\" height=\"" + num(bottom - top) + "\" fill=\"none\" stroke=\"black\"/>\n";
  svg += "<text x=\"" + num((left + right) / 2) + "\" y=\"" + num(plot.height - 15.0) +
         "\" text-anchor=\"middle\">" + escape(plot.x_label) + "</text>\n";
  svg += "<text transform=\"translate(22 " + num((top + bottom) / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + escape(plot.y_label) + "</text>\n";

  double legend_y = top + 10;
  for (const PlotSeries& s : plot.series) {
    std::string points;
    std::string markers;
    for (const auto& [x, y] : s.points) {
      if (!(x > 0.0) || !(y > 0.0) || !std::isfinite(x) || !std::isfinite(y)) continue;
      points += num(px(x)) + "," + num(py(y)) + " ";
      markers += "<circle cx=\"" + num(px(x)) + "\" cy=\"" + num(py(y)) + "\" r=\"4\" fill=\"" +
                 escape(s.color) + "\"/>\n";
    }
    if (!points.empty()) {
      svg += "<polyline fill=\"none\" stroke-width=\"2\" stroke=\"" + escape(s.color) +
             "\" points=\"" + points + "\"/>\n" + markers;
    }
    svg += "<line x1=\"" + num(right + 15) + "\" y1=\"" + num(legend_y) + "\" x2=\"" +
           num(right + 40) + "\" y2=\"" + num(legend_y) + "\" stroke-width=\"2\" stroke=\"" +
           escape(s.color) + "\"/>\n";
    svg += "<text x=\"" + num(right + 46) + "\" y=\"" + num(legend_y + 4) + "\">" +
           escape(s.label) + "</text>\n";
    legend_y += 22;
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace sphereguard::peer

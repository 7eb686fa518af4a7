#include "report/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace sphereguard::internal {

namespace {

// Plot area margins (px): room for tick labels and the axis label on the left, the legend on
// the right (at least), the title on top and the x label below (and the markers' labels).
constexpr double kLeft = 62, kRight = 118, kTop = 34, kBottom = 46, kMarkerRow = 14;
constexpr double kLegendRow = 18;   // px an entry
constexpr double kCharWidth = 6.8;  // px, about, of a 12 px Helvetica character

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", v);
  return buffer;
}

// Tick label with as many decimals as the step needs, never "-0".
std::string tick_label(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::abs(v) < step * 1e-6) v = 0.0;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

double tick_step(double range, int target) {
  const double raw = range / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / magnitude;
  const double nice = norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0;
  return nice * magnitude;
}

}  // namespace

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo < 1e-12) {
    const double pad = std::max(std::abs(lo) * 0.1, 1e-3);
    lo -= pad;
    hi += pad;
  }
  const double step = tick_step(hi - lo, target);
  const double first = std::floor(lo / step + 1e-9) * step;
  const double last = std::ceil(hi / step - 1e-9) * step;
  std::vector<double> ticks;
  for (int k = 0; first + k * step <= last + step * 1e-6 && k < 1000; ++k) {
    ticks.push_back(first + k * step);
  }
  return ticks;
}

std::string line_plot_svg(const LinePlot& plot) {
  std::size_t n = plot.failed.size();
  for (const PlotSeries& s : plot.series) n = std::max(n, s.y.size());
  const bool any_failed =
      std::find(plot.failed.begin(), plot.failed.end(), true) != plot.failed.end();
  // The legend sets the right margin (its longest label) and the least height (its entries).
  std::size_t longest = 0;
  for (const PlotSeries& s : plot.series) longest = std::max(longest, s.label.size());
  for (const PlotLevel& l : plot.levels) longest = std::max(longest, l.label.size());
  const std::size_t entries = plot.series.size() + plot.levels.size() + (any_failed ? 1 : 0);
  const double right = std::max(kRight, std::ceil(36 + kCharWidth * static_cast<double>(longest)));
  const double bottom = kBottom + (plot.markers.empty() ? 0.0 : kMarkerRow);
  const double w = std::round(plot.width - kRight + right);
  const double h =
      std::max<double>(plot.height, kTop + kLegendRow * static_cast<double>(entries) + bottom);
  const double plot_w = w - kLeft - right, plot_h = h - kTop - bottom;
  const double x_first = kLeft, x_last = kLeft + plot_w;

  // The y range: every finite value, on round ticks.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const PlotSeries& s : plot.series) {
    for (double v : s.y) {
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  const bool has_data = std::isfinite(lo);
  if (!has_data) {
    lo = 0.0;
    hi = 1.0;
  }
  if (plot.zero_line) {
    lo = std::min(lo, 0.0);
    hi = std::max(hi, 0.0);
  }
  for (const PlotLevel& l : plot.levels) {
    if (!std::isfinite(l.y)) continue;
    lo = std::min(lo, l.y);
    hi = std::max(hi, l.y);
  }
  const std::vector<double> y_ticks = nice_ticks(lo, hi, 6);
  const double y_lo = y_ticks.front(), y_hi = y_ticks.back();
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0;
  auto px = [&](double i) {  // waypoint number (1-based) to pixel
    return n > 1 ? x_first + (i - 1.0) / static_cast<double>(n - 1) * plot_w : x_first + plot_w / 2;
  };
  auto py = [&](double v) { return kTop + (y_hi - v) / (y_hi - y_lo) * plot_h; };

  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\"";
  if (!plot.id.empty()) svg += " id=\"" + xml_escape(plot.id) + "\"";
  const std::string width = std::to_string(static_cast<int>(w));
  const std::string height = std::to_string(static_cast<int>(h));
  svg += " width=\"" + width + "\" height=\"" + height + "\" viewBox=\"0 0 " + width + " " +
         height + "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\"";
  if (plot.cursor) {
    svg += " data-x-first=\"" + num(x_first) + "\" data-x-last=\"" + num(x_last) +
           "\" data-count=\"" + std::to_string(n) + "\"";
  }
  svg += ">\n<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  svg += "<text x=\"" + num(kLeft) + "\" y=\"20\" font-size=\"14\" font-weight=\"bold\">" +
         xml_escape(plot.title) + "</text>\n";

  // Failed waypoints: shaded bands.
  const double band = n > 1 ? plot_w / static_cast<double>(n - 1) : plot_w;
  for (std::size_t i = 0; i < plot.failed.size(); ++i) {
    if (!plot.failed[i]) continue;
    const double x0 = std::max(x_first, px(static_cast<double>(i + 1)) - band / 2);
    const double x1 = std::min(x_last, px(static_cast<double>(i + 1)) + band / 2);
    svg += "<rect x=\"" + num(x0) + "\" y=\"" + num(kTop) + "\" width=\"" + num(x1 - x0) +
           "\" height=\"" + num(plot_h) + "\" fill=\"#fbd5d5\"/>\n";
  }

  // Grid, ticks and labels.
  svg += "<g stroke=\"#e3e3e3\" stroke-width=\"1\">\n";
  for (double t : y_ticks) {
    svg += "<line x1=\"" + num(x_first) + "\" x2=\"" + num(x_last) + "\" y1=\"" + num(py(t)) +
           "\" y2=\"" + num(py(t)) + "\"/>\n";
  }
  std::vector<double> x_ticks;
  if (n >= 1 && plot.x_ticks) {
    x_ticks.push_back(1.0);
    const double step = n > 1 ? tick_step(static_cast<double>(n - 1), 8) : 1.0;
    const double x_step = std::max(1.0, std::round(step));
    for (double t = x_step; t <= static_cast<double>(n) + 1e-9; t += x_step) {
      if (t - 1.0 > x_step * 0.4) x_ticks.push_back(t);
    }
  }
  for (double t : x_ticks) {
    svg += "<line x1=\"" + num(px(t)) + "\" x2=\"" + num(px(t)) + "\" y1=\"" + num(kTop) +
           "\" y2=\"" + num(kTop + plot_h) + "\"/>\n";
  }
  svg += "</g>\n<g fill=\"#333333\" text-anchor=\"end\">\n";
  for (double t : y_ticks) {
    svg += "<text x=\"" + num(x_first - 6) + "\" y=\"" + num(py(t) + 4) + "\">" +
           tick_label(t, y_step) + "</text>\n";
  }
  svg += "</g>\n<g fill=\"#333333\" text-anchor=\"middle\">\n";
  for (double t : x_ticks) {
    svg += "<text x=\"" + num(px(t)) + "\" y=\"" + num(kTop + plot_h + 16) + "\">" +
           tick_label(t, 1.0) + "</text>\n";
  }
  for (const PlotMarker& m : plot.markers) {  // the path's corners, under the tick labels
    if (!(m.x >= 1.0 && m.x <= static_cast<double>(std::max<std::size_t>(n, 1)))) continue;
    svg += "<text class=\"sg-marker\" x=\"" + num(px(m.x)) + "\" y=\"" +
           num(kTop + plot_h + 16 + kMarkerRow) + "\" font-weight=\"bold\">" + xml_escape(m.label) +
           "</text>\n";
  }
  svg += "<text x=\"" + num(x_first + plot_w / 2) + "\" y=\"" + num(h - 10) + "\">" +
         xml_escape(plot.x_label) + "</text>\n";
  svg += "<text transform=\"translate(16 " + num(kTop + plot_h / 2) + ") rotate(-90)\">" +
         xml_escape(plot.y_label) + "</text>\n</g>\n";
  for (const PlotMarker& m : plot.markers) {
    if (!(m.x >= 1.0 && m.x <= static_cast<double>(std::max<std::size_t>(n, 1)))) continue;
    svg += "<line class=\"sg-marker-line\" x1=\"" + num(px(m.x)) + "\" x2=\"" + num(px(m.x)) +
           "\" y1=\"" + num(kTop) + "\" y2=\"" + num(kTop + plot_h) +
           "\" stroke=\"#9ca3af\" stroke-width=\"1\" stroke-dasharray=\"2 3\"/>\n";
  }
  for (const PlotLevel& l : plot.levels) {
    if (!std::isfinite(l.y)) continue;
    svg += "<line class=\"sg-level\" x1=\"" + num(x_first) + "\" x2=\"" + num(x_last) + "\" y1=\"" +
           num(py(l.y)) + "\" y2=\"" + num(py(l.y)) + "\" stroke=\"" + xml_escape(l.color) +
           "\" stroke-width=\"1.2\" stroke-dasharray=\"6 4\"><title>" + xml_escape(l.label) +
           "</title></line>\n";
  }
  if (plot.zero_line && y_lo < 0.0 && y_hi > 0.0) {
    svg += "<line x1=\"" + num(x_first) + "\" x2=\"" + num(x_last) + "\" y1=\"" + num(py(0)) +
           "\" y2=\"" + num(py(0)) + "\" stroke=\"#555555\" stroke-width=\"1.2\"/>\n";
  }
  svg += "<rect x=\"" + num(x_first) + "\" y=\"" + num(kTop) + "\" width=\"" + num(plot_w) +
         "\" height=\"" + num(plot_h) + "\" fill=\"none\" stroke=\"#888888\"/>\n";
  if (!has_data) {
    svg += "<text x=\"" + num(x_first + plot_w / 2) + "\" y=\"" + num(kTop + plot_h / 2) +
           "\" text-anchor=\"middle\" fill=\"#b91c1c\">no solved waypoint</text>\n";
  }

  // Curves: one path per series, broken at gaps; a lone point gets a dot.
  for (const PlotSeries& s : plot.series) {
    std::string d;
    std::string dots;
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      const bool prev = i > 0 && std::isfinite(s.y[i - 1]);
      const bool next = i + 1 < s.y.size() && std::isfinite(s.y[i + 1]);
      const double x = px(static_cast<double>(i + 1)), y = py(s.y[i]);
      d += (prev ? "L" : "M") + num(x) + " " + num(y);
      if (!prev && !next) {
        dots += "<circle cx=\"" + num(x) + "\" cy=\"" + num(y) + "\" r=\"2\" fill=\"" +
                xml_escape(s.color) + "\"/>";
      }
    }
    svg += "<path fill=\"none\" stroke=\"" + xml_escape(s.color) +
           "\" stroke-width=\"1.6\" stroke-linejoin=\"round\" d=\"" + d + "\"><title>" +
           xml_escape(s.label) + "</title></path>" + dots + "\n";
  }

  // Legend, right of the plot area.
  const double legend_x = x_last + 12;
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const double y = kTop + 8 + kLegendRow * static_cast<double>(k);
    svg += "<line x1=\"" + num(legend_x) + "\" x2=\"" + num(legend_x + 18) + "\" y1=\"" + num(y) +
           "\" y2=\"" + num(y) + "\" stroke=\"" + xml_escape(plot.series[k].color) +
           "\" stroke-width=\"2.5\"/><text x=\"" + num(legend_x + 24) + "\" y=\"" + num(y + 4) +
           "\">" + xml_escape(plot.series[k].label) + "</text>\n";
  }
  for (std::size_t k = 0; k < plot.levels.size(); ++k) {
    const double y = kTop + 8 + kLegendRow * static_cast<double>(plot.series.size() + k);
    svg += "<line x1=\"" + num(legend_x) + "\" x2=\"" + num(legend_x + 18) + "\" y1=\"" + num(y) +
           "\" y2=\"" + num(y) + "\" stroke=\"" + xml_escape(plot.levels[k].color) +
           "\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/><text x=\"" + num(legend_x + 24) +
           "\" y=\"" + num(y + 4) + "\">" + xml_escape(plot.levels[k].label) + "</text>\n";
  }
  if (any_failed) {
    const double y =
        kTop + 8 + kLegendRow * static_cast<double>(plot.series.size() + plot.levels.size());
    svg += "<rect x=\"" + num(legend_x) + "\" y=\"" + num(y - 6) +
           "\" width=\"18\" height=\"12\" fill=\"#fbd5d5\"/><text x=\"" + num(legend_x + 24) +
           "\" y=\"" + num(y + 4) + "\">" + xml_escape(plot.shade_label) + "</text>\n";
  }
  if (plot.cursor) {
    svg += "<line class=\"sg-cursor\" x1=\"" + num(px(1)) + "\" x2=\"" + num(px(1)) + "\" y1=\"" +
           num(kTop) + "\" y2=\"" + num(kTop + plot_h) +
           "\" stroke=\"#111111\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"/>\n";
  }
  svg += "</svg>\n";
  return svg;
}

std::string table_row(const std::string& key, const std::string& value, const std::string& cls) {
  return "<tr" + (cls.empty() ? std::string() : " class=\"" + cls + "\"") + "><th>" +
         xml_escape(key) + "</th><td>" + xml_escape(value) + "</td></tr>\n";
}

}  // namespace sphereguard::internal

#pragma once
// Line plots as SVG text, for the paper's Fig. 8 (joint angles and distances against the
// waypoint). Written by hand: no plotting library, the same SVG in the report and the files.
#include <string>
#include <vector>

namespace sphereguard::internal {

/// One curve: a y value per x = 1, 2, ...; NaN leaves a gap.
struct PlotSeries {
  std::string label;
  std::string color;  ///< CSS colour
  std::vector<double> y;
};

/// A vertical line at x (waypoint number, fractional between two) labelled under the x axis: a
/// corner of the cleaning path.
struct PlotMarker {
  double x = 1.0;
  std::string label;
};

/// A horizontal dashed reference line at y, with a legend entry.
struct PlotLevel {
  double y = 0.0;
  std::string label;
  std::string color;  ///< CSS colour
};

/// A line plot against the waypoint number 1..n.
struct LinePlot {
  std::string title;
  std::string x_label = "waypoint";
  std::string y_label;
  std::vector<PlotSeries> series;
  std::vector<bool> failed;            ///< per x: shaded as a failed waypoint
  std::string shade_label = "failed";  ///< the legend entry of the shaded x
  bool x_ticks = true;     ///< numbered x ticks (off when the markers label the axis, e.g. in time)
  bool zero_line = false;  ///< emphasise y = 0 (contact, for clearances)
  std::vector<PlotMarker> markers;  ///< x in [1, n]; others are not drawn
  std::vector<PlotLevel> levels;    ///< inside the y range
  /// px; the legend's column widens the SVG for labels longer than about 13 characters
  int width = 720;
  /// px; the SVG grows when the legend needs more room (about 18 px an entry)
  int height = 380;
  /// For the HTML page: an id on <svg>, the mapping from waypoint to pixel as data attributes
  /// (data-x-first, data-x-last, data-count) and a movable cursor line (class "sg-cursor").
  std::string id;
  bool cursor = false;
};

/// The plot as a complete <svg> element (no XML prolog), self-contained (inline styles).
std::string line_plot_svg(const LinePlot& plot);

/// Round tick values covering [lo, hi] (about `target` of them, steps of 1, 2 or 5 times 10^k).
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

/// One row of an HTML summary table: <tr class="cls"><th>key</th><td>value</td></tr> (escaped).
std::string table_row(const std::string& key, const std::string& value,
                      const std::string& cls = "");
/// Escapes &, <, >, " and ' for XML/HTML text and attribute values.
std::string xml_escape(const std::string& text);

}  // namespace sphereguard::internal

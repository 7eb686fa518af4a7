#include "sphereguard/report/simulation_report.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "report/svg_plot.hpp"

namespace sphereguard {

namespace {

constexpr std::size_t kPlotPoints = 1500;  // samples drawn per curve (the CSV has them all)

// Every k-th sample so that at most kPlotPoints are drawn.
std::vector<const SimulationSample*> drawn(const SimulationResult& r) {
  const std::size_t k =
      std::max<std::size_t>(1, (r.samples.size() + kPlotPoints - 1) / kPlotPoints);
  std::vector<const SimulationSample*> out;
  for (std::size_t i = 0; i < r.samples.size(); i += k) out.push_back(&r.samples[i]);
  return out;
}

// A plot over the drawn samples: x marks every few seconds, paused and stopped spans shaded.
internal::LinePlot time_plot(const std::vector<const SimulationSample*>& s, std::string title,
                             std::string y_label) {
  internal::LinePlot plot;
  plot.title = std::move(title);
  plot.y_label = std::move(y_label);
  plot.x_label = "time (s)";
  plot.shade_label = "paused / stopped";
  plot.x_ticks = false;  // the markers give the time
  const double end = s.empty() ? 0.0 : s.back()->t_s;
  const double step = end > 40 ? 10.0 : end > 12 ? 5.0 : 1.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::string state = s[i]->state;
    plot.failed.push_back(state == "paused" || state == "stopped");
    if (i > 0 && std::floor(s[i]->t_s / step) > std::floor(s[i - 1]->t_s / step)) {
      char label[32];
      std::snprintf(label, sizeof label, "%g s", step * std::floor(s[i]->t_s / step));
      plot.markers.push_back({static_cast<double>(i + 1), label});
    }
  }
  return plot;
}

std::string mm(double v) {
  if (!std::isfinite(v)) return "none";
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", 1e3 * v);
  return text;
}

}  // namespace

std::string simulation_clearance_svg(const SimulationResult& r, double safety) {
  const auto s = drawn(r);
  internal::LinePlot plot = time_plot(s, "Clearances during the run", "clearance (m)");
  internal::PlotSeries env{"environment spheres", "#1f77b4", {}},
      intruder{"intruders", "#d62728", {}};
  for (const SimulationSample* x : s) {
    env.y.push_back(x->env_clearance);
    intruder.y.push_back(std::isinf(x->intruder_clearance) ? std::nan("") : x->intruder_clearance);
  }
  plot.series = {env, intruder};
  plot.zero_line = true;
  plot.levels = {{safety, "Ds (to an intruder)", "#d62728"}};
  return internal::line_plot_svg(plot);
}

std::string simulation_deviation_svg(const SimulationResult& r) {
  const auto s = drawn(r);
  internal::LinePlot plot = time_plot(s, "Deviation from the plan", "tip (mm), joints (deg)");
  internal::PlotSeries tip{"nozzle tip (mm)", "#2ca02c", {}},
      joints{"|q_ref - q| (deg)", "#9467bd", {}};
  for (const SimulationSample* x : s) {
    tip.y.push_back(1e3 * x->tip_deviation);
    joints.y.push_back(x->joint_error * 180.0 / std::numbers::pi);
  }
  plot.series = {tip, joints};
  return internal::line_plot_svg(plot);
}

std::string simulation_report_html(const SimulationResult& r, const BridgeRun& run,
                                   const std::string& intruder_source) {
  const bool safe = r.verdict.rfind("SAFE", 0) == 0;
  std::string table;
  table += internal::table_row("scene", run.scene.source);
  table += internal::table_row("intruders", intruder_source);
  table += internal::table_row("control steps", std::to_string(r.samples.size()));
  char text[64];
  std::snprintf(text, sizeof text, "%.3f s", r.samples.empty() ? 0.0 : r.samples.back().t_s);
  table += internal::table_row("simulated", text);
  table += internal::table_row("completed", r.completed ? "yes" : "no");
  table += internal::table_row(
      "stopped (blocked)", r.stopped ? "yes, at " + std::to_string(r.stopped_at_s) + " s" : "no");
  table += internal::table_row("closest to the environment spheres", mm(r.min_env_clearance));
  table += internal::table_row("closest to an intruder (exact)", mm(r.min_intruder_clearance));
  table += internal::table_row("largest tip deviation", mm(r.max_tip_deviation));
  std::string spans;
  for (const auto& [a, b] : r.deviations) {
    std::snprintf(text, sizeof text, "%s%.2f-%.2f s", spans.empty() ? "" : ", ", a, b);
    spans += text;
  }
  table += internal::table_row("deviated (tip > 5 mm off)", spans.empty() ? "never" : spans);
  table += internal::table_row("steps without a feasible QP", std::to_string(r.infeasible_steps));
  table += internal::table_row("certified",
                               "no: a reactive motion is not certified; re-check or re-plan");
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html +=
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
      "style-src 'unsafe-inline'\">\n";
  html += "<title>sphereguard simulation: " + internal::xml_escape(run.scene.source) + "</title>\n";
  html +=
      "<style>body{font-family:sans-serif;margin:1.5em;max-width:1100px}"
      ".v{padding:.6em;border-radius:4px;font-weight:bold}.safe{background:#d8f3dc}"
      ".unsafe{background:#fbd5d5}th{text-align:left;padding-right:1em}</style>\n";
  html += "</head>\n<body>\n<h1>sphereguard simulation</h1>\n";
  html += "<div id=\"sg-verdict\" class=\"v " + std::string(safe ? "safe" : "unsafe") + "\">" +
          internal::xml_escape(r.verdict) + "</div>\n";
  html += "<h2>Summary</h2>\n<table>\n" + table + "</table>\n<h2>Plots</h2>\n";
  html += simulation_clearance_svg(r, run.certificate.safety) + "\n";
  html += simulation_deviation_svg(r) + "\n</body>\n</html>\n";
  return html;
}

}  // namespace sphereguard

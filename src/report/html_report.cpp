#include "sphereguard/report/html_report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "report/report_data.hpp"
#include "report/report_page.hpp"
#include "report/svg_plot.hpp"
#include "report/viewer_assets.hpp"
#include "sphereguard/core/output_set.hpp"
#include "sphereguard/job/clearance_groups.hpp"

namespace sphereguard {

namespace {

using internal::xml_escape;

constexpr double kDeg = 180.0 / M_PI;
constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

template <class... Values>
std::string format(const char* pattern, Values... values) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, pattern, values...);
  return buffer;
}

std::vector<bool> failed_waypoints(const BridgeRun& run) {
  std::vector<bool> failed;
  for (const WaypointResult& w : run.track.waypoints) failed.push_back(!w.solved);
  return failed;
}

// The path's marks (path_marks: its corners, or the first target of each named segment).
std::vector<internal::PlotMarker> corner_markers(const BridgeRun& run) {
  std::vector<internal::PlotMarker> markers;
  for (const PathMark& m : path_marks(run.scene.task.path, run.path)) {
    markers.push_back({m.waypoint, m.label});
  }
  return markers;
}

internal::LinePlot joints_plot(const BridgeRun& run) {
  internal::LinePlot plot;
  plot.markers = corner_markers(run);
  const int joints = run.scene.robot.model.num_joints();
  plot.title = "Joint angles q1-q" + std::to_string(joints) + " (cf. the paper's Fig. 8)";
  plot.y_label = "joint angle (deg)";
  plot.failed = failed_waypoints(run);
  for (int j = 0; j < joints; ++j) {
    internal::PlotSeries s{"q" + std::to_string(j + 1), kPalette[j % 10], {}};
    for (const WaypointResult& w : run.track.waypoints) {
      s.y.push_back(w.solved && j < w.q.size() ? w.q[j] * kDeg
                                               : std::numeric_limits<double>::quiet_NaN());
    }
    plot.series.push_back(std::move(s));
  }
  return plot;
}

// The Fig. 8 distances: one curve per column of clearance_groups (the paper's d1..d7, else the
// smallest clearance per moving link, then the flange and the nozzle tip), a dashed line at Ds.
internal::LinePlot distances_plot(const BridgeRun& run) {
  internal::LinePlot plot;
  const std::vector<ClearanceGroup> groups = clearance_groups(run);
  if (paper_distance_view(run)) {
    plot.title = "Distances d1-d" + std::to_string(groups.size()) +
                 " to the environment (the paper's Fig. 8)";
  } else {
    plot.title = "Smallest clearance per link to the environment (" +
                 std::to_string(run.spheres.spheres.size()) + " robot spheres)";
  }
  plot.y_label = "clearance (m)";
  plot.failed = failed_waypoints(run);
  plot.zero_line = true;
  plot.markers = corner_markers(run);
  if (run.certificate.safety > 0.0) {
    plot.levels.push_back({run.certificate.safety,
                           "Ds " + format("%.1f mm", 1e3 * run.certificate.safety), "#b91c1c"});
  }
  for (std::size_t k = 0; k < groups.size(); ++k) {
    internal::PlotSeries s{groups[k].label, kPalette[k % 10], {}};
    for (const WaypointResult& w : run.track.waypoints) {
      s.y.push_back(group_clearance(w, groups[k]));
    }
    plot.series.push_back(std::move(s));
  }
  return plot;
}

std::string row(const std::string& key, const std::string& value, const std::string& cls = "") {
  return internal::table_row(key, value, cls);
}

std::string yes_no(bool v) {
  return v ? "yes" : "no";
}

// The rows of both pages on the models: environment spheres, their certificate, robot spheres.
std::string model_rows(const SphereIndex& environment, const SafetyCertificate& c,
                       const RobotSpheres& robot) {
  return row("environment spheres", std::to_string(environment.spheres().size()) + " (R " +
                                        format("%.3f m", c.env_radius) + ", " +
                                        layout_name(c.layout) + " layout)") +
         row("guaranteed clearance",
             format("%.2f mm", 1e3 * c.guaranteed_clearance) + " (Ds " +
                 format("%.2f mm", 1e3 * c.safety) + ")",
             c.safe ? "sg-ok" : "sg-bad") +
         row("robot spheres", std::to_string(robot.spheres.size()) + ", smallest r " +
                                  format("%.3f m", robot.min_radius()));
}

// One row a scan region (summary.json's scan_regions): where the scans found more than the CAD.
std::string scan_region_rows(const nlohmann::json& regions) {
  std::string rows;
  for (std::size_t k = 0; k < regions.size(); ++k) {
    const nlohmann::json& r = regions[k];
    const auto size = r["size_m"].get<std::vector<double>>();
    const auto lo = r["min"].get<std::vector<double>>();
    char text[320];
    std::snprintf(text, sizeof text,
                  "cloud '%s': %zu points up to %.1f mm off the CAD, %.3f x %.3f x %.3f m from "
                  "(%.3f, %.3f, %.3f) m",
                  r["cloud"].get<std::string>().c_str(), r["points"].get<std::size_t>(),
                  1e3 * r["max_deviation_m"].get<double>(), size[0], size[1], size[2], lo[0], lo[1],
                  lo[2]);
    rows += row("scan region " + std::to_string(k + 1), text, "sg-scan");
  }
  return rows;
}

// The rows on the poses the job solved (none for a checked trajectory): errors, cone, how the
// path was tracked, timings.
std::string solve_rows(const BridgeRun& run, const nlohmann::json& s) {
  return row("worst aim error", format("%.2f mm", 1e3 * s["max_aim_error_m"].get<double>())) +
         row("worst stand-off error",
             format("%.2f mm", 1e3 * s["max_standoff_error_m"].get<double>())) +
         row("largest cone angle",
             format("%.1f deg", s["max_cone_angle_deg"].get<double>()) + " (limit " +
                 format("%.0f deg", run.scene.task.options.cone * kDeg) + ")") +
         row("path tracked",
             s["tracked_backward"].get<bool>() ? "from its end" : "from its start") +
         row("solve time", format("%.1f ms", run.solve_ms) + " (spherize " +
                               format("%.1f ms", run.spherize_ms) + ")");
}

std::string summary_table(const BridgeRun& run, const nlohmann::json& s) {
  const SafetyCertificate& c = run.certificate;
  const int waypoints = s["waypoints"].get<int>();
  const int solved = s["solved"].get<int>();
  const int segments = s["segments"].get<int>();
  const int certified = s["segments_certified"].get<int>();
  std::string t = "<table class=\"sg-table\" id=\"sg-summary\">\n";
  t += row(run.checked ? "configurations collision-free and within the limits"
                       : "waypoints solved and verified",
           std::to_string(solved) + " / " + std::to_string(waypoints),
           solved == waypoints ? "sg-ok" : "sg-bad");
  t += row("segments certified collision-free",
           std::to_string(certified) + " / " + std::to_string(segments),
           certified == segments ? "sg-ok" : "sg-bad");
  if (!run.checked) {
    t += row("intermediate points (10-deg rule)",
             std::to_string(s["intermediate_points"].get<int>()));
  }
  t += model_rows(run.environment, c, run.spheres);
  // The plot's columns (the paper's d1..d7, else per moving link); every sphere's in summary.json.
  for (const ClearanceGroup& group : clearance_groups(run)) {
    std::size_t closest = 0;
    const double d = group_min_clearance(run, group, &closest);
    std::string value = std::isfinite(d) ? format("%.4f m", d) : "-";
    if (std::isfinite(d) && group.columns.size() > 1) {
      value += " (d" + std::to_string(closest + 1) + " " + distance_column_name(run, closest) + ")";
    }
    t += row("min " + group.label, value, std::isfinite(d) && d <= 0.0 ? "sg-bad" : "");
  }
  if (!paper_distance_view(run)) {
    std::size_t fixed = 0;
    for (const SphereLink& link : sphere_links(run)) fixed += link.moves ? 0 : link.spheres.size();
    if (fixed > 0) {
      t += row("spheres that never move",
               std::to_string(fixed) + " (left out above; in summary.json and distances.csv)");
    }
  }
  t += row("largest joint step", format("%.1f deg", s["max_joint_step_deg"].get<double>()));
  if (!run.checked) t += solve_rows(run, s);
  t += row("joint limits respected", yes_no(s["joint_limits_respected"].get<bool>()));
  for (const auto& m : s["planned_motions"]) {
    const bool solved = m["status"].get<std::string>() == "solved";
    std::string what = m["status"].get<std::string>();
    if (solved) {
      what =
          std::to_string(m["segments_certified"].get<int>()) + " segment(s) certified, min " +
          (m["min_clearance_m"].is_null() ? std::string("-")
                                          : format("%.4f m", m["min_clearance_m"].get<double>())) +
          ", " + format("%.1f ms", m["plan_time_ms"].get<double>()) + ", " +
          format("%.2f s", m["duration_s"].get<double>());
    } else {
      what += ": " + m["message"].get<std::string>();
    }
    t += row("planned " + m["from"].get<std::string>() + " -> " + m["to"].get<std::string>(), what,
             solved ? "sg-ok" : "sg-bad");
  }
  if (!s["planned_motions"].empty()) {
    t += row("motion duration", format("%.2f s", s["duration_s"].get<double>()));
  }
  t += scan_region_rows(s["scan_regions"]);
  for (const auto& f : s["failed_waypoints"]) {
    t += row("FAILED waypoint " + std::to_string(f["waypoint"].get<int>()),
             f["reason"].get<std::string>(), "sg-bad");
  }
  for (const auto& u : s["uncertified_segments"]) {
    t += row("NOT CERTIFIED segment",
             std::to_string(u["from_waypoint"].get<int>()) + " -> " +
                 std::to_string(u["to_waypoint"].get<int>()),
             "sg-bad");
  }
  t += "</table>\n";
  return t;
}

// Text that may not end the element it is inlined in: "</script" becomes "<\/script" (the same
// string, regular expression or comment in JavaScript, and the same selector text in CSS).
std::string guard_closing_tag(std::string text, const std::string& tag) {
  const std::string needle = "</" + tag;
  for (std::size_t i = 0; i + needle.size() <= text.size(); ++i) {
    bool match = true;
    for (std::size_t k = 0; k < needle.size() && match; ++k) {
      match = std::tolower(static_cast<unsigned char>(text[i + k])) == needle[k];
    }
    if (match) {
      text.insert(i + 1, "\\");
      i += needle.size();
    }
  }
  return text;
}

// JSON for a <script type="application/json">: every '<' (only ever inside strings) as \u003c.
std::string script_safe_json(const nlohmann::json& data) {
  const std::string text = data.dump();
  std::string out;
  out.reserve(text.size() + 64);
  for (char ch : text) {
    if (ch == '<') {
      out += "\\u003c";
    } else {
      out += ch;
    }
  }
  return out;
}

// Runs before the bundle, so even a script that fails to parse marks the page.
constexpr const char* kErrorHook =
    "(function(){function mark(m){var b=document.body;if(b&&!b.hasAttribute('data-viewer-error'))"
    "b.setAttribute('data-viewer-error',String(m).slice(0,500));}"
    "window.addEventListener('error',function(e){mark(e.message||'script error');});"
    "window.addEventListener('unhandledrejection',function(e){var r=e.reason;"
    "mark('unhandled rejection: '+(r&&r.message?r.message:r));});"
    "window.sphereguardMarkError=mark;})();";

}  // namespace

std::string internal::page_html(const internal::PageParts& parts) {
  const nlohmann::json& data = *parts.data;
  const std::size_t frames = data["motion"].size();
  const std::string source = xml_escape(parts.source);
  std::string html;
  html.reserve(8u << 20);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  // Offline by construction: the page may load nothing from anywhere.
  html +=
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src "
      "'unsafe-inline'; style-src 'unsafe-inline'; img-src data: blob:\">\n";
  html += "<title>sphereguard report: " + source + "</title>\n";
  html += "<style>\n" + guard_closing_tag(internal::viewer_style(), "style") + "\n</style>\n";
  html += "</head>\n<body data-viewer-ready=\"false\">\n<script>" + std::string(kErrorHook) +
          "</script>\n";
  html += "<header class=\"sg-header\">\n<h1>sphereguard report</h1>\n";
  html += "<div class=\"sg-source\">scene: " + source +
          " &middot; robot: " + xml_escape(parts.robot) + " &middot; " + xml_escape(parts.what) +
          "</div>\n";
  html += "<div id=\"sg-verdict\" class=\"sg-verdict " +
          std::string(parts.safe ? "sg-verdict-safe" : "sg-verdict-unsafe") + "\">" +
          xml_escape(parts.verdict) + "</div>\n</header>\n";
  html += "<main class=\"sg-main\">\n<section class=\"sg-view\">\n";
  html +=
      "<div id=\"sg-viewport\" class=\"sg-viewport\"><noscript>The 3D view needs JavaScript; the "
      "plots and the summary below do not.</noscript><div id=\"sg-legend\" "
      "class=\"sg-legend\"></div></div>\n";
  html += "<div class=\"sg-controls\">\n";
  html += "<button id=\"sg-play\" type=\"button\">&#9654; Play</button>\n";
  html += "<input id=\"sg-slider\" type=\"range\" min=\"1\" max=\"" +
          std::to_string(std::max<std::size_t>(frames, 1)) +
          "\" value=\"1\" step=\"1\" aria-label=\"frame of the motion\">\n";
  html += "<span id=\"sg-waypoint-label\" class=\"sg-waypoint-label\">1 / " +
          std::to_string(frames) + "</span>\n";
  html += "<span class=\"sg-toggles\">\n";
  const std::pair<const char*, const char*> toggles[] = {
      {"structure", "structure"},         {"meshes", "structure meshes"},
      {"clouds", "scanned clouds"},       {"env", "environment spheres"},
      {"surface", "virtual surface"},     {"robot", "robot"},
      {"robot-spheres", "robot spheres"}, {"path", "path and nozzle"},
      {"planned", "planned motions"},     {"scan-regions", "scan regions"}};
  std::vector<internal::PageToggle> all;
  for (const auto& [id, label] : toggles) all.push_back({id, label, std::string(id) != "surface"});
  all.insert(all.end(), parts.toggles.begin(), parts.toggles.end());
  for (const internal::PageToggle& t : all) {
    html += "<label><input type=\"checkbox\" id=\"sg-toggle-" + xml_escape(t.id) + "\"" +
            (t.on ? " checked" : "") + "> " + xml_escape(t.label) + "</label>\n";
  }
  html += "</span>\n</div>\n</section>\n";
  html +=
      "<aside class=\"sg-side\">\n" + parts.before_summary + "<h2>Summary</h2>\n" + parts.summary;
  html += "<h2 id=\"sg-frame-title\">Frame 1</h2>\n";
  html += "<table class=\"sg-table\" id=\"sg-wp-table\"></table>\n</aside>\n";
  if (!parts.plots.empty()) html += "<section class=\"sg-plots\">\n" + parts.plots + "</section>\n";
  html += "</main>\n";
  html +=
      "<script type=\"application/json\" id=\"sg-data\">" + script_safe_json(data) + "</script>\n";
  html += "<script>\n" + guard_closing_tag(internal::viewer_script(), "script") + "\n</script>\n";
  html += "</body>\n</html>\n";
  return html;
}

namespace {

// The plan report's summary: status, ends, certificates, clearance, timings, environment.
std::string plan_summary_table(const PlanRun& run) {
  const MotionPlan& plan = run.plan;
  const SafetyCertificate& c = run.certificate;
  auto joints = [](const Eigen::VectorXd& q) {
    std::string text;
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      text += (j ? ", " : "") + format("%.1f", q[j] * kDeg);
    }
    return text + " deg";
  };
  std::string t = "<table class=\"sg-table\" id=\"sg-summary\">\n";
  t += row("status", to_string(plan.status), plan.solved() ? "sg-ok" : "sg-bad");
  t += row("planned start -> goal", plan.message, plan.solved() ? "sg-ok" : "sg-bad");
  t += row("start", joints(run.q_start));
  t += row("goal", joints(run.q_goal));
  if (run.goal_target) {
    const PathTarget& target = *run.goal_target;
    const Vec3 &p = target.position, &n = target.normal;
    t += row("goal target (nozzle aimed at)",
             format("(%.4f, %.4f, %.4f) m, normal (%.3f, %.3f, %.3f)", p.x(), p.y(), p.z(), n.x(),
                    n.y(), n.z()));
    const PoseVerification& v = run.goal_pose.verification;
    t += run.goal_pose.solved
             ? row("goal pose",
                   format("verified: aim %.2f mm, stand-off error %.2f mm, cone %.1f deg",
                          1e3 * v.aim_error, 1e3 * v.standoff_error, v.cone_angle * kDeg),
                   "sg-ok")
             : row("goal pose", "not solved: " + run.goal_pose.failure, "sg-bad");
  }
  if (plan.solved()) {
    t += row("segments certified collision-free",
             std::to_string(plan.segments.size()) + " / " + std::to_string(plan.segments.size()),
             "sg-ok");
    t += row("configurations", std::to_string(plan.waypoints.size()));
    t += row("min clearance (checked configurations)", format("%.4f m", plan_min_clearance(plan)));
    t += row("joint-space length", format("%.3f rad", plan.length));
    t += row("duration", format("%.2f s", run.timed.duration_s()) + " (rest to rest per segment)");
  }
  t += row("plan time", format("%.2f ms", plan.total_ms) + " (" + std::to_string(plan.iterations) +
                            " iterations)");
  t += model_rows(run.environment, c, run.spheres);
  t += "</table>\n";
  return t;
}

}  // namespace

std::string joints_svg(const BridgeRun& run) {
  return internal::line_plot_svg(joints_plot(run));
}

std::string distances_svg(const BridgeRun& run) {
  return internal::line_plot_svg(distances_plot(run));
}

internal::PageParts internal::bridge_page_parts(const BridgeRun& run, const nlohmann::json& data) {
  internal::LinePlot joints = joints_plot(run);
  joints.id = "sg-plot-joints";
  joints.cursor = true;
  internal::LinePlot distances = distances_plot(run);
  distances.id = "sg-plot-distances";
  distances.cursor = true;
  internal::PageParts parts;
  parts.source = run.scene.source;
  parts.robot = run.scene.robot.model.name;
  parts.what =
      std::to_string(run.path.size()) +
      (run.checked ? " configurations checked (a trajectory planned elsewhere)" : " waypoints");
  if (!run.planned.empty())
    parts.what += ", " + std::to_string(run.planned.size()) + " planned motions";
  parts.verdict = data["verdict"].get<std::string>();
  parts.safe = bridge_safe(run);
  parts.summary = summary_table(run, data["summary"]);
  parts.plots = "<figure>" + internal::line_plot_svg(joints) +
                "<figcaption>Joint angles (deg) against the waypoint; shaded: failed "
                "waypoints; A, B, ...: the path's corners. Click to move the robot there."
                "</figcaption></figure>\n";
  parts.plots +=
      "<figure>" + internal::line_plot_svg(distances) + "<figcaption>" +
      std::string(paper_distance_view(run)
                      ? "Clearances (m) of the robot spheres and the flange and nozzle-tip points"
                      : "The smallest clearance (m) of each moving link's robot spheres (their "
                        "number in brackets; every sphere's in distances.csv), and of the flange "
                        "and nozzle-tip points,") +
      " to the environment spheres; below 0 means contact, and while a robot sphere stays above "
      "0 the real structure is at least Ds (dashed) away. A, B, ...: the path's corners."
      "</figcaption></figure>\n";
  parts.data = &data;
  return parts;
}

std::string bridge_report_html(const BridgeRun& run, const ReportOptions& options) {
  const nlohmann::json data = internal::viewer_data(run, options);
  return internal::page_html(internal::bridge_page_parts(run, data));
}

std::string plan_report_html(const PlanRun& run, const ReportOptions& options) {
  const nlohmann::json data = internal::plan_viewer_data(run, options);
  internal::PageParts parts;
  parts.source = run.scene.source;
  parts.robot = run.scene.robot.model.name;
  parts.what = "planned motion start -> goal";
  parts.verdict = data["verdict"].get<std::string>();
  parts.safe = run.plan.solved();
  parts.summary = plan_summary_table(run);
  parts.data = &data;
  return internal::page_html(parts);
}

void add_plan_report(const PlanRun& run, OutputSet& set, const ReportOptions& options) {
  set.add("report.html", plan_report_html(run, options));
}

void internal::add_plot_files(const BridgeRun& run, OutputSet& set) {
  set.add("joints.svg", "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + joints_svg(run));
  set.add("distances.svg", "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + distances_svg(run));
}

void add_bridge_report(const BridgeRun& run, OutputSet& set, const ReportOptions& options) {
  internal::add_plot_files(run, set);
  set.add("report.html", bridge_report_html(run, options));
}

}  // namespace sphereguard

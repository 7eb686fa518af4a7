#include "sphereguard/report/replan_report.hpp"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "report/report_data.hpp"
#include "report/report_page.hpp"
#include "report/svg_plot.hpp"
#include "sphereguard/core/output_set.hpp"

namespace sphereguard {

namespace {

// "3, 4, 5" of a JSON array of numbers or strings, or "none".
std::string replan_list(const nlohmann::json& items) {
  if (items.empty()) return "none";
  std::string out;
  for (const auto& item : items) {
    out += out.empty() ? "" : ", ";
    out += item.is_string() ? item.get<std::string>() : item.dump();
  }
  return out;
}

// "(0.060, 0.510, 0.760)" of a JSON array of 3 numbers (m).
std::string replan_point(const nlohmann::json& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f)", p[0].get<double>(), p[1].get<double>(),
                p[2].get<double>());
  return text;
}

// " (12.3 ms)", or " (12.3 ms, what)", of a duration in ms.
std::string replan_ms(double ms, const std::string& what = "") {
  char text[48];
  std::snprintf(text, sizeof text, " (%.1f ms", ms);
  return text + (what.empty() ? "" : ", " + what) + ")";
}

// The "What changed" table from summary.json's replan object (replan_json): the same numbers.
// What broke is listed plainly (the summary says whether it was mended); only waypoints the
// lookup missed are marked.
std::string changes_table(const nlohmann::json& c) {
  using internal::table_row;
  const std::size_t added = c["added_spheres"].get<std::size_t>();
  std::string t = "<h2 id=\"sg-changes-title\">What changed</h2>\n";
  t += "<table class=\"sg-table\" id=\"sg-changes\">\n";
  t += table_row("environment spheres",
                 std::to_string(c["old_env_spheres"].get<std::size_t>()) + " in the run, " +
                     std::to_string(c["new_env_spheres"].get<std::size_t>()) + " now" +
                     replan_ms(c["diff_ms"].get<double>(), "compared"));
  t += table_row(
      "spheres added",
      std::to_string(added) + (added == 0 ? std::string()
                                          : ", centres within " + replan_point(c["added_min"]) +
                                                " .. " + replan_point(c["added_max"]) + " m"),
      added > 0 ? "sg-added" : "");
  t += table_row("spheres removed", std::to_string(c["removed_spheres"].get<std::size_t>()));
  char lookup[256];
  std::snprintf(lookup, sizeof lookup,
                "%zu of %zu configurations and %zu motions re-checked, %zu and %zu broken (%.2f "
                "ms; the run's swept index %.2f ms)",
                c["candidate_rows"].get<std::size_t>(), c["motion_rows"].get<std::size_t>(),
                c["candidate_motions"].get<std::size_t>(), c["broken_rows"].size(),
                c["broken_motions"].size(), c["lookup_ms"].get<double>(),
                c["index_ms"].get<double>());
  t += table_row("swept lookup", lookup);
  t += table_row("motions broken", replan_list(c["broken_motions"]));
  t += table_row("waypoints broken", replan_list(c["broken_waypoints"]));
  t += table_row("waypoints solved again",
                 replan_list(c["resolved_waypoints"]) +
                     replan_ms(c["resolve_ms"].get<double>(), "every kept pose verified again"));
  if (c["missed_by_lookup"].get<int>() > 0) {
    t += table_row("missed by the lookup",
                   std::to_string(c["missed_by_lookup"].get<int>()) +
                       " broken waypoint(s), found and solved again by the full re-check",
                   "sg-bad");
  }
  nlohmann::json segments = nlohmann::json::array();  // "w -> w + 1"
  for (const auto& w : c["broken_segments"]) {
    segments.push_back(std::to_string(w.get<int>()) + " -> " + std::to_string(w.get<int>() + 1));
  }
  t += table_row("segments broken", replan_list(segments) +
                                        replan_ms(c["recheck_ms"].get<double>(),
                                                  "every segment and kept motion certified again"));
  const nlohmann::json& kept = c["kept_motions"];
  const nlohmann::json& planned = c["replanned_motions"];
  t += table_row("planned motions kept",
                 std::to_string(kept.size()) + (kept.empty() ? "" : ": " + replan_list(kept)));
  t += table_row("planned motions planned now",
                 std::to_string(planned.size()) +
                     (planned.empty() ? "" : ": " + replan_list(planned)) +
                     replan_ms(c["plan_ms"].get<double>()));
  t += "</table>\n";
  return t;
}

}  // namespace

std::string replan_report_html(const ReplanResult& result, const ReportOptions& options) {
  const nlohmann::json data = internal::replan_viewer_data(result, options);
  internal::PageParts parts = internal::bridge_page_parts(result.run, data);
  const nlohmann::json& changes = data["replan"]["changes"];
  parts.what += ", replanned after a change (" +
                std::to_string(changes["added_spheres"].get<std::size_t>()) + " spheres added, " +
                std::to_string(changes["removed_spheres"].get<std::size_t>()) + " removed)";
  parts.before_summary = changes_table(changes);
  parts.toggles = {
      {"added", "added spheres"}, {"old-motion", "old motion"}, {"new-motion", "updated motion"}};
  return internal::page_html(parts);
}

void add_replan_report(const ReplanResult& result, OutputSet& set, const ReportOptions& options) {
  internal::add_plot_files(result.run, set);
  set.add("report.html", replan_report_html(result, options));
}

}  // namespace sphereguard

// The bridge job's terminal summary, shared by `sphereguard bridge` and `sphereguard replan`.
#include "bridge_print.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "sphereguard/job/clearance_groups.hpp"

namespace sphereguard::cli {

namespace {

// The views' smallest clearances (job/clearance_groups.hpp) as "key=value" words, wrapped under
// the label: the paper's d1..d7, or per moving link then flange and tip; every sphere's minimum
// stays in summary.json.
void print_clearances(const BridgeRun& run) {
  constexpr std::size_t kIndent = 25, kWidth = 100;
  std::string line = "  " + std::string("min clearance (m)");
  line.resize(kIndent, ' ');
  std::size_t column = kIndent;
  char word[160];
  for (const ClearanceGroup& group : clearance_groups(run)) {
    const double d = group_min_clearance(run, group);
    if (std::isfinite(d)) {
      std::snprintf(word, sizeof word, "%s=%.3f", group.key.c_str(), d);
    } else {
      std::snprintf(word, sizeof word, "%s=-", group.key.c_str());
    }
    const std::size_t length = std::strlen(word);
    if (column > kIndent && column + 1 + length > kWidth) {
      line += "\n" + std::string(kIndent, ' ');
      column = kIndent;
    }
    if (column > kIndent) {
      line += ' ';
      ++column;
    }
    line += word;
    column += length;
  }
  std::printf("%s\n", line.c_str());
  if (paper_distance_view(run)) return;
  int moving = 0, fixed = 0;
  for (const SphereLink& link : sphere_links(run)) {
    (link.moves ? moving : fixed) += static_cast<int>(link.spheres.size());
  }
  std::printf("%*s(smallest per moving link, %d spheres", static_cast<int>(kIndent), "", moving);
  if (fixed > 0) std::printf("; %d on links that never move left out", fixed);
  std::printf("; each sphere's in summary.json)\n");
}

}  // namespace

void print_bridge_summary(const BridgeRun& run, const nlohmann::json& summary,
                          const char* command) {
  const SafetyCertificate& c = run.certificate;
  std::printf("sphereguard %s: %s\n", command, run.scene.source.c_str());
  std::printf("  %-22s %zu spheres (R %.3f m, %s), guaranteed clearance %.2f mm >= Ds %.2f mm\n",
              "environment", run.environment.spheres().size(), c.env_radius, layout_name(c.layout),
              1e3 * c.guaranteed_clearance, 1e3 * c.safety);
  std::printf("  %-22s %zu spheres, smallest r = %.3f m (certified for r >= %.3f m)\n", "robot",
              run.spheres.spheres.size(), run.spheres.min_radius(), c.robot_radius);
  std::printf("  %-22s %d / %zu solved and verified\n", "waypoints", run.track.solved,
              run.track.waypoints.size());
  std::printf("  %-22s %d / %zu certified (%d intermediate points by the 10-deg rule)\n",
              "segments", run.track.segments_certified, run.track.segments.size(),
              summary["intermediate_points"].get<int>());
  std::printf("  %-22s %.1f deg%s\n", "largest joint step", run.track.max_joint_step * 180 / M_PI,
              run.track.backward ? " (path tracked from its end)" : "");
  print_clearances(run);
  std::printf("  %-22s aim %.2f mm, stand-off %.2f mm, cone %.1f deg\n", "worst pose errors",
              1e3 * summary["max_aim_error_m"].get<double>(),
              1e3 * summary["max_standoff_error_m"].get<double>(),
              summary["max_cone_angle_deg"].get<double>());
  std::printf("  %-22s %.1f ms (spherize %.1f ms)\n", "solve time", run.solve_ms, run.spherize_ms);
  for (const auto& group : summary["failure_groups"]) {  // repeated failures as waypoint ranges
    std::printf("  FAILED %s\n", group["message"].get<std::string>().c_str());
  }
  for (const auto& segment : summary["uncertified_segments"]) {
    if (!segment["checked"].get<bool>()) continue;  // listed below with the failed waypoints
    std::printf("  NOT CERTIFIED segment %d -> %d: %s\n", segment["from_waypoint"].get<int>(),
                segment["to_waypoint"].get<int>(), segment["reason"].get<std::string>().c_str());
  }
  for (const auto& group : summary["unchecked_segment_groups"]) {
    std::printf("  %s\n", group["message"].get<std::string>().c_str());
  }
  for (const auto& warning : summary["joint_step_warnings"]) {
    std::printf("  WARNING large joint step: %s\n", warning["message"].get<std::string>().c_str());
  }
  std::printf("%s", scan_additions_summary(run.scan_additions).c_str());
  std::printf("%s", scan_regions_summary(scan_regions(run.scan_additions)).c_str());
  std::printf("  %-22s %s\n", "verdict", summary["verdict"].get<std::string>().c_str());
}

}  // namespace sphereguard::cli

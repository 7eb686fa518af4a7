// The replan's report (issue 16 point 3): the bridge page of the updated run plus the added
// spheres (against a brute-force diff of the two sphere sets), the old and the updated run's
// nozzle-tip paths (against forward kinematics of every row), and a "What changed" table whose
// numbers are ReplanChanges'. Negative controls: the plain bridge page of the same run has no
// added-sphere layer, no old motion and no table; a replan without a change adds nothing.
#include "sphereguard/report/replan_report.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sphereguard/core/output_set.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "support/cli_runner.hpp"
#include "support/report_page.hpp"

namespace sphereguard {
namespace {

// Names apart from the other report tests': they share one unity source.
const BridgeRun& replan_plate_old() {
  static const BridgeRun run =
      run_bridge_job(load_scene_file(SPHEREGUARD_TEST_DATA "/report/plate.yaml"), {});
  return run;
}

// The plate run replanned with a bracket under the plate (plate_bracket.yaml).
const ReplanResult& replan_plate_bracket() {
  static const ReplanResult r = replan_bridge_run(
      replan_plate_old(), load_scene_file(SPHEREGUARD_TEST_DATA "/report/plate_bracket.yaml"), {});
  return r;
}

// The cell text of the row `key` of the table `id` ("" when missing).
std::string replan_table_cell(const std::string& html, const std::string& id,
                              const std::string& key) {
  const std::size_t table = html.find("<table class=\"sg-table\" id=\"" + id + "\">");
  if (table == std::string::npos) return "";
  const std::size_t end = html.find("</table>", table);
  const std::size_t th = html.find("<th>" + key + "</th><td>", table);
  if (th == std::string::npos || th > end) return "";
  const std::size_t begin = th + key.size() + 13;
  return html.substr(begin, html.find("</td>", begin) - begin);
}

// "1, 2, 3" or "none".
std::string replan_numbers(const std::vector<int>& numbers) {
  std::string out;
  for (const int n : numbers) out += (out.empty() ? "" : ", ") + std::to_string(n);
  return out.empty() ? "none" : out;
}

// The spheres of `after` with no sphere of `before` within kSameSphere, by brute force.
std::vector<int> brute_added(const SphereSet& before, const SphereSet& after) {
  std::vector<int> added;
  for (std::size_t i = 0; i < after.size(); ++i) {
    if (after.buried(i)) continue;
    bool found = false;
    for (std::size_t j = 0; j < before.size() && !found; ++j) {
      found = (after.center(i) - before.center(j)).norm() <= kSameSphere;
    }
    if (!found) added.push_back(static_cast<int>(i));
  }
  return added;
}

// Expects `paths` (the page's nozzle-tip polylines of `rows`) to be one polyline per run of rows
// with a configuration, passing through the tip of every row of it (forward kinematics, here) in
// order, from the first row's tip to the last's.
void expect_tip_paths(const nlohmann::json& paths, const std::vector<MotionRow>& rows,
                      const RobotModel& model) {
  std::vector<std::vector<Vec3>> runs;
  bool open = false;
  KinematicsData data = make_kinematics_data(model);
  for (const MotionRow& row : rows) {
    if (!row.q) {
      open = false;
      continue;
    }
    if (!open) runs.emplace_back();
    open = true;
    forward_kinematics(model, *row.q, data);
    runs.back().push_back(data.X_WT.translation());
  }
  ASSERT_EQ(paths.size(), runs.size());
  const auto point = [](const nlohmann::json& p) {
    return Vec3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  };
  constexpr double kRounding = 1e-5;  // the page's 0.01 mm
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const nlohmann::json& line = paths[k];
    ASSERT_GE(line.size(), runs[k].size());
    EXPECT_LT((point(line.front()) - runs[k].front()).norm(), kRounding);
    EXPECT_LT((point(line.back()) - runs[k].back()).norm(), kRounding);
    std::size_t at = 0;  // every row's tip, in order
    for (const Vec3& tip : runs[k]) {
      while (at < line.size() && (point(line[at]) - tip).norm() >= kRounding) ++at;
      EXPECT_LT(at, line.size()) << "polyline " << k << " misses a row's tip";
    }
  }
}

TEST(ReplanReport, DrawsTheAddedSpheresAndBothMotionsOnTheBridgePage) {
  const BridgeRun& old = replan_plate_old();
  const ReplanResult& r = replan_plate_bracket();
  const ReplanChanges& c = r.changes;
  ASSERT_FALSE(c.added.empty());             // the bracket adds spheres ...
  ASSERT_FALSE(c.broken_waypoints.empty());  // ... in the nozzle's way
  const std::string html = replan_report_html(r);
  const nlohmann::json data = testing::page_data(html);
  ASSERT_TRUE(data.contains("replan"));
  const nlohmann::json& replan = data["replan"];

  // The added spheres: the diff's indices, each a sphere of the updated set that the old set does
  // not have (brute force), drawn where the updated set has it.
  const std::vector<std::uint32_t> added = testing::decode_words(replan["added_u32"]);
  EXPECT_EQ(std::vector<int>(added.begin(), added.end()), c.added);
  EXPECT_EQ(c.added, brute_added(old.environment.spheres(), r.run.environment.spheres()));
  const std::vector<float> centres = testing::decode_floats(data["env_spheres"]["centers_f32"]);
  ASSERT_EQ(centres.size(), 3 * r.run.environment.spheres().size());
  for (const std::uint32_t i : added) {
    ASSERT_LT(i, r.run.environment.spheres().size());
    const Vec3 c_W = r.run.environment.spheres().center(i);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(centres[3 * i + k], c_W[k], 1e-6);
  }

  // Both motions: the old run's rows and the updated run's, through every row's nozzle tip.
  const RobotModel& model = r.run.scene.robot.model;
  EXPECT_EQ(r.old_motion.size(), old.motion.size());
  expect_tip_paths(replan["old_tip_paths"], old.motion, model);
  expect_tip_paths(replan["new_tip_paths"], r.run.motion, model);
  EXPECT_NE(replan["old_tip_paths"], replan["new_tip_paths"]);  // waypoints were solved again

  // The changes: ReplanChanges' numbers, in the data and in the table.
  const nlohmann::json& j = replan["changes"];
  EXPECT_EQ(j["added_spheres"].get<std::size_t>(), c.added.size());
  EXPECT_EQ(j["removed_spheres"].get<std::size_t>(), c.removed);
  EXPECT_EQ(j["broken_waypoints"].get<std::vector<int>>(), c.broken_waypoints);
  EXPECT_EQ(j["resolved_waypoints"].get<std::vector<int>>(), c.resolved_waypoints);
  EXPECT_EQ(j["broken_segments"].get<std::vector<int>>(), c.broken_segments);
  EXPECT_EQ(j["kept_motions"].size(), c.kept_motions.size());
  EXPECT_EQ(j["replanned_motions"].size(), c.replanned_motions.size());
  const auto cell = [&](const std::string& key) {
    return replan_table_cell(html, "sg-changes", key);
  };
  EXPECT_NE(html.find("<h2 id=\"sg-changes-title\">What changed</h2>"), std::string::npos);
  EXPECT_EQ(cell("spheres added").rfind(std::to_string(c.added.size()) + ", centres within (", 0),
            0u)
      << cell("spheres added");
  EXPECT_EQ(cell("spheres removed"), std::to_string(c.removed));
  EXPECT_EQ(cell("environment spheres")
                .rfind(std::to_string(c.old_spheres) + " in the run, " +
                           std::to_string(c.new_spheres) + " now",
                       0),
            0u);
  EXPECT_EQ(cell("swept lookup")
                .rfind(std::to_string(c.candidate_rows) + " of " + std::to_string(c.motion_rows) +
                           " configurations and " + std::to_string(c.candidate_motions) +
                           " motions re-checked, " + std::to_string(c.broken_rows.size()) +
                           " and " + std::to_string(c.broken_motions.size()) + " broken",
                       0),
            0u)
      << cell("swept lookup");
  EXPECT_EQ(cell("waypoints broken"), replan_numbers(c.broken_waypoints));
  std::string motions;  // "a -&gt; b, ..." (escaped), or "none"
  for (const std::string& m : c.broken_motion_labels) {
    motions += (motions.empty() ? "" : ", ") + m.substr(0, m.find(" -> ")) + " -&gt; " +
               m.substr(m.find(" -> ") + 4);
  }
  EXPECT_FALSE(c.broken_motion_labels.empty());
  EXPECT_EQ(cell("motions broken"), motions.empty() ? "none" : motions);
  EXPECT_EQ(cell("waypoints solved again").rfind(replan_numbers(c.resolved_waypoints) + " (", 0),
            0u);
  EXPECT_EQ(cell("planned motions kept").rfind(std::to_string(c.kept_motions.size()), 0), 0u);
  EXPECT_EQ(
      cell("planned motions planned now").rfind(std::to_string(c.replanned_motions.size()), 0), 0u);
  for (const char* id : {"added", "old-motion", "new-motion"}) {
    EXPECT_NE(html.find("id=\"sg-toggle-" + std::string(id) + "\""), std::string::npos) << id;
  }

  // Otherwise the updated run's bridge page: the same data but `replan`, verdict and summary.
  nlohmann::json bridge = testing::page_data(bridge_report_html(r.run));
  nlohmann::json without = data;
  without.erase("replan");
  EXPECT_EQ(without, bridge);
  EXPECT_NE(html.find("id=\"sg-summary\""), std::string::npos);
  EXPECT_NE(html.find("id=\"sg-plot-joints\""), std::string::npos);
  EXPECT_EQ(data["verdict"].get<std::string>(), bridge_verdict(r.run));
}

TEST(ReplanReport, PlainBridgePageHasNoAddedLayerNoOldMotionNoChanges) {
  const ReplanResult& r = replan_plate_bracket();
  for (const BridgeRun* run : {&r.run, &replan_plate_old()}) {
    const std::string html = bridge_report_html(*run);
    EXPECT_FALSE(testing::page_data(html).contains("replan"));
    EXPECT_EQ(html.find("id=\"sg-toggle-added\""), std::string::npos);
    EXPECT_EQ(html.find("id=\"sg-toggle-old-motion\""), std::string::npos);
    EXPECT_EQ(html.find("id=\"sg-changes\""), std::string::npos);
    EXPECT_EQ(html.find("What changed"), std::string::npos);
  }
}

TEST(ReplanReport, ReplanWithoutAChangeAddsNothing) {
  const BridgeRun& old = replan_plate_old();
  const ReplanResult r = replan_bridge_run(old, old.scene, {});
  const std::string html = replan_report_html(r);
  const nlohmann::json replan = testing::page_data(html)["replan"];
  EXPECT_TRUE(r.changes.added.empty());
  EXPECT_EQ(replan["added_u32"], "");
  EXPECT_EQ(replan["changes"]["added_spheres"], 0);
  EXPECT_EQ(replan_table_cell(html, "sg-changes", "spheres added"), "0");
  EXPECT_EQ(replan_table_cell(html, "sg-changes", "waypoints broken"), "none");
  expect_tip_paths(replan["old_tip_paths"], old.motion, old.scene.robot.model);
}

TEST(ReplanReport, StagesThePageAndThePlotsAndTheCliWritesIt) {
  const ReplanResult& r = replan_plate_bracket();
  testing::TempDir dir("replan_report");
  OutputSet set(dir.path() / "lib");
  add_replan_outputs(r, set);
  add_replan_report(r, set);
  set.commit();
  for (const char* name : {"report.html", "joints.svg", "distances.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "lib" / name)) << name;
  }
  EXPECT_EQ(testing::read_file(dir.path() / "lib/joints.svg"),
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + joints_svg(r.run));
  EXPECT_EQ(testing::read_file(dir.path() / "lib/report.html"), replan_report_html(r));

  // `sphereguard replan` writes this page: its added spheres are added_spheres.csv's rows.
  const std::string run0 = (dir.path() / "run0").string();
  const std::string run1 = (dir.path() / "run1").string();
  const testing::CliRun bridge = testing::run_cli(
      "bridge --quiet --scene " SPHEREGUARD_TEST_DATA "/report/plate.yaml --out " + run0, 300);
  ASSERT_TRUE(bridge.code == 0 || bridge.code == 1) << bridge.out;
  const testing::CliRun replan = testing::run_cli(
      "replan --run " + run0 +
          " --scene " SPHEREGUARD_TEST_DATA "/report/plate_bracket.yaml --out " + run1,
      300);
  ASSERT_TRUE(replan.code == 0 || replan.code == 1) << replan.out;
  const std::string html = testing::read_file(run1 + "/report.html");
  const nlohmann::json data = testing::page_data(html);
  const nlohmann::json summary = nlohmann::json::parse(testing::read_file(run1 + "/summary.json"));
  ASSERT_TRUE(data.contains("replan")) << "the replan wrote the plain bridge page";
  const std::string csv = testing::read_file(run1 + "/added_spheres.csv");
  const auto rows = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) - 1;
  EXPECT_GT(rows, 0u);
  EXPECT_EQ(testing::decode_words(data["replan"]["added_u32"]).size(), rows);
  EXPECT_EQ(data["replan"]["changes"]["added_spheres"], summary["replan"]["added_spheres"]);
  EXPECT_EQ(data["replan"]["changes"]["broken_waypoints"], summary["replan"]["broken_waypoints"]);
  EXPECT_EQ(
      replan_table_cell(html, "sg-changes", "spheres added").rfind(std::to_string(rows) + ", ", 0),
      0u);
}

}  // namespace
}  // namespace sphereguard

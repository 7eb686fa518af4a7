// The report of a trajectory checked by `sphereguard check --out`: the default job's trajectory
// checked again gives the job's distances and nozzle tips near the job's targets (an independent
// reference: the job solved those poses for those targets); the CLI writes the page with the
// scans' regions; a bad --out is refused before the check.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sphereguard/job/check_run.hpp"
#include "sphereguard/report/html_report.hpp"
#include "support/cli_runner.hpp"
#include "support/report_page.hpp"

namespace sphereguard {
namespace {

using testing::CliRun;
using testing::page_data;
using testing::read_file;
using testing::run_cli;
using testing::TempDir;

TEST(CheckReport, DefaultTrajectoryCheckedAgainGivesTheJobsDistancesAndTips) {
  const Scene scene = default_scene();
  const BridgeRun job = run_bridge_job(scene, {});
  std::vector<std::optional<Eigen::VectorXd>> q;
  for (const WaypointResult& w : job.track.waypoints) q.emplace_back(w.q);
  const PoseProblem problem = bridge_pose_problem(job);
  const TrajectoryCheck check = check_trajectory(problem, q);
  ASSERT_TRUE(check.safe);
  const BridgeRun run = checked_trajectory_run(scene, job.spheres, job.sphere_model,
                                               certified_environment(scene, job.spheres), q, check);
  ASSERT_EQ(run.track.waypoints.size(), job.track.waypoints.size());
  EXPECT_EQ(run.track.solved, static_cast<int>(q.size()));
  EXPECT_EQ(run.track.segments_certified, check.certified);
  const double standoff = scene.task.options.standoff;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const std::vector<double>& a = job.track.waypoints[i].distances;
    const std::vector<double>& b = run.track.waypoints[i].distances;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-9) << i << " d" << k + 1;
    // The tip looks at the job's target from the stand-off (within the pose tolerances).
    const Vec3 aimed = run.path[i].position - standoff * run.path[i].normal;
    EXPECT_LT((aimed - job.path[i].position).norm(), 0.002 + 0.005) << "configuration " << i + 1;
  }
  EXPECT_TRUE(bridge_safe(run));
  EXPECT_EQ(bridge_verdict(run).rfind("SAFE: all 88 configurations", 0), 0u) << bridge_verdict(run);
  EXPECT_TRUE(path_marks(run.scene.task.path, run.path).empty());  // no corners on a tip path
  const std::string html = bridge_report_html(run);
  EXPECT_NE(html.find("88 configurations checked"), std::string::npos);
  EXPECT_EQ(html.find("worst aim error"), std::string::npos);  // nothing was solved here
  EXPECT_NE(bridge_report_html(job).find("worst aim error"), std::string::npos);  // control
  EXPECT_EQ(page_data(html)["waypoints"].size(), 88u);
  // Negative control: a missing configuration is a failed "waypoint" on the page.
  std::vector<std::optional<Eigen::VectorXd>> bad = q;
  bad[40] = std::nullopt;
  const TrajectoryCheck failed = check_trajectory(problem, bad);
  const BridgeRun unsafe = checked_trajectory_run(
      scene, job.spheres, job.sphere_model, certified_environment(scene, job.spheres), bad, failed);
  EXPECT_FALSE(bridge_safe(unsafe));
  EXPECT_FALSE(unsafe.track.waypoints[40].solved);
  EXPECT_EQ(unsafe.track.waypoints[40].failure, "no pose");
  EXPECT_FALSE(unsafe.track.segments[39].checked);
  EXPECT_EQ(bridge_verdict(unsafe).rfind("UNSAFE", 0), 0u);
}

TEST(CheckReport, CliWritesTheReportWithTheScanRegions) {
  TempDir dir("check_report");
  const std::string scene = std::string(SPHEREGUARD_SOURCE_DIR) + "/scenes/mixed_example.yaml";
  const CliRun job =
      run_cli("bridge --quiet --scene '" + scene + "' --out " + dir.quoted() + "/job");
  ASSERT_EQ(job.code, 0) << job.out;
  EXPECT_NE(job.out.find("scan region 1 (cloud 'station_a'): 2484 points up to 145"),
            std::string::npos)
      << job.out;
  const nlohmann::json summary = nlohmann::json::parse(read_file(dir.path() / "job/summary.json"));
  ASSERT_EQ(summary["scan_regions"].size(), 2u);
  EXPECT_EQ(summary["scan_regions"][0]["points"], 2484);
  const CliRun r = run_cli("check --scene '" + scene + "' --trajectory " + dir.quoted() +
                           "/job/trajectory.csv --out " + dir.quoted() + "/check");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string html = read_file(dir.path() / "check/report.html");
  EXPECT_NE(html.find("configurations checked (a trajectory planned elsewhere)"),
            std::string::npos);
  EXPECT_NE(html.find("<th>scan region 2</th>"), std::string::npos);
  const nlohmann::json data = page_data(html);
  EXPECT_EQ(data["scan_regions"], summary["scan_regions"]);  // the same regions as the job's
  EXPECT_EQ(data["verdict"].get<std::string>().rfind("SAFE: all 88 configurations", 0), 0u);
  const nlohmann::json check = nlohmann::json::parse(read_file(dir.path() / "check/check.json"));
  EXPECT_EQ(check["verdict"], data["verdict"]);
  for (const char* name : {"certificate.json", "env_spheres.csv", "joints.svg", "distances.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "check" / name)) << name;
  }
  // A file where the directory should be: refused before the check (exit 2).
  std::ofstream(dir.path() / "file.txt") << "x";
  const CliRun refused = run_cli("check --scene '" + scene + "' --trajectory " + dir.quoted() +
                                 "/job/trajectory.csv --out " + dir.quoted() + "/file.txt");
  EXPECT_EQ(refused.code, 2) << refused.out;
  EXPECT_EQ(refused.out.find("segments"), std::string::npos) << refused.out;  // nothing checked
}

}  // namespace
}  // namespace sphereguard

// The job on the user's own targets (a targets CSV, `bridge --targets`): the default corner path's
// waypoints given as targets reproduce the corner path's run; a small custom file runs; bad files
// exit 2 naming the file and line.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sphereguard/io/targets_file.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "support/cli_runner.hpp"

namespace sphereguard {
namespace {

using testing::CliRun;
using testing::read_file;
using testing::run_cli;
using testing::TempDir;

// The waypoints as a targets CSV (%.17g: exact), each with a name and `segment`.
std::string targets_csv(const std::vector<Waypoint>& path, const std::string& segment) {
  std::string text = "name,x,y,z,nx,ny,nz,segment\n";
  char row[400];
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Vec3& p = path[i].position;
    const Vec3& n = path[i].normal;
    std::snprintf(row, sizeof row, "w%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s\n", i + 1, p.x(),
                  p.y(), p.z(), n.x(), n.y(), n.z(), segment.c_str());
    text += row;
  }
  return text;
}

TEST(TargetsJob, DefaultPathAsTargetsGivesTheCornerPathsRun) {
  const BridgeRun corners = run_bridge_job(default_scene(), {});
  Scene scene = default_scene();
  set_task_targets(scene, parse_targets_csv(targets_csv(corners.path, ""), "t.csv"));
  EXPECT_TRUE(scene.task.path.corners.empty());
  const BridgeRun targets = run_bridge_job(scene, {});
  ASSERT_EQ(targets.path.size(), corners.path.size());
  ASSERT_EQ(targets.track.waypoints.size(), corners.track.waypoints.size());
  for (std::size_t i = 0; i < corners.path.size(); ++i) {
    EXPECT_EQ(targets.path[i].position, corners.path[i].position) << i;
    EXPECT_LT((targets.path[i].normal - corners.path[i].normal).norm(), 1e-15) << i;
    const WaypointResult& a = corners.track.waypoints[i];
    const WaypointResult& b = targets.track.waypoints[i];
    ASSERT_EQ(a.solved, b.solved) << i;
    if (a.solved) {
      EXPECT_LT((a.q - b.q).cwiseAbs().maxCoeff(), 1e-6) << "waypoint " << i + 1;
    }
  }
  EXPECT_EQ(targets.track.segments_certified, corners.track.segments_certified);
  EXPECT_EQ(targets.track.backward, corners.track.backward);
  EXPECT_EQ(bridge_verdict(targets).substr(0, 5), bridge_verdict(corners).substr(0, 5));
}

// Six targets down the default beam's web face (y = 0.694, facing -y), two named segments.
std::string small_targets() {
  std::string text = "x,y,z,nx,ny,nz,segment\n";
  for (int i = 0; i < 6; ++i) {
    text += "0.0,0.694," + std::to_string(1.0 - 0.08 * i) + ",0,-1,0," +
            (i < 3 ? "upper" : "lower") + "\n";
  }
  return text;
}

// Rows of trajectory.csv that are cleaning waypoints (kind "waypoint").
int waypoint_rows(const std::string& csv) {
  int n = 0;
  for (std::size_t at = csv.find(",waypoint\n"); at != std::string::npos;
       at = csv.find(",waypoint\n", at + 1)) {
    ++n;
  }
  return n;
}

TEST(TargetsJob, CliRunsASmallTargetsFileWithSegmentMarkers) {
  TempDir dir("targets_cli");
  std::filesystem::create_directories(dir.path());
  std::ofstream(dir.path() / "t.csv") << small_targets();
  const CliRun r =
      run_cli("bridge --quiet --targets " + dir.quoted() + "/t.csv --out " + dir.quoted() + "/out");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json summary = nlohmann::json::parse(read_file(dir.path() / "out/summary.json"));
  EXPECT_EQ(summary["waypoints"], 6);
  EXPECT_EQ(summary["solved"], 6);
  const std::string svg = read_file(dir.path() / "out/distances.svg");
  EXPECT_NE(svg.find(">upper<"), std::string::npos);
  EXPECT_NE(svg.find(">lower<"), std::string::npos);
  EXPECT_EQ(svg.find(">B<"), std::string::npos);  // not the corner path's marks
  EXPECT_EQ(waypoint_rows(read_file(dir.path() / "out/trajectory.csv")), 6);
}

TEST(TargetsJob, CliRefusesBadTargetsFilesNamingTheLine) {
  TempDir dir("targets_bad");
  std::filesystem::create_directories(dir.path());
  const std::string head = "x,y,z,nx,ny,nz\n", good = "0,0.694,1.0,0,-1,0\n";
  const struct {
    std::string text, expected;
  } cases[] = {
      {"x,y,z,nx,ny\n" + good, "t.csv:1: header: missing column 'nz'"},
      {head + good + "0,0.694,abc,0,-1,0\n", "t.csv:3: column z: expected a finite number"},
      {head + good + "0,0.694,0.9,0,0,0\n", "t.csv:3: normal (nx, ny, nz) is zero"},
      {"", "t.csv: empty file"},
      {"name,x,y,z,nx,ny,nz\nnear," + good + "far,0,0,0.2,0,-1,0\n",
       "waypoint 2 (target 'far') at (0.000, 0.000, 0.200) is"},
  };
  for (const auto& c : cases) {
    std::ofstream(dir.path() / "t.csv", std::ios::trunc) << c.text;
    const CliRun r = run_cli("bridge --quiet --targets " + dir.quoted() + "/t.csv --out " +
                             dir.quoted() + "/out");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "' in " << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "out/summary.json"));
  }
  const CliRun missing = run_cli("bridge --quiet --targets " + dir.quoted() + "/none.csv");
  EXPECT_EQ(missing.code, 2) << missing.out;
  EXPECT_NE(missing.out.find("none.csv"), std::string::npos) << missing.out;
}

}  // namespace
}  // namespace sphereguard

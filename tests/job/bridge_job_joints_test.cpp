// The bridge job and `sphereguard check` on arms with 7 and 5 joints (tests/data/arms): the path
// is tracked, the trajectory has one column per joint, the outputs name the model's joints, and
// `check` re-checks the trajectory and refuses one with the wrong joint count.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli_runner.hpp"

namespace sphereguard {
namespace {

using testing::read_file;
using testing::run_cli;
using testing::TempDir;

struct ArmCase {
  std::string scene;  // file in tests/data/arms
  int dof;
  std::vector<std::string> joint_names;
};

std::string arm_scene(const ArmCase& c) {
  return "'" + std::string(SPHEREGUARD_TEST_DATA) + "/arms/" + c.scene + "'";
}

// Splits one CSV row into its cells.
std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::stringstream in(row);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  if (!row.empty() && row.back() == ',') out.emplace_back();
  return out;
}

class ArmJob : public ::testing::TestWithParam<ArmCase> {};

TEST_P(ArmJob, PathIsTrackedAndCheckedWithOneColumnPerJoint) {
  const ArmCase& c = GetParam();
  TempDir dir("arm_job_" + std::to_string(c.dof));
  const auto job = run_cli("bridge --quiet --scene " + arm_scene(c) + " --out " + dir.quoted());
  ASSERT_EQ(job.code, 0) << job.out;
  EXPECT_NE(job.out.find("SAFE: all 12 waypoints solved"), std::string::npos) << job.out;

  const std::string trajectory = read_file(dir.path() / "trajectory.csv");
  std::string header = "waypoint,t_s";
  for (int j = 1; j <= c.dof; ++j) header += ",q" + std::to_string(j) + "_deg";
  EXPECT_EQ(trajectory.rfind(header + ",kind\n", 0), 0u) << trajectory.substr(0, 120);
  std::istringstream rows(trajectory);
  std::string row;
  std::getline(rows, row);
  int n = 0;
  while (std::getline(rows, row)) {
    ++n;
    const std::vector<std::string> r = cells(row);
    ASSERT_EQ(r.size(), static_cast<std::size_t>(c.dof + 3)) << row;
    EXPECT_EQ(r.back(), "waypoint") << row;
    for (const std::string& cell : r) EXPECT_FALSE(cell.empty()) << row;
  }
  EXPECT_EQ(n, 12);

  const nlohmann::json summary = nlohmann::json::parse(read_file(dir.path() / "summary.json"));
  EXPECT_EQ(summary["joints"].get<int>(), c.dof);
  EXPECT_EQ(summary["joint_names"].get<std::vector<std::string>>(), c.joint_names);
  EXPECT_EQ(summary["solved"].get<int>(), 12);
  EXPECT_EQ(summary["segments_certified"].get<int>(), 11);
  const nlohmann::json scene = nlohmann::json::parse(read_file(dir.path() / "scene.json"));
  EXPECT_EQ(scene["robot"]["joint_names"].get<std::vector<std::string>>(), c.joint_names);
  EXPECT_EQ(scene["robot"]["joints"].size(), static_cast<std::size_t>(c.dof));

  // `check` re-checks the job's trajectory on the same scene.
  const std::string path = (dir.path() / "trajectory.csv").string();
  const auto safe = run_cli("check --scene " + arm_scene(c) + " --trajectory '" + path + "'");
  EXPECT_EQ(safe.code, 0) << safe.out;
  EXPECT_NE(safe.out.find("SAFE: all 12 configurations"), std::string::npos) << safe.out;

  // Negative control: one joint column too few is refused as bad input, naming the missing one.
  std::string fewer = "q1_deg";
  for (int j = 2; j < c.dof; ++j) fewer += ",q" + std::to_string(j) + "_deg";
  fewer += "\n";
  for (int j = 1; j < c.dof; ++j) fewer += j == 1 ? "0" : ",0";
  std::ofstream(dir.path() / "fewer.csv") << fewer << "\n";
  const auto refused =
      run_cli("check --scene " + arm_scene(c) + " --trajectory " + dir.quoted() + "/fewer.csv");
  EXPECT_EQ(refused.code, 2) << refused.out;
  EXPECT_NE(refused.out.find("missing q" + std::to_string(c.dof)), std::string::npos)
      << refused.out;
  // ... and one too many names the robot's joint count.
  std::string more =
      header.substr(std::string("waypoint,").size()) + ",q" + std::to_string(c.dof + 1) + "_deg\n";
  std::ofstream(dir.path() / "more.csv") << more;
  const auto too_many =
      run_cli("check --scene " + arm_scene(c) + " --trajectory " + dir.quoted() + "/more.csv");
  EXPECT_EQ(too_many.code, 2) << too_many.out;
  EXPECT_NE(too_many.out.find("the robot has " + std::to_string(c.dof) + " joints"),
            std::string::npos)
      << too_many.out;
}

INSTANTIATE_TEST_SUITE_P(
    Arms, ArmJob,
    ::testing::Values(ArmCase{"iiwa_like.yaml", 7, {"a1", "a2", "a3", "a4", "a5", "a6", "a7"}},
                      ArmCase{"dh5.yaml", 5, {"j1", "j2", "j3", "j4", "j5"}}),
    [](const auto& info) { return "dof" + std::to_string(info.param.dof); });

// Negative control for the 7-joint arm: a configuration lying in the block is found by `check`.
TEST(ArmJob, CheckFindsTheSevenJointArmInTheBlock) {
  const ArmCase c{"iiwa_like.yaml", 7, {}};
  TempDir dir("arm_job_collision");
  std::filesystem::create_directories(dir.path());
  // Joint 2 at 90 deg lays the arm along +x at the shoulder's height (0.36 m), through the block.
  std::ofstream(dir.path() / "t.csv") << "q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,q7_deg\n"
                                         "0,90,0,0,0,0,0\n";
  const auto r =
      run_cli("check --scene " + arm_scene(c) + " --trajectory " + dir.quoted() + "/t.csv");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("FAILED configuration 1 (line 2): collision"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("on 'block'"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace sphereguard

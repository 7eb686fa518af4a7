// The sphereguard command line: exit codes, JSON output and the files `spherize` writes.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using sphereguard::testing::CliRun;
using sphereguard::testing::read_file;
using sphereguard::testing::run_cli;
using sphereguard::testing::TempDir;

TEST(Cli, SpacingJson) {
  const CliRun r = run_cli("spacing --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"s", "line_spacing", "square_spacing", "hex_spacing"}) {
    ASSERT_TRUE(j.contains(key)) << key << " missing in " << r.out;
    EXPECT_TRUE(j[key].is_number()) << key;
  }
  EXPECT_NEAR(j["s"].get<double>(), 0.03995, 1e-4);
  EXPECT_NEAR(j["line_spacing"].get<double>(), 0.0799, 1e-4);
  EXPECT_NEAR(j["square_spacing"].get<double>(), 0.0565, 1e-4);
  EXPECT_NEAR(j["hex_spacing"].get<double>(), 0.0692, 1e-4);
}

TEST(Cli, SpacingOptionsAndFace) {
  const CliRun r = run_cli("spacing --json --robot-radius 0.1 --face 1 1");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["s"].get<double>(), std::sqrt(0.12 * 0.12 - 0.106 * 0.106), 1e-12);
  ASSERT_TRUE(j.contains("face"));
  ASSERT_EQ(j["face"]["layouts"].size(), 3u);
  EXPECT_FALSE(j["face"]["layouts"][0]["safe"].get<bool>());  // the paper's square grid at 2 s
  EXPECT_TRUE(j["face"]["layouts"][1]["safe"].get<bool>());
  EXPECT_TRUE(j["face"]["layouts"][2]["safe"].get<bool>());
  const CliRun text = run_cli("spacing");
  ASSERT_EQ(text.code, 0) << text.out;
  EXPECT_NE(text.out.find("0.03995"), std::string::npos) << text.out;
}

TEST(Cli, SpacingBadInputExits2) {
  for (const char* args :
       {"spacing --env-radius 0.005", "spacing --safety -1", "spacing --safety nan",
        "spacing --robot-radius 0", "spacing --env-radius inf", "spacing --safety abc",
        "spacing --face 1", "spacing --face 1 -1", "spacing --bogus"}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << args << ":\n" << r.out;
    EXPECT_FALSE(r.out.empty()) << args << ": no message";
  }
  // The R <= Ds message says what is wrong.
  EXPECT_NE(run_cli("spacing --env-radius 0.005").out.find("safety distance"), std::string::npos);
}

TEST(Cli, HelpExits0) {
  for (const char* args : {"--help", "spacing --help", "spherize --help", "check --help",
                           "replan --help", "--version"}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 0) << args << ":\n" << r.out;
    EXPECT_FALSE(r.out.empty()) << args;
  }
  const std::string spherize_help = run_cli("spherize --help").out;
  EXPECT_NE(spherize_help.find("--allow-unsafe"), std::string::npos);
  EXPECT_NE(spherize_help.find("--quiet"), std::string::npos);
}

TEST(Cli, NoOrUnknownSubcommandExits2) {
  EXPECT_EQ(run_cli("").code, 2);
  EXPECT_EQ(run_cli("frobnicate").code, 2);
}

// An unknown sphere model on the command line is bad input (exit 2) naming the option and the
// accepted names, before anything is computed or written; a known one the robot lacks is refused
// by the robot (its own model named), and the scene's own model is accepted (the control).
TEST(Cli, UnknownSphereModelOptionIsRefused) {
  const std::string names =
      "expected 'paper', 'covering', 'urdf', 'generate', 'list' or 'curobo', got 'cubes'";
  TempDir dir("unknown_sphere_model");
  for (const std::string& args :
       {"bridge --quiet --robot-spheres cubes --out " + dir.quoted(),
        "check --robot-spheres cubes --trajectory " + dir.quoted() + "/none.csv",
        "robot --spheres cubes --out " + dir.quoted()}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << args << ":\n" << r.out;
    const std::string option = args.find("robot --") == 0 ? "--spheres" : "--robot-spheres";
    EXPECT_NE(r.out.find(option + ": " + names), std::string::npos) << args << ":\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(dir.path()));
  const CliRun lacking = run_cli("bridge --quiet --robot-spheres list --out " + dir.quoted());
  EXPECT_EQ(lacking.code, 2) << lacking.out;
  EXPECT_NE(lacking.out.find("expected paper, covering or the scene's own (paper), got 'list'"),
            std::string::npos)
      << lacking.out;
  const CliRun own = run_cli("robot --spheres covering");
  EXPECT_EQ(own.code, 0) << own.out;
  EXPECT_NE(own.out.find("spheres (covering): "), std::string::npos) << own.out;
}

TEST(Cli, SpherizeWritesTheThreeFiles) {
  TempDir dir("spherize");
  const CliRun r = run_cli("spherize --out " + dir.quoted());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("SAFE"), std::string::npos) << r.out;
  const std::string csv = read_file(dir.path() / "env_spheres.csv");
  ASSERT_EQ(csv.rfind("x,y,z,r\n", 0), 0u) << csv.substr(0, 100);
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  std::size_t rows = 0;
  while (std::getline(lines, line)) {
    ++rows;
    double x, y, z, radius;
    char c1, c2, c3;
    std::istringstream row(line);
    ASSERT_TRUE(row >> x >> c1 >> y >> c2 >> z >> c3 >> radius) << line;
    EXPECT_EQ(c1, ',');
    EXPECT_DOUBLE_EQ(radius, 0.02) << line;
    // Centres on the bridge: inside its bounds.
    EXPECT_TRUE(std::abs(x) <= 1.0 + 1e-6 && std::abs(y) <= 1.2 + 1e-6 && z >= 0.5 - 1e-6 &&
                z <= 1.3 + 1e-6)
        << line;
  }
  EXPECT_GT(rows, 1000u);

  const nlohmann::json scene = nlohmann::json::parse(read_file(dir.path() / "scene.json"));
  ASSERT_TRUE(scene.contains("structure"));
  const nlohmann::json& boxes = scene["structure"]["boxes"];
  ASSERT_EQ(boxes.size(), 7u);
  for (const auto& box : boxes) {
    for (const char* key : {"name", "center", "half_extents", "rotation"}) {
      ASSERT_TRUE(box.contains(key)) << key;
    }
    EXPECT_TRUE(box["name"].is_string());
    EXPECT_EQ(box["center"].size(), 3u);
    EXPECT_EQ(box["half_extents"].size(), 3u);
    ASSERT_EQ(box["rotation"].size(), 3u);
    EXPECT_EQ(box["rotation"][0].size(), 3u);
  }
  std::size_t decks = 0;
  for (const auto& box : boxes) decks += box["name"] == "deck";
  EXPECT_EQ(decks, 1u);
  const nlohmann::json& env = scene["env_spheres"];
  for (const char* key : {"radius", "safety_distance", "robot_radius", "count"}) {
    ASSERT_TRUE(env.contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(env["radius"].get<double>(), 0.02);
  EXPECT_DOUBLE_EQ(env["safety_distance"].get<double>(), 0.006);
  EXPECT_DOUBLE_EQ(env["robot_radius"].get<double>(), 0.044);
  EXPECT_EQ(env["count"].get<std::size_t>(), rows);

  const nlohmann::json cert = nlohmann::json::parse(read_file(dir.path() / "certificate.json"));
  EXPECT_TRUE(cert["safe"].get<bool>());
  EXPECT_GE(cert["guaranteed_clearance"].get<double>(), 0.006);
  EXPECT_EQ(cert["sphere_count"].get<std::size_t>(), rows);
  EXPECT_EQ(cert["layout"], "hex");
  EXPECT_EQ(cert["faces"].size(), cert["counts"]["faces"].get<std::size_t>());
  EXPECT_EQ(cert["sphere_file"]["name"], "env_spheres.csv");
  EXPECT_EQ(cert["sphere_file"]["count"].get<std::size_t>(), rows);
  // No temporary files left behind: the three files and the set's lock file.
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    files += entry.path().filename() != ".sphereguard.lock";
  }
  EXPECT_EQ(files, 3u);
  EXPECT_TRUE(fs::exists(dir.path() / ".sphereguard.lock"));
}

TEST(Cli, SpherizeSquareHasMoreSpheres) {
  TempDir hex("hex"), square("square");
  ASSERT_EQ(run_cli("spherize --out " + hex.quoted()).code, 0);
  ASSERT_EQ(run_cli("spherize --layout square --out " + square.quoted()).code, 0);
  const auto count = [](const TempDir& d) {
    return nlohmann::json::parse(read_file(d.path() / "scene.json"))["env_spheres"]["count"]
        .get<int>();
  };
  EXPECT_GT(count(square), count(hex));
}

TEST(Cli, SpherizeRefusesAnUnsafeSet) {
  TempDir dir("unsafe");
  const CliRun r = run_cli("spherize --layout square --spacing 0.08 --out " + dir.quoted());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("unsafe"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir.path() / "env_spheres.csv"));
  EXPECT_FALSE(fs::exists(dir.path() / "certificate.json"));
  EXPECT_FALSE(fs::exists(dir.path() / "scene.json"));
}

TEST(Cli, SpherizeAllowUnsafeMarksTheCertificate) {
  TempDir dir("allow_unsafe");
  const CliRun r =
      run_cli("spherize --layout square --spacing 0.08 --allow-unsafe --out " + dir.quoted());
  // Written on request, and marked; the exit code says "unsafe result", not "bad input".
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("UNSAFE"), std::string::npos) << r.out;
  const nlohmann::json cert = nlohmann::json::parse(read_file(dir.path() / "certificate.json"));
  EXPECT_FALSE(cert["safe"].get<bool>());
  EXPECT_NEAR(cert["guaranteed_clearance"].get<double>(), -0.01407, 1e-4);
  const nlohmann::json scene = nlohmann::json::parse(read_file(dir.path() / "scene.json"));
  EXPECT_FALSE(scene["env_spheres"]["safe"].get<bool>());
}

TEST(Cli, SpherizeBadInputExits2) {
  TempDir dir("bad");
  for (const std::string& args :
       {std::string("spherize"), "spherize --layout triangle --out " + dir.quoted(),
        "spherize --spacing -0.05 --out " + dir.quoted(),
        "spherize --env-radius 0.005 --out " + dir.quoted(),
        "spherize --safety nan --out " + dir.quoted(),
        "spherize --scene /nonexistent/scene.yaml --out " + dir.quoted()}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << args << ":\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(dir.path()));
}

TEST(Cli, SpherizeSceneFileErrorNamesTheLine) {
  TempDir dir("scene");
  fs::create_directories(dir.path());
  const fs::path scene = dir.path() / "scene.yaml";
  std::ofstream(scene) << "structure:\n  boxes:\n    - name: b\n      center: [0, 0]\n"
                          "      half_extents: [1, 1, 1]\n";
  const CliRun r =
      run_cli("spherize --scene '" + scene.string() + "' --out " + dir.quoted() + "/out");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("scene.yaml:4:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("center"), std::string::npos) << r.out;
  // A valid scene file is used.
  std::ofstream(scene) << "structure:\n  boxes:\n    - name: b\n      center: [0, 0, 0]\n"
                          "      half_extents: [0.2, 0.2, 0.2]\n";
  const CliRun ok =
      run_cli("spherize --scene '" + scene.string() + "' --out " + dir.quoted() + "/out");
  ASSERT_EQ(ok.code, 0) << ok.out;
  const nlohmann::json j = nlohmann::json::parse(read_file(dir.path() / "out" / "scene.json"));
  EXPECT_EQ(j["structure"]["boxes"].size(), 1u);
}

}  // namespace

namespace {

// `sphereguard check` on the bridge job's own trajectory.csv: SAFE; with one row moved to the
// zero pose (a collision): UNSAFE, exit 1, the JSON saying where.
TEST(Cli, CheckRechecksTheBridgeTrajectory) {
  TempDir out("check");
  ASSERT_EQ(run_cli("bridge --quiet --out " + out.quoted()).code, 0);
  const fs::path trajectory = out.path() / "trajectory.csv";
  const CliRun safe = run_cli("check --trajectory '" + trajectory.string() + "'");
  EXPECT_EQ(safe.code, 0) << safe.out;
  // A safe run also writes its motion for ROS (one point per configuration row).
  const std::string ros = read_file(out.path() / "joint_trajectory.yaml");
  const std::string csv = read_file(trajectory);
  // Every row is a configuration: home, the planned ones, the 88 waypoints, back, home.
  std::istringstream lines(read_file(trajectory));
  std::string text, line;
  int rows = -1, row5 = 0;
  for (int n = 1; std::getline(lines, line); ++n, ++rows) {
    if (line.rfind("5,", 0) == 0) {  // waypoint 5's row, moved to the zero pose
      row5 = n;
      line = "5,0,0,0,0,0,0,0,waypoint";
    }
    text += line + "\n";
  }
  ASSERT_GT(row5, 0);
  EXPECT_NE(safe.out.find("SAFE: all " + std::to_string(rows) + " configurations"),
            std::string::npos)
      << safe.out;
  std::size_t points = 0;
  for (std::size_t at = ros.find("- positions:"); at != std::string::npos;
       at = ros.find("- positions:", at + 1)) {
    ++points;
  }
  EXPECT_EQ(points, static_cast<std::size_t>(rows)) << csv.substr(0, 200);
  EXPECT_NE(ros.find("joint_names: [\"j1\", \"j2\""), std::string::npos) << ros.substr(0, 300);
  const fs::path bad = out.path() / "bad.csv", json = out.path() / "check.json";
  std::ofstream(bad) << text;
  const CliRun unsafe =
      run_cli("check --trajectory '" + bad.string() + "' --json '" + json.string() + "'");
  EXPECT_EQ(unsafe.code, 1) << unsafe.out;
  const std::string at =
      "configuration " + std::to_string(row5 - 1) + " (line " + std::to_string(row5) + ")";
  EXPECT_NE(unsafe.out.find("FAILED " + at + ": collision"), std::string::npos) << unsafe.out;
  const nlohmann::json report = nlohmann::json::parse(read_file(json));
  EXPECT_FALSE(report["safe"].get<bool>());
  EXPECT_EQ(report["min_clearance_at"]["configuration"].get<int>(), row5 - 1);
  EXPECT_EQ(report["segments_certified"].get<int>(), rows - 3);
}

}  // namespace

namespace {

// A scene whose robot has smaller spheres than env_spheres.robot_radius: spherize spaces the set
// for the robot's smallest sphere and says so; the certificate records that r.
TEST(Cli, SpherizeSpacesForTheScenesSmallestRobotSphere) {
  TempDir dir("spherize_robot_radius");
  fs::create_directories(dir.path());
  std::ofstream(dir.path() / "paper.yaml")
      << "structure:\n  boxes:\n    - name: b\n      center: [0, 0, 0]\n"
         "      half_extents: [0.2, 0.2, 0.2]\n";
  std::ofstream(dir.path() / "covering.yaml")
      << "structure:\n  boxes:\n    - name: b\n      center: [0, 0, 0]\n"
         "      half_extents: [0.2, 0.2, 0.2]\nrobot:\n  spheres: covering\n";
  auto certificate = [&](const std::string& scene, CliRun& run) {
    run = run_cli("spherize --scene " + dir.quoted() + "/" + scene + " --out " + dir.quoted() +
                  "/" + scene + ".out");
    EXPECT_EQ(run.code, 0) << run.out;
    return nlohmann::json::parse(read_file(dir.path() / (scene + ".out") / "certificate.json"));
  };
  CliRun covering_run, paper_run;
  const nlohmann::json covering = certificate("covering.yaml", covering_run);
  EXPECT_NEAR(covering["robot_radius"].get<double>(), 0.030, 1e-12);
  EXPECT_NE(covering_run.out.find("note: the robot's smallest sphere"), std::string::npos)
      << covering_run.out;
  EXPECT_NE(covering_run.out.find("0.03 m"), std::string::npos) << covering_run.out;
  EXPECT_NE(covering_run.out.find("0.044 m"), std::string::npos) << covering_run.out;
  // Negative control: the paper's spheres (0.044 m) agree with the default r: no note.
  const nlohmann::json paper = certificate("paper.yaml", paper_run);
  EXPECT_DOUBLE_EQ(paper["robot_radius"].get<double>(), 0.044);
  EXPECT_EQ(paper_run.out.find("note:"), std::string::npos) << paper_run.out;
  EXPECT_GT(covering["sphere_count"].get<int>(), paper["sphere_count"].get<int>());
}

// `check` names what collides with what, never calls an unchecked segment uncertified, and
// refuses degrees in radian columns.
TEST(Cli, CheckSaysWhyAndRefusesDegreesInRadianColumns) {
  TempDir dir("check_why");
  fs::create_directories(dir.path());
  // The zero pose collides with the bridge; the second row is missing.
  std::ofstream(dir.path() / "t.csv") << "q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg\n"
                                         "90,-10,75,0,90,0\n,,,,,\n0,0,0,0,0,0\n";
  const CliRun r = run_cli("check --trajectory " + dir.quoted() + "/t.csv");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("not checked: segment 1 -> 2: configuration 2 has no pose"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("NOT CERTIFIED segment 1 -> 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FAILED configuration 3 (line 4): collision"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(": robot sphere '"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(") on '"), std::string::npos) << r.out;

  std::ofstream(dir.path() / "deg.csv") << "q1,q2,q3,q4,q5,q6\n1.57,-0.17,57.3,0,1.57,0\n";
  const CliRun deg = run_cli("check --trajectory " + dir.quoted() + "/deg.csv");
  EXPECT_EQ(deg.code, 2) << deg.out;
  EXPECT_NE(deg.out.find("deg.csv:2: column q3 holds 57.3"), std::string::npos) << deg.out;
  EXPECT_NE(deg.out.find("degrees? use q3_deg"), std::string::npos) << deg.out;
}

}  // namespace

namespace {

// `sphereguard plan`: home to the default job's first waypoint is planned (exit 0) with plan.csv,
// plan.json and scene.json as one set; the plan re-checks SAFE with `check`; a colliding start
// exits 1 naming the robot sphere; bad values exit 2 naming the option.
TEST(Cli, PlanHomeToTheWebAndRefusals) {
  TempDir out("plan");
  const std::string web = "--to 91.555092,-13.523382,70.502701,93.888438,-3.148224,205.751708";
  const CliRun planned =
      run_cli("plan --from home " + web + " --deg --seed 3 --out " + out.quoted());
  ASSERT_EQ(planned.code, 0) << planned.out;
  EXPECT_NE(planned.out.find("solved"), std::string::npos) << planned.out;
  const std::string csv = read_file(out.path() / "plan.csv");
  EXPECT_EQ(csv.rfind("t_s,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,kind\n0.000000,0.000000,", 0),
            0u)
      << csv;
  EXPECT_NE(csv.find(",goal\n"), std::string::npos);
  const nlohmann::json plan = nlohmann::json::parse(read_file(out.path() / "plan.json"));
  EXPECT_EQ(plan["status"], "solved");
  EXPECT_EQ(plan["per_segment"].size(), plan["waypoints"].get<std::size_t>() - 1);
  EXPECT_GT(plan["duration_s"].get<double>(), 0.0);
  EXPECT_TRUE(nlohmann::json::parse(read_file(out.path() / "scene.json")).contains("robot"));
  const CliRun check = run_cli("check --trajectory '" + (out.path() / "plan.csv").string() + "'");
  EXPECT_EQ(check.code, 0) << check.out;
  EXPECT_NE(read_file(out.path() / "joint_trajectory.yaml").find("time_from_start"),
            std::string::npos);

  // The zero pose collides (the check test above): refused, naming the sphere.
  TempDir bad("plan_bad");
  const CliRun colliding =
      run_cli("plan --from 0,0,0,0,0,0 " + web + " --deg --out " + bad.quoted());
  EXPECT_EQ(colliding.code, 1) << colliding.out;
  EXPECT_NE(colliding.out.find("start_invalid"), std::string::npos) << colliding.out;
  EXPECT_NE(colliding.out.find("sphere"), std::string::npos) << colliding.out;
  EXPECT_FALSE(fs::exists(bad.path() / "joint_trajectory.yaml"));  // no motion, nothing to replay

  const CliRun few = run_cli("plan --from 1,2,3 --to home --out " + bad.quoted());
  EXPECT_EQ(few.code, 2) << few.out;
  EXPECT_NE(few.out.find("--from: expected 6 comma-separated joint values"), std::string::npos)
      << few.out;
  const CliRun word = run_cli("plan --from home --to 0,0,x,0,0,0 --out " + bad.quoted());
  EXPECT_EQ(word.code, 2) << word.out;
  EXPECT_NE(word.out.find("--to: value 3 'x' is not a finite number"), std::string::npos)
      << word.out;
  // CLI11 alone would take -1 and 2^64 as 2^64 - 1; a parse error starts like every other error.
  for (const char* seed : {"-1", "18446744073709551616", "1.5"}) {
    const CliRun wrong = run_cli("plan --from home --to home --seed " + std::string(seed) +
                                 " --out " + bad.quoted());
    EXPECT_EQ(wrong.code, 2) << seed << ": " << wrong.out;
    EXPECT_NE(wrong.out.find("sphereguard: error: --seed: expected a whole number"),
              std::string::npos)
        << wrong.out;
  }
  const CliRun help = run_cli("plan --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--time-limit-ms"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("report.html"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--to-target"), std::string::npos) << help.out;
}

// `sphereguard plan --to-target`: the goal is the pose aiming the nozzle at a point (here under the
// bottom flange, the default path's last corner F); plan.json says how the pose came out and the
// plan checks SAFE again. A target no pose holds exits 1 with the outputs written; a goal given
// twice or not at all, and a malformed target, exit 2 naming the option.
TEST(Cli, PlanToTargetAndRefusals) {
  TempDir out("plan_target");
  const CliRun planned =
      run_cli("plan --from home --to-target 0.0,0.80,0.50,0,0,-1 --out " + out.quoted());
  ASSERT_EQ(planned.code, 0) << planned.out;
  EXPECT_NE(planned.out.find("goal pose"), std::string::npos) << planned.out;
  const nlohmann::json plan = nlohmann::json::parse(read_file(out.path() / "plan.json"));
  EXPECT_EQ(plan["status"], "solved");
  const nlohmann::json& target = plan["goal_target"];
  EXPECT_EQ(target["solved"], true);
  EXPECT_EQ(target["position"], nlohmann::json::parse("[0.0, 0.8, 0.5]"));
  EXPECT_EQ(target["normal"], nlohmann::json::parse("[0.0, 0.0, -1.0]"));
  EXPECT_LE(target["aim_error_m"].get<double>(), 0.002);
  EXPECT_LE(target["standoff_error_m"].get<double>(), 0.005);
  EXPECT_LE(target["cone_angle_deg"].get<double>(), 45.0);
  EXPECT_EQ(target["standoff_m"], 0.1);
  EXPECT_EQ(plan["to_deg"].size(), 6u);
  const CliRun check = run_cli("check --trajectory '" + (out.path() / "plan.csv").string() + "'");
  EXPECT_EQ(check.code, 0) << check.out;
  EXPECT_NE(read_file(out.path() / "report.html").find("goal target (nozzle aimed at)"),
            std::string::npos);

  TempDir far("plan_target_far");
  const CliRun unreachable =
      run_cli("plan --from home --to-target 0,0.7,3.5,0,0,1 --out " + far.quoted());
  EXPECT_EQ(unreachable.code, 1) << unreachable.out;
  EXPECT_NE(unreachable.out.find("no verified pose aimed at the target"), std::string::npos)
      << unreachable.out;
  const nlohmann::json refused = nlohmann::json::parse(read_file(far.path() / "plan.json"));
  EXPECT_EQ(refused["status"], "goal_invalid");
  EXPECT_EQ(refused["goal_target"]["solved"], false);
  EXPECT_NE(refused["goal_target"]["failure"].get<std::string>().find("out of reach"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(far.path() / "joint_trajectory.yaml"));

  TempDir bad("plan_target_bad");
  for (const char* args : {"--to home --to-target 0,0.8,0.5,0,0,-1", ""}) {
    const CliRun twice =
        run_cli("plan --from home " + std::string(args) + " --out " + bad.quoted());
    EXPECT_EQ(twice.code, 2) << args << ": " << twice.out;
    EXPECT_NE(twice.out.find("--to"), std::string::npos) << twice.out;
    EXPECT_FALSE(fs::exists(bad.path() / "plan.json"));
  }
  const CliRun five = run_cli("plan --from home --to-target 0,0.8,0.5,0,0 --out " + bad.quoted());
  EXPECT_EQ(five.code, 2) << five.out;
  EXPECT_NE(five.out.find("--to-target: expected x,y,z,nx,ny,nz"), std::string::npos) << five.out;
  const CliRun zero = run_cli("plan --from home --to-target 0,0.8,0.5,0,0,0 --out " + bad.quoted());
  EXPECT_EQ(zero.code, 2) << zero.out;
  EXPECT_NE(zero.out.find("--to-target: normal"), std::string::npos) << zero.out;
  EXPECT_FALSE(fs::exists(bad.path() / "plan.json"));
}

// The viewer's data block of a report page.
nlohmann::json report_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"sg-data\">";
  const std::size_t begin = html.find(open);
  if (begin == std::string::npos) return nullptr;
  const std::size_t end = html.find("</script>", begin);
  return nlohmann::json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

// `sphereguard plan` writes report.html in its set: the page names the planned motion, its data
// draws it (the nozzle-tip path from the start's tip to the goal's) and steps through plan.csv's
// rows; a refused plan still gets a page that says so.
TEST(Cli, PlanWritesAReportOfThePlannedMotion) {
  TempDir out("plan_report");
  const std::string web = "--to 91.555092,-13.523382,70.502701,93.888438,-3.148224,205.751708";
  const CliRun planned =
      run_cli("plan --from home " + web + " --deg --seed 3 --out " + out.quoted());
  ASSERT_EQ(planned.code, 0) << planned.out;
  EXPECT_NE(planned.out.find("report.html"), std::string::npos) << planned.out;
  const std::string html = read_file(out.path() / "report.html");
  EXPECT_NE(html.find("planned motion start -&gt; goal"), std::string::npos);
  EXPECT_NE(html.find("SAFE: motion planned, all "), std::string::npos);
  const nlohmann::json data = report_data(html);
  ASSERT_TRUE(data.is_object());
  const nlohmann::json plan = nlohmann::json::parse(read_file(out.path() / "plan.json"));
  ASSERT_EQ(data["planned"].size(), 1u);
  const nlohmann::json& motion = data["planned"][0];
  EXPECT_EQ(motion["from"], "start");
  EXPECT_EQ(motion["to"], "goal");
  EXPECT_EQ(motion["status"], "solved");
  EXPECT_EQ(motion["configurations"], plan["waypoints"]);
  EXPECT_GE(motion["tip_path"].size(), plan["waypoints"].get<std::size_t>());
  // One frame per row of plan.csv, start first and goal last, with their poses; the tip path runs
  // from the start pose's nozzle tip to the goal pose's.
  const std::string csv = read_file(out.path() / "plan.csv");
  const std::size_t rows = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) - 1;
  const nlohmann::json& frames = data["motion"];
  ASSERT_EQ(frames.size(), rows);
  EXPECT_EQ(frames.front()["kind"], "start");
  EXPECT_EQ(frames.back()["kind"], "goal");
  for (std::size_t k = 1; k + 1 < rows; ++k) {
    EXPECT_EQ(frames[k]["kind"], "planned");
    EXPECT_EQ(frames[k]["planned"], 0);
  }
  for (const nlohmann::json& f : frames) ASSERT_TRUE(f["pose"].is_object()) << f.dump();
  auto near = [](const nlohmann::json& a, const nlohmann::json& b) {
    double d = 0.0;
    for (int k = 0; k < 3; ++k) d += std::pow(a[k].get<double>() - b[k].get<double>(), 2);
    return std::sqrt(d) < 1e-4;
  };
  EXPECT_TRUE(near(motion["tip_path"].front(), frames.front()["pose"]["tip"]));
  EXPECT_TRUE(near(motion["tip_path"].back(), frames.back()["pose"]["tip"]));
  EXPECT_EQ(data["waypoints"].size(), 0u);

  // A colliding start: exit 1, and the page says the motion was not planned and why.
  TempDir bad("plan_report_bad");
  const CliRun colliding =
      run_cli("plan --from 0,0,0,0,0,0 " + web + " --deg --out " + bad.quoted());
  ASSERT_EQ(colliding.code, 1) << colliding.out;
  const std::string refused = read_file(bad.path() / "report.html");
  EXPECT_NE(refused.find("NOT PLANNED (start_invalid)"), std::string::npos);
  const nlohmann::json refused_data = report_data(refused);
  ASSERT_TRUE(refused_data.is_object());
  EXPECT_EQ(refused_data["planned"][0]["solved"], false);
  EXPECT_EQ(refused_data["motion"].size(), 2u);
}

}  // namespace

namespace {

// The terminal's clearance line: the paper's d1..d7 for its model; per moving link (then the
// flange point and the tip) for a model of many spheres, each value summary.json's; the files keep
// every sphere.
TEST(Cli, BridgePrintsPerLinkClearancesForManySpheres) {
  const std::string plate = std::string(SPHEREGUARD_TEST_DATA) + "/report/plate.yaml";
  TempDir dir("bridge_clearance_line");
  const CliRun paper =
      run_cli("bridge --quiet --scene '" + plate + "' --out " + dir.quoted() + "/paper");
  ASSERT_EQ(paper.code, 1) << paper.out;  // the plate path leaves the arm's reach
  for (int k = 1; k <= 7; ++k) {
    EXPECT_NE(paper.out.find(" d" + std::to_string(k) + "="), std::string::npos) << paper.out;
  }
  EXPECT_EQ(paper.out.find(" d8="), std::string::npos) << paper.out;
  EXPECT_EQ(paper.out.find("per moving link"), std::string::npos) << paper.out;

  const CliRun many = run_cli("bridge --quiet --robot-spheres covering --scene '" + plate +
                              "' --out " + dir.quoted() + "/covering");
  ASSERT_EQ(many.code, 1) << many.out;
  const nlohmann::json summary =
      nlohmann::json::parse(read_file(dir.path() / "covering" / "summary.json"));
  const std::size_t spheres = summary["robot_spheres"].get<std::size_t>();
  ASSERT_GT(spheres, 20u);
  EXPECT_EQ(summary["min_clearance_m"].size(), spheres + 2);  // the file keeps every sphere
  EXPECT_EQ(many.out.find(" d1="), std::string::npos) << many.out;
  EXPECT_EQ(many.out.find(" d" + std::to_string(spheres) + "="), std::string::npos);
  int links = 0;
  for (const nlohmann::json& link : summary["min_clearance_by_link"]) {
    ASSERT_TRUE(link["moves"].get<bool>());
    char word[80];
    std::snprintf(word, sizeof word, " %s=%.3f", link["name"].get<std::string>().c_str(),
                  link["min_clearance_m"].get<double>());
    EXPECT_NE(many.out.find(word), std::string::npos) << word << "\n" << many.out;
    ++links;
  }
  EXPECT_EQ(links, 5);
  char tip[80];
  std::snprintf(tip, sizeof tip, " tip=%.3f",
                summary["min_clearance_m"]["d" + std::to_string(spheres + 2)].get<double>());
  EXPECT_NE(many.out.find(tip), std::string::npos) << many.out;
  EXPECT_NE(many.out.find("(smallest per moving link, " + std::to_string(spheres) + " spheres"),
            std::string::npos)
      << many.out;
  // No line runs past 100 columns.
  std::istringstream lines(many.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("  min clearance", 0) == 0) {
      EXPECT_LE(line.size(), 100u) << line;
    }
  }
}

}  // namespace

namespace {

// `sphereguard simulate` on the example intruder: SAFE (exit 0) with its outputs; not told of it,
// the arm is hit (exit 1); a bad intruder file is refused naming it (exit 2).
TEST(Cli, SimulateTheExampleIntruder) {
  TempDir out("simulate");
  const std::string intruder =
      std::string(SPHEREGUARD_SOURCE_DIR) + "/scenes/intruder_example.yaml";
  const CliRun safe =
      run_cli("simulate --intruder '" + intruder + "' --to-s 9 --out " + out.quoted());
  ASSERT_EQ(safe.code, 0) << safe.out;
  EXPECT_NE(safe.out.find("SAFE (reactive, not certified)"), std::string::npos) << safe.out;
  const nlohmann::json s = nlohmann::json::parse(read_file(out.path() / "simulation.json"));
  EXPECT_TRUE(s["completed"].get<bool>());
  EXPECT_GE(s["min_intruder_clearance_m"].get<double>(), 0.006);
  EXPECT_EQ(read_file(out.path() / "simulation.csv").rfind("t_s,ref_t_s,q1_deg", 0), 0u);
  EXPECT_NE(read_file(out.path() / "report.html").find("Clearances during the run"),
            std::string::npos);
  const CliRun hit =
      run_cli("simulate --intruder '" + intruder + "' --to-s 9 --no-avoid --out " + out.quoted());
  EXPECT_EQ(hit.code, 1) << hit.out;
  EXPECT_NE(hit.out.find("UNSAFE"), std::string::npos) << hit.out;
  const fs::path bad = out.path() / "bad.yaml";
  std::ofstream(bad) << "intruders:\n  - name: x\n    sphere: {radius: 0}\n"
                        "    path: [{t_s: 0, position: [0, 0, 0]}]\n";
  const CliRun refused =
      run_cli("simulate --intruder '" + bad.string() + "' --out " + out.quoted());
  EXPECT_EQ(refused.code, 2) << refused.out;
  EXPECT_NE(refused.out.find("bad.yaml:3"), std::string::npos) << refused.out;
}

}  // namespace

TEST(Cli, ReplanAfterABracketAndRefusals) {
  TempDir dir("cli_replan");
  const std::string run = dir.quoted() + "/run", out = dir.quoted() + "/replanned";
  const std::string bracket = std::string(SPHEREGUARD_SOURCE_DIR) + "/scenes/bracket_example.yaml";
  ASSERT_EQ(run_cli("bridge --quiet --out " + run).code, 0);
  const CliRun r = run_cli("replan --run " + run + " --scene '" + bracket + "' --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("waypoints solved again 1, 53, 54, 55, 56"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("verdict                SAFE"), std::string::npos) << r.out;
  const nlohmann::json summary =
      nlohmann::json::parse(read_file(dir.path() / "replanned" / "summary.json"));
  EXPECT_EQ(summary["replan"]["missed_by_lookup"], 0);
  EXPECT_GT(summary["replan"]["added_spheres"].get<int>(), 0);
  EXPECT_TRUE(fs::exists(dir.path() / "replanned" / "added_spheres.csv"));
  EXPECT_TRUE(fs::exists(dir.path() / "replanned" / "report.html"));
  // The replanned trajectory, checked independently in the updated scene; the old one fails there.
  EXPECT_EQ(run_cli("check --scene '" + bracket + "' --trajectory " + out + "/trajectory.csv").code,
            0);
  EXPECT_EQ(run_cli("check --scene '" + bracket + "' --trajectory " + run + "/trajectory.csv").code,
            1);
  // --list-broken: what breaks, nothing written; exit 0 only when nothing does.
  const CliRun list = run_cli("replan --list-broken --run " + run + " --scene '" + bracket + "'");
  EXPECT_EQ(list.code, 1) << list.out;
  EXPECT_NE(list.out.find("BROKEN configuration waypoint 53"), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("BROKEN motion waypoint 52 -> waypoint 53"), std::string::npos);
  const std::string plain = std::string(SPHEREGUARD_SOURCE_DIR) + "/scenes/bridge.yaml";
  const CliRun unchanged =
      run_cli("replan --list-broken --run " + run + " --scene '" + plain + "'");
  EXPECT_EQ(unchanged.code, 0) << unchanged.out;
  EXPECT_EQ(unchanged.out.find("BROKEN"), std::string::npos) << unchanged.out;
  // Bad input: exit 2 with a message naming what is wrong.
  const CliRun same = run_cli("replan --run " + run + " --scene '" + bracket + "' --out " + run);
  EXPECT_EQ(same.code, 2);
  EXPECT_NE(same.out.find("is the --run directory"), std::string::npos) << same.out;
  const CliRun missing =
      run_cli("replan --run " + dir.quoted() + "/none --scene '" + bracket + "' --out " + out);
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.out.find("summary.json"), std::string::npos) << missing.out;
  const std::string targets = std::string(SPHEREGUARD_SOURCE_DIR) + "/scenes/example_targets.csv";
  ASSERT_EQ(
      run_cli("bridge --quiet --targets '" + targets + "' --out " + dir.quoted() + "/own").code, 0);
  const CliRun other =
      run_cli("replan --run " + dir.quoted() + "/own --scene '" + bracket + "' --out " + out);
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.out.find("cleaning path"), std::string::npos) << other.out;
}

// Scene YAML files: a valid scene parses; every bad input names the source, the line and the key.
#include "sphereguard/io/scene_file.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/geometry/bridge.hpp"

namespace sphereguard {
namespace {

// Line numbers below refer to this text (1-based).
const char* const kValidScene = R"(structure:
  boxes:
    - name: block
      center: [0.0, 0.0, 0.25]
      half_extents: [0.5, 0.4, 0.25]
      rotation_rpy_deg: [90, 0, 90]
  plates:
    - name: deck
      center: [0, 0, 1.2]
      size: [2.0, 2.4]
      thickness: 0.2
  ibeams:
    - name: beam
      bottom_center: [0, 0.7, 0.5]
      length: 2.0
      depth: 0.6
      flange_width: 0.3
      flange_thickness: 0.02
      web_thickness: 0.012
env_spheres:
  radius: 0.025
  robot_radius: 0.05
  safety_distance: 0.005
  layout: square
)";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& line : lines) out += line + "\n";
  return out;
}

// The valid scene with line `n` (1-based) replaced; an empty replacement deletes the line.
std::string with_line(int n, const std::string& replacement) {
  std::vector<std::string> lines = lines_of(kValidScene);
  if (replacement.empty()) {
    lines.erase(lines.begin() + (n - 1));
  } else {
    lines[n - 1] = replacement;
  }
  return join(lines);
}

// The InputError message of parsing `text`, or "" if it parsed.
std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "test.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The message names the source, the line ("test.yaml:<line>:") and the key.
void expect_error(const std::string& text, int line, const std::string& key,
                  const std::string& detail = "") {
  const std::string message = error_of(text);
  ASSERT_FALSE(message.empty()) << "parsed without error:\n" << text;
  EXPECT_NE(message.find("test.yaml:" + std::to_string(line) + ":"), std::string::npos)
      << "expected line " << line << " in: " << message;
  EXPECT_NE(message.find(key), std::string::npos) << "expected key '" << key << "' in: " << message;
  if (!detail.empty()) {
    EXPECT_NE(message.find(detail), std::string::npos)
        << "expected '" << detail << "' in: " << message;
  }
}

TEST(SceneFile, ValidSceneParses) {
  const Scene scene = parse_scene(kValidScene, "test.yaml");
  EXPECT_EQ(scene.source, "test.yaml");
  ASSERT_EQ(scene.structure.boxes.size(), 5u);  // box, plate, 3 I-beam parts
  const Box& block = scene.structure.boxes[0];
  EXPECT_EQ(block.name, "block");
  EXPECT_TRUE(block.center.isApprox(Vec3(0, 0, 0.25)));
  EXPECT_TRUE(block.half_extents.isApprox(Vec3(0.5, 0.4, 0.25)));
  // rpy (90, 0, 90) deg = Rz(90) Ry(0) Rx(90): x -> y, y -> z, z -> x.
  EXPECT_NEAR((block.rotation * Vec3::UnitX() - Vec3::UnitY()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((block.rotation * Vec3::UnitY() - Vec3::UnitZ()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((block.rotation * Vec3::UnitZ() - Vec3::UnitX()).norm(), 0.0, 1e-12);
  const Box& deck = scene.structure.boxes[1];
  EXPECT_EQ(deck.name, "deck");
  EXPECT_TRUE(deck.half_extents.isApprox(Vec3(1.0, 1.2, 0.1)));
  EXPECT_TRUE(deck.rotation.isIdentity(1e-15));
  EXPECT_EQ(scene.structure.boxes[2].name, "beam/bottom_flange");
  EXPECT_EQ(scene.structure.boxes[3].name, "beam/web");
  EXPECT_EQ(scene.structure.boxes[4].name, "beam/top_flange");
  EXPECT_NEAR(scene.structure.boxes[3].center.z(), 0.8, 1e-12);
  EXPECT_DOUBLE_EQ(scene.env.radius, 0.025);
  EXPECT_DOUBLE_EQ(scene.env.robot_radius, 0.05);
  EXPECT_DOUBLE_EQ(scene.env.safety, 0.005);
  EXPECT_EQ(scene.env.layout, Layout::kSquare);
}

TEST(SceneFile, OptionalPartsDefault) {
  const Scene scene = parse_scene(
      "structure:\n  plates:\n    - {name: p, center: [0, 0, 0], "
      "size: [1, 1], thickness: 0.1}\n",
      "mini.yaml");
  ASSERT_EQ(scene.structure.boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(scene.env.radius, 0.02);
  EXPECT_DOUBLE_EQ(scene.env.robot_radius, 0.044);
  EXPECT_DOUBLE_EQ(scene.env.safety, 0.006);
  EXPECT_EQ(scene.env.layout, Layout::kHex);
  // Nothing to protect is refused, not certified safe.
  expect_error("structure: {}\n", 1, "structure", "nothing to protect");
  expect_error("structure:\n  boxes: []\n", 2, "structure", "nothing to protect");
}

TEST(SceneFile, DefaultSceneIsTheBridge) {
  const Scene scene = default_scene();
  EXPECT_DOUBLE_EQ(scene.env.radius, 0.02);
  EXPECT_DOUBLE_EQ(scene.env.robot_radius, 0.044);
  EXPECT_DOUBLE_EQ(scene.env.safety, 0.006);
  EXPECT_EQ(scene.env.layout, Layout::kHex);
  // The same boxes as the C++ default bridge (in any order).
  const Structure bridge = default_bridge_structure();
  ASSERT_EQ(scene.structure.boxes.size(), bridge.boxes.size());
  for (const Box& expected : bridge.boxes) {
    std::size_t found = 0;
    for (const Box& box : scene.structure.boxes) {
      if (box.name != expected.name) continue;
      ++found;
      EXPECT_NEAR((box.center - expected.center).norm(), 0.0, 1e-12) << box.name;
      EXPECT_NEAR((box.half_extents - expected.half_extents).norm(), 0.0, 1e-12) << box.name;
      EXPECT_NEAR((box.rotation - expected.rotation).norm(), 0.0, 1e-12) << box.name;
    }
    EXPECT_EQ(found, 1u) << expected.name;
  }
}

// robot.home_deg and the per-joint dynamics limits: read in deg, stored in rad; defaults when
// absent.
TEST(SceneFile, HomeAndDynamicsLimits) {
  const std::string robot =
      "robot:\n"
      "  model: denso_vm6083\n"
      "  home_deg: [0, -30, 160, 0, 40, 0]\n"
      "  velocity_limits_deg_s: [60, 60, 60, 120, 120, 120]\n"
      "  acceleration_limits_deg_s2: [100, 100, 100, 200, 200, 200]\n";
  const Scene scene = parse_scene(std::string(kValidScene) + robot, "test.yaml");
  ASSERT_EQ(scene.robot.home.size(), 6);
  EXPECT_NEAR(scene.robot.home[2], 160.0 * M_PI / 180.0, 1e-12);
  const JointDynamicsLimits limits = robot_dynamics_limits(scene.robot);
  EXPECT_NEAR(limits.velocity[0], 60.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(limits.acceleration[5], 200.0 * M_PI / 180.0, 1e-12);

  // Absent: no home, the Denso's documented default limits.
  const Scene plain = parse_scene(kValidScene, "test.yaml");
  EXPECT_EQ(plain.robot.home.size(), 0);
  const JointDynamicsLimits denso = robot_dynamics_limits(plain.robot);
  EXPECT_EQ(denso.velocity, denso_vm6083_dynamics_limits().velocity);
  EXPECT_EQ(denso.acceleration, denso_vm6083_dynamics_limits().acceleration);
  // The default scene has a home within the limits.
  const Scene bridge = default_scene();
  ASSERT_EQ(bridge.robot.home.size(), 6);
  EXPECT_EQ(first_joint_outside_limits(bridge.robot.model, bridge.robot.home), -1);

  // Bad input names the line and the key: wrong count, not a number, outside the limits, <= 0.
  const int line = lines_of(kValidScene).size() + 3;
  auto bad = [&](const std::string& key, const std::string& value) {
    return std::string(kValidScene) + "robot:\n  model: denso_vm6083\n  " + key + ": " + value +
           "\n";
  };
  expect_error(bad("home_deg", "[0, 0, 90]"), line, "robot.home_deg", "list of 6 numbers");
  expect_error(bad("home_deg", "[0, 0, x, 0, 0, 0]"), line, "robot.home_deg[2]",
               "expected a finite number");
  expect_error(bad("home_deg", "[0, 0, 170, 0, 0, 0]"), line, "robot.home_deg[2]",
               "outside its limits [-10.0, 165.0] deg");
  expect_error(bad("velocity_limits_deg_s", "[60, 60, 0, 120, 120, 120]"), line,
               "robot.velocity_limits_deg_s[2]", "expected a number >= 0.01");
  expect_error(bad("acceleration_limits_deg_s2", "[1, 1, 1, 1, 1e-300, 1]"), line,
               "robot.acceleration_limits_deg_s2[4]", "expected a number >= 0.01");
  expect_error(bad("acceleration_limits_deg_s2", "[1, 2]"), line,
               "robot.acceleration_limits_deg_s2", "list of 6 numbers");
}

TEST(SceneFile, UnknownKeys) {
  expect_error(with_line(11, "      thicknes: 0.2"), 11, "thicknes", "unknown key");
  expect_error(with_line(5, "      half_extent: [0.5, 0.4, 0.25]"), 5, "half_extent",
               "unknown key");
  expect_error(with_line(21, "  radiuss: 0.025"), 21, "radiuss", "unknown key");
  expect_error(std::string(kValidScene) + "robots: {}\n", 25, "robots", "unknown key");
  expect_error(with_line(12, "  beams:"), 12, "beams", "unknown key");
}

TEST(SceneFile, WrongTypes) {
  expect_error(with_line(11, "      thickness: thick"), 11, "thickness", "expected a number");
  expect_error(with_line(11, "      thickness: [0.2]"), 11, "thickness", "expected a number");
  // A plate's sizes are named as the plate's keys, not as the box it becomes.
  expect_error(with_line(11, "      thickness: 0"), 11, "plates[0].thickness", "> 0 (m)");
  expect_error(with_line(10, "      size: [2.0, -1]"), 10, "plates[0].size", "two sizes > 0");
  expect_error(with_line(15, "      length: {a: 1}"), 15, "length");
  expect_error(with_line(3, "    - name: [a, b]"), 3, "name", "expected a string");
  expect_error(with_line(4, "      center: 0.25"), 4, "center", "expected a list of 3 numbers");
  expect_error(with_line(4, "      center: [0.0, zero, 0.25]"), 4, "center[1]");
  expect_error(with_line(22, "  robot_radius: big"), 22, "robot_radius");
  // A mapping where a list belongs, and a scalar where a mapping belongs.
  expect_error("structure:\n  plates: 3\n", 2, "plates", "expected a list");
  expect_error("structure:\n  boxes:\n    - 3\n", 3, "boxes[0]", "mapping");
  expect_error("structure: 3\n", 1, "structure", "mapping");
  expect_error("- 1\n- 2\n", 1, "scene", "mapping");
}

TEST(SceneFile, MissingRequiredKeys) {
  // The item without the key is named by its first line.
  expect_error(with_line(11, ""), 8, "thickness", "missing required key");
  expect_error(with_line(4, ""), 3, "center", "missing required key");
  expect_error(with_line(19, ""), 13, "web_thickness", "missing required key");
  std::string nameless = kValidScene;
  nameless.replace(nameless.find("    - name: block\n      center"), 30, "    - center");
  expect_error(nameless, 3, "name", "missing required key");
  const std::string message = error_of("env_spheres:\n  radius: 0.02\n");
  EXPECT_NE(message.find("test.yaml:1:"), std::string::npos) << message;
  EXPECT_NE(message.find("'structure'"), std::string::npos) << message;
}

TEST(SceneFile, BadYaml) {
  for (const std::string& text :
       {with_line(4, "      center: [0.0, 0.0, 0.25"), with_line(10, "      size: [2.0, 2.4]]"),
        with_line(11, "      thickness: 0.2: 3"), std::string("structure:\n  boxes: [\n")}) {
    const std::string message = error_of(text);
    ASSERT_FALSE(message.empty()) << text;
    EXPECT_TRUE(std::regex_search(message, std::regex("^test\\.yaml:[0-9]+:[0-9]+: invalid YAML")))
        << message << "\nfor:\n"
        << text;
  }
  EXPECT_NE(error_of("").find("test.yaml"), std::string::npos);
  EXPECT_NE(error_of("# only a comment\n").find("empty"), std::string::npos);
}

TEST(SceneFile, WrongListLengths) {
  expect_error(with_line(4, "      center: [0.0, 0.0]"), 4, "center", "list of 3");
  expect_error(with_line(5, "      half_extents: [0.5, 0.4, 0.25, 1]"), 5, "half_extents",
               "list of 3");
  expect_error(with_line(6, "      rotation_rpy_deg: [90, 0]"), 6, "rotation_rpy_deg", "list of 3");
  expect_error(with_line(10, "      size: [2.0, 2.4, 1.0]"), 10, "size", "list of 2");
  expect_error(with_line(14, "      bottom_center: []"), 14, "bottom_center", "list of 3");
}

TEST(SceneFile, NonFiniteNumbers) {
  expect_error(with_line(15, "      length: .nan"), 15, "length", "finite");
  expect_error(with_line(11, "      thickness: .inf"), 11, "thickness", "finite");
  expect_error(with_line(4, "      center: [0.0, .nan, 0.25]"), 4, "center", "finite");
  expect_error(with_line(6, "      rotation_rpy_deg: [90, -.inf, 90]"), 6, "rotation_rpy_deg",
               "finite");
  expect_error(with_line(21, "  radius: .NaN"), 21, "radius", "finite");
  // "nan" is not a YAML number at all.
  expect_error(with_line(23, "  safety_distance: nan"), 23, "safety_distance");
}

TEST(SceneFile, InvalidValues) {
  expect_error(with_line(21, "  radius: -0.02"), 21, "radius", "positive");
  expect_error(with_line(23, "  safety_distance: 0"), 23, "safety_distance", "positive");
  expect_error(with_line(24, "  layout: triangle"), 24, "layout", "'hex' or 'square'");
  // Geometry checks are reported at the item, with the offending field in the message.
  expect_error(with_line(5, "      half_extents: [0.5, -0.4, 0.25]"), 3, "half_extents",
               "positive");
  expect_error(with_line(11, "      thickness: -0.2"), 11, "plates[0].thickness");
  expect_error(with_line(16, "      depth: 0.03"), 13, "depth");
}

TEST(SceneFile, DuplicateKeysNameBothLines) {
  expect_error(std::string(kValidScene) + "structure:\n  boxes: []\n", 25,
               "duplicate key 'structure'", "(first at line 1)");
  expect_error(with_line(6, "      center: [5, 0, 0]"), 6, "duplicate key 'center'",
               "(first at line 4)");
  // A nested mapping, and flow style.
  expect_error(with_line(22, "  robot_radius: 0.05\n  radius: 0.03"), 23, "duplicate key 'radius'",
               "(first at line 21)");
  expect_error("structure: {boxes: [], boxes: []}\n", 1, "duplicate key 'boxes'",
               "first at line 1");
  // Aliases repeat a node, not a key: accepted.
  const Scene scene = parse_scene(
      "structure:\n  boxes:\n    - &b {name: a, center: [0, 0, 0], half_extents: [1, 1, 1]}\n"
      "    - *b\n",
      "alias.yaml");
  EXPECT_EQ(scene.structure.boxes.size(), 2u);
}

TEST(SceneFile, CoordinatesAndSizesFollowTheOneRule) {
  // Within the rule: UTM-like centres (x ~ 5e5, y ~ 6e6) and a 10 km box.
  const Scene utm = parse_scene(
      "structure:\n  boxes:\n    - {name: a, center: [512345.5, 6012345.5, 10], "
      "half_extents: [5000, 1, 1]}\n",
      "utm.yaml");
  EXPECT_DOUBLE_EQ(utm.structure.boxes[0].center.y(), 6012345.5);
  expect_error(with_line(4, "      center: [1e300, 0.0, 0.25]"), 4, "center",
               "outside the accepted range");
  expect_error(with_line(4, "      center: [0, -1.0000001e7, 0]"), 4, "center: point y",
               "outside the accepted range");
  expect_error(with_line(5, "      half_extents: [1e6, 0.4, 0.25]"), 3, "half_extents",
               "larger than the accepted 10 km");
  expect_error(with_line(9, "      center: [0, 0, 2e7]"), 9, "plates[0].center", "outside");
  expect_error(with_line(10, "      size: [2.0, 2e5]"), 8, "plates[0]", "10 km");
  expect_error(with_line(14, "      bottom_center: [0, 1e8, 0.5]"), 14, "bottom_center", "outside");
  expect_error(with_line(15, "      length: 2e4"), 13, "ibeams[0]", "10 km");
  expect_error(with_line(6, "      rotation_rpy_deg: [90, 1e20, 90]"), 6, "rotation_rpy_deg",
               "[-360, 360]");
  expect_error(std::string(kValidScene) + "robot:\n  base_position: [0, 0, 1e9]\n", 26,
               "base_position", "outside the accepted range");
}

TEST(SceneFile, EnvSphereValuesAreCheckedWhereTheyWereGiven) {
  auto check_error = [](const std::string& text) {
    try {
      check_env_spheres(parse_scene(text, "test.yaml").env);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(check_error(kValidScene), "");
  const std::string r_le_ds = check_error(with_line(21, "  radius: 0.004"));
  EXPECT_NE(r_le_ds.find("test.yaml:21:11: env_spheres.radius"), std::string::npos) << r_le_ds;
  EXPECT_NE(r_le_ds.find("test.yaml:23:20: env_spheres.safety_distance"), std::string::npos)
      << r_le_ds;
  const std::string mm = check_error(with_line(21, "  radius: 20"));
  EXPECT_NE(mm.find("test.yaml:21:11: env_spheres.radius: 20 m is implausible"), std::string::npos)
      << mm;
  EXPECT_NE(mm.find("did you mean 0.020 m"), std::string::npos) << mm;
  EXPECT_NE(check_error(with_line(22, "  robot_radius: 44")).find("did you mean 0.044 m"),
            std::string::npos);
  EXPECT_NE(
      check_error(with_line(23, "  safety_distance: 1.5")).find("env_spheres.safety_distance"),
      std::string::npos);
  // The override, and its negative control: exactly 1 m passes without it.
  EXPECT_EQ(check_error(with_line(21, "  radius: 20\n  unit_check: false")), "");
  EXPECT_EQ(check_error(with_line(21, "  radius: 1.0")), "");
  expect_error(with_line(21, "  radius: 0.02\n  unit_check: maybe"), 22, "unit_check",
               "true or false");
}

TEST(SceneFile, TaskTargetsInlineOrAsAFile) {
  const std::string head =
      "structure:\n  boxes:\n    - name: b\n      center: [0.6, 0, 0.9]\n"
      "      half_extents: [0.3, 0.3, 0.01]\ntask:\n";
  const std::string two =
      "  targets:\n    - {position: [0.4, 0, 0.89], normal: [0, 0, -2], segment: under}\n"
      "    - {position: [0.8, 0, 0.89], normal: [0, 0, -1], name: end}\n";
  const Scene scene = parse_scene(head + two + "  standoff: 0.12\n", "test.yaml");
  ASSERT_EQ(scene.task.path.targets.size(), 2u);
  EXPECT_EQ(scene.task.path.targets[0].normal, Vec3(0, 0, -1));  // normalised
  EXPECT_EQ(scene.task.path.targets[0].segment, "under");
  EXPECT_EQ(scene.task.path.targets[1].name, "end");
  EXPECT_DOUBLE_EQ(scene.task.options.standoff, 0.12);
  expect_error(head +
                   "  targets:\n    - {position: [0.4, 0, 0.89], normal: [0, 0, 0]}\n"
                   "    - {position: [0.8, 0, 0.89], normal: [0, 0, -1]}\n",
               8, "task.targets[0]", "normal (nx, ny, nz) is zero");
  expect_error(head + "  targets:\n    - {position: [0.4, 0, 0.89], normal: [0, 0, -1]}\n", 8,
               "task.targets", "at least 2 targets");
  expect_error(head + "  targets:\n    - {position: [0.4, 0], normal: [0, 0, -1]}\n", 8,
               "task.targets[0].position");
  expect_error(head + two + "  waypoints: 10\n", 10, "task.waypoints",
               "not used with task.targets");
  expect_error(head + two +
                   "  path:\n    corners: [[0.4, 0, 0.89], [0.8, 0, 0.89]]\n"
                   "    normals: [[0, 0, -1]]\n",
               8, "task.targets", "not both");
  expect_error(head + "  standoff: 0.1\n", 7, "task", "'path' (a corner polyline) or 'targets'");
  // A file, relative to the scene's folder; its errors name the file and its line.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("sphereguard_targets_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "t.csv") << "x,y,z,nx,ny,nz,segment\n0.4,0,0.89,0,0,-1,a\n"
                                  "0.6,0,0.89,0,0,-1,a\n0.8,0,0.89,0,0,-1,b\n";
  std::ofstream(dir / "bad.csv") << "x,y,z,nx,ny,nz\n0.4,0,0.89,0,0,-1\n0.8,0,oops,0,0,-1\n";
  std::ofstream(dir / "s.yaml") << head + "  targets: t.csv\n";
  std::ofstream(dir / "b.yaml") << head + "  targets: bad.csv\n";
  const Scene from_file = load_scene_file(dir / "s.yaml");
  ASSERT_EQ(from_file.task.path.targets.size(), 3u);
  EXPECT_EQ(from_file.task.path.targets[2].segment, "b");
  try {
    load_scene_file(dir / "b.yaml");
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("task.targets"), std::string::npos) << message;
    EXPECT_NE(message.find((dir / "bad.csv").string() + ":3: column z"), std::string::npos)
        << message;
  }
  std::filesystem::remove_all(dir);
}

TEST(SceneFile, LoadFromFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("sphereguard_scene_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path good = dir / "good.yaml", bad = dir / "bad.yaml";
  std::ofstream(good) << kValidScene;
  std::ofstream(bad) << with_line(11, "      thickness: thick");
  const Scene scene = load_scene_file(good);
  EXPECT_EQ(scene.source, good.string());
  EXPECT_EQ(scene.structure.boxes.size(), 5u);
  try {
    load_scene_file(bad);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string() + ":11:"), std::string::npos) << e.what();
  }
  try {
    load_scene_file(dir / "missing.yaml");
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.yaml"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// A DH table row as YAML, from the Denso's.
std::string dh_yaml(const std::vector<DhJoint>& rows) {
  std::string out = "  dh:\n";
  char line[400];
  for (const DhJoint& j : rows) {
    std::snprintf(line, sizeof line,
                  "    - {a: %.17g, alpha_deg: %.17g, d: %.17g, offset_deg: %.17g, min_deg: %.17g, "
                  "max_deg: %.17g}\n",
                  j.a, j.alpha * 180 / M_PI, j.d, j.offset * 180 / M_PI, j.min * 180 / M_PI,
                  j.max * 180 / M_PI);
    out += line;
  }
  return out;
}

// The Denso's spheres sit on the Denso's frames: a 'dh' table that is the Denso's may use them
// (other limits allowed), another arm's is refused naming robot.spheres, with or without the key.
TEST(SceneFile, DensoSpheresNeedTheDensoDhTable) {
  const std::string head =
      "structure:\n  boxes:\n    - name: b\n      center: [1, 0, 0]\n"
      "      half_extents: [0.1, 0.1, 0.1]\nrobot:\n  model: dh\n";
  std::vector<DhJoint> rows = denso_vm6083_dh();
  rows[5].min = -2 * M_PI;
  rows[5].max = 2 * M_PI;
  for (const SphereModel kind : {SphereModel::kPaper, SphereModel::kCovering}) {
    const Scene scene =
        parse_scene(head + dh_yaml(rows) + "  spheres: " + to_string(kind) + "\n", "t.yaml");
    EXPECT_EQ(scene.robot.sphere_model, kind);
  }
  std::vector<DhJoint> other = rows;
  other[1].a = 0.5;
  for (const std::string spheres : {"  spheres: paper\n", "  spheres: covering\n", ""}) {
    const std::string message = error_of(head + dh_yaml(other) + spheres);
    EXPECT_NE(message.find("test.yaml:"), std::string::npos) << message;
    EXPECT_NE(message.find("robot.spheres"), std::string::npos) << message;
    EXPECT_NE(message.find("joint 2 'j2' differs from the Denso's DH row"), std::string::npos)
        << message;
  }
  // The arm's own spheres are fine.
  const Scene own = parse_scene(head + dh_yaml(other) +
                                    "  spheres: {list: [{name: s, link: 3, center: [0, 0, 0], "
                                    "radius: 0.05}]}\n",
                                "t.yaml");
  EXPECT_EQ(own.robot.sphere_model, SphereModel::kList);
}

// An unknown robot model or sphere model is refused at its line, naming the key and the accepted
// names; a map-only model (list, curobo) given as a name says how to give it.
TEST(SceneFile, UnknownRobotModelAndSphereModelAreRefused) {
  const std::string head =
      "structure:\n  boxes:\n    - name: b\n      center: [1, 0, 0]\n"
      "      half_extents: [0.1, 0.1, 0.1]\nrobot:\n";
  expect_error(head + "  model: scara\n", 7, "robot.model: expected 'denso_vm6083', 'dh' or 'urdf'",
               "got 'scara'");
  expect_error(head + "  model: Denso_VM6083\n", 7, "robot.model", "got 'Denso_VM6083'");
  expect_error(head + "  spheres: cubes\n", 7,
               "robot.spheres: expected 'paper', 'covering', 'urdf', 'generate', 'list' or "
               "'curobo'",
               "got 'cubes'");
  expect_error(head + "  spheres: list\n", 7, "robot.spheres", "{list: [...]}");
  // The names themselves are accepted (the controls of the refusals above).
  const Scene dh = parse_scene(
      head + "  model: dh\n" + dh_yaml(denso_vm6083_dh()) + "  spheres: covering\n", "test.yaml");
  EXPECT_EQ(dh.robot.model_kind, RobotModelKind::kDh);
  EXPECT_EQ(dh.robot.sphere_model, SphereModel::kCovering);
}

TEST(SceneFile, TaskBoundsNormalsAndStandOff) {
  const std::string head =
      "structure:\n  boxes:\n    - name: b\n      center: [0.6, 0, 0.9]\n"
      "      half_extents: [0.3, 0.3, 0.01]\ntask:\n  path:\n"
      "    corners: [[0.4, 0, 0.89], [0.8, 0, 0.89]]\n";
  Scene scene = parse_scene(head + "    normals: [[0, 0, -1]]\n", "t.yaml");
  EXPECT_NEAR(scene.task.max_joint_step, M_PI / 2, 1e-15);
  EXPECT_DOUBLE_EQ(scene.task.max_path_offset, 0.05);
  scene = parse_scene(head +
                          "    normals: [[0, 0.0005, -1]]\n  max_joint_step_deg: 45\n"
                          "  max_path_offset: 0.02\n",
                      "t.yaml");
  EXPECT_NEAR(scene.task.path.segment_normals[0].norm(), 1.0, 1e-15);  // rounding: normalised
  EXPECT_NEAR(scene.task.max_joint_step, M_PI / 4, 1e-15);
  EXPECT_DOUBLE_EQ(scene.task.max_path_offset, 0.02);
  expect_error(head + "    normals: [[0, 1, 1]]\n", 9, "task.path.normals[0]",
               "expected a unit normal (length 1), got length 1.414");
  expect_error(head + "    normals: [[0, 0, -1]]\n  standoff: 100\n", 10, "task.standoff",
               "did you mean 0.100 m?");
  expect_error(head + "    normals: [[0, 0, -1]]\n  max_joint_step_deg: -5\n", 10,
               "max_joint_step_deg");
}

}  // namespace
}  // namespace sphereguard

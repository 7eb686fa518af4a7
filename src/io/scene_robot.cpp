#include "io/scene_robot.hpp"

#include <cmath>
#include <cstdio>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/robot_sources.hpp"
#include "sphereguard/io/targets_file.hpp"
#include "sphereguard/io/urdf_robot.hpp"
#include "sphereguard/plan/time_parameterization.hpp"
#include "sphereguard/robot/geometry_spheres.hpp"
#include "sphereguard/robot/sphere_models.hpp"

namespace sphereguard {

namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<Joint> read_dh(const YamlReader& in, const YAML::Node& node, const std::string& path) {
  std::vector<Joint> joints;
  in.for_each_item(node, "dh", path, [&](const YAML::Node& item, const std::string& where) {
    in.check_keys(item, where, {"a", "alpha_deg", "d", "offset_deg", "min_deg", "max_deg"});
    DhJoint joint;
    joint.a = in.length(item, "a", where);
    joint.alpha = in.number(item, "alpha_deg", where) * kDeg;
    joint.d = in.length(item, "d", where);
    joint.offset = in.number_or(item, "offset_deg", where, 0.0) * kDeg;
    joint.min = in.number(item, "min_deg", where) * kDeg;
    joint.max = in.number(item, "max_deg", where) * kDeg;
    if (joint.min > joint.max) in.fail(item, where, "expected min_deg <= max_deg");
    joints.push_back(dh_joint(joint, "j" + std::to_string(joints.size() + 1)));
  });
  return joints;
}

// spheres: NAME | {list: [...]} | {curobo: FILE} | {generate: {margin: M}} (docs/formats.md).
void read_spheres(const YamlReader& in, const YAML::Node& node, RobotConfig& robot,
                  const std::filesystem::path& base_dir) {
  const std::string path = "robot.spheres";
  const YAML::Node spheres = node["spheres"];
  if (!spheres) {
    in.wrap(node, path + " (default paper)",
            [&] { set_robot_spheres(robot, SphereModel::kPaper); });
    return;
  }
  if (spheres.IsScalar()) {
    in.wrap(spheres, path,
            [&] { load_robot_spheres(robot, parse_sphere_model(spheres.Scalar(), "")); });
    return;
  }
  in.check_keys(spheres, path, {"list", "curobo", "generate"});
  if (spheres.size() != 1)
    in.fail(spheres, path, "expected exactly one of: list, curobo, generate");
  if (spheres["generate"]) {
    const YAML::Node g = spheres["generate"];
    const std::string where = path + ".generate";
    in.check_keys(g, where, {"margin"});
    GenerateOptions options;
    if (g["margin"]) options.margin = in.positive(g, "margin", where);
    in.wrap(g, where, [&] { load_robot_spheres(robot, SphereModel::kGenerate, options); });
  } else if (spheres["curobo"]) {
    const std::filesystem::path file = base_dir / in.string(spheres, "curobo", path);
    in.wrap(spheres["curobo"], path + ".curobo",
            [&] { robot.spheres = load_curobo_spheres(file, robot.frames); });
    robot.sphere_model = SphereModel::kCurobo;
  } else {
    RobotSpheres list;
    in.for_each_item(spheres, "list", path, [&](const YAML::Node& item, const std::string& where) {
      in.check_keys(item, where, {"name", "link", "center", "radius"});
      const std::string name = in.string(item, "name", where);
      const std::string link = in.string(item, "link", where);
      const Vec3 center = in.vec3(item, "center", where);
      const double radius = in.positive(item, "radius", where);
      const bool index = !link.empty() && link.find_first_not_of("0123456789") == std::string::npos;
      if (index) {
        const int k = link.size() > 6 ? -1 : std::stoi(link);
        if (k < 0 || k > robot.model.num_joints()) {
          in.fail(item["link"], where + ".link",
                  "expected a link index 0.." + std::to_string(robot.model.num_joints()) +
                      " or a link name, got " + link);
        }
        list.spheres.push_back({name, k, center, radius});
      } else {
        in.wrap(item["link"], where + ".link", [&] {
          list.spheres.push_back(sphere_on_named_link(robot.frames, name, link, center, radius,
                                                      "sphere '" + name + "'"));
        });
      }
    });
    if (list.spheres.empty()) in.fail(spheres, path + ".list", "expected at least one sphere");
    robot.spheres = std::move(list);
    robot.sphere_model = SphereModel::kList;
  }
}

}  // namespace

void read_robot(const YamlReader& in, const YAML::Node& node, RobotConfig& robot,
                const std::filesystem::path& base_dir) {
  const std::string path = "robot";
  in.check_keys(node, path,
                {"model", "base_position", "base_rotation_rpy_deg", "dh", "urdf", "base_link",
                 "tip_link", "tool", "spheres", "start_deg", "home_deg", "velocity_limits_deg_s",
                 "acceleration_limits_deg_s2"});
  RobotModelKind model = RobotModelKind::kDensoVm6083;
  if (node["model"]) {
    const std::string text = in.string(node, "model", path);
    in.wrap(node["model"], path + ".model", [&] { model = parse_robot_model_kind(text, ""); });
  }
  for (const char* key : {"urdf", "base_link", "tip_link"}) {
    if (model != RobotModelKind::kUrdf && node[key]) {
      in.fail(node[key], path + "." + key, std::string("'") + key + "' needs model: urdf");
    }
  }
  robot.model = denso_vm6083();
  robot.model_kind = model;
  if (model == RobotModelKind::kDh) {
    if (!node["dh"]) in.fail(node, path, "model 'dh' needs a 'dh' list of joints");
    robot.model.name = "dh";
    robot.model.joints = read_dh(in, node, path);
  } else if (node["dh"]) {
    in.fail(node["dh"], path + ".dh", "a 'dh' list needs model: dh");
  }
  if (node["base_position"])
    robot.model.X_WB.translation() = in.world_point(node, "base_position", path);
  robot.model.X_WB.linear() = in.rotation_rpy_deg(node, "base_rotation_rpy_deg", path);
  if (model == RobotModelKind::kUrdf) robot.model.tool = Tool{};
  if (node["tool"]) {
    const YAML::Node tool = node["tool"];
    const std::string where = path + ".tool";
    in.check_keys(tool, where, {"position", "axis"});
    robot.model.tool.position_F = in.vec3(tool, "position", where);
    const Vec3 axis = in.vec3(tool, "axis", where);
    if (axis.stableNorm() < 1e-9)
      in.fail(tool["axis"], where + ".axis", "expected a non-zero direction");
    robot.model.tool.axis_F = axis.stableNormalized();
  }
  if (model == RobotModelKind::kUrdf) {
    if (!node["urdf"]) in.fail(node, path, "model 'urdf' needs 'urdf: FILE'");
    const std::filesystem::path file = base_dir / in.string(node, "urdf", path);
    const std::string base = node["base_link"] ? in.string(node, "base_link", path) : "base_link";
    if (!node["tip_link"]) in.fail(node, path, "model 'urdf' needs 'tip_link'");
    const std::string tip = in.string(node, "tip_link", path);
    in.wrap(node["urdf"], path + ".urdf",
            [&] { use_urdf_robot(robot, load_urdf_robot(file, base, tip)); });
  } else {
    robot.frames = numbered_link_frames(robot.model.num_joints());
  }
  in.wrap(node, path, [&] { validate_robot_model(robot.model); });
  read_spheres(in, node, robot, base_dir);
  const int n = robot.model.num_joints();
  if (node["start_deg"]) {
    robot.start = in.vector_node(node["start_deg"], path + ".start_deg", n) * kDeg;
  } else {
    robot.start = Eigen::VectorXd::Zero(n);
  }
  robot.home.resize(0);
  if (node["home_deg"]) {
    const std::string where = path + ".home_deg";
    robot.home = in.vector_node(node["home_deg"], where, n) * kDeg;
    const int j = first_joint_outside_limits(robot.model, robot.home);
    if (j >= 0) {
      in.fail(node["home_deg"][j], where + "[" + std::to_string(j) + "]",
              joint_limits_message(robot.model, robot.home, j));
    }
  }
  // Per-joint limits in deg/s and deg/s^2, each at least 0.01 (time_parameterization.hpp).
  auto limits = [&](const char* key, Eigen::VectorXd& out, double floor) {
    out.resize(0);
    if (!node[key]) return;
    const std::string where = path + "." + key;
    out = in.vector_node(node[key], where, n) * kDeg;
    for (int j = 0; j < n; ++j) {
      if (!(out[j] >= floor * (1.0 - 1e-9)))
        in.fail(node[key][j], where + "[" + std::to_string(j) + "]", "expected a number >= 0.01");
    }
  };
  limits("velocity_limits_deg_s", robot.velocity_limits, kMinJointVelocityLimit);
  limits("acceleration_limits_deg_s2", robot.acceleration_limits, kMinJointAccelerationLimit);
}

namespace {

// task.path: the corner polyline, its segment normals (unit, rounded input normalised) and labels.
void read_corner_path(const YamlReader& in, const YAML::Node& corners_node, SurfacePathSpec& spec) {
  const std::string where = "task.path";
  in.check_keys(corners_node, where, {"corners", "normals", "corner_labels"});
  spec.corners = in.vec3_list(corners_node, "corners", where);
  spec.segment_normals = in.vec3_list(corners_node, "normals", where);
  in.for_each_item(corners_node, "corner_labels", where,
                   [&](const YAML::Node& item, const std::string& field) {
                     if (!item.IsScalar()) in.fail(item, field, "expected a label (text)");
                     spec.corner_labels.push_back(item.as<std::string>());
                   });
  if (corners_node["corner_labels"] && spec.corner_labels.size() != spec.corners.size()) {
    in.fail(corners_node["corner_labels"], where + ".corner_labels",
            "expected one label per corner (" + std::to_string(spec.corners.size()) + "), got " +
                std::to_string(spec.corner_labels.size()));
  }
  // Normals are unit vectors: within 1e-3 of length 1 they are normalised (rounded input such as
  // [0.7071, 0, 0.7071]); anything else is refused rather than silently rescaled.
  for (std::size_t k = 0; k < spec.segment_normals.size(); ++k) {
    Vec3& n = spec.segment_normals[k];
    const std::string field = where + ".normals[" + std::to_string(k) + "]";
    if (std::abs(n.norm() - 1.0) > 1e-3) {
      char got[120];
      std::snprintf(got, sizeof got, "expected a unit normal (length 1), got length %.4g",
                    n.norm());
      in.fail(corners_node["normals"][k], field, got);
    }
    n.normalize();
  }
}

// An optional text field of a target ("" when absent).
std::string optional_text(const YamlReader& in, const YAML::Node& item, const char* key,
                          const std::string& where) {
  return item[key] ? in.string(item, key, where) : std::string();
}

// task.targets: a targets CSV file (relative to base_dir) or a list of {position, normal, name,
// segment} (m, W; each normal normalised, a zero one refused).
void read_targets(const YamlReader& in, const YAML::Node& node,
                  const std::filesystem::path& base_dir, SurfacePathSpec& spec) {
  const std::string where = "task.targets";
  if (node.IsScalar()) {
    const std::filesystem::path file = base_dir / node.as<std::string>();
    in.wrap(node, where, [&] { spec.targets = load_targets_csv(file); });
    return;
  }
  if (!node.IsSequence()) {
    in.fail(node, where,
            "expected a targets CSV file or a list of {position: [x, y, z], normal: [nx, ny, nz], "
            "name, segment}");
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node item = node[i];
    const std::string at = where + "[" + std::to_string(i) + "]";
    in.check_keys(item, at, {"position", "normal", "name", "segment"});
    const Vec3 p = in.vec3(item, "position", at), n = in.vec3(item, "normal", at);
    PathTarget target;
    in.wrap(item, at, [&] { target = make_path_target(p, n, "target " + std::to_string(i)); });
    target.name = optional_text(in, item, "name", at);
    target.segment = optional_text(in, item, "segment", at);
    spec.targets.push_back(std::move(target));
  }
}

}  // namespace

void read_task(const YamlReader& in, const YAML::Node& node, TaskConfig& task,
               const std::filesystem::path& base_dir) {
  const std::string path = "task";
  in.check_keys(node, path,
                {"path", "targets", "waypoints", "blend_length", "standoff", "cone_deg", "weights",
                 "tolerances", "max_joint_step_deg", "max_path_offset"});
  if (node["path"] && node["targets"]) {
    in.fail(node["targets"], path + ".targets",
            "give either task.path (a corner polyline) or task.targets (your own targets), not "
            "both");
  }
  if (!node["path"] && !node["targets"]) {
    in.fail(node, path,
            "missing required key 'path' (a corner polyline) or 'targets' (your own targets)");
  }
  for (const char* key : {"waypoints", "blend_length"}) {
    if (node["targets"] && node[key]) {
      in.fail(node[key], path + "." + key,
              "not used with task.targets (the targets are the waypoints): remove it");
    }
  }
  const bool corners = static_cast<bool>(node["path"]);
  const YAML::Node path_node = corners ? node["path"] : node["targets"];
  if (corners) {
    read_corner_path(in, path_node, task.path);
  } else {
    read_targets(in, path_node, base_dir, task.path);
  }
  if (node["waypoints"]) {
    const double waypoints = in.number(node, "waypoints", path);
    if (waypoints < 2 || waypoints != std::floor(waypoints) || waypoints > 1e6) {
      in.fail(node["waypoints"], path + ".waypoints", "expected a whole number from 2 to 1000000");
    }
    task.path.waypoints = static_cast<int>(waypoints);
  }
  task.path.blend_length = in.number_or(node, "blend_length", path, task.path.blend_length);
  if (task.path.blend_length < 0)
    in.fail(node["blend_length"], path + ".blend_length", "expected >= 0");
  if (node["standoff"]) {
    double& standoff = task.options.standoff;
    standoff = in.positive(node, "standoff", path);
    if (standoff > 2.0) {  // metres; a stand-off in mm is the usual cause
      char hint[160];
      std::snprintf(hint, sizeof hint,
                    "a stand-off of %g m is implausible (more than 2 m): did you mean %.3f m?",
                    standoff, standoff / 1000.0);
      in.fail(node["standoff"], path + ".standoff", hint);
    }
  }
  if (node["max_joint_step_deg"]) {
    task.max_joint_step = in.positive(node, "max_joint_step_deg", path) * kDeg;
  }
  if (node["max_path_offset"]) task.max_path_offset = in.positive(node, "max_path_offset", path);
  if (node["cone_deg"]) {
    task.options.cone = in.positive(node, "cone_deg", path) * kDeg;
    if (task.options.cone >= M_PI / 2)
      in.fail(node["cone_deg"], path + ".cone_deg", "expected < 90");
  }
  in.wrap(path_node, corners ? "task.path" : "task.targets", [&] { make_surface_path(task.path); });
  if (node["weights"]) {
    const YAML::Node w = node["weights"];
    const std::string wp = path + ".weights";
    in.check_keys(w, wp,
                  {"aim", "cone", "standoff", "limits", "obstacle", "continuity",
                   "cone_slope_per_rad", "limit_slope_per_rad", "obstacle_slope_per_m"});
    PoseWeights& pw = task.weights;
    auto non_negative = [&](const char* key, double& value) {
      value = in.number_or(w, key, wp, value);
      if (value < 0) in.fail(w[key], wp + "." + key, "expected a number >= 0");
    };
    non_negative("aim", pw.aim);
    non_negative("cone", pw.cone);
    non_negative("standoff", pw.standoff);
    non_negative("limits", pw.limits);
    non_negative("obstacle", pw.obstacle);
    non_negative("continuity", pw.continuity);
    non_negative("cone_slope_per_rad", pw.cone_slope);
    non_negative("limit_slope_per_rad", pw.limit_slope);
    non_negative("obstacle_slope_per_m", pw.obstacle_slope);
  }
  if (node["tolerances"]) {
    const YAML::Node t = node["tolerances"];
    const std::string tp = path + ".tolerances";
    in.check_keys(t, tp, {"aim", "standoff"});
    if (t["aim"]) task.tolerances.aim = in.positive(t, "aim", tp);
    if (t["standoff"]) task.tolerances.standoff = in.positive(t, "standoff", tp);
  }
}

}  // namespace sphereguard

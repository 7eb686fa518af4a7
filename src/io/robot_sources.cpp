// A scene robot's URDF model and sphere sources (docs/formats.md, robot section).
#include "sphereguard/io/robot_sources.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/yaml_reader.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/io/file_bytes.hpp"
#include "sphereguard/io/link_meshes.hpp"

namespace sphereguard {

void use_urdf_robot(RobotConfig& robot, const UrdfRobot& urdf) {
  const Eigen::Isometry3d X_WB = robot.model.X_WB;
  const Tool tool = robot.model.tool;
  robot.model = urdf.model;
  robot.model.X_WB = X_WB;
  robot.model.tool = tool;
  robot.model_kind = "urdf";
  robot.frames = urdf.frames;
  robot.geometry = urdf.collisions;
  robot.urdf_file = urdf.source;
  for (const std::string& w : urdf.warnings) robot.notes.push_back(urdf.source + ": " + w);
}

namespace {

// "" when the chain has the Denso VM-6083's DH frames (a, alpha, d and offset of every joint;
// limits may differ), else the first difference, for messages.
std::string denso_frames_mismatch(const RobotModel& model) {
  const RobotModel denso = denso_vm6083();
  if (model.num_joints() != denso.num_joints()) {
    return "the chain has " + std::to_string(model.num_joints()) + " joints, the Denso 6";
  }
  for (std::size_t j = 0; j < denso.joints.size(); ++j) {
    const Joint &a = model.joints[j], &b = denso.joints[j];
    if (!a.X_PJ.matrix().isApprox(b.X_PJ.matrix(), 1e-9) ||
        !a.X_JL.matrix().isApprox(b.X_JL.matrix(), 1e-9) || std::abs(a.offset - b.offset) > 1e-9) {
      return joint_label(model, j) + " differs from the Denso's DH row";
    }
  }
  return "";
}

// The paper and covering spheres are placed on the Denso's own link frames: refuse them for a
// URDF chain or a DH table that is not the Denso's.
void require_denso_frames(const RobotConfig& robot, const std::string& kind) {
  if (robot.model_kind == "urdf") {
    throw InputError("spheres '" + kind +
                     "' sit on the built-in Denso DH frames; a URDF robot needs spheres urdf, "
                     "generate, list or curobo");
  }
  if (robot.model_kind != "dh") return;
  const std::string mismatch = denso_frames_mismatch(robot.model);
  if (!mismatch.empty()) {
    throw InputError("spheres '" + kind +
                     "' sit on the built-in Denso VM-6083's DH frames, but this 'dh' table is "
                     "another arm's (" +
                     mismatch + "); give the arm's own spheres: list or curobo");
  }
}

}  // namespace

void set_robot_spheres(RobotConfig& robot, const std::string& kind,
                       const GenerateOptions& options) {
  const bool urdf = robot.model_kind == "urdf";
  if (kind == "paper" || kind == "covering") {
    require_denso_frames(robot, kind);
    robot.sphere_model = kind;
    robot.spheres = {};
    return;
  }
  if (kind != "urdf" && kind != "generate") {
    throw InputError("spheres: expected paper, covering, urdf or generate, got '" + kind + "'");
  }
  if (!urdf) throw InputError("spheres '" + kind + "' need model: urdf");
  RobotSpheres spheres;
  if (kind == "urdf") {
    spheres = collision_sphere_elements(robot.geometry, robot.notes);
    if (spheres.spheres.empty()) {
      throw InputError(
          "spheres 'urdf': the URDF has no <sphere> collision elements on the "
          "base..tip chain");
    }
  } else {
    load_link_meshes(robot.geometry, robot.urdf_file);
    spheres = generate_geometry_spheres(robot.geometry, options, robot.notes);
    if (spheres.spheres.empty()) {
      throw InputError("spheres 'generate': the URDF has no collision geometry on the chain");
    }
    const CoverageReport coverage = check_geometry_coverage(spheres, robot.geometry);
    char line[200];
    std::snprintf(line, sizeof line,
                  "generated %zu spheres (margin %.3f m): %.2f %% of %d sampled points of the "
                  "collision geometry covered, worst gap %.4f m, spheres reach %.4f m beyond it",
                  spheres.spheres.size(), options.margin, 100.0 * coverage.fraction,
                  coverage.samples, coverage.worst_uncovered, coverage.max_reach);
    robot.notes.push_back(line);
  }
  validate_robot_spheres(spheres, robot.model);
  robot.sphere_model = kind;
  robot.spheres = std::move(spheres);
}

RobotSpheres robot_spheres_for(const RobotConfig& robot, const std::string& requested) {
  const std::string& kind = requested.empty() ? robot.sphere_model : requested;
  RobotSpheres spheres;
  if (kind == "paper" || kind == "covering") {
    if (robot.model_kind == "urdf") {
      throw InputError("robot spheres '" + kind +
                       "' sit on the built-in Denso DH frames, not on the URDF robot '" +
                       robot.model.name + "'; use the scene's spheres (" + robot.sphere_model +
                       ")");
    }
    require_denso_frames(robot, kind);
    spheres = kind == "paper" ? paper_spheres(robot.model)
                              : covering_spheres(robot.model, denso_link_capsules());
  } else if (kind == robot.sphere_model && !robot.spheres.spheres.empty()) {
    spheres = robot.spheres;
  } else {
    throw InputError("robot spheres: expected paper, covering or the scene's own (" +
                     robot.sphere_model + "), got '" + kind + "'");
  }
  validate_robot_spheres(spheres, robot.model);
  return spheres;
}

SpacingRadius spacing_robot_radius(const EnvSpheresConfig& env, const RobotSpheres& spheres) {
  SpacingRadius out;
  const double robot = spheres.min_radius();
  out.radius = std::min(env.robot_radius, robot);
  if (robot == env.robot_radius || !std::isfinite(robot)) return out;
  std::string smallest;
  for (const RobotSphere& s : spheres.spheres) {
    if (s.radius == robot) {
      smallest = s.name;
      break;
    }
  }
  char text[240];
  if (robot < env.robot_radius) {
    std::snprintf(text, sizeof text,
                  "the robot's smallest sphere '%s' has radius %.4g m, below env_spheres."
                  "robot_radius %.4g m: the environment is spaced for r = %.4g m",
                  smallest.c_str(), robot, env.robot_radius, out.radius);
  } else {
    std::snprintf(
        text, sizeof text,
        "env_spheres.robot_radius %.4g m is below the robot's smallest sphere '%s' "
        "(%.4g m): the environment is spaced for r = %.4g m (denser than the robot needs)",
        env.robot_radius, smallest.c_str(), robot, out.radius);
  }
  out.note = text;
  return out;
}

RobotSpheres parse_curobo_spheres(const std::string& text, const std::string& source,
                                  const LinkFrames& frames) {
  const YamlReader in(source);
  const YAML::Node root = in.parse(text);
  in.check_keys(root, "the file", {"collision_spheres"});
  const YAML::Node map = root["collision_spheres"];
  if (!map) in.fail(root, "the file", "missing required key 'collision_spheres'");
  in.expect_map(map, "collision_spheres");
  RobotSpheres out;
  for (const auto& entry : map) {
    const std::string link = entry.first.Scalar();
    const std::string path = "collision_spheres." + link;
    if (!frames.find(link)) {
      in.fail(entry.first, path,
              "link '" + link +
                  "' is not fixed to the robot's chain; expected one of: " + frames.list());
    }
    if (!entry.second.IsSequence()) in.fail(entry.second, path, "expected a list of spheres");
    for (std::size_t i = 0; i < entry.second.size(); ++i) {
      const YAML::Node item = entry.second[i];
      const std::string where = path + "[" + std::to_string(i) + "]";
      in.check_keys(item, where, {"center", "radius"});
      const Vec3 center = in.vec3(item, "center", where);
      const double radius = in.positive(item, "radius", where);
      in.wrap(item, where, [&] {
        out.spheres.push_back(sphere_on_named_link(frames, link + "_" + std::to_string(i), link,
                                                   center, radius, where));
      });
    }
  }
  if (out.spheres.empty()) in.fail(map, "collision_spheres", "expected at least one sphere");
  return out;
}

RobotSpheres load_curobo_spheres(const std::filesystem::path& path, const LinkFrames& frames) {
  return parse_curobo_spheres(read_text_file(path, "cuRobo sphere file"), path.string(), frames);
}

}  // namespace sphereguard

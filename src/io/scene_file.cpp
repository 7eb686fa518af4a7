#include "sphereguard/io/scene_file.hpp"

#include <cmath>
#include <initializer_list>
#include <iterator>

#include <yaml-cpp/yaml.h>
#include <Eigen/Geometry>

#include "io/scene_robot.hpp"
#include "io/yaml_reader.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/file_bytes.hpp"
#include "sphereguard/core/world_range.hpp"
#include "sphereguard/io/mesh_file.hpp"
#include "sphereguard/io/moveit_scene.hpp"
#include "sphereguard/io/point_cloud_file.hpp"

namespace sphereguard {

namespace {

void read_structure(const YamlReader& in, const YAML::Node& node,
                    const std::filesystem::path& folder, Structure& structure) {
  in.expect_map(node, "structure");
  in.check_keys(node, "structure",
                {"boxes", "plates", "ibeams", "meshes", "moveit_scenes", "clouds"});
  // MoveIt .scene files, relative to the scene file's folder, placed by a pose (the file's frame
  // in W).
  in.for_each_item(
      node, "moveit_scenes", "structure", [&](const YAML::Node& item, const std::string& path) {
        in.check_keys(item, path, {"file", "position", "rotation_rpy_deg"});
        const std::filesystem::path file = folder / in.string(item, "file", path);
        Pose3 X_WS = Pose3::Identity();
        if (item["position"]) X_WS.translation() = in.world_point(item, "position", path);
        X_WS.linear() = in.rotation_rpy_deg(item, "rotation_rpy_deg", path);
        in.wrap(item, path, [&] {
          Structure parts = read_moveit_scene(file, X_WS);
          for (MeshSolid& m : parts.meshes) m.source = file.string();
          structure.boxes.insert(structure.boxes.end(), parts.boxes.begin(), parts.boxes.end());
          std::move(parts.meshes.begin(), parts.meshes.end(), std::back_inserter(structure.meshes));
        });
      });
  // Mesh files (STL, OBJ, PLY), relative to the scene file's folder, placed by a pose and scale.
  in.for_each_item(
      node, "meshes", "structure", [&](const YAML::Node& item, const std::string& path) {
        in.check_keys(item, path, {"name", "file", "position", "rotation_rpy_deg", "scale"});
        MeshSolid solid;
        solid.name = in.string(item, "name", path);
        const std::filesystem::path file = folder / in.string(item, "file", path);
        solid.source = file.string();
        const Vec3 position =
            item["position"] ? in.world_point(item, "position", path) : Vec3::Zero();
        const Mat3 rotation = in.rotation_rpy_deg(item, "rotation_rpy_deg", path);
        const double scale = item["scale"] ? in.positive(item, "scale", path) : 1.0;
        in.wrap(item, path, [&] {
          solid.mesh = read_mesh_file(file);
          transform_mesh(solid.mesh, rotation, position, scale);
          require_world_mesh(solid.mesh, file.string() + " (placed by position, rotation, scale)");
        });
        structure.meshes.push_back(std::move(solid));
      });
  in.for_each_item(
      node, "boxes", "structure", [&](const YAML::Node& item, const std::string& path) {
        in.check_keys(item, path, {"name", "center", "half_extents", "rotation_rpy_deg"});
        Box box;
        box.name = in.string(item, "name", path);
        box.center = in.world_point(item, "center", path);
        box.half_extents = in.vec3(item, "half_extents", path);
        box.rotation = in.rotation_rpy_deg(item, "rotation_rpy_deg", path);
        in.wrap(item, path, [&] { validate_box(box); });
        structure.boxes.push_back(box);
      });
  in.for_each_item(
      node, "plates", "structure", [&](const YAML::Node& item, const std::string& path) {
        in.check_keys(item, path, {"name", "center", "size", "thickness", "rotation_rpy_deg"});
        PlateSpec plate;
        plate.name = in.string(item, "name", path);
        plate.center = in.world_point(item, "center", path);
        const Eigen::Vector2d size = in.vec2(item, "size", path);
        plate.size_x = size.x();
        plate.size_y = size.y();
        plate.thickness = in.number(item, "thickness", path);
        if (!(size.x() > 0.0 && size.y() > 0.0))
          in.fail(item["size"], path + ".size", "expected two sizes > 0 (m)");
        if (!(plate.thickness > 0.0))
          in.fail(item["thickness"], path + ".thickness", "expected a number > 0 (m)");
        plate.rotation = in.rotation_rpy_deg(item, "rotation_rpy_deg", path);
        in.wrap(item, path, [&] { add_plate(structure, plate); });
      });
  in.for_each_item(node, "ibeams", "structure",
                   [&](const YAML::Node& item, const std::string& path) {
                     in.check_keys(item, path,
                                   {"name", "bottom_center", "rotation_rpy_deg", "length", "depth",
                                    "flange_width", "flange_thickness", "web_thickness"});
                     IBeamSpec beam;
                     beam.name = in.string(item, "name", path);
                     beam.bottom_center = in.world_point(item, "bottom_center", path);
                     beam.rotation = in.rotation_rpy_deg(item, "rotation_rpy_deg", path);
                     beam.length = in.number(item, "length", path);
                     beam.depth = in.number(item, "depth", path);
                     beam.flange_width = in.number(item, "flange_width", path);
                     beam.flange_thickness = in.number(item, "flange_thickness", path);
                     beam.web_thickness = in.number(item, "web_thickness", path);
                     in.wrap(item, path, [&] { add_ibeam(structure, beam); });
                   });
}

// structure.clouds[]: scanned point clouds; `file` is relative to the scene file's folder.
void read_clouds(const YamlReader& in, const YAML::Node& node, const std::filesystem::path& folder,
                 Structure& structure) {
  in.for_each_item(
      node, "clouds", "structure", [&](const YAML::Node& item, const std::string& path) {
        in.check_keys(item, path,
                      {"name", "file", "position", "rotation_rpy_deg", "noise", "sampling_gap",
                       "cad_tolerance", "viewpoint"});
        CloudPlacement placement;
        placement.name = in.string(item, "name", path);
        placement.file = folder / in.string(item, "file", path);
        placement.X_WC.linear() = in.rotation_rpy_deg(item, "rotation_rpy_deg", path);
        placement.X_WC.translation() =
            item["position"] ? in.world_point(item, "position", path) : Vec3::Zero();
        auto non_negative = [&](const char* key) {
          const double value = in.number_or(item, key, path, 0.0);
          if (!(value >= 0.0 && value <= kMaxExtent))
            in.fail(item[key], path + "." + key, "expected a value >= 0 and <= 1e4 (m)");
          return value;
        };
        placement.noise = non_negative("noise");
        placement.sampling_gap = non_negative("sampling_gap");
        placement.cad_tolerance = non_negative("cad_tolerance");
        if (item["viewpoint"]) placement.viewpoint_C = in.world_point(item, "viewpoint", path);
        in.wrap(item, path, [&] { structure.clouds.push_back(load_cloud_solid(placement)); });
      });
}

void read_env_spheres(const YamlReader& in, const YAML::Node& node, EnvSpheresConfig& env) {
  const std::string path = "env_spheres";
  in.expect_map(node, path);
  in.check_keys(
      node, path,
      {"radius", "robot_radius", "safety_distance", "layout", "unit_check", "max_spheres"});
  // "FILE:LINE:COL: env_spheres.KEY" of a value, for check_env_spheres' messages.
  auto where = [&](const char* key) {
    const YAML::Mark mark = node[key].Mark();
    return in.source() + ":" + std::to_string(mark.line + 1) + ":" +
           std::to_string(mark.column + 1) + ": " + path + "." + key;
  };
  if (node["radius"]) {
    env.radius = in.positive(node, "radius", path);
    env.sources.radius = where("radius");
  }
  if (node["robot_radius"]) {
    env.robot_radius = in.positive(node, "robot_radius", path);
    env.sources.robot_radius = where("robot_radius");
  }
  if (node["safety_distance"]) {
    env.safety = in.positive(node, "safety_distance", path);
    env.sources.safety = where("safety_distance");
  }
  if (node["layout"]) {
    const std::string layout = in.string(node, "layout", path);
    in.wrap(node["layout"], path + ".layout", [&] { env.layout = parse_layout(layout.c_str()); });
  }
  if (node["unit_check"]) {
    bool value = true;
    if (!node["unit_check"].IsScalar() || !YAML::convert<bool>::decode(node["unit_check"], value))
      in.fail(node["unit_check"], path + ".unit_check", "expected true or false");
    env.unit_check = value;
  }
  if (node["max_spheres"]) env.max_spheres = in.positive(node, "max_spheres", path);
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& source) {
  const YamlReader in(source);
  const YAML::Node root = in.parse(text);
  in.expect_map(root, "the scene");
  in.check_keys(root, "the scene", {"structure", "env_spheres", "robot", "task"});
  Scene scene;
  scene.source = source;
  if (!root["structure"]) in.fail(root, "the scene", "missing required key 'structure'");
  read_structure(in, root["structure"], std::filesystem::path(source).parent_path(),
                 scene.structure);
  read_clouds(in, root["structure"], std::filesystem::path(source).parent_path(), scene.structure);
  const Structure& structure = scene.structure;
  if (structure.boxes.empty() && structure.meshes.empty() && structure.clouds.empty()) {
    in.fail(root["structure"], "structure",
            "no boxes, plates, ibeams, meshes, moveit_scenes or clouds: nothing to protect (an "
            "empty structure is "
            "never certified safe)");
  }
  if (root["env_spheres"]) read_env_spheres(in, root["env_spheres"], scene.env);
  if (root["robot"]) {
    read_robot(in, root["robot"], scene.robot, std::filesystem::path(source).parent_path());
  }
  if (root["task"]) {
    read_task(in, root["task"], scene.task, std::filesystem::path(source).parent_path());
    scene.has_task = true;
  }
  return scene;
}

JointDynamicsLimits robot_dynamics_limits(const RobotConfig& robot) {
  const int n = robot.model.num_joints();
  JointDynamicsLimits limits = robot.model_kind == RobotModelKind::kDensoVm6083 && n == 6
                                   ? denso_vm6083_dynamics_limits()
                                   : conservative_dynamics_limits(n);
  if (robot.velocity_limits.size() == n) limits.velocity = robot.velocity_limits;
  if (robot.acceleration_limits.size() == n) limits.acceleration = robot.acceleration_limits;
  return limits;
}

Scene load_scene_file(const std::filesystem::path& path) {
  return parse_scene(read_text_file(path, "scene file"), path.string());
}

}  // namespace sphereguard

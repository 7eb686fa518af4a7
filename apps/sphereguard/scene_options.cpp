#include "scene_options.hpp"

#include "sphereguard/core/error.hpp"

namespace sphereguard::cli {

void SceneOptions::add_to(CLI::App& app) {
  app.add_option("--scene", scene_file, "scene YAML file (default: the built-in bridge scene)")
      ->check(CLI::ExistingFile);
  app.add_option("--env-radius", env_radius, "environment sphere radius R (m; scene default 0.02)");
  app.add_option("--robot-radius", robot_radius,
                 "smallest robot sphere radius r (m; scene default 0.044)");
  app.add_option("--safety", safety, "safety distance Ds to guarantee (m; scene default 0.006)");
  app.add_option("--layout", layout, "face layout: hex (default) or square")
      ->check(CLI::IsMember({"hex", "square"}));
  app.add_flag("--no-unit-check", no_unit_check,
               "accept R, r or Ds above 1 m (refused by default as a likely unit mistake)");
  app.add_option("--max-spheres", max_spheres,
                 "refuse a structure whose estimated sphere count exceeds this (default 5e7)");
}

Scene SceneOptions::resolve() const {
  Scene scene = scene_file.empty() ? default_scene() : load_scene_file(scene_file);
  EnvSpheresConfig& env = scene.env;
  if (env_radius) {
    env.radius = *env_radius;
    env.sources.radius = "--env-radius";
  }
  if (robot_radius) {
    env.robot_radius = *robot_radius;
    env.sources.robot_radius = "--robot-radius";
  }
  if (safety) {
    env.safety = *safety;
    env.sources.safety = "--safety";
  }
  if (layout) env.layout = parse_layout(layout->c_str());
  if (no_unit_check) env.unit_check = false;
  if (max_spheres) {
    require_positive(*max_spheres, "--max-spheres");
    env.max_spheres = *max_spheres;
  }
  check_env_spheres(env);
  try {
    check_structure_size(scene.structure, spherize_options(env));
  } catch (const InputError& e) {
    throw InputError(scene.source + ": " + e.what());
  }
  return scene;
}

void RobotSpheresOption::add_to(CLI::App& app) {
  app.add_option("--robot-spheres", name,
                 "robot sphere model: paper, covering or the scene's own (urdf, generate, list, "
                 "curobo); default: the scene's");
}

std::optional<SphereModel> RobotSpheresOption::resolve() const {
  if (!name) return std::nullopt;
  return parse_sphere_model(*name, "--robot-spheres");
}

}  // namespace sphereguard::cli

#include "scene_options.hpp"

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
}

Scene SceneOptions::resolve() const {
  Scene scene = scene_file.empty() ? default_scene() : load_scene_file(scene_file);
  if (env_radius) scene.env.radius = *env_radius;
  if (robot_radius) scene.env.robot_radius = *robot_radius;
  if (safety) scene.env.safety = *safety;
  if (layout) scene.env.layout = parse_layout(layout->c_str());
  return scene;
}

}  // namespace sphereguard::cli

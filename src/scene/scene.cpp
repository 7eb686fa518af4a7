#include "sphereguard/scene/scene.hpp"

#include "sphereguard/core/error.hpp"
#include "sphereguard/core/world_range.hpp"

namespace sphereguard {

void check_env_spheres(const EnvSpheresConfig& env) {
  require_sphere_size(env.radius, env.sources.radius);
  require_sphere_size(env.robot_radius, env.sources.robot_radius);
  require_sphere_size(env.safety, env.sources.safety);
  if (!(env.radius > env.safety)) {
    throw InputError(
        env.sources.radius + ": R = " + std::to_string(env.radius) +
        " m must be larger than the safety distance Ds = " + std::to_string(env.safety) + " m (" +
        env.sources.safety + "): no spacing can guarantee the clearance otherwise");
  }
  if (!env.unit_check) return;
  const std::string allow =
      "To use it as given, set env_spheres.unit_check: false in the scene or pass --no-unit-check.";
  require_plausible_radius(env.radius, env.sources.radius, allow);
  require_plausible_radius(env.robot_radius, env.sources.robot_radius, allow);
  require_plausible_radius(env.safety, env.sources.safety, allow);
}

void set_task_targets(Scene& scene, std::vector<PathTarget> targets) {
  SurfacePathSpec path;
  path.targets = std::move(targets);
  make_surface_path(path);  // refuses bad targets before the scene changes
  scene.task.path = std::move(path);
  scene.has_task = true;
}

}  // namespace sphereguard

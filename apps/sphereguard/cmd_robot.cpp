// sphereguard robot: loads a robot (a scene's robot section, or a URDF chain), makes its spheres
// and reports the chain, the spheres and how well they cover the URDF's collision geometry.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "out_path.hpp"
#include "sphereguard/core/atomic_file.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/io/robot_sources.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/io/urdf_robot.hpp"
#include "sphereguard/robot/geometry_spheres.hpp"
#include "sphereguard/robot/sphere_models.hpp"

namespace sphereguard::cli {

namespace {

struct RobotArgs {
  std::string scene, urdf, base_link = "base_link", tip_link, spheres, curobo, out;
  double margin = GenerateOptions{}.margin;
};

// The robot_spheres.csv text: one sphere a row, centre in its chain link's frame (m).
std::string spheres_csv(const RobotConfig& robot, const RobotSpheres& spheres) {
  std::string out = "name,link,link_name,x,y,z,r\n";
  char row[256];
  for (const RobotSphere& s : spheres.spheres) {
    const std::string link_name =
        s.link < static_cast<int>(robot.frames.chain.size()) ? robot.frames.chain[s.link] : "";
    std::snprintf(row, sizeof row, ",%d,%s,%.9g,%.9g,%.9g,%.9g\n", s.link, link_name.c_str(),
                  s.center_L.x(), s.center_L.y(), s.center_L.z(), s.radius);
    out += s.name + row;
  }
  return out;
}

int run_robot(const RobotArgs& args) {
  check_out_dir(args.out);
  RobotConfig robot;
  std::optional<SphereModel> make;  // the sphere model to make, if the robot's is not kept
  if (!args.spheres.empty()) {
    make = parse_sphere_model(args.spheres, "--spheres");
    if (*make == SphereModel::kList || *make == SphereModel::kCurobo) {
      throw InputError("--spheres " + args.spheres + ": expected paper, covering, urdf or " +
                       "generate here; give a list in the scene's robot.spheres ({list: [...]}) " +
                       "and cuRobo spheres with --curobo FILE");
    }
  }
  if (!args.urdf.empty()) {
    if (args.tip_link.empty()) throw InputError("--urdf needs --tip-link");
    robot.model.X_WB = Eigen::Isometry3d::Identity();
    robot.model.tool = Tool{};
    use_urdf_robot(robot, load_urdf_robot(args.urdf, args.base_link, args.tip_link));
    if (!make) make = SphereModel::kUrdf;  // a bare URDF's own spheres
  } else if (!args.scene.empty()) {
    robot = load_scene_file(args.scene).robot;
  } else {
    robot.frames = numbered_link_frames(robot.model.num_joints());
  }
  if (!args.curobo.empty()) {
    robot.spheres = load_curobo_spheres(args.curobo, robot.frames);
    robot.sphere_model = SphereModel::kCurobo;
  } else if (make) {
    GenerateOptions options;
    options.margin = args.margin;
    load_robot_spheres(robot, *make, options);
  }
  const RobotSpheres spheres = robot_spheres_for(robot);
  for (const std::string& note : robot.notes) std::fprintf(stderr, "note: %s\n", note.c_str());
  std::printf("robot '%s' (%s): %d joints\n", robot.model.name.c_str(), to_string(robot.model_kind),
              robot.model.num_joints());
  for (std::size_t k = 0; k < robot.frames.chain.size(); ++k) {
    const std::string joint = k == 0 ? "" : "  after " + joint_label(robot.model, k - 1);
    std::printf("  link %zu: %s%s\n", k, robot.frames.chain[k].c_str(), joint.c_str());
  }
  std::printf("spheres (%s): %zu, smallest r = %.4f m\n", to_string(robot.sphere_model),
              spheres.spheres.size(), spheres.min_radius());
  if (!robot.geometry.empty()) {
    const CoverageReport coverage = check_geometry_coverage(spheres, robot.geometry);
    std::printf(
        "coverage of the URDF collision geometry: %.2f %% of %d samples, worst gap %.4f m, "
        "reach %.4f m\n",
        100.0 * coverage.fraction, coverage.samples, coverage.worst_uncovered, coverage.max_reach);
    for (const std::string& line : coverage.lines) std::printf("  %s\n", line.c_str());
  }
  if (!args.out.empty()) {
    write_file_atomic(std::filesystem::path(args.out) / "robot_spheres.csv",
                      spheres_csv(robot, spheres));
    std::printf("outputs in %s/: robot_spheres.csv\n", args.out.c_str());
  }
  return 0;
}

}  // namespace

Command add_robot_command(CLI::App& parent) {
  auto args = std::make_shared<RobotArgs>();
  CLI::App* app = parent.add_subcommand(
      "robot", "Load a robot (scene robot section or URDF chain), make its spheres, report them.");
  CLI::Option* scene =
      app->add_option("--scene", args->scene, "scene YAML file (default: the built-in Denso)");
  app->add_option("--urdf", args->urdf, "URDF file (instead of a scene)")->excludes(scene);
  app->add_option("--base-link", args->base_link, "URDF base link")->capture_default_str();
  app->add_option("--tip-link", args->tip_link, "URDF tip link (the flange)");
  app->add_option("--spheres", args->spheres, "paper, covering, urdf or generate");
  app->add_option("--margin", args->margin, "generate: how far spheres may reach past a box (m)")
      ->capture_default_str();
  app->add_option("--curobo", args->curobo, "cuRobo-style collision_spheres YAML file");
  app->add_option("--out", args->out, "output directory for robot_spheres.csv");
  return {app, [args] { return run_robot(*args); }};
}

}  // namespace sphereguard::cli

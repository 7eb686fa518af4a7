// `sphereguard spherize`: environment spheres with a measured safety certificate.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "scene_options.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/io/atomic_file.hpp"
#include "sphereguard/io/mesh_file.hpp"
#include "sphereguard/io/scene_json.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard::cli {

namespace {

struct SpherizeArgs {
  SceneOptions scene;
  std::vector<std::string> meshes;
  double mesh_scale = 1.0;
  double spacing = 0.0;
  bool allow_unsafe = false;
  std::string out;
};

int run_spherize(const SpherizeArgs& args) {
  Scene scene = args.scene.resolve();
  if (!args.meshes.empty()) {
    // Without --scene the meshes replace the built-in structure; with it they join the scene's.
    if (args.scene.scene_file.empty()) scene.structure = Structure{};
    for (const std::string& file : args.meshes) {
      MeshSolid solid{std::filesystem::path(file).stem().string(), read_mesh_file(file)};
      transform_mesh(solid.mesh, Mat3::Identity(), Vec3::Zero(), args.mesh_scale);
      scene.structure.meshes.push_back(std::move(solid));
    }
  }
  SpherizeOptions options = spherize_options(scene.env);
  options.spacing = args.spacing;
  const SpherizeResult result = spherize(scene.structure, options);
  const SafetyCertificate& cert = result.certificate;
  std::cout << "scene: " << scene.source << " (" << scene.structure.boxes.size() << " boxes, "
            << scene.structure.meshes.size() << " meshes)\n"
            << certificate_summary(cert);
  if (!cert.safe && !args.allow_unsafe) {
    throw InputError(
        "refusing to write an unsafe sphere set: guaranteed clearance " +
        std::to_string(cert.guaranteed_clearance) + " m < Ds " + std::to_string(cert.safety) +
        " m (use a smaller --spacing or pass --allow-unsafe to write it marked unsafe)");
  }
  const std::filesystem::path dir = args.out;
  write_file_atomic(dir / "env_spheres.csv", spheres_to_csv(result.spheres));
  write_file_atomic(dir / "certificate.json", certificate_to_json(cert).dump(2) + "\n");
  write_file_atomic(dir / "scene.json",
                    scene_to_json(scene.structure, result.spheres, cert).dump(2) + "\n");
  if (!cert.safe) std::cout << "WARNING: the set is UNSAFE and marked so in certificate.json\n";
  std::cout << "wrote " << (dir / "env_spheres.csv").string() << ", certificate.json, scene.json\n";
  return cert.safe ? 0 : 1;  // an unsafe set written on request is still an unsafe result
}

}  // namespace

Command add_spherize_command(CLI::App& parent) {
  auto args = std::make_shared<SpherizeArgs>();
  CLI::App* app = parent.add_subcommand(
      "spherize",
      "Cover the structure's exposed surface with environment spheres and certify the clearance.");
  args->scene.add_to(*app);
  app->add_option("--mesh", args->meshes,
                  "structure mesh file (.stl binary/ASCII, .obj, .ply; metres; repeatable): "
                  "replaces the built-in structure, or joins --scene's");
  app->add_option("--mesh-scale", args->mesh_scale,
                  "scale applied to every --mesh file (e.g. 0.001 for millimetres; default 1)");
  app->add_option("--spacing", args->spacing,
                  "face in-row spacing (m); default: the layout's largest safe spacing less 0.1 %");
  app->add_flag(
      "--allow-unsafe", args->allow_unsafe,
      "write the set even when its guaranteed clearance is below Ds (marked unsafe; exit 1)");
  app->add_option("--out", args->out, "output directory")->required();
  return {app, [args] { return run_spherize(*args); }};
}

}  // namespace sphereguard::cli

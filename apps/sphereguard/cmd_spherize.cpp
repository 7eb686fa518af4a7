// `sphereguard spherize`: environment spheres with a measured safety certificate.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "out_path.hpp"
#include "progress_lines.hpp"
#include "scene_options.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/output_set.hpp"
#include "sphereguard/core/world_range.hpp"
#include "sphereguard/io/mesh_file.hpp"
#include "sphereguard/io/point_cloud_file.hpp"
#include "sphereguard/io/robot_sources.hpp"
#include "sphereguard/io/scene_json.hpp"
#include "sphereguard/io/sphere_set_file.hpp"
#include "sphereguard/robot/sphere_models.hpp"
#include "sphereguard/spherize/cloud_normals.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard::cli {

namespace {

struct SpherizeArgs {
  SceneOptions scene;
  std::vector<std::string> meshes;
  double mesh_scale = 1.0;
  double spacing = 0.0;
  bool allow_unsafe = false;
  bool quiet = false;
  std::string out;
  std::string cloud;  // --cloud FILE: alone, or merged with --scene's boxes
  double noise = 0.0, cad_tolerance = 0.0, scan_gap = 0.0;
};

// Adds --cloud to the scene: without --scene the cloud alone is the structure.
void add_cloud(const SpherizeArgs& args, Scene& scene) {
  if (args.cloud.empty()) return;
  for (const auto& [name, value] : {std::pair{"--noise", args.noise},
                                    {"--cad-tolerance", args.cad_tolerance},
                                    {"--scan-gap", args.scan_gap}}) {
    require_finite(value, name);
    if (value < 0.0 || value > kMaxExtent) {  // the scene's cloud keys take the same range
      throw InputError(std::string(name) + ": expected a value >= 0 and <= 1e4 (m), got " +
                       std::to_string(value));
    }
  }
  CloudPlacement placement;
  placement.file = args.cloud;
  placement.name = placement.file.stem().string();
  placement.noise = args.noise;
  placement.cad_tolerance = args.cad_tolerance;
  placement.sampling_gap = args.scan_gap;
  scene.structure.clouds.push_back(load_cloud_solid(placement));
}

// cloud_normals.csv: the estimated normal at each cloud sphere's centre (the clouds' spheres come
// last in the set, cloud by cloud).
std::string cloud_normals_csv(const Structure& structure, const SpherizeResult& result) {
  std::string out = "cloud,x,y,z,nx,ny,nz,flatness\n";
  std::size_t at = result.spheres.size();
  for (const CloudCoverage& c : result.certificate.clouds) at -= c.centres;
  char line[200];
  for (std::size_t k = 0; k < structure.clouds.size(); ++k) {
    const PointCloudSolid& cloud = structure.clouds[k];
    std::vector<Vec3> centres;
    for (std::size_t i = 0; i < result.certificate.clouds[k].centres; ++i) {
      centres.push_back(result.spheres.center(at++));
    }
    const std::vector<NormalEstimate> normals = estimate_normals(cloud, centres);
    for (std::size_t i = 0; i < centres.size(); ++i) {
      const Vec3& p = centres[i];
      const Eigen::Vector3f& n = normals[i].normal;
      std::snprintf(line, sizeof line, ",%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f\n", p.x(), p.y(), p.z(),
                    n.x(), n.y(), n.z(), normals[i].flatness);
      out += cloud.name;
      out += line;
    }
  }
  return out;
}

int run_spherize(const SpherizeArgs& args) {
  check_out_dir(args.out);
  Scene scene = args.scene.resolve();
  // Without --scene, --mesh and --cloud replace the built-in structure; with it they join it.
  if ((!args.meshes.empty() || !args.cloud.empty()) && args.scene.scene_file.empty())
    scene.structure = Structure{};
  for (const std::string& file : args.meshes) {
    MeshSolid solid{std::filesystem::path(file).stem().string(), read_mesh_file(file), file};
    transform_mesh(solid.mesh, Mat3::Identity(), Vec3::Zero(), args.mesh_scale);
    require_world_mesh(solid.mesh, file + " (after --mesh-scale)");
    scene.structure.meshes.push_back(std::move(solid));
  }
  add_cloud(args, scene);
  // Spaced for the scene robot's smallest sphere when it is below env_spheres.robot_radius.
  const SpacingRadius r = spacing_robot_radius(scene.env, robot_spheres_for(scene.robot));
  SpherizeOptions options = spherize_options(scene.env);
  options.robot_radius = r.radius;
  options.spacing = args.spacing;
  if (!args.quiet) options.progress = delayed_progress();
  const SpherizeResult result = spherize(scene.structure, options);
  const SafetyCertificate& cert = result.certificate;
  std::size_t points = 0;
  for (const PointCloudSolid& cloud : scene.structure.clouds) points += cloud.points.size();
  const bool replaced =
      (!args.cloud.empty() || !args.meshes.empty()) && args.scene.scene_file.empty();
  std::cout << "scene: "
            << (replaced ? std::string("the --mesh/--cloud files alone (no CAD)") : scene.source)
            << " (" << scene.structure.boxes.size() << " boxes, " << scene.structure.meshes.size()
            << " meshes";
  if (!scene.structure.clouds.empty()) {
    std::cout << ", " << scene.structure.clouds.size() << " clouds with " << points << " points";
  }
  std::cout << ")\n";
  if (!r.note.empty()) std::cout << "note: " << r.note << "\n";
  std::cout << certificate_summary(cert) << scan_additions_summary(result.scan_additions);
  if (!cert.safe && !args.allow_unsafe) {
    throw InputError("refusing to write an unsafe sphere set: " + unsafe_reason(cert) +
                     (unsafe_by_file_rounding(cert) ? " (--allow-unsafe writes it marked unsafe)"
                                                    : " (use a smaller --spacing or pass "
                                                      "--allow-unsafe to write it marked unsafe)"));
  }
  const std::filesystem::path dir = args.out;
  OutputSet set(dir);  // one set: a reader never sees files of two runs (docs/formats.md)
  add_sphere_set(set, result.spheres, cert);
  set.add("scene.json", scene_to_json(scene.structure, result.spheres, cert).dump(2) + "\n");
  std::string extra;
  if (!scene.structure.clouds.empty()) {
    set.add("cloud_normals.csv", cloud_normals_csv(scene.structure, result));
    extra += ", cloud_normals.csv";
  }
  if (!result.scan_additions.empty()) {
    set.add("scan_additions.csv", scan_additions_csv(result.scan_additions));
    extra += ", scan_additions.csv";
  }
  set.commit();
  if (!cert.safe) std::cout << "WARNING: the set is UNSAFE and marked so in certificate.json\n";
  std::cout << "wrote " << (dir / "env_spheres.csv").string() << ", certificate.json, scene.json"
            << extra << "\n";
  return cert.safe ? 0 : 1;  // an unsafe set written on request is still an unsafe result
}

}  // namespace

Command add_spherize_command(CLI::App& parent) {
  auto args = std::make_shared<SpherizeArgs>();
  CLI::App* app = parent.add_subcommand(
      "spherize",
      "Cover the structure's exposed surface with environment spheres and certify the clearance.");
  app->footer(
      "Scanned clouds (--cloud, or structure.clouds in the scene) add spheres of radius R + 3 "
      "sigma; with a CAD model (boxes, meshes) their points off the CAD are listed in "
      "scan_additions.csv, and "
      "cloud_normals.csv holds the estimated normal at each cloud sphere. The certificate's "
      "assumptions are in certificate.json (docs/safety.md section 8).");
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
  app->add_option("--cloud", args->cloud,
                  "scanned point cloud (.ply, .pcd, .xyz) in world coordinates (m): alone, or "
                  "merged with the CAD (boxes, meshes) of --scene and --mesh");
  app->add_option("--noise", args->noise,
                  "the cloud's sensor noise sigma (m); spheres grow by 3 sigma (default 0)");
  app->add_option("--cad-tolerance", args->cad_tolerance,
                  "cloud points within this of the CAD (boxes, meshes) are the CAD's (m; default "
                  "3 sigma + "
                  "1 mm)");
  app->add_option("--scan-gap", args->scan_gap,
                  "the cloud's sampling gap assumed (m; default: estimated from the points)");
  app->add_flag("--quiet", args->quiet,
                "no progress lines (otherwise a run over a second reports each stage of the mesh "
                "certificate on stderr)");
  app->add_option("--out", args->out, "output directory")->required();
  return {app, [args] { return run_spherize(*args); }};
}

}  // namespace sphereguard::cli

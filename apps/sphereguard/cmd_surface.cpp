// `sphereguard surface`: the virtual surface (boundary of the union of environment spheres) as a
// triangle mesh file.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "out_path.hpp"
#include "scene_options.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/spherize/spherize.hpp"
#include "sphereguard/surface/mesh_io.hpp"
#include "sphereguard/surface/virtual_surface.hpp"

namespace sphereguard::cli {

namespace {

// Grids at least this large print a progress line.
constexpr std::uint64_t kProgressSamples = 20'000'000;

struct SurfaceArgs {
  SceneOptions scene;
  double resolution = VirtualSurfaceOptions{}.resolution;
  std::string out;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int run_surface(const SurfaceArgs& args) {
  check_out_file(args.out, "--out");
  const auto start = std::chrono::steady_clock::now();
  require_positive(args.resolution, "--resolution (m)");
  const std::filesystem::path out = args.out;
  mesh_format_for(out);  // reject a bad extension before the work

  const Scene scene = args.scene.resolve();
  const SpherizeResult spherized = spherize(scene.structure, spherize_options(scene.env));
  std::printf("scene: %s (%zu boxes)\n", scene.source.c_str(), scene.structure.boxes.size());
  std::printf("environment spheres: %zu (R = %.4f m, certificate %s)\n", spherized.spheres.size(),
              spherized.spheres.radius(), spherized.certificate.safe ? "SAFE" : "UNSAFE");

  VirtualSurfaceOptions options;
  options.resolution = args.resolution;
  const VirtualSurfaceGrid grid = virtual_surface_grid(spherized.spheres, options);
  std::printf("grid: %lld x %lld x %lld = %.1f M samples at %.4f m\n",
              static_cast<long long>(grid.samples[0]), static_cast<long long>(grid.samples[1]),
              static_cast<long long>(grid.samples[2]), grid.sample_count() / 1e6, grid.resolution);
  std::fflush(stdout);
  const bool show_progress = grid.sample_count() >= kProgressSamples;
  if (show_progress) {
    std::printf("progress:");
    std::fflush(stdout);
    options.progress = [next = 10](std::size_t done, std::size_t total) mutable {
      while (next <= 100 && done * 100 >= static_cast<std::size_t>(next) * total) {
        std::printf(" %d%%", next);
        std::fflush(stdout);
        next += 10;
      }
    };
  }
  const auto mesh_start = std::chrono::steady_clock::now();
  const TriangleMesh mesh = virtual_surface_mesh(spherized.spheres, options);
  if (show_progress) std::printf("\n");
  const double mesh_seconds = seconds_since(mesh_start);
  std::printf("surface: %zu vertices, %zu triangles, area %.4f m^2, enclosed volume %.6f m^3\n",
              mesh.vertices.size(), mesh.triangles.size(), mesh_area(mesh), mesh_volume(mesh));

  if (mesh.empty() && !spherized.spheres.empty()) {
    std::printf("WARNING: no grid sample fell inside a sphere; use a --resolution below R\n");
  }
  const auto write_start = std::chrono::steady_clock::now();
  write_mesh(out, mesh);
  const double write_seconds = seconds_since(write_start);
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(out, ec);
  std::printf("wrote %s (%.1f MB) in %.2f s (mesh %.2f s, write %.2f s)\n", out.string().c_str(),
              ec ? 0.0 : bytes / 1e6, seconds_since(start), mesh_seconds, write_seconds);
  return 0;
}

}  // namespace

Command add_surface_command(CLI::App& parent) {
  auto args = std::make_shared<SurfaceArgs>();
  CLI::App* app = parent.add_subcommand(
      "surface",
      "Export the virtual surface (the boundary of the union of the environment spheres) as a "
      "triangle mesh.");
  app->footer(
      "The environment spheres come from spherizing the scene with its R, r, Ds and layout (as "
      "`spherize` does). The surface is the zero level set of f(x) = min_j |x - e_j| - R, sampled "
      "on a grid of spacing --resolution and extracted with marching tetrahedra: an indexed, "
      "closed mesh, triangles counter-clockwise seen from outside, metres, world frame. At the "
      "default 0.01 m the default bridge gives about 1.9 M triangles; 0.005 m gives four times "
      "that (a 150 MB PLY).");
  args->scene.add_to(*app);
  app->add_option("--resolution", args->resolution,
                  "grid spacing h (m, > 0; default 0.01); finer grows the mesh as 1/h^2 and the "
                  "grid as 1/h^3 (at most 200 M samples)");
  app->add_option("--out", args->out, "output mesh: FILE.ply (binary) or FILE.obj (ASCII)")
      ->required();
  return {app, [args] { return run_surface(*args); }};
}

}  // namespace sphereguard::cli

// Spherizing a one-million-triangle curved mesh (issue 6 target: <= 5 s), and the I-beam mesh.
#include <cstring>
#include <filesystem>
#include <fstream>

#include <benchmark/benchmark.h>

#include "sphereguard/io/mesh_file.hpp"
#include "sphereguard/spherize/spherize.hpp"
#include "spherize/mesh_test_shapes.hpp"

namespace sphereguard {
namespace {

// A UV sphere of radius 0.5 m with 500 rings: 998 000 triangles about 3 mm across.
void BM_SpherizeMillionTriangleSphere(benchmark::State& state) {
  Structure structure;
  structure.meshes.push_back({"sphere", testing::uv_sphere(Vec3(0, 0, 1), 0.5, 500)});
  std::size_t spheres = 0;
  double clearance = 0.0;
  for (auto _ : state) {
    const SpherizeResult result = spherize(structure, SpherizeOptions{});
    spheres = result.spheres.size();
    clearance = result.certificate.guaranteed_clearance;
    benchmark::DoNotOptimize(spheres);
  }
  state.counters["triangles"] = static_cast<double>(structure.meshes[0].mesh.triangles.size());
  state.counters["spheres"] = static_cast<double>(spheres);
  state.counters["clearance_mm"] = 1e3 * clearance;
}
BENCHMARK(BM_SpherizeMillionTriangleSphere)->Unit(benchmark::kMillisecond)->Iterations(1);

// The binary STL of `mesh` (little-endian floats, zero normals) at `path`.
void write_binary_stl(const TriangleMesh& mesh, const std::filesystem::path& path) {
  std::string bytes(84 + 50 * mesh.triangles.size(), '\0');
  const auto count = static_cast<std::uint32_t>(mesh.triangles.size());
  std::memcpy(bytes.data() + 80, &count, 4);
  char* out = bytes.data() + 84;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const float xyz[3] = {static_cast<float>(mesh.vertices[t[k]].x()),
                            static_cast<float>(mesh.vertices[t[k]].y()),
                            static_cast<float>(mesh.vertices[t[k]].z())};
      std::memcpy(out + 12 + 12 * k, xyz, 12);
    }
    out += 50;
  }
  std::ofstream(path, std::ios::binary) << bytes;
}

// The same sphere as a binary STL file (50 MB): read (assimp, welding, checks) and spherize, as
// `sphereguard spherize --mesh` does.
void BM_LoadSpherizeMillionTriangleStl(benchmark::State& state) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "sphereguard_bench_1M.stl";
  write_binary_stl(testing::uv_sphere(Vec3(0, 0, 1), 0.5, 500), path);
  std::size_t spheres = 0, triangles = 0;
  for (auto _ : state) {
    Structure structure;
    structure.meshes.push_back({"sphere", read_mesh_file(path)});
    triangles = structure.meshes[0].mesh.triangles.size();
    spheres = spherize(structure, SpherizeOptions{}).spheres.size();
    benchmark::DoNotOptimize(spheres);
  }
  std::filesystem::remove(path);
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["spheres"] = static_cast<double>(spheres);
}
BENCHMARK(BM_LoadSpherizeMillionTriangleStl)->Unit(benchmark::kMillisecond)->Iterations(1);

// The default bridge with both beams as meshes (scripts/make_example_mesh.py) and the deck a box.
void BM_SpherizeBridgeWithMeshBeams(benchmark::State& state) {
  const Structure structure = testing::bridge_with_mesh_beams(true);
  for (auto _ : state) benchmark::DoNotOptimize(spherize(structure, SpherizeOptions{}));
}
BENCHMARK(BM_SpherizeBridgeWithMeshBeams)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sphereguard

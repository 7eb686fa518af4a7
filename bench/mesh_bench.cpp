// Spherizing a one-million-triangle curved mesh (issue 6 target: <= 5 s), and the I-beam mesh.
#include <benchmark/benchmark.h>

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

// The default bridge with both beams as meshes (scripts/make_example_mesh.py) and the deck a box.
void BM_SpherizeBridgeWithMeshBeams(benchmark::State& state) {
  const Structure structure = testing::bridge_with_mesh_beams(true);
  for (auto _ : state) benchmark::DoNotOptimize(spherize(structure, SpherizeOptions{}));
}
BENCHMARK(BM_SpherizeBridgeWithMeshBeams)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sphereguard

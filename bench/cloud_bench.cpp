// Point-cloud benchmarks (issue 6: a 10-million-point cloud becomes spheres in <= 5 s): a synthetic
// scan of the whole default bridge, 10M points on its exposed faces in scanner (raster) order with
// 0.3 mm noise. Cases: spherize from memory (raster and shuffled order), binary PLY load +
// spherize, and the merge with the bridge's CAD boxes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/io/point_cloud_file.hpp"
#include "sphereguard/spherize/exposed_faces.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sg = sphereguard;

namespace {

constexpr std::size_t kPoints = 10'000'000;
constexpr double kSigma = 0.0003;  // m

// About kPoints on the bridge's exposed rectangles, row by row, with noise clipped at 3 sigma.
const std::vector<Eigen::Vector3f>& bridge_scan() {
  static const std::vector<Eigen::Vector3f> points = [] {
    const sg::Structure bridge = sg::default_bridge_structure();
    const std::vector<sg::ExposedRect> rects = sg::exposed_rectangles(bridge);
    double area = 0.0;
    for (const sg::ExposedRect& r : rects) area += r.length_u * r.length_v;
    const double h = std::sqrt(area / kPoints);
    std::mt19937_64 rng(42);
    std::normal_distribution<double> g(0.0, kSigma);
    std::vector<Eigen::Vector3f> out;
    out.reserve(kPoints + kPoints / 10);
    for (const sg::ExposedRect& r : rects) {
      const int nu = std::max(1, static_cast<int>(std::round(r.length_u / h)));
      const int nv = std::max(1, static_cast<int>(std::round(r.length_v / h)));
      for (int j = 0; j <= nv; ++j) {
        for (int i = 0; i <= nu; ++i) {
          const double noise = std::clamp(g(rng), -3 * kSigma, 3 * kSigma);
          const sg::Vec3 p = r.origin + (r.length_u * i / nu) * r.u + (r.length_v * j / nv) * r.v +
                             noise * r.normal;
          out.push_back(p.cast<float>());
        }
      }
    }
    return out;
  }();
  return points;
}

sg::Structure cloud_structure(std::vector<Eigen::Vector3f> points, bool with_cad) {
  sg::Structure s = with_cad ? sg::default_bridge_structure() : sg::Structure{};
  sg::PointCloudSolid cloud;
  cloud.name = "bridge_scan";
  cloud.points = std::move(points);
  cloud.noise = kSigma;
  s.clouds.push_back(std::move(cloud));
  return s;
}

void report(benchmark::State& state, const sg::SpherizeResult& r, std::size_t points) {
  state.counters["points"] = static_cast<double>(points);
  state.counters["spheres"] = static_cast<double>(r.spheres.size());
  state.counters["guaranteed_mm"] = 1e3 * r.certificate.guaranteed_clearance;
  state.counters["safe"] = r.certificate.safe ? 1.0 : 0.0;
  state.counters["gap_mm"] = 1e3 * r.certificate.clouds.at(0).sampling_gap;
}

// The cloud alone (no CAD): gap estimate, de-duplication, certificate.
void BM_CloudSpherize10M(benchmark::State& state) {
  const bool shuffled = state.range(0) != 0;
  std::vector<Eigen::Vector3f> points = bridge_scan();
  if (shuffled) std::shuffle(points.begin(), points.end(), std::mt19937_64(7));
  const sg::Structure s = cloud_structure(std::move(points), false);
  sg::SpherizeResult r;
  for (auto _ : state) {
    r = sg::spherize(s, {});
    benchmark::DoNotOptimize(r.spheres.size());
  }
  report(state, r, s.clouds[0].points.size());
  state.SetLabel(shuffled ? "shuffled order" : "scan (raster) order");
}
BENCHMARK(BM_CloudSpherize10M)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(2);

// From a binary little-endian PLY file on disk: read, parse, place in W, spherize.
void BM_CloudLoadPlySpherize10M(benchmark::State& state) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "sphereguard_bench_10M.ply";
  {
    sg::PointCloud cloud;
    cloud.points = bridge_scan();
    std::ofstream(path, std::ios::binary)
        << sg::write_ply(cloud, sg::PlyEncoding::kBinaryLittleEndian);
  }
  sg::SpherizeResult r;
  std::size_t points = 0;
  for (auto _ : state) {
    sg::CloudPlacement placement;
    placement.name = "bridge_scan";
    placement.file = path;
    placement.noise = kSigma;
    sg::Structure s;
    s.clouds.push_back(sg::load_cloud_solid(placement));
    points = s.clouds[0].points.size();
    r = sg::spherize(s, {});
    benchmark::DoNotOptimize(r.spheres.size());
  }
  std::filesystem::remove(path);
  report(state, r, points);
}
BENCHMARK(BM_CloudLoadPlySpherize10M)->Unit(benchmark::kMillisecond)->Iterations(2);

// The scan merged with the bridge's CAD boxes: 10M exact point-to-box distances, the CAD spheres
// spaced for the scan's offset, no additions (the scan is the CAD).
void BM_CloudMergeWithCad10M(benchmark::State& state) {
  const sg::Structure s = cloud_structure(bridge_scan(), true);
  sg::SpherizeResult r;
  for (auto _ : state) {
    r = sg::spherize(s, {});
    benchmark::DoNotOptimize(r.spheres.size());
  }
  report(state, r, s.clouds[0].points.size());
  state.counters["additions"] = static_cast<double>(r.scan_additions.at(0).points_C.size());
}
BENCHMARK(BM_CloudMergeWithCad10M)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

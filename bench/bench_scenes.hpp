#pragma once
// Scenes and query bodies shared by the micro-benchmarks: arm-like bodies in the bridge's bay and
// stacks of plates of a given sphere count.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "sphereguard/geometry/structure.hpp"
#include "sphereguard/query/query_types.hpp"

namespace sphereguard::bench {

namespace sg = sphereguard;

// 5 robot spheres with the paper's radii plus 2 points (flange centre, nozzle tip).
inline constexpr double kBodyRadii[7] = {0.20, 0.18, 0.10, 0.044, 0.11, 0.0, 0.0};

// Random arm-like configurations in the bay between the beams (bodies along a bent chain).
inline std::vector<sg::QuerySphere> bridge_configs(std::size_t count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<sg::QuerySphere> out;
  out.reserve(count * 7);
  for (std::size_t c = 0; c < count; ++c) {
    sg::Vec3 p(0.0, 0.0, -0.05);  // shoulder above the base at (0, 0, -0.30)
    for (int i = 0; i < 7; ++i) {
      out.push_back({p, kBodyRadii[i]});
      p += sg::Vec3(0.25 * u(rng), 0.3 * u(rng), 0.12 + 0.08 * u(rng));
    }
  }
  return out;
}

// Parallel plates 2 m x 2 m, 0.25 m apart, in a square arrangement: about `target` spheres.
inline sg::Structure plate_stack(std::size_t target) {
  const double per_plate = 2 * 2.0 * 2.0 * 255.0;  // both faces of a 2 x 2 m plate, ~255 per m^2
  const auto plates = static_cast<int>(std::max(1.0, std::round(target / per_plate)));
  const int side = static_cast<int>(std::ceil(std::sqrt(plates)));
  sg::Structure structure;
  for (int i = 0; i < plates; ++i) {
    sg::PlateSpec plate;
    plate.name = "plate" + std::to_string(i);
    plate.center = sg::Vec3(2.5 * (i % side), 2.5 * (i / side), 0.0);
    plate.size_x = plate.size_y = 2.0;
    plate.thickness = 0.01;
    if (target < per_plate) plate.size_x = plate.size_y = std::sqrt(target / (2.0 * 255.0));
    sg::add_plate(structure, plate);
  }
  return structure;
}

}  // namespace sphereguard::bench

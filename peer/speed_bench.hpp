#pragma once
// The `speed` object of `sphereguard bench` (issue 15): the hot queries on the default bridge,
// measured in the same run, one thread unless named, medians of repeated passes (wall clock) with
// the process CPU time beside them. docs/benchmarks.md explains every key.
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "sphereguard/job/bridge_job.hpp"

namespace sphereguard::peer {

/// Cold-cache timings at one environment size: ns per configuration, medians of the passes.
struct ColdTiming {
  double distance_ns = 0.0, distance_cpu_ns = 0.0;  ///< wall, process CPU
  double collide_ns = 0.0, collide_cpu_ns = 0.0;
  double collision_fraction = 0.0;
  std::size_t configurations = 0;
};

/// Times distance_into (every body of a configuration, the default 1 m cutoff) and collide (its
/// first `spheres` bodies) over configurations of `per_config` bodies, each once a pass, in order:
/// cold when consecutive configurations lie far apart in a structure larger than the caches.
ColdTiming time_cold_queries(const SphereIndex& index, std::span<const QuerySphere> bodies,
                             std::size_t per_config, std::size_t spheres, int passes);

/// Nanoseconds per configuration (wall and CPU), keyed as in the JSON.
struct SpeedReport {
  std::size_t configurations = 0;  ///< random configurations of the whole joint range
  std::size_t poses = 0;           ///< solved cleaning poses of the default path
  std::size_t brute_force_configurations = 0;
  std::size_t env_spheres = 0;
  std::size_t covering_spheres = 0;
  int passes = 0;
  std::map<std::string, double> wall_ns, cpu_ns;  ///< e.g. "fk_collide_ns"
  double batch_fk_collide_per_s = 0.0;            ///< one thread, wall clock
  double batch_fk_collide_per_s_2_threads = 0.0;
  double collision_fraction = 0.0;            ///< of the random configurations (paper spheres)
  std::size_t brute_force_disagreements = 0;  ///< brute force vs collide_configurations verdicts
  /// batch_error_bound in the index frame (m): paper and covering spheres.
  double fk_error_bound_m = 0.0, fk_error_bound_covering_m = 0.0;
  /// Cold-cache rows by nominal environment size (the scaling sizes; filled by the scaling part).
  std::map<std::size_t, ColdTiming> cold;
};

/// Runs the speed rows on the job's environment and robot (a second or so; --quick less).
SpeedReport run_speed_benchmark(const Scene& scene, const BridgeRun& bridge, bool quick,
                                std::uint32_t seed, int passes);

/// The terminal lines.
std::string speed_text(const SpeedReport& speed);

/// The `speed` object: collide_random_ns, collide_poses_ns, fk_collide_ns, fk_collide_covering_ns,
/// distance_ns, batch_fk_collide_per_s, brute_force_collide_ns, the previous per-configuration
/// figures, cpu_ns {same keys}, the sizes and, when measured, cold_distance_ns {size: ns},
/// cold_distance_growth (largest size / smallest), cold_collide_ns {size: ns},
/// cold_collide_largest_ns and cold_cpu_ns {distance, collide: {size: ns}}.
nlohmann::ordered_json speed_json(const SpeedReport& speed);

}  // namespace sphereguard::peer

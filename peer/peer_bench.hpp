#pragma once
// `sphereguard bench` (issue 4): sphereguard against FCL 0.7 on six random paths of the default
// bridge (the paper's Table 2), the answers of both compared, scaling with environment size, batch
// throughput and the path solve time. docs/benchmarks.md describes every number.
//
// Methods, each timed for "distance queries plus collision detection" of one configuration:
//   (a) sphereguard: distance_into + collide of the 5 robot spheres against the sphere index;
//   (b) FCL: the 5 robot spheres (fcl::Sphered) against the structure mesh (BVHModel<OBBRSS>);
//   (c) FCL: the 5 robot spheres against the same environment spheres in a
//       DynamicAABBTreeCollisionManager;
//   (d) FCL: the 7 link capsules (fcl::Capsuled) against the structure mesh.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "peer/speed_bench.hpp"

namespace sphereguard::peer {

/// Benchmark settings; zeros take the defaults of a full or a --quick run.
struct BenchOptions {
  bool quick = false;
  std::uint32_t seed = 2024;             ///< random paths, scaling queries and batch configurations
  int repetitions = 0;                   ///< timed runs per path and method (median): 31, quick 5
  std::size_t max_env_spheres = 0;       ///< largest scaling size: 10^7, quick 10^5
  std::size_t fcl_max_env_spheres = 0;   ///< largest size FCL (c) is built for: 10^7, quick 10^5
  std::size_t batch_configurations = 0;  ///< collide_batch size: 10^6, quick 10^5
  std::function<void(const std::string&)> progress;  ///< one line per step; may be empty
};

/// One row of Table 2: the total query time over a path's configurations (microseconds, median
/// of the repetitions) and the reductions 100 (1 - sphereguard / FCL).
struct PathRow {
  int path = 0;  ///< 1..6
  std::string name;
  int waypoints = 0;
  int solved = 0;
  bool collision_free = false;
  double solve_ms = 0.0;
  std::size_t configurations = 0;  ///< solved waypoints, the configurations timed
  double sphereguard_us = 0.0;     ///< (a)
  double fcl_mesh_us = 0.0;        ///< (b)
  double fcl_spheres_us = 0.0;     ///< (c)
  double fcl_capsules_us = 0.0;    ///< (d)
  double reduction_vs_fcl_mesh_pct = 0.0;
  double reduction_vs_fcl_spheres_pct = 0.0;
  double reduction_vs_fcl_capsules_pct = 0.0;
};

/// How far the answers of the methods differ over a set of configurations.
struct Agreement {
  std::size_t configurations = 0;
  std::size_t sphere_queries = 0;  ///< configurations x robot spheres
  std::size_t collisions_sphereguard = 0, collisions_fcl_mesh = 0, collisions_fcl_spheres = 0,
              collisions_fcl_capsules = 0;
  std::size_t verdicts_equal_sg_fcl_spheres = 0;  ///< (a) == (c) (or a sphere within 1e-5 m)
  std::size_t verdicts_equal_capsules_mesh = 0;   ///< (d) == (b)
  /// (a) against (b), over the configurations whose sphere centres all lie outside the solid (a
  /// mesh is a surface: FCL sees nothing of a sphere wholly inside a box, the spheres may not).
  std::size_t mesh_verdicts_compared = 0;
  std::size_t verdicts_equal_sg_fcl_mesh = 0;  ///< (a) == (b)
  std::size_t sg_only_collisions = 0;    ///< (a) collides, (b) does not: the conservative side
  std::size_t mesh_only_collisions = 0;  ///< (b) collides, (a) does not: must be 0
  double max_abs_diff_sg_fcl_spheres_m = 0.0;  ///< |(a) - (c)| per sphere, same geometry
  /// d_s - (D - R) per sphere with D the exact mesh clearance: within [0, allowed] by the bound.
  double min_excess_m = 0.0, max_excess_m = 0.0;
  double max_allowed_excess_m = 0.0;     ///< largest upper bound of the excess met
  std::size_t bound_checks = 0;          ///< spheres outside the solid and clear of the mesh
  std::size_t bound_violations = 0;      ///< spheres outside the interval of clearance_bound.hpp
  std::size_t centres_inside_solid = 0;  ///< robot sphere centres inside a box (never checked)
  double env_radius_m = 0.0, covering_radius_m = 0.0, tolerance_m = 0.0;
  double guaranteed_clearance_m = 0.0;   ///< the certificate's
  double min_sphere_clearance_m = 0.0;   ///< (a) minimum over everything
  double min_exact_clearance_m = 0.0;    ///< (b) minimum
  double min_capsule_clearance_m = 0.0;  ///< (d) minimum
};

/// One environment size of the scaling run: per-configuration times (microseconds, median).
struct ScalingRow {
  std::size_t env_spheres = 0;
  std::size_t plates = 0;
  double spherize_ms = 0.0;
  double index_build_ms = 0.0;
  double sphereguard_us = 0.0;
  bool fcl_measured = false;
  double fcl_build_ms = 0.0;
  double fcl_spheres_us = 0.0;
  double fcl_bytes_per_sphere = 0.0;  ///< resident memory growth of building FCL (c) / spheres
  double max_abs_diff_m = 0.0;        ///< |(a) - (c)| over the scaling queries
  std::size_t verdicts_equal = 0;
  std::size_t configurations = 0;
  ColdTiming cold;  ///< the cold-cache distance and collide rows at this size
};

/// collide_batch throughput on random configurations of the default bridge.
struct BatchRow {
  int threads = 0;
  std::size_t configurations = 0;
  double seconds = 0.0;  ///< median
  double configurations_per_second = 0.0;
  double collision_fraction = 0.0;
};

/// track_path on the default scene's 88-waypoint path.
struct PathSolveTiming {
  int waypoints = 0;
  int solved = 0;
  bool collision_free = false;
  int runs = 0;
  double median_ms = 0.0;
  double min_ms = 0.0;
};

/// Where the numbers came from.
struct MachineInfo {
  std::string cpu;  ///< /proc/cpuinfo model name
  unsigned cores = 0;
  std::string compiler;
  std::string build_type;
  std::string isa;  ///< the kernels' instruction set (kernel_isa(): avx512, avx2 or scalar)
  std::string fcl_version;
  std::string loadavg_start, loadavg_end;  ///< /proc/loadavg: the machine may be shared
  /// clock_probe_ghz() at the start and at the end of the run (GHz): a virtual machine's core may
  /// run slower while its host shares it, which the load average does not show.
  double clock_ghz_start = 0.0, clock_ghz_end = 0.0;
};

/// The machine this process runs on (the load average now as loadavg_start).
MachineInfo machine_info();

/// The first line of /proc/loadavg: the machine may be shared.
std::string load_average();

/// Dependent integer adds per nanosecond on the calling thread (about the core's clock in GHz, one
/// add a cycle): the median of 5 chains of 2^22 adds, about 6 ms in all.
double clock_probe_ghz();

/// "LOAD; clock probe G GHz": a load average line and a clock probe, as the reports print them.
std::string machine_state(const std::string& load_average, double clock_ghz);

/// Everything `sphereguard bench` measured.
struct BenchReport {
  bool quick = false;
  std::uint32_t seed = 0;
  int repetitions = 0;
  std::size_t env_spheres = 0;
  std::size_t mesh_triangles = 0;
  std::size_t robot_spheres = 0;
  std::size_t robot_capsules = 0;
  double distance_cutoff_m = 0.0;
  std::vector<PathRow> paths;
  double mean_reduction_vs_fcl_mesh_pct = 0.0;
  double mean_reduction_vs_fcl_spheres_pct = 0.0;
  double mean_reduction_vs_fcl_capsules_pct = 0.0;
  Agreement agreement;         ///< over every configuration of the six paths (all collision-free)
  Agreement random_agreement;  ///< over random configurations of the whole joint range (untimed)
  std::vector<ScalingRow> scaling;
  std::vector<BatchRow> batch;
  PathSolveTiming path_solve;
  SpeedReport speed;  ///< the hot queries, one thread (speed_bench.hpp)
  MachineInfo machine;
  double total_seconds = 0.0;

  /// No bound violation, no collision that only the exact mesh sees, and (a) and (c) give the
  /// same verdicts and clearances (to 1e-5 m) on the same spheres: in the paths, the random
  /// configurations and the scaling.
  bool answers_agree() const;
};

/// Runs everything (seconds with --quick, minutes in full).
BenchReport run_peer_benchmark(const BenchOptions& options);

/// The terminal report: Table 2 with its mean row, agreement, scaling, batch and path solve.
std::string report_text(const BenchReport& report);

/// The JSON report: `paths` [{path, fcl_mesh_us, fcl_spheres_us, fcl_capsules_us,
/// sphereguard_us, ...}], mean_reduction_vs_fcl_mesh_pct, mean_reduction_vs_fcl_spheres_pct,
/// machine, agreement, scaling, batch, path_solve, speed, settings.
nlohmann::ordered_json report_json(const BenchReport& report);

/// The machine line as JSON: cpu, cores, compiler, build, then `peer_key` (the peer's version) and
/// the load averages at start and end.
nlohmann::ordered_json machine_json(const MachineInfo& machine, const char* peer_key,
                                    const std::string& peer_version);

/// The scaling plot (log-log SVG): per-configuration query time against environment size.
std::string scaling_svg(const BenchReport& report);

}  // namespace sphereguard::peer

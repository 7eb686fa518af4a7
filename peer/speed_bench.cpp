#include "peer/speed_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <random>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "peer/bench_stats.hpp"
#include "peer/text_format.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/robot/configuration_queries.hpp"

namespace sphereguard::peer {

namespace {

double process_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e9 + static_cast<double>(t.tv_nsec);
}

// Times fn() (which handles `count` configurations) `passes` times: median ns per configuration,
// wall and CPU, stored under `key`.
template <typename Fn>
void time_row(SpeedReport& report, const std::string& key, std::size_t count, Fn&& fn) {
  std::vector<double> wall, cpu;
  for (int p = 0; p < report.passes; ++p) {
    const double c0 = process_cpu_ns();
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    const double ns =
        std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    cpu.push_back((process_cpu_ns() - c0) / static_cast<double>(count));
    wall.push_back(ns / static_cast<double>(count));
  }
  report.wall_ns[key] = median(wall);
  report.cpu_ns[key] = median(cpu);
}

// The robot's bodies (W, m) at q: its spheres, then (with_points) the flange origin and the nozzle
// tip as points, as the bridge job's distances d1..dk, flange, tip.
void bodies_at(const RobotModel& robot, const RobotSpheres& spheres, const Eigen::VectorXd& q,
               bool with_points, KinematicsData& data, std::vector<Vec3>& centres,
               std::vector<QuerySphere>& out) {
  forward_kinematics(robot, q, data);
  sphere_centres(spheres, data, centres);
  for (std::size_t i = 0; i < centres.size(); ++i)
    out.push_back({centres[i], spheres.spheres[i].radius});
  if (with_points) {
    out.push_back({data.X_WL.back().translation(), 0.0});
    out.push_back({data.X_WT.translation(), 0.0});
  }
}

// Brute force: per body every environment centre, a plain loop over the SoA floats (frame I), the
// reach widened as collide widens it; true at the first body that has a centre within reach.
bool brute_force_collide(const SphereIndex& index, std::span<const QuerySphere> bodies) {
  const SphereSet& s = index.spheres();
  const float *xs = s.x(), *ys = s.y(), *zs = s.z();
  const std::size_t n = s.size();
  const CollideRequest request;
  for (const QuerySphere& b : bodies) {
    double limit = b.radius + index.radius() + request.padding + request.contact_tolerance;
    limit += index.rounding_allowance(limit);
    const Vec3 d = b.center - s.origin();
    const float px = static_cast<float>(d.x()), py = static_cast<float>(d.y()),
                pz = static_cast<float>(d.z()), reach2 = static_cast<float>(limit * limit);
    int within = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const float dx = xs[j] - px, dy = ys[j] - py, dz = zs[j] - pz;
      within += dx * dx + dy * dy + dz * dz < reach2;
    }
    if (within > 0) return true;
  }
  return false;
}

}  // namespace

ColdTiming time_cold_queries(const SphereIndex& index, std::span<const QuerySphere> bodies,
                             std::size_t per_config, std::size_t spheres, int passes) {
  SpeedReport rows;
  rows.passes = passes;
  ColdTiming out;
  out.configurations = bodies.size() / per_config;
  const std::size_t n = out.configurations;
  std::size_t hits = 0;
  time_row(rows, "distance", n, [&] {
    std::vector<SphereClearance> clearances(per_config);
    double sum = 0.0;
    for (std::size_t c = 0; c < n; ++c)
      sum += distance_into(index, bodies.subspan(c * per_config, per_config), {}, clearances);
    if (!(sum == sum)) std::abort();
  });
  time_row(rows, "collide", n, [&] {
    hits = 0;
    for (std::size_t c = 0; c < n; ++c)
      hits += collide(index, bodies.subspan(c * per_config, spheres));
  });
  out.distance_ns = rows.wall_ns["distance"];
  out.distance_cpu_ns = rows.cpu_ns["distance"];
  out.collide_ns = rows.wall_ns["collide"];
  out.collide_cpu_ns = rows.cpu_ns["collide"];
  out.collision_fraction = n > 0 ? static_cast<double>(hits) / static_cast<double>(n) : 0.0;
  return out;
}

SpeedReport run_speed_benchmark(const Scene& scene, const BridgeRun& bridge, bool quick,
                                std::uint32_t seed, int passes) {
  SpeedReport report;
  report.passes = passes;
  const RobotModel& robot = scene.robot.model;
  const SphereIndex& index = bridge.environment;
  const RobotSpheres& paper = bridge.spheres;
  const RobotSpheres covering = covering_spheres(robot, denso_link_capsules());
  report.env_spheres = index.spheres().size();
  report.covering_spheres = covering.spheres.size();
  const std::size_t n = quick ? 8192 : 65536;
  report.configurations = n;

  // Random configurations of the whole joint range, as rows and as the bodies of the paper spheres.
  std::mt19937 rng(seed + 13);
  std::vector<Eigen::VectorXd> qs;
  std::vector<double> rows;
  for (std::size_t c = 0; c < n; ++c) {
    Eigen::VectorXd q(robot.num_joints());
    for (int j = 0; j < robot.num_joints(); ++j) {
      q[j] = std::uniform_real_distribution<double>(robot.joints[j].min, robot.joints[j].max)(rng);
    }
    rows.insert(rows.end(), q.data(), q.data() + q.size());
    qs.push_back(q);
  }
  KinematicsData data = make_kinematics_data(robot);
  std::vector<Vec3> centres;
  std::vector<QuerySphere> bodies, bodies_points;
  for (const Eigen::VectorXd& q : qs) {
    bodies_at(robot, paper, q, false, data, centres, bodies);
    bodies_at(robot, paper, q, true, data, centres, bodies_points);
  }
  const std::size_t k = paper.spheres.size();

  std::size_t hits = 0;
  time_row(report, "collide_random_ns", n, [&] {
    hits = 0;
    for (std::size_t c = 0; c < n; ++c) hits += collide(index, std::span(bodies).subspan(c * k, k));
  });
  report.collision_fraction = static_cast<double>(hits) / static_cast<double>(n);

  // The cleaning poses: the solved waypoints of the default path, 64 rounds a pass.
  std::vector<QuerySphere> pose_bodies;
  for (const WaypointResult& w : bridge.track.waypoints) {
    if (w.solved) bodies_at(robot, paper, w.q, false, data, centres, pose_bodies);
  }
  report.poses = pose_bodies.size() / k;
  if (report.poses > 0) {
    time_row(report, "collide_poses_ns", report.poses * 64, [&] {
      std::size_t h = 0;
      for (int round = 0; round < 64; ++round) {
        for (std::size_t c = 0; c < report.poses; ++c)
          h += collide(index, std::span(pose_bodies).subspan(c * k, k));
      }
      if (h > report.poses * 64) std::abort();  // keeps the loop; never true
    });
  }

  // Forward kinematics + collide: per configuration (double kinematics, the previous way) and in
  // batches (float block kinematics).
  time_row(report, "fk_collide_per_configuration_ns", n, [&] {
    std::vector<QuerySphere> one(k);
    std::size_t h = 0;
    for (const Eigen::VectorXd& q : qs) {
      forward_kinematics(robot, q, data);
      sphere_centres(paper, data, centres);
      for (std::size_t i = 0; i < k; ++i) one[i] = {centres[i], paper.spheres[i].radius};
      h += collide(index, one);
    }
    if (h > n) std::abort();
  });
  const BatchRobot batch_paper(robot, paper), batch_covering(robot, covering);
  report.fk_error_bound_m = batch_error_bound(batch_paper, index.spheres().origin());
  report.fk_error_bound_covering_m = batch_error_bound(batch_covering, index.spheres().origin());
  std::vector<std::uint8_t> batch_hits;
  time_row(report, "fk_collide_ns", n, [&] {
    batch_hits = collide_configurations(index, batch_paper, rows, {}, BatchOptions{1});
  });
  time_row(report, "fk_collide_covering_ns", n, [&] {
    batch_hits = collide_configurations(index, batch_covering, rows, {}, BatchOptions{1});
  });
  time_row(report, "fk_collide_2_threads_ns", n, [&] {
    batch_hits = collide_configurations(index, batch_paper, rows, {}, BatchOptions{2});
  });
  report.batch_fk_collide_per_s = 1e9 / report.wall_ns["fk_collide_ns"];
  report.batch_fk_collide_per_s_2_threads = 1e9 / report.wall_ns["fk_collide_2_threads_ns"];
  batch_hits = collide_configurations(index, batch_paper, rows, {}, BatchOptions{1});

  // Distance: the 5 spheres and the flange and tip points, cutoff 1 m.
  const std::size_t kp = k + 2;
  time_row(report, "distance_ns", n, [&] {
    std::vector<SphereClearance> out(kp);
    double sum = 0.0;
    for (std::size_t c = 0; c < n; ++c)
      sum += distance_into(index, std::span(bodies_points).subspan(c * kp, kp), {}, out);
    if (!(sum == sum)) std::abort();
  });

  // Brute force over every centre: the in-run reference, on the first configurations.
  const std::size_t m = std::min<std::size_t>(n, quick ? 64 : 512);
  report.brute_force_configurations = m;
  std::vector<std::uint8_t> brute(m);
  time_row(report, "brute_force_collide_ns", m, [&] {
    for (std::size_t c = 0; c < m; ++c)
      brute[c] = brute_force_collide(index, std::span(bodies).subspan(c * k, k));
  });
  for (std::size_t c = 0; c < m; ++c) report.brute_force_disagreements += brute[c] != batch_hits[c];
  return report;
}

std::string speed_text(const SpeedReport& r) {
  std::string out;
  append_format(out,
                "\nSpeed (one thread unless named; ns per configuration, median of %d passes, "
                "wall / CPU; %zu random configurations, %zu environment spheres)\n",
                r.passes, r.configurations, r.env_spheres);
  const char* rows[][2] = {
      {"collide_random_ns", "collide, 5 spheres, random configurations"},
      {"collide_poses_ns", "collide, 5 spheres, the cleaning poses"},
      {"fk_collide_per_configuration_ns", "FK + collide, 5 spheres, one configuration a call"},
      {"fk_collide_ns", "FK + collide, 5 spheres, collide_configurations"},
      {"fk_collide_covering_ns", "FK + collide, covering spheres, collide_configurations"},
      {"fk_collide_2_threads_ns", "FK + collide, 5 spheres, collide_configurations, 2 threads"},
      {"distance_ns", "distance, 5 spheres + flange + tip"},
      {"brute_force_collide_ns", "brute force collide (every centre), 5 spheres"}};
  for (const auto& row : rows) {
    const auto w = r.wall_ns.find(row[0]);
    if (w == r.wall_ns.end()) continue;
    append_format(out, "  %-62s %10.1f / %10.1f\n", row[1], w->second, r.cpu_ns.at(row[0]));
  }
  append_format(out,
                "  batch FK + collide: %.1f M configurations/s on 1 thread, %.1f M/s on 2; "
                "brute force disagrees on %zu of %zu; float FK error bound %.2g m (covering "
                "%.2g m)\n",
                r.batch_fk_collide_per_s / 1e6, r.batch_fk_collide_per_s_2_threads / 1e6,
                r.brute_force_disagreements, r.brute_force_configurations, r.fk_error_bound_m,
                r.fk_error_bound_covering_m);
  if (!r.cold.empty()) {
    const auto& [small, first] = *r.cold.begin();
    const auto& [large, last] = *r.cold.rbegin();
    append_format(out,
                  "  cold caches: distance %.1f ns at %zu spheres, %.1f ns at %zu (growth %.2fx); "
                  "collide %.1f ns at %zu (rows in the scaling section)\n",
                  first.distance_ns, small, last.distance_ns, large,
                  last.distance_ns / first.distance_ns, last.collide_ns, large);
  }
  return out;
}

nlohmann::ordered_json speed_json(const SpeedReport& r) {
  nlohmann::ordered_json out;
  for (const char* key : {"collide_random_ns", "collide_poses_ns", "fk_collide_ns",
                          "fk_collide_covering_ns", "distance_ns"}) {
    if (r.wall_ns.count(key)) out[key] = r.wall_ns.at(key);
  }
  out["batch_fk_collide_per_s"] = r.batch_fk_collide_per_s;
  out["brute_force_collide_ns"] = r.wall_ns.at("brute_force_collide_ns");
  out["fk_collide_per_configuration_ns"] = r.wall_ns.at("fk_collide_per_configuration_ns");
  out["fk_collide_2_threads_ns"] = r.wall_ns.at("fk_collide_2_threads_ns");
  out["batch_fk_collide_per_s_2_threads"] = r.batch_fk_collide_per_s_2_threads;
  out["cpu_ns"] = r.cpu_ns;
  if (!r.cold.empty()) {
    nlohmann::ordered_json distance, collide, distance_cpu, collide_cpu;
    for (const auto& [size, t] : r.cold) {
      const std::string key = std::to_string(size);
      distance[key] = t.distance_ns;
      collide[key] = t.collide_ns;
      distance_cpu[key] = t.distance_cpu_ns;
      collide_cpu[key] = t.collide_cpu_ns;
    }
    out["cold_distance_ns"] = distance;
    out["cold_distance_growth"] =
        r.cold.rbegin()->second.distance_ns / r.cold.begin()->second.distance_ns;
    out["cold_collide_ns"] = collide;
    out["cold_collide_largest_ns"] = r.cold.rbegin()->second.collide_ns;
    out["cold_cpu_ns"] = {{"distance", distance_cpu}, {"collide", collide_cpu}};
  }
  out["collision_fraction"] = r.collision_fraction;
  out["brute_force_disagreements"] = r.brute_force_disagreements;
  out["fk_error_bound_m"] = r.fk_error_bound_m;
  out["fk_error_bound_covering_m"] = r.fk_error_bound_covering_m;
  out["configurations"] = r.configurations;
  out["poses"] = r.poses;
  out["brute_force_configurations"] = r.brute_force_configurations;
  out["env_spheres"] = r.env_spheres;
  out["covering_spheres"] = r.covering_spheres;
  out["passes"] = r.passes;
  return out;
}

}  // namespace sphereguard::peer

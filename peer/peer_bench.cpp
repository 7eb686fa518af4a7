#include "peer/peer_bench.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numeric>
#include <random>
#include <span>
#include <thread>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "peer/bench_paths.hpp"
#include "peer/bench_stats.hpp"
#include "peer/clearance_bound.hpp"
#include "peer/fcl_peer.hpp"
#include "peer/svg_plot.hpp"
#include "peer/text_format.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/simd/kernel_isa.hpp"

namespace sphereguard::peer {

namespace {

using Clock = std::chrono::steady_clock;

// Clearances of sphereguard are exact below the cutoff: 10 m is beyond the whole bridge and every
// plate field's local neighbourhood, so (a) computes the same exact minimum as FCL.
constexpr double kCutoff = 10.0;
// Clearances closer to zero than this are "borderline": float centres and the contact tolerance
// may legitimately flip the verdict there.
constexpr double kBorderline = 1e-5;

double us_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

double reduction_pct(double ours, double theirs) {
  return 100.0 * (1.0 - ours / theirs);
}

std::size_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

// The robot of a configuration, in every form the methods take it.
struct RobotPoses {
  std::vector<QuerySphere> bodies;  // sphereguard
  std::vector<Vec3> centres;        // FCL spheres
  std::vector<RigidPose> capsules;  // FCL capsules
};

class PoseMaker {
 public:
  PoseMaker(const RobotModel& model, const RobotSpheres& spheres,
            const std::vector<LinkCapsule>& capsules)
      : model_(model), spheres_(spheres), capsules_(capsules), data_(make_kinematics_data(model)) {}

  void make(const Eigen::VectorXd& q, RobotPoses& out) {
    forward_kinematics(model_, q, data_);
    sphere_centres(spheres_, data_, centres_);
    out.centres = centres_;
    out.bodies.resize(centres_.size());
    for (std::size_t i = 0; i < centres_.size(); ++i) {
      out.bodies[i] = {centres_[i], spheres_.spheres[i].radius};
    }
    out.capsules.resize(capsules_.size());
    for (std::size_t i = 0; i < capsules_.size(); ++i) {
      const LinkCapsule& c = capsules_[i];
      const Eigen::Isometry3d& X_WL = data_.X_WL[c.link];
      const Vec3 a = X_WL * c.a_L, b = X_WL * c.b_L;
      // fcl::Capsule lies along its local z axis, centred on its origin.
      out.capsules[i].translation = 0.5 * (a + b);
      out.capsules[i].rotation =
          Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), b - a).toRotationMatrix();
    }
  }

 private:
  const RobotModel& model_;
  const RobotSpheres& spheres_;
  const std::vector<LinkCapsule>& capsules_;
  KinematicsData data_;
  std::vector<Vec3> centres_;
};

std::vector<CapsuleShape> capsule_shapes(const std::vector<LinkCapsule>& capsules) {
  std::vector<CapsuleShape> out;
  for (const LinkCapsule& c : capsules) out.push_back({c.radius, (c.b_L - c.a_L).norm()});
  return out;
}

std::vector<double> radii_of(const RobotSpheres& spheres) {
  std::vector<double> out;
  for (const RobotSphere& s : spheres.spheres) out.push_back(s.radius);
  return out;
}

// The four methods on one configuration; each returns its verdict, distances go to its buffer.
struct Methods {
  const SphereIndex& index;
  FclMeshPeer& mesh;
  FclSpherePeer& spheres;
  std::vector<SphereClearance> sg_out;
  std::vector<double> mesh_out, spheres_out, capsules_out;
  DistanceRequest distance_request{kCutoff};
  CollideRequest collide_request{};

  Methods(const SphereIndex& i, FclMeshPeer& m, FclSpherePeer& s, std::size_t n_spheres,
          std::size_t n_capsules)
      : index(i),
        mesh(m),
        spheres(s),
        sg_out(n_spheres),
        mesh_out(n_spheres),
        spheres_out(n_spheres),
        capsules_out(n_capsules) {}

  bool sphereguard(const RobotPoses& p) {
    distance_into(index, p.bodies, distance_request, sg_out);
    return collide(index, p.bodies, collide_request);
  }
  bool fcl_mesh(const RobotPoses& p) { return mesh.query_spheres(p.centres, mesh_out); }
  bool fcl_spheres(const RobotPoses& p) { return spheres.query_spheres(p.centres, spheres_out); }
  bool fcl_capsules(const RobotPoses& p) { return mesh.query_capsules(p.capsules, capsules_out); }
  bool run(int method, const RobotPoses& p) {
    switch (method) {
      case 0:
        return sphereguard(p);
      case 1:
        return fcl_mesh(p);
      case 2:
        return fcl_spheres(p);
      default:
        return fcl_capsules(p);
    }
  }
};

// Some sphere is within kBorderline of contact: there either verdict is right.
bool borderline(std::span<const SphereClearance> clearances) {
  return std::any_of(clearances.begin(), clearances.end(),
                     [](const SphereClearance& c) { return std::abs(c.clearance) <= kBorderline; });
}

// Whether p_W lies inside one of the structure's boxes (a mesh is only a surface: FCL sees no
// contact for a sphere wholly inside a box, and the bound speaks of centres outside the solid).
bool inside_structure(const Structure& structure, const Vec3& p_W) {
  for (const Box& box : structure.boxes) {
    const Vec3 p_B = box.rotation.transpose() * (p_W - box.center);
    if ((p_B.cwiseAbs() - box.half_extents).maxCoeff() < 0.0) return true;
  }
  return false;
}

void compare_answers(Methods& m, const RobotPoses& p, const RobotSpheres& robot,
                     const Structure& structure, Agreement& a) {
  const bool sg = m.sphereguard(p), mesh = m.fcl_mesh(p), spheres = m.fcl_spheres(p),
             capsules = m.fcl_capsules(p);
  ++a.configurations;
  a.collisions_sphereguard += sg;
  a.collisions_fcl_mesh += mesh;
  a.collisions_fcl_spheres += spheres;
  a.collisions_fcl_capsules += capsules;
  a.verdicts_equal_sg_fcl_spheres += sg == spheres || borderline(m.sg_out);
  a.verdicts_equal_capsules_mesh += capsules == mesh;
  const bool outside = std::none_of(p.centres.begin(), p.centres.end(),
                                    [&](const Vec3& c) { return inside_structure(structure, c); });
  if (outside) {
    ++a.mesh_verdicts_compared;
    a.verdicts_equal_sg_fcl_mesh += sg == mesh;
    a.sg_only_collisions += sg && !mesh;
    a.mesh_only_collisions += mesh && !sg;
  }
  for (std::size_t i = 0; i < p.bodies.size(); ++i) {
    ++a.sphere_queries;
    const double d_s = m.sg_out[i].clearance, d_c = m.spheres_out[i], D = m.mesh_out[i];
    a.min_sphere_clearance_m = std::min(a.min_sphere_clearance_m, d_s);
    // FCL reports -1 for overlapping spheres: compare values where both are apart, signs else.
    if (d_s > kBorderline || d_c >= 0.0) {
      a.max_abs_diff_sg_fcl_spheres_m =
          std::max(a.max_abs_diff_sg_fcl_spheres_m, std::abs(d_s - d_c));
    }
    if (inside_structure(structure, p.centres[i])) {
      ++a.centres_inside_solid;
      continue;
    }
    if (m.mesh.sphere_collides(i)) continue;  // FCL's mesh distance means nothing there
    a.min_exact_clearance_m = std::min(a.min_exact_clearance_m, D);
    const double r = robot.spheres[i].radius;
    const ClearanceInterval bound =
        sphere_clearance_interval(D, r, a.env_radius_m, a.covering_radius_m, a.tolerance_m);
    const double excess = d_s - (D - a.env_radius_m);
    ++a.bound_checks;
    a.min_excess_m = std::min(a.min_excess_m, excess);
    a.max_excess_m = std::max(a.max_excess_m, excess);
    a.max_allowed_excess_m = std::max(a.max_allowed_excess_m, bound.upper - (D - a.env_radius_m));
    a.bound_violations += !bound.contains(d_s);
  }
  for (std::size_t i = 0; i < m.capsules_out.size(); ++i) {
    if (!m.mesh.capsule_collides(i)) {
      a.min_capsule_clearance_m = std::min(a.min_capsule_clearance_m, m.capsules_out[i]);
    }
  }
}

// Times `passes` runs of every method over every configuration. Methods are interleaved per run
// (the starting method rotates, so no method always runs first, and load changes on a shared
// machine hit all of them alike), and each timed run follows an untimed run of the same method:
// the other methods' passes evict its data, and a cold first configuration would be a large part
// of a short pass (sphereguard's whole pass over 88 configurations is about 50 us). Returns the
// median total per method (microseconds).
std::array<double, 4> time_methods(Methods& m, const std::vector<RobotPoses>& poses, int passes) {
  std::array<std::vector<double>, 4> samples;
  volatile std::size_t sink = 0;
  for (int pass = 0; pass < passes; ++pass) {
    for (int k = 0; k < 4; ++k) {
      const int method = (pass + k) % 4;
      for (const RobotPoses& p : poses) sink = sink + m.run(method, p);  // warm-up, untimed
      std::size_t hits = 0;
      const auto t0 = Clock::now();
      for (const RobotPoses& p : poses) hits += m.run(method, p);
      samples[method].push_back(us_since(t0));
      sink = sink + hits;
    }
  }
  return {median(samples[0]), median(samples[1]), median(samples[2]), median(samples[3])};
}

// ---------------------------------------------------------------------------------------------
// Scaling: stacks of 2 m x 2 m plates, 1 cm thick, 0.6 m apart, five per stack, stacks on a grid.

struct PlateField {
  Structure structure;
  std::vector<Vec3> centres;
  double side = 2.0;
};

PlateField plate_field(std::size_t target, std::size_t spheres_per_plate) {
  PlateField field;
  std::size_t plates = 1;
  if (target < spheres_per_plate) {
    field.side = 2.0 * std::sqrt(static_cast<double>(target) / spheres_per_plate);
  } else {
    plates = static_cast<std::size_t>(
        std::llround(static_cast<double>(target) / static_cast<double>(spheres_per_plate)));
  }
  constexpr std::size_t kStack = 5;
  const std::size_t stacks = (plates + kStack - 1) / kStack;
  const auto grid = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(stacks))));
  const double pitch = field.side + 0.5;
  for (std::size_t i = 0; i < plates; ++i) {
    const std::size_t stack = i / kStack, level = i % kStack;
    PlateSpec plate;
    plate.name = "plate" + std::to_string(i);
    plate.center =
        Vec3(pitch * static_cast<double>(stack % grid), pitch * static_cast<double>(stack / grid),
             0.6 * static_cast<double>(level));
    plate.size_x = plate.size_y = field.side;
    plate.thickness = 0.01;
    add_plate(field.structure, plate);
    field.centres.push_back(plate.center);
  }
  return field;
}

// Configurations of the 5 robot spheres near a random plate: clearances from -1 cm to 10 cm; with
// `points`, each pose's bodies end with two points (flange and tip) 15 to 40 cm off the plate.
std::vector<RobotPoses> plate_queries(const PlateField& field, const RobotSpheres& robot,
                                      std::size_t count, std::mt19937& rng, bool points = false) {
  std::uniform_int_distribution<std::size_t> pick(0, field.centres.size() - 1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), gap(-0.01, 0.10);
  const double half = 0.45 * field.side;
  std::vector<RobotPoses> out(count);
  for (RobotPoses& pose : out) {
    const Vec3& plate = field.centres[pick(rng)];
    const double u = half * unit(rng), v = half * unit(rng), side = unit(rng) < 0 ? -1.0 : 1.0;
    for (const RobotSphere& s : robot.spheres) {
      const double x = std::clamp(u + 0.2 * unit(rng), -half, half);
      const double y = std::clamp(v + 0.2 * unit(rng), -half, half);
      const Vec3 c = plate + Vec3(x, y, side * (0.005 + s.radius + gap(rng)));
      pose.bodies.push_back({c, s.radius});
      pose.centres.push_back(c);
    }
    for (int k = 0; points && k < 2; ++k) {
      const Vec3 c(u + 0.2 * unit(rng), v + 0.2 * unit(rng), side * (0.275 + 0.125 * unit(rng)));
      pose.bodies.push_back({plate + c, 0.0});
    }
  }
  return out;
}

ScalingRow scaling_row(std::size_t target, std::size_t per_plate, const RobotSpheres& robot,
                       std::size_t fcl_max, std::size_t queries, int passes, std::mt19937& rng,
                       const BenchOptions& options) {
  ScalingRow row;
  const PlateField field = plate_field(target, per_plate);
  row.plates = field.centres.size();
  auto t0 = Clock::now();
  SpherizeResult spherized = spherize(field.structure, {});
  row.spherize_ms = us_since(t0) / 1e3;
  t0 = Clock::now();
  const SphereIndex index(std::move(spherized.spheres));
  row.index_build_ms = us_since(t0) / 1e3;
  row.env_spheres = index.spheres().size();
  const std::vector<RobotPoses> poses = plate_queries(field, robot, queries, rng);
  row.configurations = poses.size();

  const DistanceRequest dreq{kCutoff};
  std::vector<SphereClearance> sg_out(robot.spheres.size());
  auto sg = [&](const RobotPoses& p) {
    distance_into(index, p.bodies, dreq, sg_out);
    return collide(index, p.bodies);
  };
  std::vector<double> sg_times;
  volatile std::size_t sink = 0;
  for (const RobotPoses& p : poses) sink = sink + sg(p);
  for (int pass = 0; pass < passes; ++pass) {
    std::size_t hits = 0;
    const auto t = Clock::now();
    for (const RobotPoses& p : poses) hits += sg(p);
    sg_times.push_back(us_since(t) / static_cast<double>(poses.size()));
    sink = sink + hits;
  }
  row.sphereguard_us = median(sg_times);

  // Cold caches: distance (5 spheres + 2 points) and collide (the spheres) alone, each
  // configuration at a random plate and used once a pass, over many more configurations than the
  // warm rows (docs/benchmarks.md, "Cold-cache scaling").
  const std::size_t cold_count = options.quick ? 2000 : 20000;
  std::vector<QuerySphere> cold_bodies;
  std::mt19937 cold_rng(static_cast<std::uint32_t>(target) + options.seed);  // warm rows unchanged
  for (const RobotPoses& p : plate_queries(field, robot, cold_count, cold_rng, true))
    cold_bodies.insert(cold_bodies.end(), p.bodies.begin(), p.bodies.end());
  row.cold = time_cold_queries(index, cold_bodies, robot.spheres.size() + 2, robot.spheres.size(),
                               options.quick ? 3 : 5);
  if (target > fcl_max) return row;  // the nominal size: 10^5 plates hold 100044 spheres

  if (options.progress) {
    options.progress("  building FCL broadphase over " + std::to_string(row.env_spheres) +
                     " spheres");
  }
  const std::vector<double> radii = radii_of(robot);
  const std::size_t rss0 = resident_bytes();
  t0 = Clock::now();
  FclSpherePeer fcl(index.spheres(), radii);
  row.fcl_build_ms = us_since(t0) / 1e3;
  const std::size_t rss1 = resident_bytes();
  row.fcl_bytes_per_sphere =
      static_cast<double>(rss1 - std::min(rss0, rss1)) / static_cast<double>(row.env_spheres);
  row.fcl_measured = true;
  std::vector<double> fcl_out(radii.size()), fcl_times;
  for (const RobotPoses& p : poses) {  // answers (untimed) and warm-up
    const bool a = sg(p), c = fcl.query_spheres(p.centres, fcl_out);
    row.verdicts_equal += a == c || borderline(sg_out);
    for (std::size_t i = 0; i < radii.size(); ++i) {
      if (sg_out[i].clearance > kBorderline || fcl_out[i] >= 0.0) {  // FCL: -1 when overlapping
        row.max_abs_diff_m =
            std::max(row.max_abs_diff_m, std::abs(sg_out[i].clearance - fcl_out[i]));
      }
    }
  }
  for (int pass = 0; pass < passes; ++pass) {
    std::size_t hits = 0;
    const auto t = Clock::now();
    for (const RobotPoses& p : poses) hits += fcl.query_spheres(p.centres, fcl_out);
    fcl_times.push_back(us_since(t) / static_cast<double>(poses.size()));
    sink = sink + hits;
  }
  row.fcl_spheres_us = median(fcl_times);
  return row;
}

nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

std::string agreement_text(const Agreement& a, const char* over) {
  std::string out;
  append_format(out, "Answers on %s: %zu configurations, %zu sphere queries\n", over,
                a.configurations, a.sphere_queries);
  append_format(
      out,
      "  collisions: (a) %zu, (b) %zu, (c) %zu, (d) %zu; verdicts equal: (a)=(c) %zu/%zu, "
      "(d)=(b) %zu/%zu\n",
      a.collisions_sphereguard, a.collisions_fcl_mesh, a.collisions_fcl_spheres,
      a.collisions_fcl_capsules, a.verdicts_equal_sg_fcl_spheres, a.configurations,
      a.verdicts_equal_capsules_mesh, a.configurations);
  append_format(out,
                "  (a)=(b) %zu/%zu with every centre outside the solid: %zu collide for (a) only "
                "(conservative), %zu for (b) only (must be 0)\n",
                a.verdicts_equal_sg_fcl_mesh, a.mesh_verdicts_compared, a.sg_only_collisions,
                a.mesh_only_collisions);
  append_format(out, "  (a) vs (c), same spheres: max |difference| %.2e m\n",
                a.max_abs_diff_sg_fcl_spheres_m);
  append_format(
      out,
      "  (a) vs (b), sphere set vs exact mesh (%zu spheres): d_s - (D - R) in [%.2f, %.2f] mm, "
      "allowed [0, %.2f] mm (rho = %.2f mm), %zu outside the bound\n",
      a.bound_checks, 1e3 * a.min_excess_m, 1e3 * a.max_excess_m, 1e3 * a.max_allowed_excess_m,
      1e3 * a.covering_radius_m, a.bound_violations);
  append_format(
      out,
      "  smallest clearance: (a) %.1f mm, (b) exact %.1f mm, (d) capsules %.1f mm (of bodies "
      "clear of the mesh); certificate %.2f mm\n",
      1e3 * a.min_sphere_clearance_m, 1e3 * a.min_exact_clearance_m,
      1e3 * a.min_capsule_clearance_m, 1e3 * a.guaranteed_clearance_m);
  return out;
}

nlohmann::ordered_json agreement_json(const Agreement& a) {
  return {{"configurations", a.configurations},
          {"sphere_queries", a.sphere_queries},
          {"collisions",
           {{"sphereguard", a.collisions_sphereguard},
            {"fcl_mesh", a.collisions_fcl_mesh},
            {"fcl_spheres", a.collisions_fcl_spheres},
            {"fcl_capsules", a.collisions_fcl_capsules}}},
          {"verdicts_equal",
           {{"sphereguard_vs_fcl_spheres", a.verdicts_equal_sg_fcl_spheres},
            {"fcl_capsules_vs_fcl_mesh", a.verdicts_equal_capsules_mesh}}},
          {"mesh_verdicts",
           {{"compared", a.mesh_verdicts_compared},
            {"equal", a.verdicts_equal_sg_fcl_mesh},
            {"sphereguard_only_collisions", a.sg_only_collisions},
            {"mesh_only_collisions", a.mesh_only_collisions}}},
          {"max_abs_diff_sphereguard_vs_fcl_spheres_m", a.max_abs_diff_sg_fcl_spheres_m},
          {"bound",
           {{"statement", "D - R - tol <= d_s <= sqrt((D + r)^2 + rho^2) - r - R + tol"},
            {"env_radius_m", a.env_radius_m},
            {"covering_radius_m", a.covering_radius_m},
            {"tolerance_m", a.tolerance_m},
            {"min_excess_m", number_or_null(a.min_excess_m)},
            {"max_excess_m", number_or_null(a.max_excess_m)},
            {"max_allowed_excess_m", a.max_allowed_excess_m},
            {"checks", a.bound_checks},
            {"violations", a.bound_violations}}},
          {"robot_centres_inside_solid", a.centres_inside_solid},
          {"min_clearance_m",
           {{"sphereguard", number_or_null(a.min_sphere_clearance_m)},
            {"fcl_mesh_exact", number_or_null(a.min_exact_clearance_m)},
            {"fcl_capsules", number_or_null(a.min_capsule_clearance_m)},
            {"certificate_guaranteed", a.guaranteed_clearance_m}}}};
}

}  // namespace

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string line;
  std::getline(in, line);
  return line;
}

double clock_probe_ghz() {
  constexpr std::uint32_t kAdds = 1u << 22;
  std::array<double, 5> rates{};
  for (double& rate : rates) {
    std::uint64_t x = 0;
    const auto t0 = Clock::now();
    for (std::uint32_t i = 0; i < kAdds; ++i) {
      x += 1;
      asm volatile("" : "+r"(x));  // one add a step, each waiting for the one before
    }
    const double ns = std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
    rate = ns > 0.0 ? static_cast<double>(kAdds) / ns : 0.0;
  }
  std::sort(rates.begin(), rates.end());
  return rates[rates.size() / 2];
}

std::string machine_state(const std::string& load_average, double clock_ghz) {
  std::string out = load_average;
  append_format(out, "; clock probe %.2f GHz", clock_ghz);
  return out;
}

MachineInfo machine_info() {
  MachineInfo m;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      m.cpu = colon == std::string::npos ? line : line.substr(colon + 2);
      break;
    }
  }
  m.cores = std::thread::hardware_concurrency();
  m.isa = std::string(kernel_isa());
#if defined(__clang__)
  m.compiler = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  m.compiler = std::string("GCC ") + __VERSION__;
#else
  m.compiler = "unknown";
#endif
#ifdef NDEBUG
  m.build_type = "optimised (NDEBUG)";
#else
  m.build_type = "debug (assertions on)";
#endif
  m.fcl_version = fcl_version();
  m.loadavg_start = load_average();
  m.clock_ghz_start = clock_probe_ghz();
  return m;
}

bool BenchReport::answers_agree() const {
  for (const Agreement* a : {&agreement, &random_agreement}) {
    if (a->bound_violations != 0 || a->mesh_only_collisions != 0) return false;
    if (a->verdicts_equal_sg_fcl_spheres != a->configurations) return false;
    if (a->max_abs_diff_sg_fcl_spheres_m > kBorderline) return false;
  }
  for (const ScalingRow& row : scaling) {
    if (!row.fcl_measured) continue;
    if (row.verdicts_equal != row.configurations || row.max_abs_diff_m > kBorderline) return false;
  }
  return true;
}

BenchReport run_peer_benchmark(const BenchOptions& options) {
  const auto start = Clock::now();
  auto say = [&options](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  BenchReport report;
  report.quick = options.quick;
  report.seed = options.seed;
  report.repetitions = options.repetitions > 0 ? options.repetitions : (options.quick ? 5 : 31);
  report.distance_cutoff_m = kCutoff;
  report.machine = machine_info();
  const std::size_t max_env =
      options.max_env_spheres > 0 ? options.max_env_spheres : (options.quick ? 100000 : 10000000);
  const std::size_t fcl_max = options.fcl_max_env_spheres > 0 ? options.fcl_max_env_spheres
                                                              : (options.quick ? 100000 : 10000000);
  const std::size_t batch_n = options.batch_configurations > 0 ? options.batch_configurations
                                                               : (options.quick ? 100000 : 1000000);

  // The default bridge: environment spheres, the paper's robot spheres, the certificate.
  say("spherizing the default bridge and solving its A-F path");
  const Scene scene = default_scene();
  const BridgeRun bridge = run_bridge_job(scene, {});
  const RobotModel& robot = scene.robot.model;
  const std::vector<LinkCapsule> capsules = denso_link_capsules();
  const PoseProblem problem{
      robot, bridge.spheres, bridge.environment, scene.task.weights, scene.task.tolerances, 1.0};
  TrackOptions track;
  track.task = scene.task.options;
  report.env_spheres = bridge.environment.spheres().size();
  report.robot_spheres = bridge.spheres.spheres.size();
  report.robot_capsules = capsules.size();

  // Six random paths, solved.
  std::vector<SolvedPath> solved;
  for (const BenchPath& path : random_bridge_paths(options.seed)) {
    solved.push_back(solve_bench_path(problem, path, track));
    say("path " + std::to_string(solved.size()) + " (" + path.name +
        "): " + std::to_string(solved.back().solved) + "/" +
        std::to_string(solved.back().waypoints) + " waypoints solved");
  }

  // The peers.
  const std::vector<double> radii = radii_of(bridge.spheres);
  FclMeshPeer mesh(scene.structure, radii, capsule_shapes(capsules));
  FclSpherePeer fcl_spheres(bridge.environment.spheres(), radii);
  report.mesh_triangles = mesh.triangle_count();
  Methods methods(bridge.environment, mesh, fcl_spheres, radii.size(), capsules.size());
  PoseMaker maker(robot, bridge.spheres, capsules);

  for (Agreement* a : {&report.agreement, &report.random_agreement}) {
    a->env_radius_m = bridge.environment.radius();
    a->covering_radius_m = certificate_covering_radius(bridge.certificate);
    a->tolerance_m = certificate_tolerance(bridge.certificate);
    a->guaranteed_clearance_m = bridge.certificate.guaranteed_clearance;
    a->min_sphere_clearance_m = a->min_exact_clearance_m = a->min_capsule_clearance_m =
        std::numeric_limits<double>::infinity();
    a->min_excess_m = std::numeric_limits<double>::infinity();
    a->max_excess_m = -std::numeric_limits<double>::infinity();
  }
  Agreement& agreement = report.agreement;

  say("timing Table 2: " + std::to_string(report.repetitions) + " runs per path and method");
  std::vector<double> red_mesh, red_spheres, red_capsules;
  for (std::size_t k = 0; k < solved.size(); ++k) {
    const SolvedPath& s = solved[k];
    PathRow row;
    row.path = static_cast<int>(k + 1);
    row.name = s.name;
    row.waypoints = s.waypoints;
    row.solved = s.solved;
    row.collision_free = s.collision_free;
    row.solve_ms = s.solve_ms;
    row.configurations = s.configurations.size();
    std::vector<RobotPoses> poses(s.configurations.size());
    for (std::size_t c = 0; c < poses.size(); ++c) maker.make(s.configurations[c], poses[c]);
    for (const RobotPoses& p : poses) {
      compare_answers(methods, p, bridge.spheres, scene.structure, agreement);
    }
    if (!poses.empty()) {
      const std::array<double, 4> t = time_methods(methods, poses, report.repetitions);
      row.sphereguard_us = t[0];
      row.fcl_mesh_us = t[1];
      row.fcl_spheres_us = t[2];
      row.fcl_capsules_us = t[3];
      row.reduction_vs_fcl_mesh_pct = reduction_pct(t[0], t[1]);
      row.reduction_vs_fcl_spheres_pct = reduction_pct(t[0], t[2]);
      row.reduction_vs_fcl_capsules_pct = reduction_pct(t[0], t[3]);
      red_mesh.push_back(row.reduction_vs_fcl_mesh_pct);
      red_spheres.push_back(row.reduction_vs_fcl_spheres_pct);
      red_capsules.push_back(row.reduction_vs_fcl_capsules_pct);
    } else {
      row.sphereguard_us = row.fcl_mesh_us = row.fcl_spheres_us = row.fcl_capsules_us =
          row.reduction_vs_fcl_mesh_pct = row.reduction_vs_fcl_spheres_pct =
              row.reduction_vs_fcl_capsules_pct = std::numeric_limits<double>::quiet_NaN();
    }
    report.paths.push_back(row);
  }
  auto mean = [](const std::vector<double>& v) {
    return v.empty() ? std::numeric_limits<double>::quiet_NaN()
                     : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  };
  report.mean_reduction_vs_fcl_mesh_pct = mean(red_mesh);
  report.mean_reduction_vs_fcl_spheres_pct = mean(red_spheres);
  report.mean_reduction_vs_fcl_capsules_pct = mean(red_capsules);

  // The answers on random configurations of the whole joint range: collisions included.
  {
    const std::size_t count = options.quick ? 2000 : 20000;
    say("comparing answers on " + std::to_string(count) + " random configurations");
    std::mt19937 rng(options.seed + 3);
    Eigen::VectorXd q(robot.num_joints());
    RobotPoses pose;
    for (std::size_t c = 0; c < count; ++c) {
      for (int j = 0; j < robot.num_joints(); ++j) {
        q[j] =
            std::uniform_real_distribution<double>(robot.joints[j].min, robot.joints[j].max)(rng);
      }
      maker.make(q, pose);
      compare_answers(methods, pose, bridge.spheres, scene.structure, report.random_agreement);
    }
  }

  // The default path's solve time.
  {
    say("timing the 88-waypoint path solve (track_path on the default scene)");
    const int runs = options.quick ? 3 : 11;
    const Eigen::VectorXd q_start = scene.robot.start.size() == robot.num_joints()
                                        ? scene.robot.start
                                        : Eigen::VectorXd::Zero(robot.num_joints());
    std::vector<double> ms;
    TrackResult last;
    for (int i = 0; i < runs; ++i) {
      const auto t0 = Clock::now();
      last = track_path(problem, bridge.path, q_start, track);
      ms.push_back(us_since(t0) / 1e3);
    }
    report.path_solve.waypoints = static_cast<int>(bridge.path.size());
    report.path_solve.solved = last.solved;
    report.path_solve.collision_free = last.collision_free;
    report.path_solve.runs = runs;
    report.path_solve.median_ms = median(ms);
    report.path_solve.min_ms = *std::min_element(ms.begin(), ms.end());
  }

  // Batch throughput on random configurations of the whole joint range.
  {
    say("batch: " + std::to_string(batch_n) +
        " random configurations, collide_batch on 1 and 2 threads");
    std::mt19937 rng(options.seed + 7);
    KinematicsData data = make_kinematics_data(robot);
    std::vector<Vec3> centres;
    std::vector<QuerySphere> bodies;
    bodies.reserve(batch_n * radii.size());
    Eigen::VectorXd q(robot.num_joints());
    for (std::size_t c = 0; c < batch_n; ++c) {
      for (int j = 0; j < robot.num_joints(); ++j) {
        q[j] =
            std::uniform_real_distribution<double>(robot.joints[j].min, robot.joints[j].max)(rng);
      }
      forward_kinematics(robot, q, data);
      sphere_centres(bridge.spheres, data, centres);
      for (std::size_t i = 0; i < centres.size(); ++i) bodies.push_back({centres[i], radii[i]});
    }
    const int runs = options.quick ? 1 : 3;
    for (const int threads : {1, 2}) {
      BatchRow row;
      row.threads = threads;
      row.configurations = batch_n;
      std::vector<double> seconds;
      std::vector<std::uint8_t> hits;
      for (int r = 0; r < runs; ++r) {
        const auto t0 = Clock::now();
        hits = collide_batch(bridge.environment, bodies, radii.size(), {}, BatchOptions{threads});
        seconds.push_back(us_since(t0) / 1e6);
      }
      row.seconds = median(seconds);
      row.configurations_per_second = static_cast<double>(batch_n) / row.seconds;
      row.collision_fraction = static_cast<double>(std::count(hits.begin(), hits.end(), 1)) /
                               static_cast<double>(batch_n);
      report.batch.push_back(row);
    }
  }

  // The hot queries, one thread: the `speed` object.
  say("speed: collide, FK + collide (per configuration and in batches), distance, brute force");
  report.speed =
      run_speed_benchmark(scene, bridge, options.quick, options.seed, options.quick ? 5 : 15);

  // Scaling with environment size.
  {
    Structure one;
    PlateSpec plate;
    plate.name = "plate";
    plate.size_x = plate.size_y = 2.0;
    plate.thickness = 0.01;
    add_plate(one, plate);
    const std::size_t per_plate = spherize(one, {}).spheres.size();
    std::mt19937 rng(options.seed + 11);
    const std::size_t queries = options.quick ? 200 : 1000;
    const int passes = options.quick ? 3 : 7;
    for (std::size_t n = 1000; n <= max_env; n *= 10) {
      say("scaling: about " + std::to_string(n) + " environment spheres");
      report.scaling.push_back(
          scaling_row(n, per_plate, bridge.spheres, fcl_max, queries, passes, rng, options));
      report.speed.cold[n] = report.scaling.back().cold;
    }
  }
  report.machine.loadavg_end = load_average();
  report.machine.clock_ghz_end = clock_probe_ghz();
  report.total_seconds = us_since(start) / 1e6;
  return report;
}

std::string report_text(const BenchReport& r) {
  std::string out;
  append_format(
      out,
      "sphereguard bench%s: distance queries + collision detection for every configuration of six\n"
      "random cleaning paths on the default bridge (median of %d runs per path and method)\n",
      r.quick ? " --quick" : "", r.repetitions);
  append_format(out, "  machine: %s, %u cores, %s, kernels %s, FCL %s\n", r.machine.cpu.c_str(),
                r.machine.cores, r.machine.compiler.c_str(), r.machine.isa.c_str(),
                r.machine.fcl_version.c_str());
  append_format(out, "  load average at start: %s\n",
                machine_state(r.machine.loadavg_start, r.machine.clock_ghz_start).c_str());
  append_format(
      out,
      "  environment: %zu spheres (R = %.3f m) | mesh: %zu triangles | robot: %zu spheres, %zu "
      "capsules\n\n",
      r.env_spheres, r.agreement.env_radius_m, r.mesh_triangles, r.robot_spheres, r.robot_capsules);
  append_format(out,
                "Table 2: total time per path (us); reduction = 100 (1 - sphereguard / FCL)\n");
  append_format(
      out,
      "  (a) sphereguard, (b) FCL spheres vs mesh (PQP's method), (c) FCL spheres vs env spheres\n"
      "  (broadphase), (d) FCL capsules vs mesh\n");
  append_format(out, "%-4s %-44s %7s %11s %11s %11s %11s %8s %8s %8s\n", "path", "cleans",
                "configs", "FCL (b)", "FCL (c)", "FCL (d)", "sg (a)", "vs (b)", "vs (c)", "vs (d)");
  for (const PathRow& p : r.paths) {
    append_format(out, "%-4d %-44s %3zu/%-3d %11.1f %11.1f %11.1f %11.1f %7.2f%% %7.2f%% %7.2f%%\n",
                  p.path, p.name.c_str(), p.configurations, p.waypoints, p.fcl_mesh_us,
                  p.fcl_spheres_us, p.fcl_capsules_us, p.sphereguard_us,
                  p.reduction_vs_fcl_mesh_pct, p.reduction_vs_fcl_spheres_pct,
                  p.reduction_vs_fcl_capsules_pct);
  }
  append_format(out, "%-4s %-44s %7s %11s %11s %11s %11s %7.2f%% %7.2f%% %7.2f%%\n", "mean", "", "",
                "", "", "", "", r.mean_reduction_vs_fcl_mesh_pct,
                r.mean_reduction_vs_fcl_spheres_pct, r.mean_reduction_vs_fcl_capsules_pct);
  append_format(out,
                "  targets (reported, not asserted): >= 99%% vs (b): %s; >= 95%% vs (c): %s\n\n",
                r.mean_reduction_vs_fcl_mesh_pct >= 99.0 ? "met" : "NOT met",
                r.mean_reduction_vs_fcl_spheres_pct >= 95.0 ? "met" : "NOT met");

  out += agreement_text(r.agreement, "the six paths");
  out += agreement_text(r.random_agreement,
                        "random configurations of the whole joint range (untimed)");
  out += "\n";
  append_format(
      out,
      "Scaling: time per configuration (5 spheres, distance + collide, us), plates of spheres\n");
  append_format(out, "%12s %7s %12s %12s %12s %14s %12s\n", "env spheres", "plates", "sg (a)",
                "FCL (c)", "sg build ms", "FCL build ms", "FCL B/sphere");
  for (const ScalingRow& s : r.scaling) {
    if (s.fcl_measured) {
      append_format(out, "%12zu %7zu %12.2f %12.2f %12.1f %14.1f %12.0f\n", s.env_spheres, s.plates,
                    s.sphereguard_us, s.fcl_spheres_us, s.spherize_ms + s.index_build_ms,
                    s.fcl_build_ms, s.fcl_bytes_per_sphere);
    } else {
      append_format(out, "%12zu %7zu %12.2f %12s %12.1f %14s %12s\n", s.env_spheres, s.plates,
                    s.sphereguard_us, "not run", s.spherize_ms + s.index_build_ms, "-", "-");
    }
  }
  append_format(out,
                "Cold caches (ns per configuration, wall / CPU; a random plate each, used once a "
                "pass): distance (5 spheres + 2 points), collide (5 spheres)\n");
  for (const ScalingRow& s : r.scaling) {
    append_format(out, "%12zu  distance %8.1f / %8.1f   collide %8.1f / %8.1f (%.0f%% collide)\n",
                  s.env_spheres, s.cold.distance_ns, s.cold.distance_cpu_ns, s.cold.collide_ns,
                  s.cold.collide_cpu_ns, 100.0 * s.cold.collision_fraction);
  }
  append_format(
      out,
      "\nBatch: collide_batch of random configurations (whole joint range) on the default "
      "bridge\n");
  for (const BatchRow& b : r.batch) {
    append_format(
        out,
        "  %d thread%s: %zu configurations in %.3f s = %.2f M configurations/s (%.1f%% collide)\n",
        b.threads, b.threads == 1 ? " " : "s", b.configurations, b.seconds,
        b.configurations_per_second / 1e6, 100.0 * b.collision_fraction);
  }
  out += speed_text(r.speed);
  append_format(
      out,
      "\nPath solve: track_path, %d waypoints of the default scene: median %.2f ms (min %.2f, %d "
      "runs), %d solved%s\n",
      r.path_solve.waypoints, r.path_solve.median_ms, r.path_solve.min_ms, r.path_solve.runs,
      r.path_solve.solved, r.path_solve.collision_free ? ", collision-free" : "");
  append_format(out, "  load average at end: %s; total %.1f s\n",
                machine_state(r.machine.loadavg_end, r.machine.clock_ghz_end).c_str(),
                r.total_seconds);
  return out;
}

nlohmann::ordered_json report_json(const BenchReport& r) {
  nlohmann::ordered_json paths = nlohmann::ordered_json::array();
  for (const PathRow& p : r.paths) {
    paths.push_back(
        {{"path", p.path},
         {"name", p.name},
         {"waypoints", p.waypoints},
         {"solved", p.solved},
         {"collision_free", p.collision_free},
         {"configurations", p.configurations},
         {"solve_ms", p.solve_ms},
         {"fcl_mesh_us", number_or_null(p.fcl_mesh_us)},
         {"fcl_spheres_us", number_or_null(p.fcl_spheres_us)},
         {"fcl_capsules_us", number_or_null(p.fcl_capsules_us)},
         {"sphereguard_us", number_or_null(p.sphereguard_us)},
         {"reduction_vs_fcl_mesh_pct", number_or_null(p.reduction_vs_fcl_mesh_pct)},
         {"reduction_vs_fcl_spheres_pct", number_or_null(p.reduction_vs_fcl_spheres_pct)},
         {"reduction_vs_fcl_capsules_pct", number_or_null(p.reduction_vs_fcl_capsules_pct)}});
  }
  nlohmann::ordered_json scaling = nlohmann::ordered_json::array();
  for (const ScalingRow& s : r.scaling) {
    scaling.push_back(
        {{"env_spheres", s.env_spheres},
         {"plates", s.plates},
         {"configurations", s.configurations},
         {"sphereguard_us", s.sphereguard_us},
         {"sphereguard_build_ms", s.spherize_ms + s.index_build_ms},
         {"fcl_spheres_us", s.fcl_measured ? nlohmann::ordered_json(s.fcl_spheres_us)
                                           : nlohmann::ordered_json(nullptr)},
         {"fcl_build_ms", s.fcl_measured ? nlohmann::ordered_json(s.fcl_build_ms)
                                         : nlohmann::ordered_json(nullptr)},
         {"fcl_bytes_per_sphere", s.fcl_measured ? nlohmann::ordered_json(s.fcl_bytes_per_sphere)
                                                 : nlohmann::ordered_json(nullptr)},
         {"cold_distance_ns", s.cold.distance_ns},
         {"cold_collide_ns", s.cold.collide_ns},
         {"verdicts_equal", s.verdicts_equal},
         {"max_abs_diff_m", s.max_abs_diff_m}});
  }
  nlohmann::ordered_json batch = nlohmann::ordered_json::array();
  for (const BatchRow& b : r.batch) {
    batch.push_back({{"threads", b.threads},
                     {"configurations", b.configurations},
                     {"seconds", b.seconds},
                     {"configurations_per_second", b.configurations_per_second},
                     {"collision_fraction", b.collision_fraction}});
  }
  return {
      {"paths", paths},
      {"mean_reduction_vs_fcl_mesh_pct", number_or_null(r.mean_reduction_vs_fcl_mesh_pct)},
      {"mean_reduction_vs_fcl_spheres_pct", number_or_null(r.mean_reduction_vs_fcl_spheres_pct)},
      {"mean_reduction_vs_fcl_capsules_pct", number_or_null(r.mean_reduction_vs_fcl_capsules_pct)},
      {"targets",
       {{"reduction_vs_fcl_mesh_pct", 99.0},
        {"reduction_vs_fcl_spheres_pct", 95.0},
        {"met",
         r.mean_reduction_vs_fcl_mesh_pct >= 99.0 && r.mean_reduction_vs_fcl_spheres_pct >= 95.0}}},
      {"agreement", agreement_json(r.agreement)},
      {"agreement_random_configurations", agreement_json(r.random_agreement)},
      {"answers_agree", r.answers_agree()},
      {"scaling", scaling},
      {"batch", batch},
      {"speed", speed_json(r.speed)},
      {"path_solve",
       {{"waypoints", r.path_solve.waypoints},
        {"solved", r.path_solve.solved},
        {"collision_free", r.path_solve.collision_free},
        {"runs", r.path_solve.runs},
        {"median_ms", r.path_solve.median_ms},
        {"min_ms", r.path_solve.min_ms}}},
      {"machine", machine_json(r.machine, "fcl_version", r.machine.fcl_version)},
      {"settings",
       {{"quick", r.quick},
        {"seed", r.seed},
        {"repetitions", r.repetitions},
        {"env_spheres", r.env_spheres},
        {"mesh_triangles", r.mesh_triangles},
        {"robot_spheres", r.robot_spheres},
        {"robot_capsules", r.robot_capsules},
        {"sphereguard_distance_cutoff_m", r.distance_cutoff_m},
        {"total_seconds", r.total_seconds}}}};
}

nlohmann::ordered_json machine_json(const MachineInfo& machine, const char* peer_key,
                                    const std::string& peer_version) {
  return {{"cpu", machine.cpu},
          {"cores", machine.cores},
          {"compiler", machine.compiler},
          {"build", machine.build_type},
          {"isa", machine.isa},
          {peer_key, peer_version},
          {"loadavg_start", machine.loadavg_start},
          {"loadavg_end", machine.loadavg_end},
          {"clock_ghz_start", machine.clock_ghz_start},
          {"clock_ghz_end", machine.clock_ghz_end}};
}

std::string scaling_svg(const BenchReport& r) {
  LogLogPlot plot;
  plot.title = "Query time vs environment size (5 robot spheres, distance + collide)";
  plot.x_label = "environment spheres";
  plot.y_label = "time per configuration (us)";
  PlotSeries sg{"sphereguard (a)", "#1f77b4", {}};
  PlotSeries fcl{"FCL broadphase (c)", "#d62728", {}};
  for (const ScalingRow& s : r.scaling) {
    sg.points.emplace_back(static_cast<double>(s.env_spheres), s.sphereguard_us);
    if (s.fcl_measured)
      fcl.points.emplace_back(static_cast<double>(s.env_spheres), s.fcl_spheres_us);
  }
  plot.series = {sg, fcl};
  return render_loglog_svg(plot);
}

}  // namespace sphereguard::peer

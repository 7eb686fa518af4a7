#include "peer/bench_paths.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "sphereguard/core/error.hpp"

namespace sphereguard::peer {

namespace {

// Faces of the default bridge (docs/design.md section 7, scenes/bridge.yaml), metres.
constexpr double kWebFace = 0.694;   // inner web faces at y = +-0.694 (web 0.012 at +-0.70)
constexpr double kFlangeTip = 0.55;  // bottom flange y in [0.55, 0.85] (mirrored for the left)
constexpr double kFlangeTop = 0.52;  // bottom flange z in [0.50, 0.52]
constexpr double kFlangeBottom = 0.50;
constexpr double kDeckBottom = 1.10;  // deck underside; top flanges end there at |y| >= 0.55
constexpr double kDeg = M_PI / 180.0;

std::string format(const char* pattern, double a, double b = 0.0) {
  char text[128];
  std::snprintf(text, sizeof text, pattern, a, b);
  return text;
}

// The warm start of the default scene, turned about J1 towards the first target.
Eigen::VectorXd start_towards(const Vec3& target) {
  Eigen::VectorXd q(6);
  q << std::atan2(target.y(), target.x()), -10 * kDeg, 75 * kDeg, 0, 90 * kDeg, 0;
  return q;
}

// The A-F route of the default path (web, junction, flange top, tip, flange bottom) at x on the
// beam whose web is at side * 0.70.
SurfacePathSpec af_route(double x, double side) {
  SurfacePathSpec spec;
  const double w = side * kWebFace, tip = side * kFlangeTip;
  spec.corners = {{x, w, 1.06},
                  {x, w, 0.54},
                  {x, w, kFlangeTop},
                  {x, tip, kFlangeTop},
                  {x, tip, kFlangeBottom},
                  {x, side * 0.70, kFlangeBottom},
                  {x, side * 0.80, kFlangeBottom}};
  const Vec3 inward(0, -side, 0);
  spec.segment_normals = {inward, inward, Vec3::UnitZ(), inward, -Vec3::UnitZ(), -Vec3::UnitZ()};
  return spec;
}

SurfacePathSpec line(const Vec3& a, const Vec3& b, const Vec3& normal) {
  SurfacePathSpec spec;
  spec.corners = {a, b};
  spec.segment_normals = {normal};
  return spec;
}

}  // namespace

std::vector<BenchPath> random_bridge_paths(std::uint32_t seed, int waypoints) {
  if (waypoints < 2) throw InputError("bench paths: expected >= 2 waypoints per path");
  std::mt19937 rng(seed);
  auto uniform = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  std::vector<BenchPath> paths;
  auto add = [&](std::string name, SurfacePathSpec spec) {
    spec.waypoints = waypoints;
    Eigen::VectorXd start = start_towards(spec.corners.front());
    paths.push_back({std::move(name), std::move(spec), std::move(start)});
  };

  const double x1 = uniform(-0.5, 0.5), top1 = uniform(0.98, 1.06), bottom1 = uniform(0.54, 0.62);
  add(format("right web, vertical at x = %+.2f", x1),
      line({x1, kWebFace, top1}, {x1, kWebFace, bottom1}, -Vec3::UnitY()));

  const double x2 = uniform(-0.5, 0.5);
  add(format("left beam, A-F route at x = %+.2f", x2), af_route(x2, -1.0));

  const double x3 = uniform(-0.5, 0.5), dx3 = uniform(-0.3, 0.3);
  const double y3a = uniform(-0.4, -0.1), y3b = uniform(0.1, 0.4);
  add(format("deck underside, across at x = %+.2f", x3),
      line({x3, y3a, kDeckBottom}, {x3 + dx3, y3b, kDeckBottom}, -Vec3::UnitZ()));

  const double y4 = uniform(0.58, 0.82), x4 = uniform(-0.6, -0.1), len4 = uniform(0.4, 0.7);
  add(format("right flange underside, along at y = %+.2f", y4),
      line({x4, y4, kFlangeBottom}, {x4 + len4, y4, kFlangeBottom}, -Vec3::UnitZ()));

  const double z5 = uniform(0.6, 1.0), x5 = uniform(-0.6, -0.1), len5 = uniform(0.4, 0.7);
  add(format("left web, horizontal at z = %.2f", z5),
      line({x5, -kWebFace, z5}, {x5 + len5, -kWebFace, z5}, Vec3::UnitY()));

  const double x6 = uniform(-0.5, 0.5);
  add(format("right beam, A-F route at x = %+.2f", x6), af_route(x6, 1.0));
  return paths;
}

SolvedPath solve_bench_path(const PoseProblem& problem, const BenchPath& path,
                            const TrackOptions& options) {
  const std::vector<Waypoint> waypoints = make_surface_path(path.spec);
  const auto start = std::chrono::steady_clock::now();
  const TrackResult track = track_path(problem, waypoints, path.start, options);
  SolvedPath solved;
  solved.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  solved.name = path.name;
  solved.waypoints = static_cast<int>(waypoints.size());
  solved.solved = track.solved;
  solved.collision_free = track.collision_free;
  for (const WaypointResult& w : track.waypoints) {
    if (w.solved) solved.configurations.push_back(w.q);
  }
  return solved;
}

}  // namespace sphereguard::peer

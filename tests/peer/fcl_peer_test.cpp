// The FCL peer of `sphereguard bench`: FCL's mesh distances against analytic ones, the peer's
// verdicts against sphereguard's, and sphereguard's sphere clearances against FCL's exact mesh
// distances on the default bridge (the bound of peer/clearance_bound.hpp).
#include "peer/fcl_peer.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "peer/bench_paths.hpp"
#include "peer/clearance_bound.hpp"
#include "peer/svg_plot.hpp"
#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard::peer {
namespace {

Mat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

// Distance from p to the solid box (0 inside), exact.
double box_distance(const Box& box, const Vec3& p_W) {
  const Vec3 p_B = box.rotation.transpose() * (p_W - box.center);
  return (p_B.cwiseAbs() - box.half_extents).cwiseMax(0.0).norm();
}

bool inside_box(const Box& box, const Vec3& p_W) {
  const Vec3 p_B = box.rotation.transpose() * (p_W - box.center);
  return (p_B.cwiseAbs() - box.half_extents).maxCoeff() < 0.0;
}

double structure_distance(const Structure& s, const Vec3& p_W) {
  double best = std::numeric_limits<double>::infinity();
  for (const Box& b : s.boxes) best = std::min(best, box_distance(b, p_W));
  return best;
}

bool inside_structure(const Structure& s, const Vec3& p_W) {
  return std::any_of(s.boxes.begin(), s.boxes.end(),
                     [&](const Box& b) { return inside_box(b, p_W); });
}

TEST(FclMeshPeer, TwelveTrianglesPerBoxWoundOutward) {
  const Structure bridge = default_bridge_structure();
  const TriangleSoup soup = structure_triangles(bridge);
  ASSERT_EQ(soup.triangles.size(), 12 * bridge.boxes.size());
  for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
    const Box& box = bridge.boxes[t / 12];
    const auto& tri = soup.triangles[t];
    const Vec3 a = soup.vertices[tri[0]], b = soup.vertices[tri[1]], c = soup.vertices[tri[2]];
    const Vec3 normal = (b - a).cross(c - a);
    EXPECT_GT(normal.dot((a + b + c) / 3.0 - box.center), 0.0) << "triangle " << t;
  }
}

TEST(FclMeshPeer, SphereDistanceToABoxIsAnalytic) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(-1.0, 1.0), size(0.05, 0.6);
  const std::vector<double> radii = {0.05, 0.2};
  for (int trial = 0; trial < 20; ++trial) {
    Structure s;
    s.boxes.push_back({"box", Vec3(u(rng), u(rng), u(rng)), Vec3(size(rng), size(rng), size(rng)),
                       random_rotation(rng)});
    FclMeshPeer peer(s, radii, {});
    int checked = 0;
    while (checked < 50) {
      const std::vector<Vec3> p = {s.boxes[0].center + 1.5 * Vec3(u(rng), u(rng), u(rng)),
                                   s.boxes[0].center + 1.5 * Vec3(u(rng), u(rng), u(rng))};
      if (inside_box(s.boxes[0], p[0]) || inside_box(s.boxes[0], p[1])) continue;
      std::vector<double> d(2);
      const bool hit = peer.query_spheres(p, d);
      bool expect_hit = false;
      for (int i = 0; i < 2; ++i) {
        const double exact = box_distance(s.boxes[0], p[i]) - radii[i];
        if (exact > 1e-9) {
          EXPECT_NEAR(d[i], exact, 1e-9) << "trial " << trial << " sphere " << i;
        }
        expect_hit |= exact < 0.0;
        if (std::abs(exact) < 1e-9) expect_hit = hit;  // touching: either answer
      }
      EXPECT_EQ(hit, expect_hit) << "trial " << trial;
      ++checked;
    }
  }
}

TEST(FclMeshPeer, CapsuleLiesAlongLocalZCentred) {
  Structure s;
  s.boxes.push_back({"box", Vec3::Zero(), Vec3(1, 1, 1), Mat3::Identity()});
  const std::vector<CapsuleShape> capsule = {{0.05, 0.4}};
  FclMeshPeer peer(s, {}, capsule);
  std::vector<double> d(1);
  // Upright (identity): the lower cap's end is at centre - 0.2 - 0.05.
  std::vector<RigidPose> X = {{Mat3::Identity(), Vec3(0.1, 0.2, 1.0 + 0.3 + 0.25)}};
  EXPECT_FALSE(peer.query_capsules(X, d));
  EXPECT_NEAR(d[0], 0.3, 1e-6);
  // Lying along x: only the radius separates the axis from the top face.
  X[0].rotation = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()).toRotationMatrix();
  X[0].translation = Vec3(0.1, 0.2, 1.0 + 0.3 + 0.05);
  EXPECT_FALSE(peer.query_capsules(X, d));
  EXPECT_NEAR(d[0], 0.3, 1e-6);
  X[0].translation.z() = 1.0 + 0.04;
  EXPECT_TRUE(peer.query_capsules(X, d));
}

// The default bridge, its sphere set, the paper's robot spheres, and both FCL peers.
struct Bridge {
  Structure structure = default_bridge_structure();
  SpherizeResult spherized = spherize(structure, {});
  SafetyCertificate certificate = spherized.certificate;
  SphereIndex index{spherized.spheres};
  RobotModel robot = denso_vm6083();
  RobotSpheres spheres = paper_spheres(robot);
  std::vector<double> radii = [this] {
    std::vector<double> r;
    for (const RobotSphere& s : spheres.spheres) r.push_back(s.radius);
    return r;
  }();
  FclMeshPeer mesh{structure, radii, {}};
  FclSpherePeer env{index.spheres(), radii};
  KinematicsData data = make_kinematics_data(robot);

  std::vector<Vec3> centres(const Eigen::VectorXd& q) {
    std::vector<Vec3> p;
    forward_kinematics(robot, q, data);
    sphere_centres(spheres, data, p);
    return p;
  }
  std::vector<QuerySphere> bodies(const std::vector<Vec3>& p) const {
    std::vector<QuerySphere> b;
    for (std::size_t i = 0; i < p.size(); ++i) b.push_back({p[i], radii[i]});
    return b;
  }
  Eigen::VectorXd random_q(std::mt19937& rng) const {
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j) {
      q[j] = std::uniform_real_distribution<double>(robot.joints[j].min, robot.joints[j].max)(rng);
    }
    return q;
  }
};

TEST(FclPeer, VerdictsMatchSphereguardWhereClearCut) {
  Bridge b;
  ASSERT_TRUE(b.certificate.safe);
  std::mt19937 rng(7);
  const double R = b.index.radius();
  int same_geometry = 0, exact_hits = 0, exact_free = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const std::vector<Vec3> p = b.centres(b.random_q(rng));
    const std::vector<QuerySphere> bodies = b.bodies(p);
    const DistanceResult sg = distance(b.index, bodies, {10.0});
    const bool sg_hit = collide(b.index, bodies);
    std::vector<double> d_env(p.size()), d_mesh(p.size());
    const bool env_hit = b.env.query_spheres(p, d_env);
    const bool mesh_hit = b.mesh.query_spheres(p, d_mesh);

    // (a) vs (c): the same spheres, so the same answers away from contact.
    double min_abs = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (sg.bodies[i].clearance > 1e-5) {
        EXPECT_NEAR(sg.bodies[i].clearance, d_env[i], 1e-5) << "trial " << trial << " sphere " << i;
      } else if (sg.bodies[i].clearance < -1e-5) {
        EXPECT_LT(d_env[i], 0.0) << "FCL reports -1 for overlapping spheres";
      }
      min_abs = std::min(min_abs, std::abs(sg.bodies[i].clearance));
    }
    if (min_abs > 1e-4) {
      EXPECT_EQ(sg_hit, env_hit) << "trial " << trial;
      ++same_geometry;
    }

    // (a) vs (b): with every centre outside the solid, an exact contact is a sphere-set contact
    // (the certificate), and exact clearance > R leaves every environment sphere untouched.
    bool outside = true;
    for (const Vec3& c : p) outside = outside && !inside_structure(b.structure, c);
    if (!outside) continue;
    const double min_exact = *std::min_element(d_mesh.begin(), d_mesh.end());
    if (mesh_hit) {
      EXPECT_TRUE(sg_hit) << "trial " << trial << ": FCL mesh contact missed by the sphere set";
      ++exact_hits;
    } else if (min_exact > R + 1e-3) {
      EXPECT_FALSE(sg_hit) << "trial " << trial << ": exact clearance " << min_exact;
      ++exact_free;
    }
  }
  EXPECT_GT(same_geometry, 2000);
  EXPECT_GT(exact_hits, 100);  // the test must see both kinds
  EXPECT_GT(exact_free, 100);
}

// Checks every sphere of configuration q against the bound; returns how many were checked.
int check_bound(Bridge& b, const Eigen::VectorXd& q, double& max_excess) {
  const std::vector<Vec3> p = b.centres(q);
  const DistanceResult sg = distance(b.index, b.bodies(p), {10.0});
  std::vector<double> exact(p.size());
  b.mesh.query_spheres(p, exact);
  const double R = b.index.radius(), rho = certificate_covering_radius(b.certificate);
  const double tol = certificate_tolerance(b.certificate);
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // A mesh is a surface: a centre inside a box is not the bound's case, and FCL's distance of a
    // sphere that touches a triangle is not meaningful (peer/fcl_peer.hpp).
    if (inside_structure(b.structure, p[i]) || b.mesh.sphere_collides(i)) continue;
    const double D = structure_distance(b.structure, p[i]) - b.radii[i];
    EXPECT_NEAR(exact[i], D, 1e-9) << "FCL mesh vs analytic box distance, sphere " << i;
    const ClearanceInterval bound = sphere_clearance_interval(exact[i], b.radii[i], R, rho, tol);
    const double d_s = sg.bodies[i].clearance;
    EXPECT_TRUE(bound.contains(d_s))
        << "sphere " << i << ": d_s " << d_s << " not in [" << bound.lower << ", " << bound.upper
        << "], exact " << exact[i];
    max_excess = std::max(max_excess, d_s - (exact[i] - R));
    ++checked;
  }
  return checked;
}

TEST(FclPeer, SphereClearanceWithinTheBoundOfExactMeshDistance) {
  Bridge b;
  ASSERT_TRUE(b.certificate.safe);
  EXPECT_LE(certificate_covering_radius(b.certificate), b.certificate.bound_s + 1e-9);
  double max_excess = 0.0;
  int checked = 0;
  // The configurations the arm really takes: the default A-F path, solved.
  const BridgeRun run = run_bridge_job(default_scene(), {});
  for (const WaypointResult& w : run.track.waypoints) {
    if (w.solved) checked += check_bound(b, w.q, max_excess);
  }
  EXPECT_GE(checked, 5 * 80);
  // And random ones over the whole joint range.
  std::mt19937 rng(11);
  for (int trial = 0; trial < 2000; ++trial) checked += check_bound(b, b.random_q(rng), max_excess);
  EXPECT_GT(checked, 5000);
  // The sphere set's clearance is not just D - R: the covering slack shows up.
  EXPECT_GT(max_excess, 1e-3);
}

TEST(BenchPaths, SeededSixPathsOnTheSurface) {
  const Structure bridge = default_bridge_structure();
  const std::vector<BenchPath> a = random_bridge_paths(2024), b = random_bridge_paths(2024);
  const std::vector<BenchPath> c = random_bridge_paths(2025);
  ASSERT_EQ(a.size(), 6u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].name, b[k].name);
    EXPECT_EQ(a[k].spec.corners.front(), b[k].spec.corners.front());
    EXPECT_NE(a[k].spec.corners.front(), c[k].spec.corners.front());
    const std::vector<Waypoint> w = make_surface_path(a[k].spec);
    ASSERT_EQ(w.size(), 88u) << a[k].name;
    for (const Waypoint& p : w) {
      EXPECT_LT(structure_distance(bridge, p.position), 1e-9) << a[k].name;
      EXPECT_FALSE(inside_structure(bridge, p.position + 1e-3 * p.normal)) << a[k].name;
      const double off = structure_distance(bridge, p.position + 0.01 * p.normal);
      EXPECT_GT(off, 0.005) << a[k].name << " at " << p.position.transpose();  // blended corners
      EXPECT_LE(off, 0.01 + 1e-9) << a[k].name;
    }
  }
}

TEST(BenchPaths, SolvedByThePoseSolver) {
  const Scene scene = default_scene();
  const RobotSpheres spheres = paper_spheres(scene.robot.model);
  const SphereIndex env(spherize(scene.structure, {}).spheres);
  const PoseProblem problem{scene.robot.model,     spheres, env, scene.task.weights,
                            scene.task.tolerances, 1.0};
  TrackOptions track;
  int solved = 0;
  for (const BenchPath& path : random_bridge_paths(2024)) {
    const SolvedPath s = solve_bench_path(problem, path, track);
    EXPECT_EQ(s.waypoints, 88);
    EXPECT_EQ(static_cast<int>(s.configurations.size()), s.solved);
    solved += s.solved;
  }
  EXPECT_GE(solved, 6 * 88 * 3 / 4);  // most waypoints have a verified pose
}

TEST(SvgPlot, LogLogDecades) {
  LogLogPlot plot;
  plot.title = "a < b & c";
  plot.series = {{"one", "#000", {{1e3, 0.5}, {1e5, 2.0}, {0.0, 1.0}}}, {"two", "#f00", {}}};
  const std::string svg = render_loglog_svg(plot);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("a &lt; b &amp; c"), std::string::npos);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find(">3</tspan>"), std::string::npos);  // 10^3 .. 10^5 on x
  EXPECT_NE(svg.find(">5</tspan>"), std::string::npos);
  EXPECT_NE(svg.find(">-1</tspan>"), std::string::npos);  // 10^-1 .. 10^1 on y
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

}  // namespace
}  // namespace sphereguard::peer

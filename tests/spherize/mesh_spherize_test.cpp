// spherize() on triangle meshes: coplanar merging, the I-beam mesh against the primitive path,
// curved meshes, and the certificate against an independent brute-force check.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/spherize/spherize.hpp"
#include "spherize/mesh_test_shapes.hpp"

namespace sphereguard {
namespace {

using testing::bridge_with_mesh_beams;
using testing::subdivided_square;
using testing::uv_sphere;
using testing::wedge_mesh;

Structure one_mesh(TriangleMesh mesh, const std::string& name = "m") {
  Structure s;
  s.meshes.push_back({name, std::move(mesh)});
  return s;
}

void print(const char* what, const SafetyCertificate& c) {
  std::cout << "[mesh] " << what << ": " << c.sphere_count << " spheres, clearance "
            << 1e3 * c.guaranteed_clearance << " mm, faces " << c.faces.size() << ", edges "
            << c.edges.size() << ", vertices " << c.vertices.size() << "\n";
}

TEST(MeshSpherize, SubdividedSquareIsOneFaceWithoutInnerEdges) {
  const SpherizeResult result = spherize(one_mesh(subdivided_square(1.0, 16)), SpherizeOptions{});
  const SafetyCertificate& c = result.certificate;
  print("square 16x16", c);
  // One face entry for the square, one (empty, so absent) curved entry; the edges entry holds
  // only the boundary: 4 sides of 16 mesh edges.
  ASSERT_EQ(c.faces.size(), 1u);
  EXPECT_NE(c.faces[0].label.find("1 rectangle"), std::string::npos) << c.faces[0].label;
  ASSERT_EQ(c.edges.size(), 1u);
  EXPECT_NE(c.edges[0].label.find("(64 elements"), std::string::npos) << c.edges[0].label;
  ASSERT_EQ(c.vertices.size(), 1u);
  EXPECT_NE(c.vertices[0].label.find("(64 elements"), std::string::npos) << c.vertices[0].label;
  EXPECT_TRUE(c.safe);
  // The same lattice as a 1 m x 1 m box face: the count is the fitted lattice's, no extra.
  Structure plate;
  PlateSpec spec;
  spec.size_x = spec.size_y = 1.0;
  spec.thickness = 0.01;
  add_plate(plate, spec);
  const SpherizeResult box = spherize(plate, SpherizeOptions{});
  print("1 m plate", box.certificate);
  EXPECT_GE(c.guaranteed_clearance, box.certificate.guaranteed_clearance - 1e-7);
}

// A 0.2 m cube [-0.2, 0]^3 with a needle the reader collapsed to the line (0, 0, 0) -> (4, 4, 0)
// (its middle vertex at (2, 2, 0)): the needle is refused. Negative control: with the collapsed
// triangle forgotten, as the reader did before, the rest is certified SAFE while a free robot
// sphere 3 cm above the needle's line is 14 mm into the safety distance.
TEST(MeshSpherize, ACollapsedNeedleIsRefusedNotDropped) {
  TriangleMesh mesh;
  for (int k = 0; k < 8; ++k) {
    mesh.vertices.push_back(Vec3(k & 1 ? 0.0 : -0.2, k & 2 ? 0.0 : -0.2, k & 4 ? 0.0 : -0.2));
  }
  mesh.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                    {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  mesh.vertices.push_back(Vec3(4, 4, 0));
  mesh.vertices.push_back(Vec3(2, 2, 0));
  mesh.collapsed.push_back({{7, 8, 9}, 13});
  mesh.file_rounding = std::sqrt(3.0) * std::ldexp(4.0, -21);
  try {
    (void)spherize(one_mesh(mesh), SpherizeOptions{});
    ADD_FAILURE() << "the needle was dropped";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 13 has no area as read"), std::string::npos)
        << e.what();
  }
  mesh.collapsed.clear();
  const SpherizeResult forgotten = spherize(one_mesh(mesh), SpherizeOptions{});
  const SafetyCertificate& c = forgotten.certificate;
  ASSERT_TRUE(c.safe) << c.guaranteed_clearance;
  const Vec3 probe(2.0, 2.0, 0.03);
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < forgotten.spheres.size(); ++i) {
    nearest = std::min(nearest, (forgotten.spheres.center(i) - probe).norm());
  }
  EXPECT_GT(nearest, c.env_radius + c.robot_radius);  // the robot sphere touches none ...
  EXPECT_LT(0.03 - c.robot_radius, c.safety);         // ... but is closer than Ds to the needle
}

TEST(MeshSpherize, OneLargeTriangleIsCoveredInFewRounds) {
  // A 3 m triangle (its vertices as a binary STL stores them) needs hundreds of centres between
  // its boundary points and its inner lattice: one a round (the first failing point of each
  // element) ran out of rounds and left it at -9.8 mm; every failing point of a round gets its
  // centre now.
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(double{0.9f}, double{2.4f}, 0)};
  mesh.triangles = {{0, 1, 2}};
  const SafetyCertificate c = spherize(one_mesh(mesh), SpherizeOptions{}).certificate;
  EXPECT_TRUE(c.safe) << 1e3 * c.guaranteed_clearance << " mm";
  EXPECT_GE(c.guaranteed_clearance, SpherizeOptions{}.safety);
}

TEST(MeshSpherize, ProgressReportsEachStageAndChangesNothing) {
  // The 3 m triangle above needs refinement rounds: placement, the rounds in order, the final
  // measure; the centres the rounds report add up to the set; the set is the one without progress.
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(double{0.9f}, double{2.4f}, 0)};
  mesh.triangles = {{0, 1, 2}};
  const SpherizeResult quiet = spherize(one_mesh(mesh), SpherizeOptions{});
  SpherizeOptions options;
  std::vector<std::string> lines;
  options.progress = [&lines](const std::string& line) { lines.push_back(line); };
  const SpherizeResult told = spherize(one_mesh(mesh), options);
  ASSERT_EQ(told.spheres.size(), quiet.spheres.size());
  for (std::size_t i = 0; i < told.spheres.size(); ++i)
    ASSERT_EQ(told.spheres.center(i), quiet.spheres.center(i)) << i;
  ASSERT_GE(lines.size(), 3u);
  std::size_t placed = 0, added = 0;
  ASSERT_EQ(
      std::sscanf(lines.front().c_str(), "mesh certificate: 1 meshes, 1 triangles, %zu", &placed),
      1)
      << lines.front();
  for (std::size_t k = 1; k + 1 < lines.size(); ++k) {
    const std::string head = "mesh certificate round " + std::to_string(k) + ": ";
    ASSERT_EQ(lines[k].rfind(head, 0), 0u) << lines[k];
    const std::size_t at = lines[k].find("target, ");
    ASSERT_NE(at, std::string::npos) << lines[k];
    added += std::stoul(lines[k].substr(at + 8));
  }
  EXPECT_EQ(lines.back().rfind("mesh certificate: final measure of ", 0), 0u) << lines.back();
  EXPECT_GT(added, 0u);
  EXPECT_EQ(placed + added, told.spheres.size());
}

TEST(MeshSpherize, FileRoundingLowersTheMeshCertificate) {
  // The reader's float rounding of a file's vertices (TriangleMesh::file_rounding) moves the real
  // surface by up to that much: every mesh feature's clearance is lowered by it. At 50 mm (more
  // than the placement can make up) the same spheres are certified 50 mm lower: unsafe.
  TriangleMesh mesh = subdivided_square(1.0, 4);
  const SafetyCertificate exact = spherize(one_mesh(mesh), SpherizeOptions{}).certificate;
  ASSERT_TRUE(exact.safe);
  mesh.file_rounding = 0.05;
  const SpherizeResult rounded = spherize(one_mesh(mesh), SpherizeOptions{});
  EXPECT_EQ(rounded.certificate.sphere_count, exact.sphere_count);
  EXPECT_NEAR(rounded.certificate.guaranteed_clearance, exact.guaranteed_clearance - 0.05, 1e-12);
  EXPECT_FALSE(rounded.certificate.safe);
  ASSERT_FALSE(rounded.certificate.faces.empty());
  EXPECT_NE(rounded.certificate.faces[0].label.find("file rounding 50 mm"), std::string::npos)
      << rounded.certificate.faces[0].label;
  EXPECT_EQ(rounded.certificate.faces[0].file_rounding, 0.05);
  // The refusal says that spacing cannot help: the rounding alone made it unsafe.
  EXPECT_TRUE(unsafe_by_file_rounding(rounded.certificate));
  EXPECT_NE(unsafe_reason(rounded.certificate).find("no spacing can make that up"),
            std::string::npos)
      << unsafe_reason(rounded.certificate);
  // Negative controls: a spacing too wide is unsafe without rounding, or with it as well.
  SpherizeOptions wide;
  wide.spacing = 0.12;
  mesh.file_rounding = 0.0;
  const SafetyCertificate sparse = spherize(one_mesh(mesh), wide).certificate;
  ASSERT_FALSE(sparse.safe);
  EXPECT_FALSE(unsafe_by_file_rounding(sparse));
  EXPECT_EQ(unsafe_reason(sparse).find("no spacing"), std::string::npos) << unsafe_reason(sparse);
  mesh.file_rounding = 0.001;
  const SafetyCertificate both = spherize(one_mesh(mesh), wide).certificate;
  ASSERT_FALSE(both.safe);
  EXPECT_FALSE(unsafe_by_file_rounding(both));
  EXPECT_FALSE(unsafe_by_file_rounding(exact));
}

TEST(MeshSpherize, IBeamMeshIsAsGoodAsThePrimitives) {
  const SpherizeResult primitive = spherize(default_bridge_structure(), SpherizeOptions{});
  const SpherizeResult mesh = spherize(bridge_with_mesh_beams(true), SpherizeOptions{});
  print("primitive bridge", primitive.certificate);
  print("mesh beams", mesh.certificate);
  EXPECT_TRUE(mesh.certificate.safe);
  // Equal up to the float32 coordinates of the STL (a few 1e-8 m).
  EXPECT_GE(mesh.certificate.guaranteed_clearance,
            primitive.certificate.guaranteed_clearance - 1e-7);
  // The beam-deck contacts are not buried across a mesh and a box, so the mesh path keeps the
  // lattices there (inside the union: harmless, just more spheres).
  EXPECT_GE(mesh.certificate.sphere_count, primitive.certificate.sphere_count);
  // Every mesh face of the beams is a rectangle or an I (3 rectangles), as the boxes' faces.
  std::size_t beam_faces = 0;
  for (const auto& f : mesh.certificate.faces) {
    if (f.label.rfind("beam_", 0) != 0) continue;
    ++beam_faces;
    EXPECT_TRUE(f.label.find("1 rectangle") != std::string::npos ||
                f.label.find("3 rectangle") != std::string::npos)
        << f.label;
  }
  EXPECT_EQ(beam_faces, 28u);  // 12 long faces and 2 I-shaped ends per beam
}

TEST(MeshSpherize, OneBeamMeshGetsThePrimitiveLattices) {
  Structure primitive;
  IBeamSpec spec;
  spec.name = "b";
  add_ibeam(primitive, spec);
  const SpherizeResult p = spherize(primitive, SpherizeOptions{});
  const SpherizeResult m =
      spherize(one_mesh(testing::example_ibeam_mesh(), "b"), SpherizeOptions{});
  print("one beam, boxes", p.certificate);
  print("one beam, mesh", m.certificate);
  EXPECT_EQ(m.certificate.sphere_count, p.certificate.sphere_count);
  EXPECT_NEAR(m.certificate.guaranteed_clearance, p.certificate.guaranteed_clearance, 1e-7);
  // No centre was needed beyond the lattices: the count equality says so too.
  for (const auto& f : m.certificate.faces) {
    EXPECT_LE(f.covering_radius, p.certificate.bound_s) << f.label;
  }
}

// ---- an independent check on a curved mesh: probes against the exact polyhedron -------------

// Distance from p to the closed triangle abc: the minimum over its interior (plane projection
// when it falls inside) and its three edges (clamped segment projection).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a).normalized();
  const Vec3 q = p - n.dot(p - a) * n;
  const Vec3 corners[3] = {a, b, c};
  bool inside = true;
  for (int k = 0; k < 3; ++k) {
    const Vec3 &u = corners[k], &v = corners[(k + 1) % 3];
    inside = inside && (v - u).cross(q - u).dot(n) >= 0.0;
  }
  if (inside) return std::abs(n.dot(p - a));
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const Vec3 &u = corners[k], &v = corners[(k + 1) % 3];
    const double t = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - (u + t * (v - u))).norm());
  }
  return best;
}

double triangle_distance(const TriangleMesh& mesh, std::size_t t, const Vec3& p) {
  const auto& tri = mesh.triangles[t];
  return point_triangle_distance(p, mesh.vertices[tri[0]], mesh.vertices[tri[1]],
                                 mesh.vertices[tri[2]]);
}

double mesh_distance(const TriangleMesh& mesh, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    best = std::min(best, triangle_distance(mesh, t, p));
  return best;
}

// The triangles that can be nearest to some point of the segment ab (brute force, exactly culled):
// with m its midpoint and h its half length, any point s of it has d(s) <= d(m) + h, and a
// triangle inside the ball (c, r) is at least |m - c| - h - r from s.
std::vector<std::size_t> triangles_near_segment(const TriangleMesh& mesh, const Vec3& a,
                                                const Vec3& b) {
  const Vec3 m = 0.5 * (a + b);
  const double h = 0.5 * (b - a).norm(), reach = mesh_distance(mesh, m) + h;
  std::vector<std::size_t> near;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3 c = (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0;
    double r = 0.0;
    for (const auto v : tri) r = std::max(r, (mesh.vertices[v] - c).norm());
    if ((m - c).norm() - h - r <= reach) near.push_back(t);
  }
  return near;
}

TEST(MeshSpherize, PointTriangleDistanceMatchesSampling) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), w(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3 p(u(rng), u(rng), u(rng));
    double sampled = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 200; ++i) {
      for (int j = 0; i + j <= 200; ++j) {
        sampled =
            std::min(sampled, (p - (a + (i / 200.0) * (b - a) + (j / 200.0) * (c - a))).norm());
      }
    }
    const double exact = point_triangle_distance(p, a, b, c);
    EXPECT_LE(exact, sampled + 1e-12);
    EXPECT_GE(exact, sampled - 2.0 * ((b - a).norm() + (c - a).norm()) / 200.0);
  }
}

// Probe outcome: the smallest clearance along an approach to `target` from 0.2 m along `dir`,
// up to the first sphere contact; nullopt if the start already touches a sphere.
struct ProbeRun {
  bool valid = false, untouched = false;
  double clearance = 0.0;
};

ProbeRun run_probe(const TriangleMesh& mesh, const std::vector<Vec3>& centres, double rho,
                   double robot_radius, const Vec3& target, const Vec3& dir) {
  ProbeRun out;
  const Vec3 p0 = target + 0.2 * dir, d = -0.2 * dir;
  if (!(mesh_distance(mesh, p0) > robot_radius)) return out;
  double first = 2.0;
  for (const Vec3& e : centres) {
    const Vec3 m = p0 - e;
    const double qa = d.squaredNorm(), qb = m.dot(d), qc = m.squaredNorm() - rho * rho;
    if (qc <= 0.0) return out;
    const double disc = qb * qb - qa * qc;
    if (qb < 0.0 && disc >= 0.0) first = std::min(first, (-qb - std::sqrt(disc)) / qa);
  }
  out.valid = true;
  out.untouched = first > 1.0;
  const double end = std::min(first, 1.0);
  out.clearance = std::numeric_limits<double>::infinity();
  // The approach nears the surface at its end: sample the last 30 % densely, and the end.
  const std::vector<std::size_t> near =
      triangles_near_segment(mesh, p0 + 0.7 * end * d, p0 + end * d);
  for (int i = 0; i <= 60; ++i) {
    const Vec3 p = p0 + end * (0.7 + 0.3 * i / 60.0) * d;
    for (const std::size_t t : near)
      out.clearance = std::min(out.clearance, triangle_distance(mesh, t, p) - robot_radius);
  }
  return out;
}

// Sanitizer builds run a quarter of the curved-mesh probes (the same checks on fewer samples), so
// the test stays inside ctest's time limit there.
#ifdef SPHEREGUARD_SANITIZED
constexpr int kCurvedProbes = 300, kClimbSeeds = 3;
#else
constexpr int kCurvedProbes = 1200, kClimbSeeds = 12;
#endif

// Probes of a mesh's certificate: random points of random triangles approached along the normal
// or up to 80 deg off it, then a hill climb of the worst normal approaches (the target moved
// within its triangle's plane).
struct MeshProbes {
  std::size_t valid = 0, untouched = 0;
  double worst = std::numeric_limits<double>::infinity();  // smallest clearance reached (m)
};

MeshProbes probe_mesh(const TriangleMesh& mesh, const SpherizeResult& result, unsigned seed) {
  const SafetyCertificate& c = result.certificate;
  std::vector<Vec3> centres;
  for (std::size_t i = 0; i < result.spheres.size(); ++i)
    centres.push_back(result.spheres.center(i));
  const double rho = c.env_radius + c.robot_radius;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, mesh.triangles.size() - 1);
  struct Seed {
    double clearance;
    Vec3 target, normal;
  };
  std::vector<Seed> seeds;
  MeshProbes out;
  for (int probe = 0; probe < kCurvedProbes; ++probe) {
    const auto& t = mesh.triangles[pick(rng)];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &cc = mesh.vertices[t[2]];
    double x = unit(rng), y = unit(rng);
    if (x + y > 1.0) x = 1.0 - x, y = 1.0 - y;
    const Vec3 target = a + x * (b - a) + y * (cc - a);
    const Vec3 n = (b - a).cross(cc - a).normalized();
    const Vec3 side = n.unitOrthogonal(), other = n.cross(side);
    const double theta = probe % 2 ? 80.0 * M_PI / 180.0 * unit(rng) : 0.0;
    const double phi = 2 * M_PI * unit(rng);
    const Vec3 dir =
        std::cos(theta) * n + std::sin(theta) * (std::cos(phi) * side + std::sin(phi) * other);
    const ProbeRun run = run_probe(mesh, centres, rho, c.robot_radius, target, dir);
    if (!run.valid) continue;
    ++out.valid;
    out.untouched += run.untouched;
    out.worst = std::min(out.worst, run.clearance);
    if (theta == 0.0) seeds.push_back({run.clearance, target, n});
  }
  std::sort(seeds.begin(), seeds.end(),
            [](const Seed& a, const Seed& b) { return a.clearance < b.clearance; });
  seeds.resize(std::min<std::size_t>(seeds.size(), kClimbSeeds));
  for (Seed& s : seeds) {
    for (int it = 0; it < 80; ++it) {
      const double sigma = 5e-3 * std::pow(1e-2, it / 80.0);
      const Vec3 side = s.normal.unitOrthogonal(), other = s.normal.cross(side);
      const Vec3 target = s.target + sigma * gauss(rng) * side + sigma * gauss(rng) * other;
      if (mesh_distance(mesh, target) > 1e-9) continue;  // left the triangle's plane
      const ProbeRun run = run_probe(mesh, centres, rho, c.robot_radius, target, s.normal);
      if (!run.valid) continue;
      out.untouched += run.untouched;
      out.worst = std::min(out.worst, run.clearance);
      if (run.clearance < s.clearance) s.clearance = run.clearance, s.target = target;
    }
  }
  return out;
}

TEST(MeshSpherize, CurvedMeshCertificateHoldsAgainstProbes) {
  // A UV sphere of radius 0.25 m (16 rings: 480 triangles, every edge a shallow crease).
  const TriangleMesh mesh = uv_sphere(Vec3(0.1, -0.2, 0.3), 0.25, 16);
  const SpherizeResult result = spherize(one_mesh(mesh), SpherizeOptions{});
  const SafetyCertificate& c = result.certificate;
  print("uv sphere r 0.25, 16 rings", c);
  ASSERT_TRUE(c.safe);
  const MeshProbes probes = probe_mesh(mesh, result, 17);
  std::cout << "[mesh] curved probes: " << probes.valid << " valid, worst clearance "
            << 1e3 * probes.worst << " mm; certificate " << 1e3 * c.guaranteed_clearance << " mm\n";
  EXPECT_GT(probes.valid, static_cast<std::size_t>(kCurvedProbes) * 5 / 6);
  EXPECT_EQ(probes.untouched, 0u);
  // Samples only overestimate the path's minimum: a sample below the certificate refutes it.
  EXPECT_GE(probes.worst, c.guaranteed_clearance - 1e-9);
  EXPECT_LE(probes.worst, c.guaranteed_clearance + 3e-3);  // and the probes get near it
}

// A bar of `size` (m) from the origin, turned by R and moved by t: 8 corners, 12 triangles (each
// face two), so its long faces are slivers.
TriangleMesh bar_mesh(const Vec3& size, const Eigen::Matrix3d& R, const Vec3& t) {
  TriangleMesh mesh;
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner(k & 1 ? size.x() : 0.0, k & 2 ? size.y() : 0.0, k & 4 ? size.z() : 0.0);
    mesh.vertices.push_back(R * corner + t);
  }
  // Outward-facing quads of the bar (corner bits x, y, z), two triangles each.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.push_back({static_cast<std::uint32_t>(q[0]), static_cast<std::uint32_t>(q[1]),
                              static_cast<std::uint32_t>(q[2])});
    mesh.triangles.push_back({static_cast<std::uint32_t>(q[0]), static_cast<std::uint32_t>(q[2]),
                              static_cast<std::uint32_t>(q[3])});
  }
  return mesh;
}

TEST(MeshSpherize, SliverTrianglesAreCertifiedAndHoldAgainstProbes) {
  // A 1.5 m x 1 cm x 1 cm bar of 12 triangles (its long faces are slivers 150 times longer than
  // wide), turned and moved at random: the face pieces are cut across their length.
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), offset(-50.0, 50.0);
  for (int trial = 0; trial < 2; ++trial) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(angle(rng), Vec3::UnitZ()) *
                               Eigen::AngleAxisd(angle(rng), Vec3::UnitY()) *
                               Eigen::AngleAxisd(angle(rng), Vec3::UnitX()))
                                  .toRotationMatrix();
    const Vec3 t(offset(rng), offset(rng), offset(rng));
    const TriangleMesh mesh = bar_mesh(Vec3(1.5, 0.01, 0.01), R, t);
    const SpherizeResult result = spherize(one_mesh(mesh), SpherizeOptions{});
    print("sliver bar", result.certificate);
    ASSERT_TRUE(result.certificate.safe);
    const MeshProbes probes = probe_mesh(mesh, result, 29 + trial);
    EXPECT_GT(probes.valid, static_cast<std::size_t>(kCurvedProbes) / 2);
    EXPECT_EQ(probes.untouched, 0u);
    EXPECT_GE(probes.worst, result.certificate.guaranteed_clearance - 1e-9) << trial;
    if (trial > 0) continue;
    // Negative control: every third sphere taken away, the probes find the certificate broken.
    SpherizeResult thinned = result;
    thinned.spheres = SphereSet(result.spheres.radius(), result.spheres.origin());
    for (std::size_t i = 0; i < result.spheres.size(); ++i) {
      if (i % 3 != 1) thinned.spheres.add(result.spheres.center(i));
    }
    EXPECT_LT(probe_mesh(mesh, thinned, 29).worst, result.certificate.guaranteed_clearance);
  }
}

TEST(MeshSpherize, LongSliverFacesAreCertifiedLikeThePrimitive) {
  // A 30 m x 0.3 m x 2 cm bar of 12 triangles (faces of 1,500:1 and 100:1), turned and moved at
  // random: certified at the primitive box's clearance (its faces get the same lattices), every
  // probe at least that far. The face pieces are cut across their length and searched in parallel
  // parts; the nearly flat diagonals' caps lie along the face normals.
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), offset(-500.0, 500.0);
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(angle(rng), Vec3::UnitZ()) * Eigen::AngleAxisd(angle(rng), Vec3::UnitY()) *
       Eigen::AngleAxisd(angle(rng), Vec3::UnitX()))
          .toRotationMatrix();
  const Vec3 t(offset(rng), offset(rng), offset(rng));
  const Vec3 size(30.0, 0.3, 0.02);
  const TriangleMesh mesh = bar_mesh(size, R, t);
  const SpherizeResult result = spherize(one_mesh(mesh), SpherizeOptions{});
  print("30 m bar", result.certificate);
  ASSERT_TRUE(result.certificate.safe);
  Structure box;
  Box b;
  b.name = "bar";
  b.rotation = R;
  b.center = R * (0.5 * size) + t;
  b.half_extents = 0.5 * size;
  box.boxes.push_back(b);
  const SpherizeResult primitive = spherize(box, SpherizeOptions{});
  print("30 m box", primitive.certificate);
  EXPECT_GE(result.certificate.guaranteed_clearance,
            primitive.certificate.guaranteed_clearance - 1e-6);
  EXPECT_EQ(result.certificate.sphere_count, primitive.certificate.sphere_count);  // no refinement
  const MeshProbes probes = probe_mesh(mesh, result, 37);
  EXPECT_GT(probes.valid, static_cast<std::size_t>(kCurvedProbes) / 2);
  EXPECT_EQ(probes.untouched, 0u);
  EXPECT_GE(probes.worst, result.certificate.guaranteed_clearance - 1e-9);
  // Negative control: every third sphere taken away, the probes find the certificate broken.
  SpherizeResult thinned = result;
  thinned.spheres = SphereSet(result.spheres.radius(), result.spheres.origin());
  for (std::size_t i = 0; i < result.spheres.size(); ++i) {
    if (i % 3 != 1) thinned.spheres.add(result.spheres.center(i));
  }
  EXPECT_LT(probe_mesh(mesh, thinned, 37).worst, result.certificate.guaranteed_clearance);
}

TEST(MeshSpherize, FinerCurvedMeshCentresLieOnTheSurface) {
  // 24 rings: facets below the face spacing, so the Poisson sample and the refinement place
  // the centres; each must lie on the real surface and the set must prove Ds.
  const TriangleMesh mesh = uv_sphere(Vec3(0.0, 0.0, 0.5), 0.25, 24);
  const SpherizeResult result = spherize(one_mesh(mesh), SpherizeOptions{});
  print("uv sphere r 0.25, 24 rings", result.certificate);
  EXPECT_TRUE(result.certificate.safe);
  EXPECT_GE(result.certificate.guaranteed_clearance, 0.006);
  for (std::size_t i = 0; i < result.spheres.size(); ++i) {
    ASSERT_LT(mesh_distance(mesh, result.spheres.center(i)), 1e-6) << "centre " << i;
  }
  // A wider spacing than the rule allows is refined only to what it aims for: not proven safe.
  SpherizeOptions wide;
  wide.spacing = 0.09;
  const SpherizeResult unsafe = spherize(one_mesh(mesh), wide);
  print("same, spacing 0.09 m", unsafe.certificate);
  EXPECT_FALSE(unsafe.certificate.safe);
  EXPECT_LT(unsafe.certificate.sphere_count, result.certificate.sphere_count);
}

TEST(MeshSpherize, AnotherMeshLowersNoCertificate) {
  // Regression (found by the randomized property test): a curved mesh whose vertices need
  // refinement, then a wedge with large triangles. The curved mesh's failing vertex values (stale
  // once refinement adds a centre there) entered the sampled minima, the wedge's faces were
  // accepted against them with their coarse root bound and never measured again: the pair was
  // certified unsafe although each mesh alone is safe (and the probe finds >= 5 mm on the pair).
  SpherizeOptions options;
  options.env_radius = 0.0231879;
  options.robot_radius = 0.0559009;
  options.safety = 0.0046782;
  options.layout = Layout::kSquare;
  Structure both;
  both.meshes.push_back({"sphere", uv_sphere(Vec3::Zero(), 0.1578, 11)});
  TriangleMesh wedge = wedge_mesh(18.013895 * M_PI / 180.0, 0.228, 0.066);
  transform_mesh(wedge, Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix(),
                 Vec3(0.10, 0.05, 0.12), 1.0);
  both.meshes.push_back({"wedge", wedge});
  for (const MeshSolid& m : both.meshes) {
    const SafetyCertificate c = spherize(one_mesh(m.mesh, m.name), options).certificate;
    print(m.name.c_str(), c);
    EXPECT_TRUE(c.safe) << m.name;
  }
  const SafetyCertificate c = spherize(both, options).certificate;
  print("sphere + wedge", c);
  // Before the fix: -3.62 mm, unsafe. The pair refines differently from either mesh alone, so its
  // figure need not equal theirs; it must prove Ds.
  EXPECT_TRUE(c.safe) << unsafe_reason(c);
  EXPECT_GE(c.guaranteed_clearance, options.safety);
}

TEST(MeshSpherize, RejectsInvalidMeshes) {
  TriangleMesh bad = subdivided_square(1.0, 2);
  bad.vertices[3].x() = std::nan("");
  EXPECT_THROW(spherize(one_mesh(bad), SpherizeOptions{}), InputError);
  TriangleMesh flat = subdivided_square(1.0, 2);
  flat.triangles.push_back({0, 0, 1});
  EXPECT_THROW(spherize(one_mesh(flat), SpherizeOptions{}), InputError);
  EXPECT_THROW(spherize(one_mesh(TriangleMesh{}), SpherizeOptions{}), InputError);
}

}  // namespace
}  // namespace sphereguard

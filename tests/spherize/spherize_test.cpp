// spherize(): the default bridge's sphere set and its certificate, checked against the boxes.
#include "sphereguard/spherize/spherize.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/spherize/exposed_faces.hpp"

namespace sphereguard {
namespace {

// Distance from p to the closed box (0 inside) and the signed depth (negative inside).
double box_distance(const Box& box, const Vec3& p) {
  const Vec3 local = box.rotation.transpose() * (p - box.center);
  const Vec3 excess = (local.cwiseAbs() - box.half_extents).cwiseMax(0.0);
  return excess.norm();
}
double box_depth(const Box& box, const Vec3& p) {  // > 0: strictly inside by that much
  const Vec3 local = box.rotation.transpose() * (p - box.center);
  return (box.half_extents - local.cwiseAbs()).minCoeff();
}
double union_distance(const Structure& s, const Vec3& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const Box& box : s.boxes) d = std::min(d, box_distance(box, p));
  return d;
}

// A point on the union's surface has a direction (of 26 axis/diagonal ones) leading straight out.
bool has_exterior_direction(const Structure& s, const Vec3& p, double step) {
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      for (int k = -1; k <= 1; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        const Vec3 q = p + step * Vec3(i, j, k).normalized();
        if (union_distance(s, q) > 0.1 * step) return true;
      }
    }
  }
  return false;
}

SpherizeResult default_set(Layout layout = Layout::kHex, double spacing = 0.0) {
  SpherizeOptions options;
  options.layout = layout;
  options.spacing = spacing;
  return spherize(default_bridge_structure(), options);
}

TEST(Spherize, DefaultBridgeIsCertifiedSafe) {
  const SpherizeResult result = default_set();
  const SafetyCertificate& c = result.certificate;
  EXPECT_TRUE(c.safe);
  EXPECT_GE(c.guaranteed_clearance, 0.006);
  EXPECT_DOUBLE_EQ(c.env_radius, 0.02);
  EXPECT_DOUBLE_EQ(c.robot_radius, 0.044);
  EXPECT_DOUBLE_EQ(c.safety, 0.006);
  EXPECT_EQ(c.layout, Layout::kHex);
  EXPECT_NEAR(c.bound_s, 0.03995, 1e-4);
  EXPECT_LE(c.max_face_covering_radius, c.bound_s);
  EXPECT_LE(c.max_edge_covering_radius, c.bound_s);
  EXPECT_LT(c.max_vertex_offset, 1e-6);  // float rounding of the vertex centres only
  EXPECT_NEAR(result.spheres.radius(), 0.02, 1e-15);
  // Not wastefully far below the bound either: the fit aims at s less 0.1 %.
  EXPECT_GT(c.max_face_covering_radius, 0.99 * c.bound_s);
}

TEST(Spherize, CertificateCountsAreConsistent) {
  const Structure bridge = default_bridge_structure();
  const SpherizeResult result = spherize(bridge, SpherizeOptions{});
  const SafetyCertificate& c = result.certificate;
  const std::size_t rects = exposed_rectangles(bridge).size();
  EXPECT_EQ(c.sphere_count, result.spheres.size());
  EXPECT_EQ(c.faces.size(), rects);
  EXPECT_EQ(c.edges.size(), 4 * rects);
  EXPECT_EQ(c.vertices.size(), 4 * rects);
  // The summary values are the extremes of the per-feature lists.
  double face = 0, edge = 0, vertex = 0, clearance = std::numeric_limits<double>::infinity();
  for (const auto& f : c.faces) face = std::max(face, f.covering_radius);
  for (const auto& f : c.edges) edge = std::max(edge, f.covering_radius);
  for (const auto& f : c.vertices) vertex = std::max(vertex, f.covering_radius);
  for (const auto* list : {&c.faces, &c.edges, &c.vertices}) {
    for (const auto& f : *list) {
      clearance = std::min(clearance, f.clearance);
      EXPECT_FALSE(f.label.empty());
      EXPECT_LT(f.off_surface, 1e-6) << f.label;
    }
  }
  EXPECT_DOUBLE_EQ(c.max_face_covering_radius, face);
  EXPECT_DOUBLE_EQ(c.max_edge_covering_radius, edge);
  EXPECT_DOUBLE_EQ(c.max_vertex_offset, vertex);
  EXPECT_DOUBLE_EQ(c.guaranteed_clearance, clearance);
  // The face clearance follows the rule from the worst covering radius (float offsets aside).
  EXPECT_NEAR(c.guaranteed_clearance, guaranteed_clearance(0.02, 0.044, face), 1e-6);
  EXPECT_EQ(c.safe, c.guaranteed_clearance >= c.safety);
}

TEST(Spherize, EveryCentreLiesOnTheRealSurface) {
  const Structure bridge = default_bridge_structure();
  const SpherizeResult result = spherize(bridge, SpherizeOptions{});
  const SphereSet& set = result.spheres;
  ASSERT_GT(set.size(), 1000u);
  for (std::size_t i = 0; i < set.size(); ++i) {
    const Vec3 e = set.center(i);
    // On the closed union (float rounding of ~1e-7 m aside) and inside no box.
    ASSERT_LT(union_distance(bridge, e), 2e-7) << "centre " << i << " " << e.transpose();
    for (const Box& box : bridge.boxes) {
      ASSERT_LT(box_depth(box, e), 2e-7) << "centre " << i << " inside " << box.name;
    }
    // Not on a buried face: some direction leads straight out of the solid.
    ASSERT_TRUE(has_exterior_direction(bridge, e, 1e-4)) << "centre " << i << " " << e.transpose();
  }
}

TEST(Spherize, NoCentreOnABuriedContact) {
  const SpherizeResult result = default_set();
  const SphereSet& set = result.spheres;
  std::size_t on_web_edge = 0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const Vec3 e = set.center(i);
    // The end faces (x = +-1) run across the contacts: their centres there are on the surface.
    if (std::abs(e.x()) > 1.0 - 1e-6) continue;
    for (const double y_web : {-0.70, 0.70}) {
      const double dy = std::abs(e.y() - y_web);
      for (const double z : {0.52, 1.08}) {  // web / flange contacts
        if (std::abs(e.z() - z) < 1e-6) {
          EXPECT_FALSE(dy < 0.006 - 1e-6)
              << "centre inside the web/flange contact " << e.transpose();
          if (std::abs(dy - 0.006) < 1e-6) ++on_web_edge;
        }
      }
      // Top flange / deck contact.
      if (std::abs(e.z() - 1.10) < 1e-6) {
        EXPECT_FALSE(dy < 0.15 - 1e-6) << "centre inside the flange/deck contact " << e.transpose();
      }
    }
  }
  // The concave web/flange junction lines do carry centres (4 lines per beam).
  EXPECT_GE(on_web_edge, 8u * 20u);
}

TEST(Spherize, CentresAreNotDuplicated) {
  const SpherizeResult result = default_set();
  const SphereSet& set = result.spheres;
  std::vector<std::array<float, 3>> points(set.size());
  for (std::size_t i = 0; i < set.size(); ++i) points[i] = {set.x()[i], set.y()[i], set.z()[i]};
  std::sort(points.begin(), points.end());
  // Shared corner and edge centres of neighbouring faces are merged into one.
  std::size_t near_pairs = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size() && points[j][0] - points[i][0] < 1e-6; ++j) {
      const double d = std::hypot(points[j][0] - points[i][0], points[j][1] - points[i][1],
                                  points[j][2] - points[i][2]);
      if (d < 1e-6) ++near_pairs;
    }
  }
  EXPECT_EQ(near_pairs, 0u);
}

TEST(Spherize, SquareLayoutNeedsMoreSpheresThanHex) {
  const SpherizeResult hex = default_set(Layout::kHex);
  const SpherizeResult square = default_set(Layout::kSquare);
  EXPECT_TRUE(square.certificate.safe);
  EXPECT_EQ(square.certificate.layout, Layout::kSquare);
  EXPECT_GT(square.spheres.size(), hex.spheres.size());
  EXPECT_NEAR(square.certificate.spacing, std::sqrt(2.0) * square.certificate.bound_s * (1 - 1e-3),
              1e-12);
  EXPECT_NEAR(hex.certificate.spacing, std::sqrt(3.0) * hex.certificate.bound_s * (1 - 1e-3),
              1e-12);
}

TEST(Spherize, PaperSquareGridAt8cmIsUnsafe) {
  // The paper's Eq. 3: its line spacing d = 0.08 m laid on a square grid. Faces of 2.0 m, 2.4 m and
  // 0.56 m fit 0.08 exactly, so their cells have covering radius 0.08 / sqrt(2).
  const SpherizeResult paper = default_set(Layout::kSquare, 0.08);
  const SafetyCertificate& c = paper.certificate;
  EXPECT_FALSE(c.safe);
  EXPECT_NEAR(c.max_face_covering_radius, 0.08 / std::sqrt(2.0), 1e-6);
  const double expected = std::sqrt(0.064 * 0.064 - 0.0032) - 0.044;  // -14.07 mm
  EXPECT_NEAR(c.guaranteed_clearance, expected, 2e-6);
  EXPECT_NEAR(c.guaranteed_clearance, -0.01407, 1e-5);
  EXPECT_DOUBLE_EQ(c.spacing, 0.08);
  EXPECT_LT(paper.spheres.size(), default_set(Layout::kSquare).spheres.size());
}

TEST(Spherize, ExplicitSafeSpacingIsSafe) {
  const SpherizeResult r = default_set(Layout::kHex, 0.06);
  EXPECT_TRUE(r.certificate.safe);
  EXPECT_LE(r.certificate.max_face_covering_radius, 0.06 / std::sqrt(3.0) + 1e-6);
}

TEST(Spherize, RobotRadiusChangesTheSpacing) {
  SpherizeOptions small, large;
  large.robot_radius = 0.10;
  const Structure bridge = default_bridge_structure();
  const SpherizeResult a = spherize(bridge, small), b = spherize(bridge, large);
  EXPECT_GT(b.certificate.bound_s, a.certificate.bound_s);
  EXPECT_GT(b.certificate.spacing, a.certificate.spacing);
  EXPECT_LT(b.spheres.size(), a.spheres.size());
  EXPECT_TRUE(b.certificate.safe);
  EXPECT_NEAR(b.certificate.bound_s, spacing_rule(0.02, 0.10, 0.006).s, 1e-15);
  // A smaller safety distance allows a sparser set.
  SpherizeOptions loose;
  loose.safety = 0.003;
  EXPECT_LT(spherize(bridge, loose).spheres.size(), a.spheres.size());
}

TEST(Spherize, RejectsBadOptions) {
  const Structure bridge = default_bridge_structure();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto with = [](auto edit) {
    SpherizeOptions o;
    edit(o);
    return o;
  };
  EXPECT_THROW(spherize(bridge, with([](auto& o) { o.env_radius = 0.005; })), InputError);
  EXPECT_THROW(spherize(bridge, with([](auto& o) { o.robot_radius = -0.044; })), InputError);
  EXPECT_THROW(spherize(bridge, with([&](auto& o) { o.safety = nan; })), InputError);
  EXPECT_THROW(spherize(bridge, with([](auto& o) { o.spacing = -0.05; })), InputError);
  EXPECT_THROW(spherize(bridge, with([&](auto& o) { o.spacing = nan; })), InputError);
  EXPECT_THROW(spherize(bridge, with([](auto& o) { o.margin = 0.5; })), InputError);
  EXPECT_THROW(spherize(bridge, with([](auto& o) { o.margin = -0.1; })), InputError);
  Structure bad = bridge;
  bad.boxes[0].half_extents.x() = -1.0;
  EXPECT_THROW(spherize(bad, SpherizeOptions{}), InputError);
}

TEST(Spherize, EmptyStructureIsRefusedNotCertified) {
  try {
    spherize(Structure{}, SpherizeOptions{});
    ADD_FAILURE() << "an empty structure was spherized";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nothing to protect"), std::string::npos) << e.what();
  }
  // A certificate over no spheres is never safe, whatever its clearance.
  SafetyCertificate empty;
  empty.env_radius = 0.02;
  empty.safety = 0.006;
  finalize_certificate(empty);
  EXPECT_FALSE(empty.safe);
  EXPECT_NE(unsafe_reason(empty).find("nothing to protect"), std::string::npos);
}

TEST(Spherize, UnsafeByFileRoundingOnlyWhenRoundingAloneIsTheCause) {
  // A mesh face 1 mm short of Ds, 3 mm of it the file's rounding: no spacing can help.
  SafetyCertificate c;
  c.env_radius = 0.02;
  c.safety = 0.006;
  c.sphere_count = 10;
  c.faces.push_back({"mesh face", 0.039, 0.0, 0.005, 0.003});
  c.edges.push_back({"box edge", 0.039, 0.0, 0.008, 0.0});
  finalize_certificate(c);
  ASSERT_FALSE(c.safe);
  EXPECT_TRUE(unsafe_by_file_rounding(c));
  // Each of these has another cause below Ds as well, so the answer is no.
  SafetyCertificate more = c;
  more.faces[0].file_rounding = 0.0005;  // rounding too small to be the cause
  EXPECT_FALSE(unsafe_by_file_rounding(more));
  more = c;
  more.edges[0].clearance = 0.004;  // a box edge short of Ds
  EXPECT_FALSE(unsafe_by_file_rounding(more));
  more = c;
  more.clouds.emplace_back();
  more.clouds[0].centres = 5;
  more.clouds[0].clearance = 0.002;  // a cloud's own spheres short of Ds
  EXPECT_FALSE(unsafe_by_file_rounding(more));
  more.clouds[0].clearance = 0.01;
  more.clouds[0].near_cad = 3;
  more.clouds[0].cad_clearance = 0.002;  // its points on the CAD short of Ds
  EXPECT_FALSE(unsafe_by_file_rounding(more));
  more.clouds[0].cad_clearance = 0.01;
  EXPECT_TRUE(unsafe_by_file_rounding(more));
  // A safe set, or one without spheres, is never reported so.
  more = c;
  more.faces[0].clearance = 0.007;
  finalize_certificate(more);
  ASSERT_TRUE(more.safe);
  EXPECT_FALSE(unsafe_by_file_rounding(more));
  more = c;
  more.sphere_count = 0;
  EXPECT_FALSE(unsafe_by_file_rounding(more));
}

TEST(Spherize, CoordinatesAreCheckedBeforeAnyGeometry) {
  Structure far;
  Box box;
  box.name = "far";
  box.half_extents = Vec3(0.5, 0.5, 0.5);
  box.center = Vec3(1e300, 0, 0);
  far.boxes.push_back(box);
  EXPECT_THROW(spherize(far, SpherizeOptions{}), InputError);
  far.boxes[0].center = Vec3(0, 0, 0);
  far.boxes[0].half_extents = Vec3(1e6, 1, 1);
  EXPECT_THROW(spherize(far, SpherizeOptions{}), InputError);
  Structure mesh;
  mesh.meshes.push_back({"huge", {}});
  const double m = 3.4e38;
  mesh.meshes[0].mesh.vertices = {Vec3(m, -m, m), Vec3(-m, m, m), Vec3(m, m, -m)};
  mesh.meshes[0].mesh.triangles = {{0, 1, 2}};
  try {
    spherize(mesh, SpherizeOptions{});
    ADD_FAILURE() << "a mesh at 3.4e38 m was spherized";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh 'huge': vertex 0 x"), std::string::npos) << e.what();
  }
}

// The estimate bounds the spheres made from above, within a factor 10 (random boxes, both
// layouts); absurd inputs are refused with the likely unit mistake.
TEST(Spherize, SphereEstimateBoundsTheCountAndRefusesAbsurdInputs) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> half(0.01, 0.8), where(-2.0, 2.0), angle(-3.0, 3.0);
  for (int trial = 0; trial < 12; ++trial) {
    Structure s;
    for (int b = 0; b < 1 + trial % 3; ++b) {
      Box box;
      box.name = "b" + std::to_string(b);
      box.center = Vec3(where(rng), where(rng), where(rng));
      box.half_extents = Vec3(half(rng), half(rng), half(rng));
      box.rotation = Eigen::AngleAxisd(angle(rng), Vec3(where(rng), where(rng), 1).normalized())
                         .toRotationMatrix();
      s.boxes.push_back(box);
    }
    SpherizeOptions options;
    options.layout = trial % 2 ? Layout::kHex : Layout::kSquare;
    const std::size_t count = spherize(s, options).spheres.size();
    // An upper bound: any limit below the real count refuses ...
    options.max_spheres = static_cast<double>(count) - 1.0;
    EXPECT_THROW(spherize(s, options), InputError) << "trial " << trial << ": " << count;
    // ... and not a loose one: ten times the count passes.
    options.max_spheres = 10.0 * static_cast<double>(count);
    EXPECT_NO_THROW(spherize(s, options)) << "trial " << trial << ": " << count;
  }
  // A 2 m plate in millimetres read as metres: about 1e10 spheres, refused with the hint.
  Structure plate;
  Box mm;
  mm.name = "plate_mm";
  mm.half_extents = Vec3(1000, 1000, 5);
  plate.boxes.push_back(mm);
  try {
    spherize(plate, SpherizeOptions{});
    ADD_FAILURE() << "the millimetre plate was spherized";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("box 'plate_mm'"), std::string::npos) << message;
    EXPECT_NE(message.find("in millimetres?"), std::string::npos) << message;
    EXPECT_NE(message.find("--max-spheres"), std::string::npos) << message;
  }
  // The same count from a spacing of 1e-9 m on the 2 m plate: no millimetre hint for it.
  Structure metres;
  mm.half_extents = Vec3(1, 1, 0.005);
  metres.boxes.push_back(mm);
  SpherizeOptions tiny;
  tiny.spacing = 1e-9;
  try {
    spherize(metres, tiny);
    ADD_FAILURE() << "a 1e-9 m spacing was spherized";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("at spacing 1e-09 m"), std::string::npos) << message;
    EXPECT_EQ(message.find("in millimetres?"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace sphereguard

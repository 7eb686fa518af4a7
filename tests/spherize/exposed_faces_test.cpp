// Exposed rectangles of a box union: buried faces removed, checked on the default bridge.
#include "sphereguard/spherize/exposed_faces.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "sphereguard/geometry/bridge.hpp"

namespace sphereguard {
namespace {

double area(const ExposedRect& rect) {
  return rect.length_u * rect.length_v;
}

// Exposed rectangles of box `name` on the face with outward normal `normal` (world frame).
std::vector<ExposedRect> face_rects(const Structure& structure, const std::vector<ExposedRect>& all,
                                    const std::string& name, const Vec3& normal) {
  std::vector<ExposedRect> out;
  for (const ExposedRect& rect : all) {
    if (structure.boxes[rect.box].name == name && (rect.normal - normal).norm() < 1e-12) {
      out.push_back(rect);
    }
  }
  return out;
}

double total_area(const std::vector<ExposedRect>& rects) {
  double sum = 0.0;
  for (const ExposedRect& rect : rects) sum += area(rect);
  return sum;
}

// True if the world point p lies in the closed rectangle (within tol of its plane and extent).
bool in_rect(const ExposedRect& rect, const Vec3& p, double tol) {
  const Vec3 d = p - rect.origin;
  const double a = d.dot(rect.u), b = d.dot(rect.v);
  return std::abs(d.dot(rect.normal)) <= tol && a >= -tol && a <= rect.length_u + tol &&
         b >= -tol && b <= rect.length_v + tol;
}

bool in_any(const std::vector<ExposedRect>& rects, const Vec3& p, double tol) {
  for (const ExposedRect& rect : rects) {
    if (in_rect(rect, p, tol)) return true;
  }
  return false;
}

TEST(ExposedFaces, RectanglesLieOnTheirBoxFaceWithOutwardNormals) {
  const Structure bridge = default_bridge_structure();
  const std::vector<ExposedRect> rects = exposed_rectangles(bridge);
  ASSERT_FALSE(rects.empty());
  for (const ExposedRect& rect : rects) {
    const Box& box = bridge.boxes[rect.box];
    SCOPED_TRACE(face_label(bridge, rect));
    EXPECT_GT(rect.length_u, 0.0);
    EXPECT_GT(rect.length_v, 0.0);
    EXPECT_NEAR(rect.u.norm(), 1.0, 1e-12);
    EXPECT_NEAR(rect.v.norm(), 1.0, 1e-12);
    EXPECT_NEAR(rect.u.dot(rect.v), 0.0, 1e-12);
    EXPECT_NEAR(rect.u.cross(rect.v).cross(rect.normal).norm(), 0.0, 1e-12);
    EXPECT_NEAR((rect.normal - rect.sign * box.rotation.col(rect.axis)).norm(), 0.0, 1e-12);
    // The box centre is on the inner side, and every corner lies on the box face.
    EXPECT_LT((box.center - rect.origin).dot(rect.normal), 0.0);
    for (const double a : {0.0, rect.length_u}) {
      for (const double b : {0.0, rect.length_v}) {
        const Vec3 p_B =
            box.rotation.transpose() * (rect.origin + a * rect.u + b * rect.v - box.center);
        EXPECT_NEAR(p_B[rect.axis], rect.sign * box.half_extents[rect.axis], 1e-12);
        for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(p_B[k]), box.half_extents[k] + 1e-12);
      }
    }
  }
}

TEST(ExposedFaces, DefaultBridgeBuriedFaces) {
  const Structure bridge = default_bridge_structure();
  const std::vector<ExposedRect> rects = exposed_rectangles(bridge);
  const Vec3 up = Vec3::UnitZ(), down = -Vec3::UnitZ();
  for (const std::string beam : {"beam_left", "beam_right"}) {
    SCOPED_TRACE(beam);
    const double y_web = beam == "beam_left" ? -0.70 : 0.70;
    // The web's top and bottom faces are fully buried in the flanges.
    EXPECT_TRUE(face_rects(bridge, rects, beam + "/web", up).empty());
    EXPECT_TRUE(face_rects(bridge, rects, beam + "/web", down).empty());
    // The top flange's top face is buried under the deck.
    EXPECT_TRUE(face_rects(bridge, rects, beam + "/top_flange", up).empty());
    // The flange faces against the web: the web strip (0.012 wide) is removed, the rest stays.
    for (const auto& [part, normal] :
         {std::pair{"/bottom_flange", up}, std::pair{"/top_flange", down}}) {
      const std::vector<ExposedRect> flange = face_rects(bridge, rects, beam + part, normal);
      EXPECT_NEAR(total_area(flange), 2.0 * (0.30 - 0.012), 1e-12) << part;
      const double z = std::string(part) == "/bottom_flange" ? 0.52 : 1.08;
      std::mt19937 rng(3);
      std::uniform_real_distribution<double> x(-1.0, 1.0), y(-0.15, 0.15);
      for (int k = 0; k < 2000; ++k) {
        const Vec3 p(x(rng), y_web + y(rng), z);
        const bool under_web = std::abs(p.y() - y_web) < 0.006 - 1e-9;
        EXPECT_EQ(in_any(flange, p, 1e-12), !under_web) << part << " " << p.transpose();
      }
    }
    // Untouched faces stay whole: the bottom flange's bottom face, both web sides.
    EXPECT_NEAR(total_area(face_rects(bridge, rects, beam + "/bottom_flange", down)), 2.0 * 0.30,
                1e-12);
    EXPECT_EQ(face_rects(bridge, rects, beam + "/bottom_flange", down).size(), 1u);
    for (const Vec3& side : {Vec3(Vec3::UnitY()), Vec3(-Vec3::UnitY())}) {
      EXPECT_NEAR(total_area(face_rects(bridge, rects, beam + "/web", side)), 2.0 * 0.56, 1e-12);
    }
  }
  // The deck's bottom face is exposed except the two 0.30 m strips over the top flanges.
  const std::vector<ExposedRect> deck_bottom = face_rects(bridge, rects, "deck", down);
  EXPECT_NEAR(total_area(deck_bottom), 2.0 * (2.4 - 2 * 0.30), 1e-12);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> x(-1.0, 1.0), y(-1.2, 1.2);
  for (int k = 0; k < 5000; ++k) {
    const Vec3 p(x(rng), y(rng), 1.10);
    const bool over_flange = std::abs(std::abs(p.y()) - 0.70) < 0.15 - 1e-9;
    EXPECT_EQ(in_any(deck_bottom, p, 1e-12), !over_flange) << p.transpose();
  }
  // The strip borders stay (they are concave edges of the union and carry centres).
  EXPECT_TRUE(in_any(deck_bottom, Vec3(0.3, 0.55, 1.10), 1e-12));
  EXPECT_TRUE(in_any(deck_bottom, Vec3(0.3, 0.85, 1.10), 1e-12));
  EXPECT_NEAR(total_area(face_rects(bridge, rects, "deck", up)), 2.0 * 2.4, 1e-12);
}

TEST(ExposedFaces, DefaultBridgeTotalAreaIsAnalytic) {
  const Structure bridge = default_bridge_structure();
  const std::vector<ExposedRect> rects = exposed_rectangles(bridge);
  auto box_area = [](double a, double b, double c) { return 2.0 * (a * b + b * c + c * a); };
  const double L = 2.0, bf = 0.30, tf = 0.02, tw = 0.012, hw = 0.60 - 2 * tf;
  const double web_contact = L * tw, deck_contact = L * bf;
  const double bottom_flange = box_area(L, bf, tf) - web_contact;
  const double web = box_area(L, tw, hw) - 2 * web_contact;
  const double top_flange = box_area(L, bf, tf) - web_contact - deck_contact;
  const double deck = box_area(2.0, 2.4, 0.20) - 2 * deck_contact;
  const double expected = 2 * (bottom_flange + web + top_flange) + deck;
  EXPECT_NEAR(total_area(rects), expected, 1e-10);
  EXPECT_NEAR(expected, 18.53888, 1e-9);
  // Every box face except the buried ones shows up; the deck's bottom face and the flange faces
  // against the webs are split into pieces.
  std::size_t web_pieces = 0;
  for (const ExposedRect& rect : rects)
    web_pieces += bridge.boxes[rect.box].name == "beam_left/web";
  EXPECT_EQ(web_pieces, 4u);  // +-x ends and +-y sides
}

TEST(ExposedFaces, ExposedPiecesOfOneFaceDoNotOverlap) {
  const Structure bridge = default_bridge_structure();
  const std::vector<ExposedRect> rects = exposed_rectangles(bridge);
  for (std::size_t i = 0; i < rects.size(); ++i) {
    for (std::size_t j = i + 1; j < rects.size(); ++j) {
      const ExposedRect &a = rects[i], &b = rects[j];
      if (a.box != b.box || a.axis != b.axis || a.sign != b.sign) continue;
      // Same face: the open rectangles are disjoint (pieces share at most a boundary line).
      const double a0 = (b.origin - a.origin).dot(a.u), b0 = (b.origin - a.origin).dot(a.v);
      const double overlap_u = std::min(a.length_u, a0 + b.length_u) - std::max(0.0, a0);
      const double overlap_v = std::min(a.length_v, b0 + b.length_v) - std::max(0.0, b0);
      EXPECT_FALSE(overlap_u > 1e-12 && overlap_v > 1e-12)
          << face_label(bridge, a) << " pieces " << i << " and " << j << " overlap";
    }
  }
}

TEST(ExposedFaces, SameOrientationStackBuriesTheContact) {
  Structure s;
  Box a;
  a.name = "a";
  a.half_extents = Vec3(0.5, 0.5, 0.1);
  Box b = a;
  b.name = "b";
  b.center = Vec3(0.2, 0.0, 0.2);  // sits on a, shifted: half of its bottom overhangs
  b.half_extents = Vec3(0.5, 0.25, 0.1);
  s.boxes = {a, b};
  const std::vector<ExposedRect> rects = exposed_rectangles(s);
  // a's top minus b's footprint (x in [-0.3, 0.5], y in [-0.25, 0.25]) of its own 1 x 1.
  EXPECT_NEAR(total_area(face_rects(s, rects, "a", Vec3::UnitZ())), 1.0 - 0.8 * 0.5, 1e-12);
  // b's bottom minus a's top: the overhang x in [0.5, 0.7].
  EXPECT_NEAR(total_area(face_rects(s, rects, "b", -Vec3::UnitZ())), 0.2 * 0.5, 1e-12);
  // Boxes apart: nothing buried.
  s.boxes[1].center = Vec3(0.2, 0.0, 0.2 + 1e-6);
  EXPECT_NEAR(total_area(exposed_rectangles(s)), 2 * (1 + 0.2 + 0.2) + 2 * (0.5 + 0.2 + 0.1),
              1e-12);
}

TEST(ExposedFaces, InterpenetratingBoxesBuryTheOverlap) {
  Structure s;
  Box a;
  a.name = "a";
  a.half_extents = Vec3(0.5, 0.5, 0.5);
  Box b = a;
  b.name = "b";
  b.center = Vec3(0.5, 0.0, 0.0);  // overlaps half of a
  s.boxes = {a, b};
  const std::vector<ExposedRect> rects = exposed_rectangles(s);
  // a's +x face and b's -x face are inside the union and go. The union is a 1.5 x 1 x 1 box (area
  // 8); coplanar overlapping pieces are not merged (x in [0, 0.5] on four faces: +2, which only
  // adds spheres), so the pieces sum to 10.
  EXPECT_NEAR(total_area(rects), 10.0, 1e-12);
  EXPECT_EQ(rects.size(), 10u);
  EXPECT_TRUE(face_rects(s, rects, "a", Vec3::UnitX()).empty());
  EXPECT_TRUE(face_rects(s, rects, "b", -Vec3::UnitX()).empty());
}

TEST(ExposedFaces, DifferentRotationsBuryNothing) {
  Structure s;
  Box a;
  a.name = "a";
  a.half_extents = Vec3(0.5, 0.5, 0.1);
  Box b;
  b.name = "b";
  b.center = Vec3(0.0, 0.0, 0.2);  // resting on a's top face, turned by 30 deg about z
  b.half_extents = Vec3(0.2, 0.2, 0.1);
  b.rotation = Eigen::AngleAxisd(M_PI / 6, Vec3::UnitZ()).toRotationMatrix();
  s.boxes = {a, b};
  const std::vector<ExposedRect> rects = exposed_rectangles(s);
  EXPECT_EQ(rects.size(), 12u);
  EXPECT_NEAR(total_area(rects), 2 * (1 + 0.2 + 0.2) + 2 * (0.16 + 0.08 + 0.08), 1e-12);
}

TEST(ExposedFaces, CubeLatticeMatchesCountedFreeFaces) {
  // Cubes of side 0.1 m on random cells of a 12^3 lattice, all with one rotation (axis-aligned:
  // world bounds exactly touching; turned: overlapping): every cube face with an occupied
  // neighbour cell is buried, every other face exposed (the oracle counts them).
  for (const Mat3& rotation :
       {Mat3(Mat3::Identity()),
        Mat3(Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, 3.0).normalized()).toRotationMatrix())}) {
    constexpr int kN = 12;
    std::mt19937 rng(5);
    std::bernoulli_distribution occupied(0.3);
    std::vector<bool> cell(kN * kN * kN);
    Structure s;
    for (int i = 0; i < kN * kN * kN; ++i) {
      if (!(cell[i] = occupied(rng))) continue;
      Box b;
      b.name = "c" + std::to_string(i);
      b.center = Vec3(3.0, -2.0, 1.0) + rotation * (0.1 * Vec3(i % kN, i / kN % kN, i / (kN * kN)));
      b.half_extents = Vec3::Constant(0.05);
      b.rotation = rotation;
      s.boxes.push_back(b);
    }
    std::shuffle(s.boxes.begin(), s.boxes.end(), rng);
    std::size_t free_faces = 0;
    for (int i = 0; i < kN * kN * kN; ++i) {
      if (!cell[i]) continue;
      const int c[3] = {i % kN, i / kN % kN, i / (kN * kN)};
      for (int axis = 0; axis < 3; ++axis) {
        for (const int step : {-1, 1}) {
          int n[3] = {c[0], c[1], c[2]};
          n[axis] += step;
          const bool inside = n[axis] >= 0 && n[axis] < kN;
          free_faces += !(inside && cell[n[0] + kN * n[1] + kN * kN * n[2]]);
        }
      }
    }
    ASSERT_GT(s.boxes.size(), 300u);
    EXPECT_NEAR(total_area(exposed_rectangles(s)), 0.01 * static_cast<double>(free_faces), 1e-9)
        << "rotation\n"
        << rotation;
  }
}

TEST(ExposedFaces, FaceLabel) {
  const Structure bridge = default_bridge_structure();
  for (const ExposedRect& rect : exposed_rectangles(bridge)) {
    if (bridge.boxes[rect.box].name == "deck" && rect.normal.z() < -0.5) {
      EXPECT_EQ(face_label(bridge, rect), "deck -z face");
    }
    if (bridge.boxes[rect.box].name == "beam_right/web" && rect.normal.y() > 0.5) {
      EXPECT_EQ(face_label(bridge, rect), "beam_right/web +y face");
    }
  }
}

}  // namespace
}  // namespace sphereguard

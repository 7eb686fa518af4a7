// Mesh files read with assimp: STL (binary, ASCII), OBJ and PLY written here byte by byte.
#include "sphereguard/io/mesh_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "sphereguard/core/error.hpp"
#include "sphereguard/geometry/triangle_mesh.hpp"

namespace sphereguard {
namespace {

// A unit tetrahedron, outward-facing: 4 vertices, 4 triangles.
const Vec3 kTet[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const int kTetFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

std::string binary_stl() {
  std::string out(80, ' ');
  const std::uint32_t n = 4;
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& f : kTetFaces) {
    float values[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      for (int d = 0; d < 3; ++d) values[3 + 3 * k + d] = static_cast<float>(kTet[f[k]][d]);
    }
    out.append(reinterpret_cast<const char*>(values), sizeof values);
    out.append(2, '\0');
  }
  return out;
}

std::string ascii_stl() {
  std::string out = "solid tet\n";
  for (const auto& f : kTetFaces) {
    out += " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      out += "   vertex " + std::to_string(kTet[f[k]].x()) + " " + std::to_string(kTet[f[k]].y()) +
             " " + std::to_string(kTet[f[k]].z()) + "\n";
    }
    out += "  endloop\n endfacet\n";
  }
  return out + "endsolid tet\n";
}

std::string obj() {
  std::string out = "# tetrahedron\n";
  for (const Vec3& v : kTet) {
    out += "v " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " +
           std::to_string(v.z()) + "\n";
  }
  for (const auto& f : kTetFaces) {
    out += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " +
           std::to_string(f[2] + 1) + "\n";
  }
  return out;
}

std::string ascii_ply() {
  std::string out =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vec3& v : kTet) {
    out += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  }
  for (const auto& f : kTetFaces) {
    out += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
           "\n";
  }
  return out;
}

// The tetrahedron, whatever the vertex order: 4 welded vertices, the right volume and area.
void expect_tetrahedron(const TriangleMesh& mesh) {
  ASSERT_EQ(mesh.vertices.size(), 4u);
  ASSERT_EQ(mesh.triangles.size(), 4u);
  EXPECT_NEAR(mesh_volume(mesh), 1.0 / 6.0, 1e-6);  // positive: outward orientation kept
  EXPECT_NEAR(mesh_area(mesh), 1.5 + std::sqrt(3.0) / 2.0, 1e-6);
}

TEST(MeshFile, ReadsBinaryStl) {
  expect_tetrahedron(parse_mesh(binary_stl(), MeshFileFormat::kStl, "t.stl"));
}
TEST(MeshFile, ReadsAsciiStl) {
  expect_tetrahedron(parse_mesh(ascii_stl(), MeshFileFormat::kStl, "t.stl"));
}
TEST(MeshFile, ReadsObj) {
  expect_tetrahedron(parse_mesh(obj(), MeshFileFormat::kObj, "t.obj"));
}
TEST(MeshFile, ReadsPly) {
  expect_tetrahedron(parse_mesh(ascii_ply(), MeshFileFormat::kPly, "t.ply"));
}

TEST(MeshFile, BinaryStlStartingWithSolidIsStillBinary) {
  std::string bytes = binary_stl();
  bytes.replace(0, 5, "solid");  // many exporters write "solid" into the binary header
  expect_tetrahedron(parse_mesh(bytes, MeshFileFormat::kStl, "t.stl"));
}

TEST(MeshFile, ObjQuadsAreTriangulated) {
  const TriangleMesh mesh =
      parse_mesh("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4\n", MeshFileFormat::kObj, "q.obj");
  EXPECT_EQ(mesh.triangles.size(), 2u);
  EXPECT_NEAR(mesh_area(mesh), 2.0, 1e-12);
}

TEST(MeshFile, KeepsTinyTrianglesAndPoints) {
  // A 0.1 mm x 0.2 mm triangle (area 1e-8 m^2): assimp's FindDegenerates would drop it (its area
  // check removes triangles under 1e-6), leaving a hole in the surface. A point and a line are
  // not surface and are dropped.
  const TriangleMesh mesh =
      parse_mesh("v 0 0 0\nv 0.0001 0 0\nv 0 0.0002 0\nv 1 1 1\nf 1 2 3\nf 4\nf 1 4\n",
                 MeshFileFormat::kObj, "tiny.obj");
  ASSERT_EQ(mesh.triangles.size(), 1u);
  EXPECT_NEAR(mesh_area(mesh), 1e-8, 1e-14);
  // The same in a PLY with a face of no indices is refused (assimp would abort on it).
  try {
    (void)parse_mesh(
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n0.0001 0 0\n0 0.0002 0\n3 0 1 2\n0\n",
        MeshFileFormat::kPly, "empty_face.ply");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has no vertex indices"), std::string::npos) << e.what();
  }
}

TEST(MeshFile, ReadsFromDiskByExtension) {
  const auto dir = std::filesystem::temp_directory_path() / "sphereguard_mesh_file_test";
  std::filesystem::create_directories(dir);
  for (const auto& [name, bytes] : {std::pair<std::string, std::string>{"a.STL", binary_stl()},
                                    {"b.obj", obj()},
                                    {"c.ply", ascii_ply()}}) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    expect_tetrahedron(read_mesh_file(dir / name));
  }
  std::filesystem::remove_all(dir);
}

// Each bad input: InputError whose message starts with the source name and holds `fragment`.
void expect_error(const std::string& bytes, MeshFileFormat format, const std::string& fragment) {
  try {
    (void)parse_mesh(bytes, format, "bad.mesh");
    ADD_FAILURE() << "no error for fragment " << fragment;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("bad.mesh", 0), 0u) << message;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
  }
}

TEST(MeshFile, RejectsBadInput) {
  expect_error("", MeshFileFormat::kStl, "empty file");
  std::string stl = binary_stl();
  expect_error(stl.substr(0, 60), MeshFileFormat::kStl, "truncated binary STL");
  expect_error(stl.substr(0, 150), MeshFileFormat::kStl, "truncated binary STL");
  expect_error(stl + std::string(50, '\0'), MeshFileFormat::kStl,
               "binary STL: the header declares 4 triangles (284 bytes), the file has 334 bytes");
  std::string huge = stl;
  const std::uint32_t n = 0xFFFFFFFFu;
  std::memcpy(huge.data() + 80, &n, 4);
  expect_error(huge, MeshFileFormat::kStl, "expected at most");
  std::string nan = stl;
  const float bad = std::nanf("");
  std::memcpy(nan.data() + 84 + 12, &bad, 4);
  expect_error(nan, MeshFileFormat::kStl, "non-finite");
  std::string inf = stl;
  const float big = INFINITY;
  std::memcpy(inf.data() + 84 + 50 + 20, &big, 4);
  expect_error(inf, MeshFileFormat::kStl, "non-finite");
  expect_error("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", MeshFileFormat::kObj, "non-zero area");
  expect_error("v 0 0 0\n", MeshFileFormat::kObj, "");
  EXPECT_THROW((void)mesh_file_format_for("x.step"), InputError);
  EXPECT_EQ(mesh_file_format_for("X.Ply"), MeshFileFormat::kPly);
}

TEST(MeshFile, ObjVertexWeightsOtherThanOneAreRefused) {
  // The importer would divide by w (a box of half the size, with no warning); w = 1 and colour
  // values (x y z r g b) keep their meaning.
  const std::string faces = "f 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n";
  expect_error("v 0 0 0\nv 1 0 0 2\nv 0 1 0\nv 0 0 1\n" + faces, MeshFileFormat::kObj,
               "bad.mesh:2: vertex weight w = 2");
  expect_error("v 0 0 0 0.5 1 1 1\nv 1 0 0\nv 0 1 0\nv 0 0 1\n" + faces, MeshFileFormat::kObj,
               "bad.mesh:1: vertex weight w = 0.5");
  for (const char* ok : {"v 0 0 0 1\nv 1 0 0 1\nv 0 1 0 1\nv 0 0 1 1\n",
                         "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 0 0 1 1 1 1\n"}) {
    const TriangleMesh mesh = parse_mesh(std::string(ok) + faces, MeshFileFormat::kObj, "t.obj");
    EXPECT_NEAR(std::abs(mesh_volume(mesh)), 1.0 / 6.0, 1e-6) << ok;
  }
}

TEST(MeshFile, PlyElementsOutOfOrderAreRefusedNamingTheLine) {
  // The importer needs vertices first and faces next: an element before the vertices left every
  // face without indices ("face 0 ... has no vertex indices"), one between them read its records
  // as faces. Other elements after the faces are skipped, as before.
  const std::string head = "ply\nformat ascii 1.0\n";
  const std::string vertex =
      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string face = "element face 4\nproperty list uchar int vertex_indices\n";
  const std::string camera = "element camera 1\nproperty float a\n";
  std::string vertices, faces;
  for (const Vec3& v : kTet) {
    vertices +=
        std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  }
  for (const auto& f : kTetFaces) {
    faces += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
             "\n";
  }
  expect_error(head + camera + vertex + face + "end_header\n7\n" + vertices + faces,
               MeshFileFormat::kPly, "bad.mesh:3: element 'camera' comes before 'element vertex'");
  expect_error(head + face + vertex + "end_header\n" + faces + vertices, MeshFileFormat::kPly,
               "bad.mesh:3: element 'face' comes before 'element vertex'");
  expect_error(head + vertex + camera + face + "end_header\n" + vertices + "7\n" + faces,
               MeshFileFormat::kPly,
               "bad.mesh:9: element 'face' comes after element 'camera' (line 7)");
  expect_tetrahedron(
      parse_mesh(head + vertex + face + camera + "end_header\n" + vertices + faces + "7\n",
                 MeshFileFormat::kPly, "t.ply"));
}

// Random decimal coordinates (1 to 17 digits, 1e-3 to 1e7 m, fixed and exponent forms), three
// distinct vertices a triangle, in `format`; `want` gets each triangle corner's value as strtod
// reads it.
std::string random_decimal_mesh(MeshFileFormat format, std::mt19937& rng, int triangles,
                                std::vector<Vec3>& want) {
  std::uniform_real_distribution<double> exponent(-3.0, 7.0), mantissa(1.0, 10.0);
  std::uniform_int_distribution<int> digits(1, 17), style(0, 2);
  auto number = [&](double& value) {
    double x = mantissa(rng) * std::pow(10.0, std::floor(exponent(rng)));
    if (rng() % 2 == 0) x = -x;
    char text[64];
    const int d = digits(rng);
    const int s = style(rng);
    std::snprintf(text, sizeof text,
                  s == 0   ? "%.*g"
                  : s == 1 ? "%.*e"
                           : "%.*f",
                  s == 2 ? d % 10 : d, x);
    value = std::strtod(text, nullptr);
    return std::string(text);
  };
  std::string vertices, faces;
  for (int t = 0; t < triangles; ++t) {
    for (int k = 0; k < 3; ++k) {
      Vec3 v;
      std::string line;
      for (int a = 0; a < 3; ++a) line += (a ? " " : "") + number(v[a]);
      want.push_back(v);
      vertices += (format == MeshFileFormat::kObj   ? "v "
                   : format == MeshFileFormat::kStl ? "vertex "
                                                    : "") +
                  line + "\n";
    }
  }
  if (format == MeshFileFormat::kObj) {
    for (int t = 0; t < triangles; ++t)
      faces += "f " + std::to_string(3 * t + 1) + " " + std::to_string(3 * t + 2) + " " +
               std::to_string(3 * t + 3) + "\n";
    return vertices + faces;
  }
  if (format == MeshFileFormat::kPly) {
    for (int t = 0; t < triangles; ++t)
      faces += "3 " + std::to_string(3 * t) + " " + std::to_string(3 * t + 1) + " " +
               std::to_string(3 * t + 2) + "\n";
    return "ply\nformat ascii 1.0\nelement vertex " + std::to_string(3 * triangles) +
           "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
           std::to_string(triangles) + "\nproperty list uchar int vertex_indices\nend_header\n" +
           vertices + faces;
  }
  std::string stl = "solid r\n";
  std::size_t at = 0;
  for (int t = 0; t < triangles; ++t) {
    stl += " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const std::size_t end = vertices.find('\n', at);
      stl += "   " + vertices.substr(at, end + 1 - at);
      at = end + 1;
    }
    stl += "  endloop\n endfacet\n";
  }
  return stl + "endsolid r\n";
}

TEST(MeshFile, FileRoundingBoundsTheReadersFloatCoordinates) {
  // Binary STL holds floats: read exactly. Text (and double PLY) coordinates become floats: every
  // one lies within 2^-21 |x| of its value (the reader is not correctly rounded: some are more
  // than half a float step off), and the mesh's file_rounding is sqrt(3) 2^-21 of its largest
  // |coordinate|, scaled with the mesh.
  EXPECT_EQ(parse_mesh(binary_stl(), MeshFileFormat::kStl, "t.stl").file_rounding, 0.0);
  TriangleMesh tet = parse_mesh(obj(), MeshFileFormat::kObj, "t.obj");
  EXPECT_EQ(tet.file_rounding, std::sqrt(3.0) * std::ldexp(1.0, -21));
  transform_mesh(tet, Mat3::Identity(), Vec3(5e5, 6e6, 0.0), 3.0);
  EXPECT_EQ(tet.file_rounding, 3.0 * std::sqrt(3.0) * std::ldexp(1.0, -21));
  std::mt19937 rng(41);
  for (const MeshFileFormat format :
       {MeshFileFormat::kObj, MeshFileFormat::kStl, MeshFileFormat::kPly}) {
    std::vector<Vec3> want;
    const std::string text = random_decimal_mesh(format, rng, 4000, want);
    const TriangleMesh mesh = parse_mesh(text, format, "r");
    ASSERT_EQ(mesh.triangles.size(), 4000u);
    double worst = 0.0, largest = 0.0;
    int beyond_half_step = 0;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        const Vec3& got = mesh.vertices[mesh.triangles[t][static_cast<std::size_t>(k)]];
        const Vec3& file = want[3 * t + static_cast<std::size_t>(k)];
        for (int a = 0; a < 3; ++a) {
          const double error = std::abs(got[a] - file[a]);
          worst = std::max(worst, error / std::abs(file[a]));
          largest = std::max(largest, std::abs(file[a]));
          beyond_half_step += error > std::ldexp(std::abs(file[a]), -24);
        }
      }
    }
    EXPECT_LE(worst, std::ldexp(1.0, -21)) << static_cast<int>(format);
    EXPECT_GE(mesh.file_rounding, std::sqrt(3.0) * std::ldexp(largest, -21) * (1 - 1e-7));
    if (format != MeshFileFormat::kPly) {
      EXPECT_GT(beyond_half_step, 0) << static_cast<int>(format);
    }
  }
}

// A closed cube [0, 1]^3 as OBJ (vertices 1..8, 12 triangles), then `extra` lines.
std::string cube_obj(const std::string& extra) {
  return "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
         "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
         "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n" +
         extra;
}

// The message of require_collapsed_covered, or "" when it passes.
std::string collapsed_error(const TriangleMesh& mesh) {
  try {
    require_collapsed_covered(mesh, "m.obj");
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

// A needle the reader's float rounding makes collinear (0.1 um wide, 5.7 m long, touching the cube
// at one corner) was dropped and the rest certified SAFE, while a free robot sphere sat on it
// (found by an adversarial audit). Now its line must lie on the kept triangles' edges.
TEST(MeshFile, CollapsedTrianglesMustLieOnTheKeptEdges) {
  const TriangleMesh needle = parse_mesh(cube_obj("v 5 5 1\nv 3 3.0000001 1\nf 7 9 10\n"),
                                         MeshFileFormat::kObj, "needle.obj");
  ASSERT_EQ(needle.triangles.size(), 12u);
  ASSERT_EQ(needle.collapsed.size(), 1u);
  EXPECT_EQ(needle.collapsed[0].face, 13u);
  const std::string refused = collapsed_error(needle);
  EXPECT_NE(refused.find("m.obj: triangle 13 has no area as read"), std::string::npos) << refused;
  EXPECT_NE(refused.find("after the reader's float rounding"), std::string::npos) << refused;
  // The same needle in the file itself (binary STL: no rounding) is refused too.
  TriangleMesh exact = needle;
  exact.file_rounding = 0.0;
  EXPECT_NE(collapsed_error(exact).find("no area as read (its vertices are collinear)"),
            std::string::npos);
  // Collapsed triangles on the surface pass: along one cube edge (1 -> 2 with its middle), and
  // along two edges meeting at the middle vertex (a degenerate fill between 1, 2 and 3 would not
  // be collinear, so: the face diagonal 1 -> 3 is an edge; 1, (0.5, 0.5, 0), 3 lies on it).
  for (const char* extra : {"v 0.5 0 0\nf 1 9 2\n", "v 0.5 0.5 0\nf 1 9 3\n", "f 1 1 2\n"}) {
    const TriangleMesh on = parse_mesh(cube_obj(extra), MeshFileFormat::kObj, "on.obj");
    ASSERT_EQ(on.collapsed.size(), 1u) << extra;
    EXPECT_EQ(collapsed_error(on), "") << extra;
  }
  // A line through the cube's inside (corner 1 to corner 7) is no edge: refused.
  const TriangleMesh inside =
      parse_mesh(cube_obj("v 0.5 0.5 0.5\nf 1 9 7\n"), MeshFileFormat::kObj, "in.obj");
  EXPECT_NE(collapsed_error(inside).find("triangle 13"), std::string::npos);
  // One within twice the rounding of a vertex is covered by it (the rule before).
  TriangleMesh tiny = parse_mesh(cube_obj("v 1.0000001 1 1\nv 1.0000002 1 1\nf 7 9 10\n"),
                                 MeshFileFormat::kObj, "tiny.obj");
  ASSERT_EQ(tiny.collapsed.size(), 1u);
  EXPECT_EQ(collapsed_error(tiny), "");
}

// Randomized: a unit cube rotated and moved up to 1e5 m, written as OBJ to 17 digits, with one
// extra triangle: a needle from a corner (0.5 to 5 m long, 1e-12 to 1e-6 of its length wide), or a
// fill along one of the cube's edges (its middle vertex up to 1e-12 m off the edge). Whether the
// float rounding collapses it or not, the needle is never silently dropped (kept as a triangle, or
// refused) and the fill is always accepted.
TEST(MeshFile, RandomNeedlesAreKeptOrRefusedAndEdgeFillsPass) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), len(0.5, 5.0), power(-12.0, -6.0);
  int refused = 0, kept = 0, fills_collapsed = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Mat3 R = Eigen::AngleAxisd(3.0 * unit(rng), Vec3(unit(rng), unit(rng), 1.0).normalized())
                       .toRotationMatrix();
    const Vec3 o =
        Vec3(unit(rng), unit(rng), unit(rng)) * std::pow(10.0, 5.0 * (unit(rng) + 1) / 2);
    std::string text;
    char line[200];
    auto vertex = [&](const Vec3& p) {
      const Vec3 w = R * p + o;
      std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", w.x(), w.y(), w.z());
      text += line;
    };
    for (int k = 0; k < 8; ++k) vertex(Vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1));
    text +=
        "f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\n"
        "f 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\nf 2 4 8\nf 2 8 6\n";
    const bool needle = trial % 2 == 0;
    if (needle) {  // from corner 8 (1, 1, 1) outward along a random direction
      const Vec3 d = Vec3(1.0 + unit(rng), 1.0 + unit(rng), 1.0 + unit(rng)).normalized();
      const Vec3 e = d.unitOrthogonal();
      const double L = len(rng);
      vertex(Vec3(1, 1, 1) + L * d);
      vertex(Vec3(1, 1, 1) + 0.5 * L * d + std::pow(10.0, power(rng)) * L * e);
    } else {  // along the edge from corner 1 (0, 0, 0) to corner 2 (1, 0, 0)
      vertex(Vec3(0.5, 1e-12 * unit(rng), 1e-12 * unit(rng)));
      vertex(Vec3(0.5, 0.0, 0.0));  // unused: keeps the face's indices the same in both cases
    }
    text += needle ? "f 8 9 10\n" : "f 1 9 2\n";
    const TriangleMesh mesh = parse_mesh(text, MeshFileFormat::kObj, "r.obj");
    const std::string error = collapsed_error(mesh);
    if (needle) {
      const bool as_triangle = mesh.triangles.size() == 13;
      if (as_triangle) {
        EXPECT_EQ(error, "") << "trial " << trial;
      } else {
        EXPECT_NE(error, "") << "trial " << trial << ": the needle was dropped";
      }
      (as_triangle ? kept : refused) += 1;
    } else {
      EXPECT_EQ(error, "") << "trial " << trial;
      fills_collapsed += mesh.collapsed.size() == 1;
    }
  }
  std::cout << "[mesh] random needles: " << kept << " kept as triangles, " << refused
            << " refused; edge fills collapsed by the rounding: " << fills_collapsed << " of 30\n";
  EXPECT_GT(refused, 0);  // the rounding does collapse some: the check is exercised
  EXPECT_GT(fills_collapsed, 0);
}

}  // namespace
}  // namespace sphereguard

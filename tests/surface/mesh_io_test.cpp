// Mesh files: parse what write_mesh wrote (PLY binary little-endian, OBJ ASCII) and compare.
#include "sphereguard/surface/mesh_io.hpp"

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <unistd.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/surface/virtual_surface.hpp"

namespace sphereguard {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() /
                       ("sphereguard_mesh_io_" + std::to_string(::getpid()) + "_" + info->name());
  fs::remove_all(dir);
  return dir;
}

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A unit tetrahedron with an off-grid vertex, triangles facing outward.
TriangleMesh tetrahedron() {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0.1, 0.2, 1.0 / 3.0)};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  return mesh;
}

TriangleMesh sphere_mesh() {
  SphereSet set(0.02);
  set.add(Vec3(1.25, -0.5, 0.75));
  VirtualSurfaceOptions options;
  options.resolution = 0.004;
  return virtual_surface_mesh(set, options);
}

std::uint32_t get_u32_le(const std::string& bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (int b = 0; b < 4; ++b) {
    value |= std::uint32_t{static_cast<unsigned char>(bytes.at(at + b))} << (8 * b);
  }
  return value;
}

// A minimal reader for exactly the PLY layout write_mesh documents.
TriangleMesh parse_ply(const std::string& bytes) {
  const std::string end = "end_header\n";
  const std::size_t body = bytes.find(end);
  EXPECT_NE(body, std::string::npos);
  std::istringstream header(bytes.substr(0, body));
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(header, line)) lines.push_back(line);
  EXPECT_GE(lines.size(), 9u);
  EXPECT_EQ(lines.at(0), "ply");
  EXPECT_EQ(lines.at(1), "format binary_little_endian 1.0");
  std::size_t n_vertices = 0, n_faces = 0;
  std::vector<std::string> properties;
  for (const std::string& l : lines) {
    if (l.rfind("element vertex ", 0) == 0) n_vertices = std::stoul(l.substr(15));
    if (l.rfind("element face ", 0) == 0) n_faces = std::stoul(l.substr(13));
    if (l.rfind("property ", 0) == 0) properties.push_back(l);
  }
  const std::vector<std::string> expected = {"property float x", "property float y",
                                             "property float z",
                                             "property list uchar int vertex_indices"};
  EXPECT_EQ(properties, expected);
  std::size_t at = body + end.size();
  EXPECT_EQ(bytes.size(), at + 12 * n_vertices + 13 * n_faces);
  TriangleMesh mesh;
  for (std::size_t v = 0; v < n_vertices; ++v) {
    Vec3 p;
    for (int a = 0; a < 3; ++a, at += 4) {
      const std::uint32_t word = get_u32_le(bytes, at);
      float value;
      std::memcpy(&value, &word, 4);
      p[a] = value;
    }
    mesh.vertices.push_back(p);
  }
  for (std::size_t f = 0; f < n_faces; ++f) {
    EXPECT_EQ(bytes.at(at), 3);
    ++at;
    std::array<std::uint32_t, 3> t{};
    for (int c = 0; c < 3; ++c, at += 4) t[c] = get_u32_le(bytes, at);
    mesh.triangles.push_back(t);
  }
  return mesh;
}

TriangleMesh parse_obj(const std::string& text) {
  TriangleMesh mesh;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string tag;
    fields >> tag;
    if (tag == "v") {
      float x = 0, y = 0, z = 0;  // written at float precision
      fields >> x >> y >> z;
      EXPECT_TRUE(fields) << line;
      mesh.vertices.emplace_back(x, y, z);
    } else if (tag == "f") {
      std::array<std::uint32_t, 3> t{};
      for (auto& index : t) {
        long one_based = 0;
        fields >> one_based;
        EXPECT_GE(one_based, 1) << line;
        index = static_cast<std::uint32_t>(one_based - 1);
      }
      EXPECT_TRUE(fields) << line;
      mesh.triangles.push_back(t);
    } else {
      EXPECT_TRUE(tag.empty() || tag[0] == '#') << line;
    }
  }
  return mesh;
}

void expect_same_at_float_precision(const TriangleMesh& read, const TriangleMesh& written) {
  ASSERT_EQ(read.vertices.size(), written.vertices.size());
  ASSERT_EQ(read.triangles.size(), written.triangles.size());
  for (std::size_t v = 0; v < written.vertices.size(); ++v) {
    for (int a = 0; a < 3; ++a) {
      ASSERT_EQ(read.vertices[v][a],
                static_cast<double>(static_cast<float>(written.vertices[v][a])))
          << "vertex " << v;
    }
  }
  EXPECT_EQ(read.triangles, written.triangles);
}

TEST(MeshIo, PlyRoundTrip) {
  const fs::path dir = temp_dir();
  for (const TriangleMesh& mesh : {tetrahedron(), sphere_mesh()}) {
    ASSERT_FALSE(mesh.empty());
    const fs::path path = dir / "surface.ply";
    write_mesh(path, mesh);
    expect_same_at_float_precision(parse_ply(read_all(path)), mesh);
  }
  fs::remove_all(dir);
}

TEST(MeshIo, ObjRoundTrip) {
  const fs::path dir = temp_dir();
  for (const TriangleMesh& mesh : {tetrahedron(), sphere_mesh()}) {
    const fs::path path = dir / "nested" / "surface.obj";
    write_mesh(path, mesh);
    expect_same_at_float_precision(parse_obj(read_all(path)), mesh);
  }
  fs::remove_all(dir);
}

TEST(MeshIo, EmptyMeshWritesValidFiles) {
  const fs::path dir = temp_dir();
  write_mesh(dir / "empty.ply", TriangleMesh{});
  write_mesh(dir / "empty.obj", TriangleMesh{});
  const TriangleMesh ply = parse_ply(read_all(dir / "empty.ply"));
  EXPECT_TRUE(ply.vertices.empty());
  EXPECT_TRUE(ply.triangles.empty());
  EXPECT_TRUE(parse_obj(read_all(dir / "empty.obj")).vertices.empty());
  fs::remove_all(dir);
}

TEST(MeshIo, ExtensionChoosesTheFormatInAnyCase) {
  EXPECT_EQ(mesh_format_for("a/b.ply"), MeshFormat::kPly);
  EXPECT_EQ(mesh_format_for("B.PLY"), MeshFormat::kPly);
  EXPECT_EQ(mesh_format_for("c.obj"), MeshFormat::kObj);
  EXPECT_EQ(mesh_format_for("c.Obj"), MeshFormat::kObj);
}

TEST(MeshIo, BadExtensionIsAnInputErrorNamingThePath) {
  const fs::path dir = temp_dir();
  for (const char* name : {"surface.stl", "surface", "surface.ply.gz"}) {
    const fs::path path = dir / name;
    try {
      write_mesh(path, tetrahedron());
      FAIL() << "expected InputError for " << path;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path.string()), std::string::npos) << what;
      EXPECT_NE(what.find(".ply"), std::string::npos) << what;
      EXPECT_NE(what.find(".obj"), std::string::npos) << what;
    }
    EXPECT_FALSE(fs::exists(path));
  }
  fs::remove_all(dir);
}

TEST(MeshIo, PlyHeaderCountsMatchTheMesh) {
  const TriangleMesh mesh = tetrahedron();
  const std::string bytes = mesh_to_ply(mesh);
  EXPECT_NE(bytes.find("element vertex 4\n"), std::string::npos);
  EXPECT_NE(bytes.find("element face 4\n"), std::string::npos);
  const std::string obj = mesh_to_obj(mesh);
  EXPECT_NE(obj.find("\nf 1 3 2\n"), std::string::npos) << obj;
}

}  // namespace
}  // namespace sphereguard

#include "sphereguard/io/mesh_file.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unordered_map>
#include <vector>

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "io/point_cloud_parse.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/file_bytes.hpp"

namespace sphereguard {

namespace {

constexpr std::size_t kStlHeader = 84, kStlFacet = 50;  // binary STL: header + count, per facet
constexpr std::size_t kMaxTriangles = std::size_t{1} << 28;  // 268 M: far beyond any structure

const char* hint_for(MeshFileFormat format) {
  switch (format) {
    case MeshFileFormat::kStl:
      return "stl";
    case MeshFileFormat::kObj:
      return "obj";
    case MeshFileFormat::kPly:
      return "ply";
  }
  return "";
}

// ASCII STL starts with "solid" (after blanks); a binary file may too, so the size decides: a
// binary STL is exactly 84 + 50 n bytes for the n triangles its header declares.
bool looks_binary_stl(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  if (bytes.substr(i, 5) != "solid") return true;
  if (bytes.size() < kStlHeader) return false;
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  return bytes.size() == kStlHeader + kStlFacet * std::size_t{count};
}

// Our own checks of the binary STL layout: assimp's messages for these cases are terse.
void check_binary_stl(std::string_view bytes, const std::string& source) {
  if (bytes.size() < kStlHeader) {
    throw InputError(source + ": truncated binary STL: " + std::to_string(bytes.size()) +
                     " bytes, expected at least 84 (80-byte header and triangle count)");
  }
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);  // little-endian on every supported target
  if (count == 0) throw InputError(source + ": binary STL declares 0 triangles (empty mesh)");
  if (count > kMaxTriangles) {
    throw InputError(source + ": binary STL declares " + std::to_string(count) +
                     " triangles, expected at most " + std::to_string(kMaxTriangles));
  }
  const std::size_t expected = kStlHeader + kStlFacet * std::size_t{count};
  if (bytes.size() != expected) {
    throw InputError(source +
                     (bytes.size() < expected ? ": truncated binary STL" : ": binary STL") +
                     ": the header declares " + std::to_string(count) + " triangles (" +
                     std::to_string(expected) + " bytes), the file has " +
                     std::to_string(bytes.size()) + " bytes");
  }
}

// Vertex lines `v x y z w` (OBJ): the importer divides by the weight w, which the OBJ format
// defines for rational curves only; a weight other than 1 is refused rather than reinterpreted.
void check_obj_vertex_weights(std::string_view bytes, const std::string& source) {
  std::size_t line = 0;
  for (std::size_t at = 0; at < bytes.size();) {
    const std::size_t end = std::min(bytes.find('\n', at), bytes.size());
    const std::string_view text = bytes.substr(at, end - at);
    at = end + 1;
    ++line;
    std::size_t i = 0;
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    if (text.size() < i + 2 || text[i] != 'v' || (text[i + 1] != ' ' && text[i + 1] != '\t'))
      continue;
    const std::string values(text.substr(i + 1));
    const char* p = values.c_str();
    double number[7];
    int n = 0;
    for (char* next = nullptr; n < 7; ++n) {
      number[n] = std::strtod(p, &next);
      if (next == p) break;
      p = next;
    }
    if ((n == 4 || n == 7) && number[3] != 1.0) {
      char what[96];
      std::snprintf(what, sizeof what, "%g", number[3]);
      throw InputError(source + ":" + std::to_string(line) + ": vertex weight w = " + what +
                       " (the 4th value of a `v` line); expected `v x y z` (a weight, if any, " +
                       "of 1: weighted vertices belong to rational curves, not to meshes)");
    }
  }
}

// PLY (after the strict reader accepted the header): the importer reads a mesh right only with
// the vertex element first and the face element next; another element before either left the
// faces without indices or read other records as faces.
void check_ply_element_order(std::string_view bytes, const std::string& source) {
  internal::LineCursor cursor(bytes);
  internal::TextLine line;
  std::vector<std::string_view> f;
  int seen = 0;        // elements so far
  std::string second;  // the element after the vertices, and its line
  std::size_t second_line = 0;
  while (cursor.next(line)) {
    internal::split_fields(line.text, f);
    if (!f.empty() && f[0] == "end_header") return;
    if (f.size() < 2 || f[0] != "element") continue;
    const std::string name(f[1]);
    const char* rule =
        "; a PLY mesh must declare its vertices first, then its faces, then any other element";
    if (seen == 0 && name != "vertex") {
      internal::fail_at_line(source, line.number,
                             "element '" + name + "' comes before 'element vertex'" + rule);
    }
    if (seen >= 2 && name == "face") {
      internal::fail_at_line(source, line.number,
                             "element 'face' comes after element '" + second + "' (line " +
                                 std::to_string(second_line) + ")" + rule);
    }
    if (seen == 1) second = name, second_line = line.number;
    ++seen;
  }
}

// Bound (m, file units) on how far the importer's float coordinates lie from the file's values:
// binary STL stores floats, read exactly; text and double coordinates are parsed into float,
// measured within 2 float steps of the value (tests/io/mesh_file_test.cpp): 2^-21 |x| per axis
// allows twice that.
double file_rounding_of(const TriangleMesh& mesh, bool exact) {
  if (exact) return 0.0;
  double largest = 0.0;
  for (const Vec3& v : mesh.vertices) largest = std::max(largest, v.cwiseAbs().maxCoeff());
  return std::sqrt(3.0) * std::ldexp(largest, -21);
}

// Faces as the importer produced them: each with at least one index, every index naming a vertex
// of its mesh (checked before any post-processing step reads them). Sets each mesh's primitive
// types from its faces (the OBJ importer omits points and lines mixed with triangles, which the
// validation step would refuse).
void check_raw_scene(aiScene& scene, const std::string& source) {
  if (scene.mNumMeshes > 0 && scene.mMeshes == nullptr)
    throw InputError(source + ": the mesh file declares meshes but holds none");
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    aiMesh* part = scene.mMeshes[m];
    if (part == nullptr || (part->mNumVertices > 0 && part->mVertices == nullptr) ||
        (part->mNumFaces > 0 && part->mFaces == nullptr)) {
      throw InputError(source + ": mesh " + std::to_string(m) + " is incomplete (no vertex or " +
                       "face data)");
    }
    unsigned types = 0;
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      types |= face.mNumIndices == 1   ? aiPrimitiveType_POINT
               : face.mNumIndices == 2 ? aiPrimitiveType_LINE
               : face.mNumIndices == 3 ? aiPrimitiveType_TRIANGLE
                                       : aiPrimitiveType_POLYGON;
      if (face.mNumIndices == 0 || face.mIndices == nullptr) {
        throw InputError(source + ": face " + std::to_string(f) + " of mesh " + std::to_string(m) +
                         " has no vertex indices, expected 3 or more");
      }
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= part->mNumVertices) {
          throw InputError(source + ": face " + std::to_string(f) + " has vertex index " +
                           std::to_string(face.mIndices[k]) + ", expected < " +
                           std::to_string(part->mNumVertices));
        }
      }
    }
    part->mPrimitiveTypes = types;
  }
}

// Exact-position vertex welding across all of assimp's meshes (it joins within one mesh only).
class Welder {
 public:
  std::uint32_t add(const aiVector3D& p, TriangleMesh& mesh) {
    const Key key{p.x, p.y, p.z};
    const auto [it, inserted] =
        index_.try_emplace(key, static_cast<std::uint32_t>(mesh.vertices.size()));
    if (inserted) mesh.vertices.emplace_back(p.x, p.y, p.z);
    return it->second;
  }

 private:
  struct Key {
    float x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint32_t b[3];
      std::memcpy(b, &k, sizeof b);
      std::uint64_t h = b[0];
      h = h * 0x9e3779b97f4a7c15ULL ^ b[1];
      h = h * 0x9e3779b97f4a7c15ULL ^ b[2];
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  std::unordered_map<Key, std::uint32_t, Hash> index_;
};

}  // namespace

MeshFileFormat mesh_file_format_for(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".stl") return MeshFileFormat::kStl;
  if (ext == ".obj") return MeshFileFormat::kObj;
  if (ext == ".ply") return MeshFileFormat::kPly;
  throw InputError(path.string() + ": unknown mesh format '" + path.extension().string() +
                   "' (expected the extension .stl, .obj or .ply)");
}

TriangleMesh parse_mesh(std::string_view bytes, MeshFileFormat format, const std::string& source) {
  if (bytes.empty()) throw InputError(source + ": empty file (expected a mesh)");
  const bool binary_stl = format == MeshFileFormat::kStl && looks_binary_stl(bytes);
  if (binary_stl) check_binary_stl(bytes, source);
  if (format == MeshFileFormat::kObj) check_obj_vertex_weights(bytes, source);
  // PLY: the whole file through sphereguard's strict PLY reader first (header grammar, counts
  // against the data, list lengths, finite vertices): assimp 5.2's PLY importer crashes or hangs
  // on malformed headers (fuzz/findings/README.md), so it only sees files that reader accepts.
  if (format == MeshFileFormat::kPly) {
    (void)internal::parse_ply(bytes, source);
    check_ply_element_order(bytes, source);
  }

  Assimp::Importer importer;
  // Import without post-processing, check the raw faces (assimp's Triangulate step asserts, and
  // aborts the process, on faces without indices), then post-process.
  const aiScene* scene =
      importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0u, hint_for(format));
  // The importer owns the scene; only its primitive-type flags are corrected in place.
  if (scene != nullptr) check_raw_scene(*const_cast<aiScene*>(scene), source);
  // Welding, degenerate faces, points and lines are handled below (faster than assimp's steps).
  const unsigned flags =
      aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_PreTransformVertices;
  if (scene != nullptr) scene = importer.ApplyPostProcessing(flags);
  if (scene == nullptr) {
    throw InputError(source + ": cannot read the " + std::string(hint_for(format)) +
                     " mesh: " + importer.GetErrorString());
  }

  TriangleMesh mesh;
  Welder welder;
  std::size_t skipped = 0, faces = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw InputError(source + ": vertex " + std::to_string(v) + " of mesh " +
                         std::to_string(m) + " has a non-finite coordinate (NaN or infinite; " +
                         "expected finite metres)");
      }
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      ++faces;
      if (face.mNumIndices != 3) continue;  // points and lines: not surface
      std::array<std::uint32_t, 3> t{};
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= part->mNumVertices) {
          throw InputError(source + ": face " + std::to_string(f) + " has vertex index " +
                           std::to_string(face.mIndices[k]) + ", expected < " +
                           std::to_string(part->mNumVertices));
        }
        t[k] = welder.add(part->mVertices[face.mIndices[k]], mesh);
      }
      const Vec3& a = mesh.vertices[t[0]];
      const double twice_area = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
      if (!(twice_area > 0.0)) {
        ++skipped;  // repeated or collinear vertices: a line, checked against the rest below
        mesh.collapsed.push_back({t, faces});
        continue;
      }
      mesh.triangles.push_back(t);
      if (mesh.triangles.size() > kMaxTriangles) {
        throw InputError(source + ": more than " + std::to_string(kMaxTriangles) +
                         " triangles (expected at most that many)");
      }
    }
  }
  if (mesh.triangles.empty()) {
    throw InputError(source + ": no triangle with a non-zero area (" + std::to_string(skipped) +
                     " degenerate ones skipped); expected a surface mesh");
  }
  validate_mesh(mesh, source);
  mesh.file_rounding = file_rounding_of(mesh, binary_stl);
  return mesh;
}

TriangleMesh read_mesh_file(const std::filesystem::path& path) {
  const MeshFileFormat format = mesh_file_format_for(path);
  return parse_mesh(read_file_bytes(path, "mesh file").view(), format, path.string());
}

}  // namespace sphereguard

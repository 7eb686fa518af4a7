#include "sphereguard/io/mesh_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <sstream>
#include <unordered_map>
#include <vector>

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/file_bytes.hpp"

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
  if (bytes.size() < expected) {
    throw InputError(source + ": truncated binary STL: the header declares " +
                     std::to_string(count) + " triangles (" + std::to_string(expected) +
                     " bytes), the file has " + std::to_string(bytes.size()) + " bytes");
  }
}

// Bytes of a PLY scalar type, 0 if unknown.
std::size_t ply_type_size(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" ||
      type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

// Our own checks of the PLY header against the data (assimp accepts a body shorter than the
// declared counts, and runs out of memory on huge ones): counts within limits, and the body long
// enough: ASCII, one non-empty line per element; binary, the fixed part of every element.
void check_ply(std::string_view bytes, const std::string& source) {
  const std::size_t end = bytes.find("end_header");
  if (bytes.substr(0, 3) != "ply" || end == std::string_view::npos) return;  // assimp reports it
  std::istringstream header{std::string(bytes.substr(0, end))};
  std::string line, format;
  struct Element {
    std::string name;
    unsigned long long count = 0;
    std::size_t fixed = 0;  // bytes per element without list items
  };
  std::vector<Element> elements;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      words >> format;
    } else if (word == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      if (count.empty() || count.find_first_not_of("0123456789") != std::string::npos ||
          count.size() > 12) {
        throw InputError(source + ": PLY element '" + e.name + "' has count '" + count +
                         "', expected a non-negative integer");
      }
      e.count = std::stoull(count);
      if (e.count > kMaxTriangles) {
        throw InputError(source + ": PLY declares " + count + " elements '" + e.name +
                         "', expected at most " + std::to_string(kMaxTriangles));
      }
      elements.push_back(e);
    } else if (word == "property" && !elements.empty()) {
      std::string type;
      words >> type;
      if (type == "list") words >> type;  // the count's type; items vary
      elements.back().fixed += ply_type_size(type);
    }
  }
  std::size_t body = bytes.find('\n', end);
  body = body == std::string_view::npos ? bytes.size() : body + 1;
  const std::string_view data = bytes.substr(body);
  unsigned long long total = 0;
  std::size_t needed = 0;
  for (const Element& e : elements) {
    total += e.count;
    needed += static_cast<std::size_t>(e.count) * e.fixed;
  }
  if (format == "ascii") {
    unsigned long long lines = 0;
    for (std::size_t i = 0; i < data.size();) {
      const std::size_t next = std::min(data.find('\n', i), data.size());
      if (data.substr(i, next - i).find_first_not_of(" \t\r") != std::string_view::npos) ++lines;
      i = next + 1;
    }
    if (lines != total) {
      throw InputError(source + ": PLY header declares " + std::to_string(total) +
                       " elements (one line each), the body has " + std::to_string(lines) +
                       " lines");
    }
  } else if (data.size() < needed) {
    throw InputError(source + ": truncated binary PLY: the header's counts need at least " +
                     std::to_string(needed) + " bytes of data, the file has " +
                     std::to_string(data.size()));
  }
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
  if (format == MeshFileFormat::kStl && looks_binary_stl(bytes)) check_binary_stl(bytes, source);
  if (format == MeshFileFormat::kPly) check_ply(bytes, source);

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
  std::size_t skipped = 0;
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
        ++skipped;  // repeated or collinear vertices: a line, not a surface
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
  return mesh;
}

TriangleMesh read_mesh_file(const std::filesystem::path& path) {
  const MeshFileFormat format = mesh_file_format_for(path);
  return parse_mesh(read_file_bytes(path, "mesh file").view(), format, path.string());
}

}  // namespace sphereguard

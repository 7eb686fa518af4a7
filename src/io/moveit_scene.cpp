#include "sphereguard/io/moveit_scene.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "sphereguard/core/error.hpp"
#include "sphereguard/core/file_bytes.hpp"
#include "sphereguard/geometry/enclosing_meshes.hpp"

namespace sphereguard {

namespace {

// The whitespace-separated words of the text with their 1-based line numbers; object names take
// the rest of their line (they may hold spaces).
class SceneWords {
 public:
  SceneWords(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {
    bool in_word = false;
    for (const char c : text_) {
      if (!is_space(c) && !in_word) ++total_words_;
      in_word = !is_space(c);
    }
  }

  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(source_ + ":" + std::to_string(line_) + ": " + message);
  }

  /// The next word; "" at the end of the text.
  std::string_view word() {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }

  /// The rest of the current line, trimmed.
  std::string rest_of_line() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    std::string_view rest = text_.substr(start, pos_ - start);
    while (!rest.empty() && is_space(rest.back())) rest.remove_suffix(1);
    return std::string(rest);
  }

  /// A finite number named `what` in the message when the next word is not one.
  double number(const std::string& what) {
    const std::string_view w = word();
    double value = 0.0;
    const auto [end, error] = std::from_chars(w.data(), w.data() + w.size(), value);
    if (w.empty() || error != std::errc() || end != w.data() + w.size() || !std::isfinite(value)) {
      fail("expected " + what + " (a number), found " + shown(w));
    }
    return value;
  }

  /// A count in [0, max] named `what`.
  std::size_t count(const std::string& what, std::size_t max) {
    const std::string_view w = word();
    std::size_t value = 0;
    const auto [end, error] = std::from_chars(w.data(), w.data() + w.size(), value);
    if (w.empty() || error != std::errc() || end != w.data() + w.size() || value > max) {
      fail("expected " + what + " (a whole number up to " + std::to_string(max) + "), found " +
           shown(w));
    }
    return value;
  }

  /// Words in the whole text (an upper bound for any count read from it).
  std::size_t total_words() const noexcept { return total_words_; }

  /// Whether the first non-empty line after the first "*" line holds a space: then the file has
  /// object poses and subframes (MoveIt's own test for its newer format).
  bool has_object_poses() const {
    std::size_t star = text_.find("\n*");
    if (star == std::string_view::npos) return false;
    std::size_t p = text_.find('\n', star + 1);
    while (p != std::string_view::npos && p + 1 < text_.size()) {
      const std::size_t end = std::min(text_.find('\n', p + 1), text_.size());
      std::string_view line = text_.substr(p + 1, end - p - 1);
      while (!line.empty() && is_space(line.back())) line.remove_suffix(1);
      while (!line.empty() && is_space(line.front())) line.remove_prefix(1);
      if (!line.empty()) return line.find(' ') != std::string_view::npos;
      p = end;
    }
    return false;
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  static std::string shown(std::string_view w) {
    return w.empty() ? std::string("the end of the file")
                     : "'" + std::string(w.substr(0, 40)) + "'";
  }
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string_view text_;
  std::string source_;
  std::size_t pos_ = 0;
  std::size_t total_words_ = 0;
  int line_ = 1;
};

// A pose as the file writes it: x y z, then the quaternion qx qy qz qw (normalised).
Pose3 read_pose(SceneWords& in, const std::string& what) {
  Vec3 t;
  for (int i = 0; i < 3; ++i) t[i] = in.number(what + " position " + "xyz"[i]);
  double q[4];
  for (int i = 0; i < 4; ++i) q[i] = in.number(what + " quaternion " + "xyzw"[i]);
  const Eigen::Quaterniond rotation(q[3], q[0], q[1], q[2]);
  if (rotation.norm() < 1e-9) in.fail(what + " quaternion is zero: not a rotation");
  Pose3 X = Pose3::Identity();
  X.linear() = rotation.normalized().toRotationMatrix();
  X.translation() = t;
  return X;
}

double positive(SceneWords& in, const std::string& what) {
  const double value = in.number(what);
  if (value <= 0.0) in.fail(what + " must be positive (m), got " + std::to_string(value));
  return value;
}

// A mesh shape: "v t", v vertices "x y z", t triangles "i j k" (0-based).
TriangleMesh read_mesh(SceneWords& in) {
  const std::size_t left = in.total_words();  // each vertex and triangle takes 3 words
  TriangleMesh mesh;
  const std::size_t v = in.count("mesh vertex count", left / 3);
  const std::size_t t = in.count("mesh triangle count", left / 3);
  mesh.vertices.resize(v);
  for (Vec3& p : mesh.vertices) {
    for (int i = 0; i < 3; ++i) p[i] = in.number(std::string("mesh vertex ") + "xyz"[i]);
  }
  mesh.triangles.resize(t);
  for (auto& tri : mesh.triangles) {
    for (auto& index : tri) {
      if (v == 0) in.fail("a mesh with triangles has no vertices");
      index = static_cast<std::uint32_t>(in.count("mesh vertex index", v - 1));
    }
  }
  // As read_mesh_file does: zero-area triangles (repeated or collinear corners) bound nothing, and
  // their lines are checked against the rest when the mesh is certified.
  std::vector<std::array<std::uint32_t, 3>> kept;
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const auto& tri = mesh.triangles[k];
    const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
    if ((b - a).cross(c - a).squaredNorm() == 0.0) {
      mesh.collapsed.push_back({tri, k + 1});
    } else {
      kept.push_back(tri);
    }
  }
  mesh.triangles = std::move(kept);
  return mesh;
}

// One shape in its own frame S: a box or a mesh of the structure (the box's centre and rotation
// are applied by the caller).
struct ShapeInS {
  std::optional<Vec3> box_half_extents;
  TriangleMesh mesh;
};

ShapeInS read_shape(SceneWords& in) {
  const std::string type(in.word());
  ShapeInS shape;
  if (type == "box") {
    Vec3 size;
    for (int i = 0; i < 3; ++i) size[i] = positive(in, std::string("box size ") + "xyz"[i]);
    shape.box_half_extents = size / 2.0;
  } else if (type == "cylinder" || type == "cone") {
    const double r = positive(in, type + " radius");
    const double l = positive(in, type + " length");
    shape.mesh = type == "cylinder" ? enclosing_cylinder(r, l, kMoveitCurveTolerance)
                                    : enclosing_cone(r, l, kMoveitCurveTolerance);
  } else if (type == "sphere") {
    shape.mesh = enclosing_sphere(positive(in, "sphere radius"), kMoveitCurveTolerance);
  } else if (type == "mesh") {
    shape.mesh = read_mesh(in);
  } else if (type == "plane") {
    in.fail("a plane is unbounded: its surface cannot be covered by spheres (give a thin box)");
  } else {
    in.fail("unknown shape '" + type.substr(0, 40) +
            "' (expected box, cylinder, cone, sphere or mesh)");
  }
  return shape;
}

// Adds one shape placed at X_WP (W from the shape's own frame) to the structure.
void add_shape(SceneWords& in, ShapeInS shape, const Pose3& X_WP, const std::string& name,
               Structure& out) {
  if (shape.box_half_extents) {
    out.boxes.push_back({name, X_WP.translation(), *shape.box_half_extents, X_WP.linear()});
    return;
  }
  transform_mesh(shape.mesh, X_WP.linear(), X_WP.translation(), 1.0);
  try {
    validate_mesh(shape.mesh, name);
    require_world_mesh(shape.mesh, name);
  } catch (const InputError& e) {
    in.fail(std::string("shape ") + e.what());
  }
  out.meshes.push_back({name, std::move(shape.mesh), {}});
}

// One object after its "*": name, [pose], shapes (each with pose and colour), [subframes].
void read_object(SceneWords& in, bool object_poses, const Pose3& X_WS, Structure& out) {
  const std::string name = in.rest_of_line();
  if (name.empty()) in.fail("an object has no name after '*'");
  const Pose3 X_SO = object_poses ? read_pose(in, "object '" + name + "'") : Pose3::Identity();
  const std::size_t shapes = in.count("shape count of object '" + name + "'", in.total_words());
  for (std::size_t k = 1; k <= shapes; ++k) {
    const std::string shape_name = shapes == 1 ? name : name + "/" + std::to_string(k);
    ShapeInS shape = read_shape(in);
    const Pose3 X_OP = read_pose(in, "shape '" + shape_name + "'");
    for (int i = 0; i < 4; ++i) in.number("shape '" + shape_name + "' colour " + "rgba"[i]);
    add_shape(in, std::move(shape), X_WS * X_SO * X_OP, shape_name, out);
  }
  if (!object_poses) return;
  const std::size_t subframes =
      in.count("subframe count of object '" + name + "'", in.total_words());
  for (std::size_t k = 0; k < subframes; ++k) {
    in.word();  // subframe name: a frame, not geometry
    read_pose(in, "subframe of object '" + name + "'");
  }
}

}  // namespace

Structure parse_moveit_scene(std::string_view text, const std::string& source, const Pose3& X_WS) {
  SceneWords in(text, source);
  const bool object_poses = in.has_object_poses();
  in.rest_of_line();  // the scene's name
  Structure out;
  for (;;) {
    const std::string_view marker = in.word();
    if (marker == ".") break;
    if (marker != "*") {
      in.fail(marker.empty() ? std::string("the file ends before its closing '.' line")
                             : "expected '*' (an object) or '.' (the end), found '" +
                                   std::string(marker.substr(0, 40)) + "'");
    }
    read_object(in, object_poses, X_WS, out);
  }
  if (out.boxes.empty() && out.meshes.empty()) in.fail("the scene has no shapes");
  return out;
}

Structure read_moveit_scene(const std::filesystem::path& path, const Pose3& X_WS) {
  return parse_moveit_scene(read_text_file(path, "MoveIt scene"), path.string(), X_WS);
}

}  // namespace sphereguard

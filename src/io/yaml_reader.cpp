#include "io/yaml_reader.hpp"

#include <cmath>
#include <map>
#include <set>
#include <utility>

#include <Eigen/Geometry>

#include "sphereguard/core/error.hpp"
#include "sphereguard/core/world_range.hpp"

namespace sphereguard {

namespace {
std::string child_path(const std::string& path, const char* key) {
  return path == "the scene" ? std::string(key) : path + "." + key;
}
}  // namespace

void YamlReader::check_unique_keys(const YAML::Node& root) const {
  // Iterative, and each container once (an alias repeats a node: its mark is the anchor's), so
  // that neither deep nesting nor aliases of aliases make the walk expensive.
  std::vector<YAML::Node> stack = {root};
  std::set<std::pair<int, int>> seen;
  while (!stack.empty()) {
    const YAML::Node node = stack.back();
    stack.pop_back();
    if (!node.IsMap() && !node.IsSequence()) continue;
    const YAML::Mark mark = node.Mark();
    if (!mark.is_null() && !seen.insert({mark.pos, node.IsMap() ? 1 : 0}).second) continue;
    if (node.IsSequence()) {
      for (const YAML::Node& item : node) stack.push_back(item);
      continue;
    }
    std::map<std::string, int> first_line;
    for (const auto& entry : node) {
      stack.push_back(entry.second);
      if (!entry.first.IsScalar()) continue;
      const int line = entry.first.Mark().line + 1;
      const auto [at, inserted] = first_line.emplace(entry.first.Scalar(), line);
      if (!inserted) {
        throw InputError(location(entry.first) + ": duplicate key '" + entry.first.Scalar() +
                         "' (first at line " + std::to_string(at->second) +
                         "); expected each key once in a mapping");
      }
    }
  }
}

YAML::Node YamlReader::parse(const std::string& text) const {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root || root.IsNull()) throw InputError(source_ + ": empty file, expected a YAML mapping");
    check_unique_keys(root);
    return root;
  } catch (const YAML::Exception& e) {
    throw InputError(source_ + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": invalid YAML: " + e.msg);
  }
}

std::string YamlReader::location(const YAML::Node& node) const {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return source_;
  return source_ + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

void YamlReader::fail(const YAML::Node& node, const std::string& path,
                      const std::string& message) const {
  throw InputError(location(node) + ": " + path + ": " + message);
}

void YamlReader::expect_map(const YAML::Node& node, const std::string& path) const {
  if (!node.IsMap()) fail(node, path, "expected a mapping of keys to values");
}

void YamlReader::check_keys(const YAML::Node& node, const std::string& path,
                            std::initializer_list<const char*> allowed) const {
  expect_map(node, path);
  for (const auto& entry : node) {
    const std::string key = entry.first.Scalar();
    bool known = false;
    for (const char* name : allowed) known = known || key == name;
    if (known) continue;
    std::string list;
    for (const char* name : allowed) list += (list.empty() ? "" : ", ") + std::string(name);
    throw InputError(location(entry.first) + ": " + path + ": unknown key '" + key +
                     "'; expected one of: " + list);
  }
}

const YAML::Node& YamlReader::require(const YAML::Node& node, const char* key,
                                      const std::string& path, YAML::Node& out) const {
  // node[key] of a missing key is an invalid node; assigning one with operator= throws
  // YAML::InvalidNode, so test it first and rebind `out` with reset().
  const YAML::Node value = node[key];
  if (!value) fail(node, path, std::string("missing required key '") + key + "'");
  out.reset(value);
  return out;
}

double YamlReader::number(const YAML::Node& node, const char* key, const std::string& path) const {
  YAML::Node value;
  require(node, key, path, value);
  double result = 0.0;
  if (!value.IsScalar() || !YAML::convert<double>::decode(value, result)) {
    fail(value, child_path(path, key),
         "expected a number, got '" + (value.IsScalar() ? value.Scalar() : "a non-scalar") + "'");
  }
  if (!std::isfinite(result)) fail(value, child_path(path, key), "expected a finite number");
  return result;
}

double YamlReader::positive(const YAML::Node& node, const char* key,
                            const std::string& path) const {
  const double value = number(node, key, path);
  if (!(value > 0.0)) fail(node[key], child_path(path, key), "expected a positive number");
  return value;
}

std::string YamlReader::string(const YAML::Node& node, const char* key,
                               const std::string& path) const {
  YAML::Node value;
  require(node, key, path, value);
  if (!value.IsScalar()) fail(value, child_path(path, key), "expected a string");
  return value.Scalar();
}

Eigen::VectorXd YamlReader::vector(const YAML::Node& node, const char* key, const std::string& path,
                                   int size) const {
  YAML::Node value;
  require(node, key, path, value);
  return vector_node(value, child_path(path, key), size);
}

Eigen::VectorXd YamlReader::vector_node(const YAML::Node& value, const std::string& where,
                                        int size) const {
  if (!value.IsSequence() || static_cast<int>(value.size()) != size) {
    fail(value, where, "expected a list of " + std::to_string(size) + " numbers");
  }
  Eigen::VectorXd out(size);
  for (int i = 0; i < size; ++i) {
    double x = 0.0;
    if (!value[i].IsScalar() || !YAML::convert<double>::decode(value[i], x) || !std::isfinite(x)) {
      fail(value[i], where + "[" + std::to_string(i) + "]", "expected a finite number");
    }
    out[i] = x;
  }
  return out;
}

Vec3 YamlReader::vec3(const YAML::Node& node, const char* key, const std::string& path) const {
  return vector(node, key, path, 3);
}

Vec3 YamlReader::world_point(const YAML::Node& node, const char* key,
                             const std::string& path) const {
  const Vec3 p = vec3(node, key, path);
  wrap(node[key], child_path(path, key), [&] { require_world_point(p, "point"); });
  return p;
}

double YamlReader::length(const YAML::Node& node, const char* key, const std::string& path) const {
  const double value = number(node, key, path);
  wrap(node[key], child_path(path, key), [&] { require_extent(std::fabs(value), "length"); });
  return value;
}

Eigen::Vector2d YamlReader::vec2(const YAML::Node& node, const char* key,
                                 const std::string& path) const {
  return vector(node, key, path, 2);
}

Mat3 YamlReader::rotation_rpy_deg(const YAML::Node& node, const char* key,
                                  const std::string& path) const {
  if (!node[key]) return Mat3::Identity();
  const Vec3 rpy_deg = vec3(node, key, path);
  wrap(node[key], child_path(path, key), [&] {
    for (int k = 0; k < 3; ++k) require_angle_deg(rpy_deg[k], "angle " + std::to_string(k));
  });
  const Vec3 rpy = rpy_deg * (M_PI / 180.0);
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

double YamlReader::number_or(const YAML::Node& node, const char* key, const std::string& path,
                             double fallback) const {
  return node[key] ? number(node, key, path) : fallback;
}

std::vector<Vec3> YamlReader::vec3_list(const YAML::Node& node, const char* key,
                                        const std::string& path) const {
  YAML::Node list;
  require(node, key, path, list);
  const std::string where = child_path(path, key);
  if (!list.IsSequence()) fail(list, where, "expected a list of [x, y, z] points");
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    out.push_back(vector_node(list[i], where + "[" + std::to_string(i) + "]", 3));
  }
  return out;
}

void YamlReader::for_each_item(
    const YAML::Node& node, const char* key, const std::string& path,
    const std::function<void(const YAML::Node&, const std::string&)>& fn) const {
  const YAML::Node list = node[key];
  if (!list) return;
  const std::string where = child_path(path, key);
  if (!list.IsSequence()) fail(list, where, "expected a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    fn(list[i], where + "[" + std::to_string(i) + "]");
  }
}

void YamlReader::wrap(const YAML::Node& node, const std::string& path,
                      const std::function<void()>& fn) const {
  try {
    fn();
  } catch (const InputError& e) {
    fail(node, path, e.what());
  }
}

}  // namespace sphereguard

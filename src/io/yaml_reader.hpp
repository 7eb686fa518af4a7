#pragma once
// Strict YAML field access: every error names the file, line, column and key path.
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "sphereguard/core/types.hpp"

namespace sphereguard {

/// Reads typed fields from YAML nodes of one source; throws InputError "<source>:<line>:<col>:
/// ...".
class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  /// Parses the text; InputError for bad YAML, an empty file or a key given twice in one mapping
  /// (naming both lines).
  YAML::Node parse(const std::string& text) const;
  /// The source named in errors (the file).
  const std::string& source() const noexcept { return source_; }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                         const std::string& message) const;
  void expect_map(const YAML::Node& node, const std::string& path) const;
  /// Rejects keys outside `allowed`, naming the key and listing the allowed ones.
  void check_keys(const YAML::Node& node, const std::string& path,
                  std::initializer_list<const char*> allowed) const;
  /// Required scalar fields.
  double number(const YAML::Node& node, const char* key, const std::string& path) const;
  double positive(const YAML::Node& node, const char* key, const std::string& path) const;
  std::string string(const YAML::Node& node, const char* key, const std::string& path) const;
  Vec3 vec3(const YAML::Node& node, const char* key, const std::string& path) const;
  /// A required [x, y, z] point in W within the coordinate rule (core/world_range.hpp).
  Vec3 world_point(const YAML::Node& node, const char* key, const std::string& path) const;
  /// A required length (m) with |value| <= 10 km (core/world_range.hpp); its sign is not checked.
  double length(const YAML::Node& node, const char* key, const std::string& path) const;
  Eigen::Vector2d vec2(const YAML::Node& node, const char* key, const std::string& path) const;
  /// Optional [roll, pitch, yaw] in degrees as R = Rz(yaw) Ry(pitch) Rx(roll); identity if absent.
  Mat3 rotation_rpy_deg(const YAML::Node& node, const char* key, const std::string& path) const;
  /// Optional number: `fallback` when the key is absent.
  double number_or(const YAML::Node& node, const char* key, const std::string& path,
                   double fallback) const;
  /// A list of `size` finite numbers at `value` (named `where` in errors).
  Eigen::VectorXd vector_node(const YAML::Node& value, const std::string& where, int size) const;
  /// Required list of 3-vectors.
  std::vector<Vec3> vec3_list(const YAML::Node& node, const char* key,
                              const std::string& path) const;
  /// Calls fn(item, "path.key[i]") for each item of an optional sequence.
  void for_each_item(const YAML::Node& node, const char* key, const std::string& path,
                     const std::function<void(const YAML::Node&, const std::string&)>& fn) const;
  /// Runs fn, prefixing any InputError it throws with this node's location.
  void wrap(const YAML::Node& node, const std::string& path, const std::function<void()>& fn) const;

 private:
  void check_unique_keys(const YAML::Node& root) const;
  const YAML::Node& require(const YAML::Node& node, const char* key, const std::string& path,
                            YAML::Node& out) const;
  std::string location(const YAML::Node& node) const;
  Eigen::VectorXd vector(const YAML::Node& node, const char* key, const std::string& path,
                         int size) const;
  std::string source_;
};

}  // namespace sphereguard

#include "sphereguard/io/intruder_file.hpp"

#include <yaml-cpp/yaml.h>

#include "io/yaml_reader.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/file_bytes.hpp"

namespace sphereguard {

namespace {

void read_shape(const YamlReader& in, const YAML::Node& item, const std::string& path,
                Intruder& out) {
  if (bool(item["sphere"]) == bool(item["box"])) {
    in.fail(item, path, "give exactly one of 'sphere' (radius) or 'box' (half_extents)");
  }
  if (item["sphere"]) {
    const YAML::Node s = item["sphere"];
    in.expect_map(s, path + ".sphere");
    in.check_keys(s, path + ".sphere", {"radius"});
    out.radius = in.positive(s, "radius", path + ".sphere");
    return;
  }
  const YAML::Node b = item["box"];
  in.expect_map(b, path + ".box");
  in.check_keys(b, path + ".box", {"half_extents", "rotation_rpy_deg"});
  out.is_box = true;
  out.half_extents = in.vec3(b, "half_extents", path + ".box");
  out.rotation = in.rotation_rpy_deg(b, "rotation_rpy_deg", path + ".box");
}

}  // namespace

std::vector<Intruder> parse_intruders(const std::string& text, const std::string& source) {
  const YamlReader in(source);
  const YAML::Node root = in.parse(text);
  in.expect_map(root, "the intruder file");
  in.check_keys(root, "the intruder file", {"intruders"});
  std::vector<Intruder> out;
  in.for_each_item(
      root, "intruders", "the intruder file", [&](const YAML::Node& item, const std::string& path) {
        in.check_keys(item, path, {"name", "sphere", "box", "appears_s", "path"});
        Intruder intruder;
        intruder.name = in.string(item, "name", path);
        read_shape(in, item, path, intruder);
        intruder.appears_s = in.number_or(item, "appears_s", path, 0.0);
        in.for_each_item(item, "path", path,
                         [&](const YAML::Node& point, const std::string& where) {
                           in.check_keys(point, where, {"t_s", "position"});
                           intruder.t_s.push_back(in.number(point, "t_s", where));
                           intruder.path.push_back(in.world_point(point, "position", where));
                         });
        in.wrap(item, path, [&] { validate_intruder(intruder); });
        out.push_back(std::move(intruder));
      });
  if (out.empty()) in.fail(root, "intruders", "expected a list of at least one intruder");
  return out;
}

std::vector<Intruder> load_intruder_file(const std::filesystem::path& path) {
  return parse_intruders(read_text_file(path, "intruder file"), path.string());
}

}  // namespace sphereguard

#pragma once
// Intruder files (YAML) for `sphereguard simulate`: the obstacles the plan did not know and how
// they move (docs/formats.md, "Intruder files").
#include <filesystem>
#include <string>
#include <vector>

#include "sphereguard/control/intruder.hpp"

namespace sphereguard {

/// Parses `intruders:`, a list of {name, sphere: {radius} | box: {half_extents,
/// rotation_rpy_deg}, appears_s, path: [{t_s, position}]}. InputError "<source>:<line>:<col>:
/// ..." naming the key for a missing or unknown key, a bad value, both or neither of sphere and
/// box, or a path whose times do not increase.
std::vector<Intruder> parse_intruders(const std::string& text, const std::string& source);

/// Reads and parses an intruder file; InputError naming it.
std::vector<Intruder> load_intruder_file(const std::filesystem::path& path);

}  // namespace sphereguard

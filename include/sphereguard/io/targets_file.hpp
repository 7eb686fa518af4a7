#pragma once
// The user's own cleaning targets as CSV (docs/formats.md, "Targets files"): `sphereguard bridge
// --targets FILE` and a scene's `task.targets: FILE`.
#include <filesystem>
#include <string>
#include <vector>

#include "sphereguard/path/surface_path.hpp"

namespace sphereguard {

/// Parses CSV text: a header row naming the columns x, y, z, nx, ny, nz (m, W as the scene's) and
/// optionally name and segment, in any order; then one target a row, its normal normalised.
/// InputError "<source>:<line>: ..." for an empty file, a missing, repeated or unknown column, a
/// wrong cell count, a value that is not a finite number, a zero normal, or fewer than 2 targets.
std::vector<PathTarget> parse_targets_csv(const std::string& text, const std::string& source);

/// Reads and parses a targets file (InputError naming the file as for parse_targets_csv).
std::vector<PathTarget> load_targets_csv(const std::filesystem::path& path);

}  // namespace sphereguard

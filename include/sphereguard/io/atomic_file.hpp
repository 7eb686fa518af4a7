#pragma once
// Output files are written to a temporary sibling and renamed, so no reader sees half a file.
#include <filesystem>
#include <string_view>

namespace sphereguard {

/// Writes `content` to `path` atomically (temporary file + rename); InputError naming the path on
/// failure. Parent directories are created.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace sphereguard

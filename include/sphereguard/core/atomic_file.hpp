#pragma once
// Output files are written to a unique temporary sibling, synced and renamed, so no reader sees
// half a file and a crash leaves the old file or the new one.
#include <filesystem>
#include <string_view>

namespace sphereguard {

/// Writes `content` to `path` atomically: a new temporary file in path's directory (a unique name,
/// created exclusively), write, fsync, rename over `path`, fsync the directory. Parent directories
/// are created. A `path` that exists and is not a regular file (or a link to one) is refused, not
/// replaced: a FIFO or a device stays what it is. On failure IoError naming the path and the OS
/// error; the old file is then intact and the temporary file removed. Safe to call from several
/// threads and processes at once: the file is then one caller's whole content.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// Removes the file `path` (nothing when it does not exist); IoError naming it on failure.
void remove_file(const std::filesystem::path& path);

/// fsync of the directory `dir` (its entries: renames and removals) ; IoError naming it on failure.
void sync_directory(const std::filesystem::path& dir);

}  // namespace sphereguard

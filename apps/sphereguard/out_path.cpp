#include "out_path.hpp"

#include <unistd.h>

#include <filesystem>

#include "sphereguard/core/error.hpp"

namespace sphereguard::cli {

namespace {

namespace fs = std::filesystem;

// `missing` does not exist: the nearest existing folder above it must be a writable directory,
// where the missing ones are then made.
void check_can_make(const fs::path& missing, const std::string& label) {
  std::error_code ec;
  fs::path above = missing.parent_path();
  while (!above.empty() && !fs::exists(above, ec)) above = above.parent_path();
  if (above.empty()) above = ".";
  if (!fs::is_directory(above, ec)) {
    throw InputError(label + ": " + above.string() + " is not a directory");
  }
  if (::access(above.c_str(), W_OK | X_OK) != 0) {
    throw InputError(label + ": the directory " + above.string() + " is not writable");
  }
}

}  // namespace

void check_out_dir(const std::string& dir, const char* option) {
  if (dir.empty()) return;
  const std::string label = std::string(option) + " " + dir;
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (!fs::exists(status)) return check_can_make(fs::path(dir), label);
  if (!fs::is_directory(status))
    throw InputError(label + ": a file is there, expected a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw InputError(label + ": the directory is not writable");
  }
}

void check_out_file(const std::string& file, const char* option) {
  if (file.empty()) return;
  const std::string label = std::string(option) + " " + file;
  std::error_code ec;
  if (fs::is_directory(file, ec))
    throw InputError(label + ": a directory is there, expected a file");
  check_can_make(fs::path(file), label);
}

}  // namespace sphereguard::cli

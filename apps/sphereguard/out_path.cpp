#include "out_path.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <filesystem>

#include "sphereguard/core/error.hpp"

namespace sphereguard::cli {

namespace {

namespace fs = std::filesystem;

// `missing` does not exist: the nearest existing folder above it must be a writable directory,
// where the missing ones are then made. The first missing one is made and removed again (access()
// says yes to root where mkdir fails: /proc, a name longer than the file system takes).
void check_can_make(const fs::path& missing, const std::string& label) {
  std::error_code ec;
  fs::path first = missing.lexically_normal();
  if (first.filename().empty()) first = first.parent_path();  // "dir/"
  fs::path above = first.parent_path();
  while (!above.empty() && !fs::exists(above, ec)) first = above, above = above.parent_path();
  if (above.empty()) above = ".";
  if (!fs::is_directory(above, ec)) {
    throw InputError(label + ": " + above.string() + " is not a directory");
  }
  if (::access(above.c_str(), W_OK | X_OK) != 0) {
    throw InputError(label + ": the directory " + above.string() + " is not writable");
  }
  if (::mkdir(first.c_str(), 0700) != 0) {
    throw InputError(label + ": cannot create " + first.string() + " (" + std::strerror(errno) +
                     ")");
  }
  ::rmdir(first.c_str());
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
  const fs::file_status status = fs::status(file, ec);
  if (fs::is_directory(status)) throw InputError(label + ": a directory is there, expected a file");
  if (fs::exists(status)) {
    if (!fs::is_regular_file(status)) {
      throw InputError(label +
                       ": not a regular file (a FIFO, device or socket), expected a file "
                       "to write");
    }
    return check_out_dir(
        fs::path(file).has_parent_path() ? fs::path(file).parent_path().string() : ".", option);
  }
  check_can_make(fs::path(file), label);
}

}  // namespace sphereguard::cli

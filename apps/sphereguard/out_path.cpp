#include "out_path.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include "sphereguard/core/error.hpp"

namespace sphereguard::cli {

namespace {

namespace fs = std::filesystem;

// `missing` does not exist: the nearest existing folder above it must be a writable directory,
// where the missing ones are then made. A uniquely named folder is made and removed there (access()
// says yes to root where mkdir fails: /proc), and each missing name must fit the file system. The
// missing folders themselves are not made: another run may be making them at the same time.
void check_can_make(const fs::path& missing, const std::string& label) {
  std::error_code ec;
  std::vector<std::string> names;  // the missing parts, deepest first
  fs::path above = missing.lexically_normal();
  if (above.filename().empty()) above = above.parent_path();  // "dir/"
  while (!above.empty() && !fs::exists(above, ec)) {
    names.push_back(above.filename().string());
    above = above.parent_path();
  }
  if (above.empty()) above = ".";
  if (!fs::is_directory(above, ec)) {
    throw InputError(label + ": " + above.string() + " is not a directory");
  }
  if (::access(above.c_str(), W_OK | X_OK) != 0) {
    throw InputError(label + ": the directory " + above.string() + " is not writable");
  }
  const long longest = ::pathconf(above.c_str(), _PC_NAME_MAX);
  for (const std::string& name : names) {
    if (longest > 0 && name.size() > static_cast<std::size_t>(longest)) {
      throw InputError(label + ": cannot create a folder named " + std::to_string(name.size()) +
                       " characters long in " + above.string() + " (it takes at most " +
                       std::to_string(longest) + ")");
    }
  }
  static std::atomic<unsigned> probes{0};
  const fs::path probe = above / (".sphereguard-probe-" + std::to_string(::getpid()) + "-" +
                                  std::to_string(probes.fetch_add(1)));
  if (::mkdir(probe.c_str(), 0700) != 0) {
    throw InputError(label + ": cannot create a folder in " + above.string() + " (" +
                     std::strerror(errno) + ")");
  }
  ::rmdir(probe.c_str());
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

#include "sphereguard/core/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <random>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

std::filesystem::path directory_of(const std::filesystem::path& path) {
  return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

// "<dir>/.<name>.tmp.<pid>.<n>.<random>": unique per call within the process (n), across
// processes (pid), and hard to guess (random); O_EXCL makes a clash fail instead of sharing.
std::filesystem::path temporary_name(const std::filesystem::path& path) {
  static std::atomic<std::uint64_t> counter{0};
  static const std::uint64_t seed = std::random_device{}();
  const std::uint64_t n = counter.fetch_add(1);
  return directory_of(path) /
         ("." + path.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
          std::to_string(n) + "." + std::to_string(seed % 1000000));
}

// Writes all of `content` to fd (a short write continues; write() returning 0 is EIO).
void write_all(int fd, std::string_view content, const std::filesystem::path& path) {
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw IoError(path.string(), "cannot write", errno);
    if (n == 0) throw IoError(path.string(), "cannot write (short write)", EIO);
    content.remove_prefix(static_cast<std::size_t>(n));
  }
}

}  // namespace

void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw IoError(dir.string(), "cannot open the directory to sync it", errno);
  // EINVAL: a file system that cannot sync directories (nothing to wait for).
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const int error = errno;
    ::close(fd);
    throw IoError(dir.string(), "cannot sync the directory", error);
  }
  ::close(fd);
}

void remove_file(const std::filesystem::path& path) {
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) {
    throw IoError(path.string(), "cannot remove", errno);
  }
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path dir = directory_of(path);
  std::error_code ec;
  // The rename would replace a FIFO, a device or a socket by a regular file.
  const std::filesystem::file_status there = std::filesystem::status(path, ec);
  if (std::filesystem::exists(there) && !std::filesystem::is_regular_file(there)) {
    throw IoError(path.string(),
                  "is not a regular file (a directory, FIFO, device or socket): not replaced",
                  std::filesystem::is_directory(there) ? EISDIR : EEXIST);
  }
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir.string(), "cannot create the directory", ec.value());
  std::filesystem::path temp;
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    temp = temporary_name(path);
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);  // umask applies
    if (fd < 0 && (errno != EEXIST || attempt == 100)) {
      throw IoError(path.string(), "cannot create a temporary file in " + dir.string(), errno);
    }
  }
  try {
    write_all(fd, content, path);
    if (::fsync(fd) != 0) throw IoError(path.string(), "cannot sync", errno);
    const int closed = ::close(fd);
    fd = -1;
    if (closed != 0) throw IoError(path.string(), "cannot write (close)", errno);
    if (::rename(temp.c_str(), path.c_str()) != 0) {
      throw IoError(path.string(), "cannot rename the temporary file into place", errno);
    }
  } catch (...) {
    if (fd >= 0) ::close(fd);
    ::unlink(temp.c_str());
    throw;
  }
  sync_directory(dir);
}

}  // namespace sphereguard

#include "sphereguard/core/output_set.hpp"

#include <algorithm>
#include <cerrno>
#include <stdexcept>
#include <system_error>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "sphereguard/core/atomic_file.hpp"
#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

// An open file descriptor, closed (and so unlocked) at scope exit.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const noexcept { return fd_; }

 private:
  int fd_;
};

// flock(fd, operation), retried when a signal interrupts the wait; IoError naming `path`.
void lock(int fd, int operation, const std::filesystem::path& path) {
  while (::flock(fd, operation) != 0) {
    if (errno != EINTR) throw IoError(path.string(), "cannot lock", errno);
  }
}

bool is_staged(const std::vector<std::pair<std::string, std::string>>& files,
               const std::string& name) {
  return std::any_of(files.begin(), files.end(), [&](const auto& f) { return f.first == name; });
}

}  // namespace

const std::vector<std::string>& output_set_file_names() {
  static const std::vector<std::string> names = {"env_spheres.csv",    "certificate.json",
                                                 "scene.json",         "cloud_normals.csv",
                                                 "scan_additions.csv", "trajectory.csv",
                                                 "distances.csv",      "summary.json",
                                                 "report.html",        "joints.svg",
                                                 "distances.svg",      "plan.csv",
                                                 "plan.json",          "joint_trajectory.yaml",
                                                 "simulation.csv",     "simulation.json",
                                                 "check.json",         "added_spheres.csv"};
  return names;
}

OutputSet::OutputSet(std::filesystem::path dir) : dir_(std::move(dir)) {}

void OutputSet::add(const std::string& name, std::string content) {
  const auto& names = output_set_file_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    throw std::logic_error("OutputSet: '" + name + "' is not in output_set_file_names()");
  }
  for (auto& [staged, bytes] : files_) {
    if (staged == name) {
      bytes = std::move(content);
      return;
    }
  }
  files_.emplace_back(name, std::move(content));
}

void OutputSet::commit() {
  const auto marker = std::find_if(files_.begin(), files_.end(),
                                   [](const auto& f) { return f.first == kSetMarker; });
  if (marker == files_.end()) throw std::logic_error("OutputSet: no certificate.json staged");
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw IoError(dir_.string(), "cannot create the directory", ec.value());
  const std::filesystem::path lock_path = dir_ / kSetLock;
  const FileDescriptor lock_file(::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666));
  if (lock_file.get() < 0) throw IoError(lock_path.string(), "cannot open the lock file", errno);
  lock(lock_file.get(), LOCK_EX, lock_path);
  // From here until the last line the directory holds no valid set.
  remove_file(dir_ / kSetMarker);
  sync_directory(dir_);
  for (const auto& [name, bytes] : files_) {
    if (name != kSetMarker) write_file_atomic(dir_ / name, bytes);
  }
  for (const std::string& name : output_set_file_names()) {
    if (!is_staged(files_, name)) remove_file(dir_ / name);
  }
  sync_directory(dir_);
  write_file_atomic(dir_ / kSetMarker, marker->second);
}

OutputSetReadLock::OutputSetReadLock(const std::filesystem::path& dir) {
  const std::filesystem::path lock_path = dir / kSetLock;
  fd_ = ::open(lock_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) {
    if (errno == ENOENT) return;  // never written by commit(): nothing to wait for
    throw IoError(lock_path.string(), "cannot open the lock file", errno);
  }
  try {
    lock(fd_, LOCK_SH, lock_path);
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

OutputSetReadLock::~OutputSetReadLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace sphereguard

#pragma once
// A small tmpfs mounted for one test (disk-full and read-only cases). Only root may mount: where
// mount(2) is refused, ok() is false and error() says why, for GTEST_SKIP.
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <string>

namespace sphereguard::testing {

/// A tmpfs of `size_bytes` mounted on `dir` (created) while it lives.
class TmpfsMount {
 public:
  TmpfsMount(const std::filesystem::path& dir, std::size_t size_bytes)
      : dir_(dir), options_("size=" + std::to_string(size_bytes)) {
    std::filesystem::create_directories(dir_);
    if (::geteuid() != 0) {
      error_ = "not root: mounting a tmpfs needs root";
    } else if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, options_.c_str()) != 0) {
      error_ = std::string("mount -t tmpfs refused: ") + std::strerror(errno);
    } else {
      mounted_ = true;
    }
  }
  ~TmpfsMount() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  TmpfsMount(const TmpfsMount&) = delete;
  TmpfsMount& operator=(const TmpfsMount&) = delete;

  bool ok() const { return mounted_; }
  const std::string& error() const { return error_; }
  /// Remounts it read-only (writes then fail with EROFS, for root too); false when refused.
  bool remount_read_only() {
    return ::mount(nullptr, dir_.c_str(), nullptr, MS_REMOUNT | MS_RDONLY, options_.c_str()) == 0;
  }

 private:
  std::filesystem::path dir_;
  std::string options_;
  std::string error_;
  bool mounted_ = false;
};

}  // namespace sphereguard::testing

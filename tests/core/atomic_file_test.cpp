// The atomic writer: a unique temporary name per call, IoError (not InputError) on I/O failure
// with the old file intact and no temporary left behind, and whole files under concurrent writers.
#include "sphereguard/core/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"
#include "support/cli_runner.hpp"
#include "support/scratch_mount.hpp"
#include "support/writer_race.hpp"

namespace sphereguard {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::TempDir;
using testing::TmpfsMount;

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// The writer's failure on `path`: IoError with `error_number`, naming the path; old file kept.
void expect_io_error(const fs::path& path, const std::string& content, int error_number) {
  try {
    write_file_atomic(path, content);
    ADD_FAILURE() << "no IoError writing " << path;
  } catch (const IoError& e) {
    EXPECT_EQ(e.error_number(), error_number) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, WritesCreatesDirectoriesAndReplaces) {
  TempDir dir("atomic_basic");
  const fs::path file = dir.path() / "a" / "b" / "out.txt";
  write_file_atomic(file, "first\n");
  EXPECT_EQ(read_file(file), "first\n");
  write_file_atomic(file, std::string(100000, 'z'));
  EXPECT_EQ(read_file(file), std::string(100000, 'z'));
  write_file_atomic(file, "");
  EXPECT_TRUE(fs::exists(file));
  EXPECT_EQ(fs::file_size(file), 0u);
  EXPECT_EQ(entries(file.parent_path()), std::vector<std::string>{"out.txt"});  // no temporaries
  // A file created by the writer has the usual permissions (umask applied), not mkstemp's 0600.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(static_cast<mode_t>(fs::status(file).permissions()), 0666 & ~mask);
}

TEST(AtomicFile, ReadOnlyDirectoryIsAnIoErrorAndKeepsTheOldFile) {
  TempDir dir("atomic_read_only");
  const fs::path out = dir.path() / "out";
  std::optional<TmpfsMount> mount;
  if (::geteuid() == 0) {  // root writes through chmod 0555: a read-only tmpfs refuses it
    mount.emplace(out, 1 << 20);
    if (!mount->ok()) GTEST_SKIP() << "root ignores chmod 0555 and " << mount->error();
  }
  write_file_atomic(out / "file.txt", "old\n");
  if (mount) {
    ASSERT_TRUE(mount->remount_read_only()) << "cannot remount the tmpfs read-only";
    expect_io_error(out / "file.txt", "new\n", EROFS);
  } else {
    fs::permissions(out, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                             fs::perms::group_exec | fs::perms::others_read |
                             fs::perms::others_exec);
    expect_io_error(out / "file.txt", "new\n", EACCES);
    fs::permissions(out, fs::perms::owner_all);
  }
  EXPECT_EQ(read_file(out / "file.txt"), "old\n");
  EXPECT_EQ(entries(out), std::vector<std::string>{"file.txt"});
}

TEST(AtomicFile, FullDiskIsAnIoErrorAndLeavesNoTemporaryFile) {
  TempDir dir("atomic_full");
  TmpfsMount mount(dir.path(), 64 * 1024);
  if (!mount.ok()) GTEST_SKIP() << "a full disk needs a 64 KiB tmpfs: " << mount.error();
  const fs::path file = dir.path() / "file.txt";
  write_file_atomic(file, "old\n");
  expect_io_error(file, std::string(256 * 1024, 'n'), ENOSPC);
  EXPECT_EQ(read_file(file), "old\n");
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"file.txt"});
  write_file_atomic(file, std::string(16 * 1024, 'm'));  // the space is free again
  EXPECT_EQ(read_file(file), std::string(16 * 1024, 'm'));
}

// A FIFO (or a device) at the path is refused, not replaced by a regular file; a link to a regular
// file is replaced as before.
TEST(AtomicFile, SpecialFilesAreRefusedNotReplaced) {
  TempDir dir("atomic_special");
  fs::create_directories(dir.path());
  const fs::path fifo = dir.path() / "out.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_io_error(fifo, "{}\n", EEXIST);
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"out.json"});
  expect_io_error(dir.path(), "x", EISDIR);
  write_file_atomic(dir.path() / "target.txt", "old\n");
  fs::create_symlink("target.txt", dir.path() / "link.txt");
  write_file_atomic(dir.path() / "link.txt", "new\n");
  EXPECT_EQ(read_file(dir.path() / "link.txt"), "new\n");
}

TEST(AtomicFile, IoErrorIsNotInputError) {
  TempDir dir("atomic_not_dir");
  write_file_atomic(dir.path() / "plain", "x");
  try {
    write_file_atomic(dir.path() / "plain" / "inside.txt", "y");  // a file where a folder must be
    ADD_FAILURE() << "no error";
  } catch (const InputError&) {
    ADD_FAILURE() << "an I/O failure reported as bad input";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("plain"), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, ConcurrentWritersLeaveOneWritersWholeFile) {
  TempDir dir("atomic_threads");
  const fs::path file = dir.path() / "shared.txt";
  constexpr int kWriters = 8, kRounds = 25;
  constexpr std::size_t kSize = 64 * 1024 + 7;  // several pages: a mixed file would show
  write_file_atomic(file, std::string(kSize, 'A'));
  std::atomic<int> torn{0}, reads{0};
  const int failures = testing::race_writers_against_reader(
      kWriters, kRounds,
      [&](int w) { write_file_atomic(file, std::string(kSize, static_cast<char>('a' + w))); },
      [&] {  // every read sees one writer's whole content
        const std::string text = read_file(file);
        ++reads;
        if (text.size() != kSize || text.find_first_not_of(text[0]) != std::string::npos) ++torn;
      });
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(torn, 0) << "of " << reads << " reads";
  const std::string text = read_file(file);
  ASSERT_EQ(text.size(), kSize);
  EXPECT_GE(text[0], 'a');
  EXPECT_LT(text[0], 'a' + kWriters);
  EXPECT_EQ(text.find_first_not_of(text[0]), std::string::npos);
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"shared.txt"});
}

}  // namespace
}  // namespace sphereguard

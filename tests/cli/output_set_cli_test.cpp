// `sphereguard spherize --out D` as an output set: concurrent runs into one directory leave one
// run's whole set, a run interrupted by SIGINT leaves the old set or none (never a mixed one), and
// an output that cannot be written is exit code 4, not 2.
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sphereguard/core/atomic_file.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/io/sphere_set_file.hpp"
#include "support/cli_runner.hpp"
#include "support/scratch_mount.hpp"

namespace sphereguard {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;
using testing::read_file;
using testing::run_cli;
using testing::TempDir;

// The set in dir is whole: the pair verifies and scene.json is of the same run.
void expect_whole_set(const fs::path& dir) {
  const SphereSetFiles set = read_sphere_set(dir);  // InputError (test error) for a mixed pair
  const nlohmann::json scene = nlohmann::json::parse(read_file(dir / "scene.json"));
  EXPECT_EQ(scene["env_spheres"]["count"].get<std::size_t>(), set.spheres.size());
  EXPECT_EQ(set.certificate["sphere_count"].get<std::size_t>(), set.spheres.size());
}

TEST(OutputSetCli, FourConcurrentSpherizeRunsLeaveOneWholeSet) {
  TempDir dir("set_cli_concurrent");
  const std::vector<double> spacings = {0.050, 0.054, 0.058, 0.062};
  std::vector<CliRun> runs(spacings.size());
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < spacings.size(); ++k) {
    threads.emplace_back([&, k] {
      runs[k] =
          run_cli("spherize --spacing " + std::to_string(spacings[k]) + " --out " + dir.quoted());
    });
  }
  for (std::thread& t : threads) t.join();
  for (const CliRun& run : runs) EXPECT_EQ(run.code, 0) << run.out;
  expect_whole_set(dir.path());
  const double spacing = read_sphere_set(dir.path()).certificate["nominal_spacing"].get<double>();
  EXPECT_TRUE(std::any_of(spacings.begin(), spacings.end(), [&](double s) {
    return std::abs(s - spacing) < 1e-12;
  })) << spacing;
}

// Runs spherize into dir and sends it SIGINT after `delay`; true when it was still running.
bool interrupt_spherize(const fs::path& dir, double spacing, std::chrono::microseconds delay) {
  const std::string spacing_text = std::to_string(spacing);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execl(SPHEREGUARD_CLI, SPHEREGUARD_CLI, "spherize", "--spacing", spacing_text.c_str(),
            "--out", dir.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(delay);
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status);
}

TEST(OutputSetCli, SigintDuringARerunLeavesTheOldSetOrNone) {
  TempDir dir("set_cli_sigint");
  const auto start = std::chrono::steady_clock::now();
  const CliRun first = run_cli("spherize --spacing 0.05 --out " + dir.quoted());
  ASSERT_EQ(first.code, 0) << first.out;
  const auto one_run = std::chrono::duration_cast<std::chrono::microseconds>(
      std::chrono::steady_clock::now() - start);
  std::mt19937 rng(::testing::UnitTest::GetInstance()->random_seed());
  std::uniform_int_distribution<long> delay(0, one_run.count() * 3 / 2);
  int interrupted = 0;
  for (int k = 0; k < 8; ++k) {  // random moments: in the computing, in the writing, or after
    interrupted += interrupt_spherize(dir.path(), k % 2 == 0 ? 0.06 : 0.05,
                                      std::chrono::microseconds(delay(rng)));
    if (fs::exists(dir.path() / "certificate.json")) {
      expect_whole_set(dir.path());
    } else {
      EXPECT_THROW(read_sphere_set(dir.path()), InputError);  // no set, and it says so
    }
  }
  RecordProperty("interrupted", interrupted);
  const CliRun last = run_cli("spherize --spacing 0.05 --out " + dir.quoted());  // a rerun heals
  ASSERT_EQ(last.code, 0) << last.out;
  expect_whole_set(dir.path());
}

// A directory that cannot be written is refused before the work (exit 2, naming it); a write that
// fails on the way (a full disk) is exit code 4.
TEST(OutputSetCli, AnUnwritableOutputIsRefusedAtOnceAndAFailedWriteIsExitCodeFour) {
  TempDir dir("set_cli_read_only");
  std::optional<testing::TmpfsMount> mount;
  if (::geteuid() == 0) {  // root writes through chmod 0555: a read-only tmpfs refuses it
    mount.emplace(dir.path(), 1 << 20);
    if (!mount->ok()) GTEST_SKIP() << "root ignores chmod 0555 and " << mount->error();
    ASSERT_TRUE(mount->remount_read_only());
  } else {
    fs::create_directories(dir.path());
    fs::permissions(dir.path(), fs::perms::owner_read | fs::perms::owner_exec);
  }
  const CliRun run = run_cli("spherize --out " + dir.quoted() + "/out");
  if (!mount) fs::permissions(dir.path(), fs::perms::owner_all);
  EXPECT_EQ(run.code, 2) << run.out;
  EXPECT_NE(run.out.find("the directory " + dir.path().string() + " is not writable"),
            std::string::npos)
      << run.out;
  EXPECT_EQ(run.out.find("environment spheres"), std::string::npos) << run.out;  // no work done
  EXPECT_EQ(run_cli("spherize --spacing -1 --out " + dir.quoted()).code, 2);  // bad input stays 2

  TempDir full_dir("set_cli_full");
  testing::TmpfsMount full(full_dir.path(), 64 * 1024);  // env_spheres.csv does not fit
  if (!full.ok()) GTEST_SKIP() << full.error();
  const CliRun full_run = run_cli("spherize --out " + full_dir.quoted());
  EXPECT_EQ(full_run.code, 4) << full_run.out;
  EXPECT_NE(full_run.out.find("cannot write output"), std::string::npos) << full_run.out;
  EXPECT_NE(full_run.out.find(full_dir.path().string()), std::string::npos) << full_run.out;
}

// Folders that access() calls writable but that cannot be made (under /proc, and a name longer than
// the file system takes), for every subcommand with --out, and a --json at a FIFO: exit 2 before
// any work, naming the path; the FIFO stays a FIFO.
TEST(OutputSetCli, OutputsThatCannotBeMadeAreRefusedBeforeTheWork) {
  const std::string long_name = (fs::temp_directory_path() / std::string(300, 'a')).string();
  for (const std::string& out : {std::string("/proc/sphereguard_no_such_dir"), long_name}) {
    for (const char* command : {"robot", "spherize", "plan --from home --to home"}) {
      const CliRun run = run_cli(std::string(command) + " --out '" + out + "'");
      EXPECT_EQ(run.code, 2) << command << " --out " << out << ": " << run.out;
      EXPECT_NE(run.out.find("--out " + out + ": cannot create"), std::string::npos) << run.out;
      std::error_code ec;
      EXPECT_FALSE(fs::exists(out, ec));
    }
  }
  TempDir dir("set_cli_fifo");
  fs::create_directories(dir.path());
  const fs::path fifo = dir.path() / "check.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path trajectory = dir.path() / "home.csv";
  write_file_atomic(trajectory, "q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg\n0,-30,160,0,40,0\n");
  const CliRun run =
      run_cli("check --trajectory '" + trajectory.string() + "' --json '" + fifo.string() + "'");
  EXPECT_EQ(run.code, 2) << run.out;
  EXPECT_NE(run.out.find("not a regular file"), std::string::npos) << run.out;
  EXPECT_TRUE(fs::is_fifo(fifo));
}

}  // namespace
}  // namespace sphereguard

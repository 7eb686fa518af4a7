// A command line that helps: suggestions for mistyped names, --out checked before the work,
// `check` reading a pipe and the robot's joint names, and the exit codes in every --help.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using sphereguard::testing::CliRun;
using sphereguard::testing::run_cli;
using sphereguard::testing::run_cli_piped;
using sphereguard::testing::TempDir;

bool has(const CliRun& r, const std::string& text) {
  return r.out.find(text) != std::string::npos;
}

TEST(HelpfulCli, MistypedCommandSuggestsTheNearest) {
  const CliRun r = run_cli("brigde --out /nonexistent/never");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r, "sphereguard: error: unknown command `brigde`; did you mean `bridge`?"))
      << r.out;
  const CliRun z = run_cli("spherise");
  EXPECT_EQ(z.code, 2) << z.out;
  EXPECT_TRUE(has(z, "unknown command `spherise`; did you mean `spherize`?")) << z.out;
  // Nothing close: the name, no guess.
  const CliRun far = run_cli("frobnicate");
  EXPECT_EQ(far.code, 2) << far.out;
  EXPECT_TRUE(has(far, "unknown command `frobnicate`")) << far.out;
  EXPECT_FALSE(has(far, "did you mean")) << far.out;
}

TEST(HelpfulCli, MistypedOptionSuggestsTheSubcommandsNearest) {
  const CliRun r = run_cli("bridge --scen scenes/bridge.yaml");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r, "unknown option `--scen`; did you mean `--scene`?")) << r.out;
  const CliRun swapped = run_cli("check --trajectroy=t.csv");
  EXPECT_EQ(swapped.code, 2) << swapped.out;
  EXPECT_TRUE(has(swapped, "unknown option `--trajectroy`; did you mean `--trajectory`?"))
      << swapped.out;
  // A unique prefix of one of the subcommand's names.
  const CliRun own = run_cli("spacing --fac 1 1");
  EXPECT_TRUE(has(own, "did you mean `--face`?")) << own.out;
  const CliRun top = run_cli("--verison");
  EXPECT_EQ(top.code, 2) << top.out;
  EXPECT_TRUE(has(top, "unknown option `--verison`; did you mean `--version`?")) << top.out;
  const CliRun far = run_cli("check --frobnicate 3");
  EXPECT_EQ(far.code, 2) << far.out;
  EXPECT_TRUE(has(far, "unknown option `--frobnicate`")) << far.out;
  EXPECT_FALSE(has(far, "did you mean")) << far.out;
  // A known option with a bad value is not called unknown.
  const CliRun value = run_cli("spacing --safety abc");
  EXPECT_EQ(value.code, 2) << value.out;
  EXPECT_FALSE(has(value, "unknown")) << value.out;
}

// --out naming a file, or below one, fails at once (exit 2, naming the path) and nothing is
// written: the folder holds only that file afterwards and no job output was printed.
TEST(HelpfulCli, OutIsCheckedBeforeTheJob) {
  TempDir dir("out_check");
  fs::create_directories(dir.path());
  const fs::path file = dir.path() / "file";
  std::ofstream(file) << "x\n";
  const std::string quoted = "'" + file.string() + "'";
  for (const std::string command :
       {"bridge --quiet", "spherize", "robot", "plan --from home --to home"}) {
    const CliRun here = run_cli(command + " --out " + quoted);
    EXPECT_EQ(here.code, 2) << command << ":\n" << here.out;
    EXPECT_TRUE(has(here, "--out " + file.string() + ": a file is there, expected a directory"))
        << command << ":\n"
        << here.out;
    const CliRun below = run_cli(command + " --out '" + (file / "sub").string() + "'");
    EXPECT_EQ(below.code, 2) << command << ":\n" << below.out;
    EXPECT_TRUE(has(below, ": " + file.string() + " is not a directory")) << command << ":\n"
                                                                          << below.out;
    EXPECT_EQ(below.out.find('\n'), below.out.size() - 1) << command << ": more than the error\n"
                                                          << below.out;
  }
  const CliRun mesh = run_cli("surface --out '" + (file / "s.ply").string() + "'");
  EXPECT_EQ(mesh.code, 2) << mesh.out;
  EXPECT_TRUE(has(mesh, "is not a directory")) << mesh.out;
  EXPECT_FALSE(has(mesh, "environment spheres")) << mesh.out;
  const CliRun json = run_cli("check --trajectory - --json " + dir.quoted() + " </dev/null");
  EXPECT_EQ(json.code, 2) << json.out;
  EXPECT_TRUE(has(json, "--json " + dir.path().string() + ": a directory is there")) << json.out;
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);
  if (::geteuid() != 0) {  // root may write anywhere
    const fs::path locked = dir.path() / "locked";
    fs::create_directories(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    const CliRun r = run_cli("spherize --out '" + (locked / "out").string() + "'");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_TRUE(has(r, "the directory " + locked.string() + " is not writable")) << r.out;
    fs::permissions(locked, fs::perms::owner_all);
  }
}

// `check --trajectory -` reads a pipe; the Denso's joint names j1..j6 head the columns as well
// as q1..q6, with the same result; a row or header with another separator says which.
TEST(HelpfulCli, CheckReadsAPipeAndTheRobotsJointNames) {
  TempDir dir("check_pipe");
  fs::create_directories(dir.path());
  const std::string rows = "90,-10,75,0,90,0\n90,-5,70,0,90,10\n";
  std::ofstream(dir.path() / "q.csv") << "q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg\n" << rows;
  std::ofstream(dir.path() / "names.csv") << "time,j6_deg,j2_deg,j3_deg,j4_deg,j5_deg,j1_deg\n"
                                          << "0,0,-10,75,0,90,90\n1,10,-5,70,0,90,90\n";
  const CliRun file = run_cli("check --trajectory " + dir.quoted() + "/q.csv");
  ASSERT_EQ(file.code, 0) << file.out;
  const CliRun piped = run_cli_piped("cat " + dir.quoted() + "/names.csv", "check --trajectory -");
  ASSERT_EQ(piped.code, 0) << piped.out;
  EXPECT_TRUE(has(piped, "sphereguard check: stdin on")) << piped.out;
  // Same configurations, same report from the first number on.
  const auto from_environment = [](const std::string& out) {
    return out.substr(out.find("environment"));
  };
  EXPECT_EQ(from_environment(piped.out), from_environment(file.out));

  const CliRun unknown =
      run_cli_piped("printf 'a1,a2,a3,a4,a5,a6\\n1,2,3,4,5,6\\n'", "check --trajectory -");
  EXPECT_EQ(unknown.code, 2) << unknown.out;
  EXPECT_TRUE(has(unknown,
                  "stdin:1: header: expected joint columns q1..q6 (rad) or "
                  "q1_deg..q6_deg or the robot's joint names (+ _deg), missing q1 ('j1')"))
      << unknown.out;
  const CliRun row = run_cli_piped("printf 'j1,j2,j3,j4,j5,j6\\n1,0,1,0,1,0\\n\\n1;0;1;0;1;0\\n'",
                                   "check --trajectory -");
  EXPECT_EQ(row.code, 2) << row.out;
  EXPECT_TRUE(
      has(row, "stdin:4: expected 6 comma-separated joint values, found ';'-separated fields"))
      << row.out;
  const CliRun tabs =
      run_cli_piped("printf 'q1\\tq2\\tq3\\tq4\\tq5\\tq6\\n'", "check --trajectory -");
  EXPECT_EQ(tabs.code, 2) << tabs.out;
  EXPECT_TRUE(has(tabs, "stdin:1: header: expected comma-separated joint columns")) << tabs.out;
  EXPECT_TRUE(has(tabs, ", found tab-separated fields")) << tabs.out;
}

TEST(HelpfulCli, EveryHelpListsTheSameExitCodes) {
  const std::string codes =
      "Exit codes: 0 success; 1 an unsafe or failed result (the outputs are still written); 2 "
      "bad input or a bad command line";
  for (const char* sub :
       {"", "bridge", "check", "plan", "robot", "spacing", "spherize", "surface", "bench"}) {
    const CliRun r = run_cli(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub << ":\n" << r.out;
    // CLI11 wraps nothing: the paragraph is one line.
    EXPECT_TRUE(has(r, codes)) << sub << ":\n" << r.out;
    EXPECT_TRUE(has(r, "3 internal error (a bug: please report it with the input)")) << sub << ":\n"
                                                                                     << r.out;
    EXPECT_TRUE(has(r, "4 an output file could not be written")) << sub << ":\n" << r.out;
  }
}

// The kernels' instruction set: --version names it; SPHEREGUARD_ISA forces one, and an unknown
// name is refused with exit code 2 and a message that says what is accepted.
TEST(HelpfulCli, VersionNamesTheKernelsAndABadIsaSettingIsRefused) {
  const CliRun version = run_cli("--version");
  EXPECT_EQ(version.code, 0) << version.out;
  EXPECT_TRUE(has(version, "(kernels: ")) << version.out;
  const CliRun scalar = sphereguard::testing::run_shell(
      "SPHEREGUARD_ISA=scalar '" + std::string(SPHEREGUARD_CLI) + "' --version");
  EXPECT_TRUE(has(scalar, "(kernels: scalar)")) << scalar.out;
  const CliRun bad = sphereguard::testing::run_shell("SPHEREGUARD_ISA=sse9 '" +
                                                     std::string(SPHEREGUARD_CLI) + "' spacing");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_TRUE(has(bad, "SPHEREGUARD_ISA=sse9: expected scalar, avx2 or avx512")) << bad.out;
}

}  // namespace

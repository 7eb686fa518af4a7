#pragma once
// Runs the built sphereguard binary (SPHEREGUARD_CLI) for command-line tests, and temp folders.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sphereguard::testing {

/// Exit code and combined stdout/stderr of one run.
struct CliRun {
  int code = -1;
  std::string out;
};

/// Exit code of a run that `timeout_s` stopped (coreutils timeout).
inline constexpr int kTimedOut = 124;

/// Runs a shell command line (stderr joined to stdout) to its end.
inline CliRun run_shell(const std::string& command) {
  CliRun result;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
    result.out.append(buffer, n);
  const int status = ::pclose(pipe);
  result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

/// Runs `sphereguard <args>` through the shell; with timeout_s > 0 it is killed after that many
/// seconds (exit code kTimedOut), so a hang fails the test instead of stalling it.
inline CliRun run_cli(const std::string& args, int timeout_s = 0) {
  std::string command = timeout_s > 0 ? "timeout -k 5 " + std::to_string(timeout_s) + " '" : "'";
  command += SPHEREGUARD_CLI;
  command += "' ";
  command += args;
  return run_shell(command);
}

/// Runs `<producer> | sphereguard <args>`: the tool reading a pipe on its standard input.
inline CliRun run_cli_piped(const std::string& producer, const std::string& args) {
  return run_shell(producer + " | '" + SPHEREGUARD_CLI + "' " + args);
}

/// Whole file as text ("" when missing).
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A path for one test's directory: removed before (so it does not exist) and after the test.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("sphereguard_test_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  /// The path in single quotes, for a shell command line.
  std::string quoted() const {
    std::string out = "'";
    out += path_.string();
    out += "'";
    return out;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace sphereguard::testing

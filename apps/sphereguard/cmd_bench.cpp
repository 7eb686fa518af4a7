// `sphereguard bench`: runs the separate sphereguard-bench program (apps/sphereguard_bench, next to
// this executable, built and installed with it) with the same arguments, so that the tool itself
// never links FCL, OMPL or the other peers.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sphereguard/core/error.hpp"

namespace sphereguard::cli {

namespace {

// sphereguard-bench beside the running executable (/proc/self/exe).
std::filesystem::path bench_program() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw InputError("bench: cannot locate the running executable: " + error.message());
  return self.parent_path() / "sphereguard-bench";
}

int run_bench(const std::vector<std::string>& arguments) {
  const std::filesystem::path program = bench_program();
  std::vector<std::string> argv_strings = {program.string()};
  argv_strings.insert(argv_strings.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(program.c_str(), argv.data());
  throw InputError("bench: cannot run " + program.string() + ": " + std::strerror(errno) +
                   " (it is built and installed next to sphereguard)");
}

}  // namespace

Command add_bench_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "bench",
      "Benchmark against FCL 0.7 (the paper's Table 2), scaling, collide_batch throughput and the "
      "path solve time, and motion planning against OMPL 1.5 (--plan runs only that): runs "
      "sphereguard-bench with these arguments (`sphereguard bench --help` lists them).");
  app->prefix_command();  // every argument after `bench` is passed on, --help included
  app->set_help_flag();
  return {app, [app] { return run_bench(app->remaining()); }};
}

}  // namespace sphereguard::cli

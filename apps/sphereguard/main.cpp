// sphereguard: the command-line tool. Exit codes: 0 success, 1 unsafe/failed result, 2 bad input
// (an input too large for memory included), 3 internal error (a bug), 4 an output file could not
// be written (IoError). See docs/formats.md.
#include <string>
#include <vector>

#include "commands.hpp"
#include "common/run_main.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/simd/kernel_isa.hpp"

int main(int argc, char** argv) {
  using namespace sphereguard;
  CLI::App app{
      "sphereguard: provably safe sphere-based collision checking, distance queries and pose "
      "planning for robot arms in tight structures.\nUnits: metres and radians inside; degrees "
      "only where an option or column says _deg."};
  app.require_subcommand(1);
  // The version and the kernels' instruction set (a refused SPHEREGUARD_ISA says why instead).
  app.set_version_flag("--version", [] {
    std::string version = "sphereguard 0.1.0";
    try {
      version += " (kernels: " + std::string(kernel_isa()) + ")";
    } catch (const InputError& e) {
      version += std::string(" (") + e.what() + ")";
    }
    return version;
  });
  const std::vector<cli::Command> commands = {
      cli::add_bench_command(app),    cli::add_bridge_command(app),  cli::add_check_command(app),
      cli::add_plan_command(app),     cli::add_replan_command(app),  cli::add_robot_command(app),
      cli::add_simulate_command(app), cli::add_spacing_command(app), cli::add_spherize_command(app),
      cli::add_surface_command(app)};
  app.footer(app::kExitCodesHelp);
  for (const cli::Command& command : commands) {  // the same codes in every subcommand's --help
    const std::string footer = command.app->get_footer();
    command.app->footer(footer.empty() ? app::kExitCodesHelp
                                       : footer + "\n\n" + app::kExitCodesHelp);
  }
  return app::run_main(
      app, argc, argv, "sphereguard",
      [&commands] {
        for (const cli::Command& command : commands) {
          if (command.app->parsed()) return command.run();
        }
        return 2;  // unreachable: require_subcommand(1)
      },
      "check units and scale; see --max-spheres");
}

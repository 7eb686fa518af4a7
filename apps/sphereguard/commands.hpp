#pragma once
// Subcommands of the sphereguard tool; each file adds one and returns how to run it.
#include <functional>

#include <CLI/CLI.hpp>

namespace sphereguard::cli {

/// A registered subcommand: its CLI11 app and the action run after a successful parse.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_bench_command(CLI::App& parent);
Command add_bridge_command(CLI::App& parent);
Command add_check_command(CLI::App& parent);
Command add_plan_command(CLI::App& parent);
Command add_replan_command(CLI::App& parent);
Command add_robot_command(CLI::App& parent);
Command add_simulate_command(CLI::App& parent);
Command add_spacing_command(CLI::App& parent);
Command add_spherize_command(CLI::App& parent);
Command add_surface_command(CLI::App& parent);

}  // namespace sphereguard::cli

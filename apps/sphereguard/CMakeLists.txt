# The sphereguard command-line tool: one file per subcommand. It links the libraries and CLI11,
# never a peer: `sphereguard bench` runs the separate sphereguard-bench program.
add_executable(sphereguard_cli
  main.cpp
  scene_options.cpp
  out_path.cpp
  progress_lines.cpp
  bridge_print.cpp
  cmd_bench.cpp
  cmd_bridge.cpp
  cmd_check.cpp
  cmd_plan.cpp
  cmd_replan.cpp
  cmd_robot.cpp
  cmd_simulate.cpp
  cmd_spacing.cpp
  cmd_spherize.cpp
  cmd_surface.cpp
  ${PROJECT_SOURCE_DIR}/apps/common/did_you_mean.cpp
  ${PROJECT_SOURCE_DIR}/apps/common/run_main.cpp)
set_target_properties(sphereguard_cli PROPERTIES OUTPUT_NAME sphereguard
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(sphereguard_cli PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(sphereguard_cli PRIVATE sphereguard sphereguard_flags CLI11::CLI11)
# CLI11 and nlohmann::json are header-only and large: parsed once for all subcommand files.
target_precompile_headers(sphereguard_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Core>)
# CLI11 is header-only and its functions are inline: each file that builds options compiles them
# again. Two unity sources (five files each) compile them twice, on two cores in parallel.
set_target_properties(sphereguard_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 5)

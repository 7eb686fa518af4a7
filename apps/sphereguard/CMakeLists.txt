add_executable(sphereguard_cli main.cpp scene_options.cpp cmd_bridge.cpp cmd_check.cpp cmd_spacing.cpp cmd_spherize.cpp
               cmd_surface.cpp)
set_target_properties(sphereguard_cli PROPERTIES OUTPUT_NAME sphereguard
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(sphereguard_cli PRIVATE sphereguard sphereguard_flags CLI11::CLI11)
# CLI11 and nlohmann::json are header-only and large: parsed once for all subcommand files.
target_precompile_headers(sphereguard_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Core>)
# `sphereguard bench` (issue 4) runs against FCL through the peer library (peer/), never the
# sphereguard library itself.
if(NOT TARGET sphereguard_fcl_peer)
  add_subdirectory(${PROJECT_SOURCE_DIR}/peer ${PROJECT_BINARY_DIR}/peer)
endif()
target_sources(sphereguard_cli PRIVATE cmd_bench.cpp)
# `sphereguard robot` (issue 6): a robot from a scene or URDF file, its spheres and their coverage
target_sources(sphereguard_cli PRIVATE cmd_robot.cpp)
target_link_libraries(sphereguard_cli PRIVATE sphereguard_fcl_peer)

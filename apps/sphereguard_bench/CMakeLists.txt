# sphereguard-bench (`sphereguard bench` runs it): the benchmarks against the peers in peer/. A
# program of its own, so that only it links FCL, libccd, octomap and OMPL.
if(NOT TARGET sphereguard_fcl_peer)
  add_subdirectory(${PROJECT_SOURCE_DIR}/peer ${PROJECT_BINARY_DIR}/peer)
endif()
# apps/common/run_main.cpp and did_you_mean.cpp: the command line and exit codes, shared with the sphereguard tool.
add_executable(sphereguard_bench_cli main.cpp ${PROJECT_SOURCE_DIR}/apps/common/run_main.cpp
               ${PROJECT_SOURCE_DIR}/apps/common/did_you_mean.cpp)
target_include_directories(sphereguard_bench_cli PRIVATE ${PROJECT_SOURCE_DIR}/apps)
set_target_properties(sphereguard_bench_cli PROPERTIES OUTPUT_NAME sphereguard-bench
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(sphereguard_bench_cli PRIVATE sphereguard_ompl_peer sphereguard_fcl_peer
                      sphereguard_flags CLI11::CLI11)

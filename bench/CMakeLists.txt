# Google Benchmark micro-benchmarks of the kernels, one file per module (the peer comparisons are
# sphereguard-bench, apps/sphereguard_bench). Mesh shapes come from the tests.
find_package(benchmark REQUIRED)
add_executable(sphereguard_micro_bench
  micro_bench.cpp
  cloud_bench.cpp
  mesh_bench.cpp
  kinematics_bench.cpp
  pose_bench.cpp
  plan_bench.cpp
  collide_bench.cpp
  control_bench.cpp
  change_bench.cpp
  live_bench.cpp
  cold_bench.cpp)
target_link_libraries(sphereguard_micro_bench PRIVATE sphereguard sphereguard_flags benchmark::benchmark)
target_include_directories(sphereguard_micro_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(sphereguard_micro_bench PRIVATE SPHEREGUARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

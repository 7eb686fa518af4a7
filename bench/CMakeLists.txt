# Google Benchmark micro-benchmarks of the kernels. The FCL peer comparison has its own target.
find_package(benchmark REQUIRED)
add_executable(sphereguard_micro_bench micro_bench.cpp pose_bench.cpp cloud_bench.cpp)
target_link_libraries(sphereguard_micro_bench PRIVATE sphereguard sphereguard_flags benchmark::benchmark)

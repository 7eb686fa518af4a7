# Google Benchmark micro-benchmarks of the kernels. The FCL peer comparison has its own target.
find_package(benchmark REQUIRED)

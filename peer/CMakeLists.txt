# The FCL peer of `sphereguard bench` (issue 4, docs/benchmarks.md): FCL 0.7 models of the same
# structure and robot, the random bench paths and the benchmark harness. Only this library links
# FCL; the sphereguard library never does. Added by apps/sphereguard and tests (whichever comes
# first), so it exists whenever the tool or the tests are built.
find_package(fcl REQUIRED)
add_library(sphereguard_fcl_peer STATIC fcl_peer.cpp bench_paths.cpp peer_bench.cpp svg_plot.cpp)
target_include_directories(sphereguard_fcl_peer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sphereguard_fcl_peer PUBLIC sphereguard PRIVATE sphereguard_flags fcl)
# Debian's libfcl is built for baseline x86-64, where Eigen aligns 4x4 matrices (fcl::Transform3d,
# held inside fcl::CollisionObject) to 16 bytes; with AVX it would be 32. The one file that
# includes FCL must see libfcl's layout, so it is compiled without AVX (these options come after
# sphereguard_flags' -mavx2 -mfma on the command line) and its interface holds no Eigen type whose
# alignment depends on the ISA.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(fcl_peer.cpp PROPERTIES COMPILE_OPTIONS "-mno-avx;-mno-fma")
endif()

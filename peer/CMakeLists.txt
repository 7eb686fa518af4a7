# The FCL peer of `sphereguard bench` (issue 4, docs/benchmarks.md): FCL 0.7 models of the same
# structure and robot, the random bench paths and the benchmark harness. Only this library links
# FCL; the sphereguard library never does. Added by apps/sphereguard and tests (whichever comes
# first), so it exists whenever the tool or the tests are built.
find_package(fcl REQUIRED)
add_library(sphereguard_fcl_peer STATIC fcl_peer.cpp bench_paths.cpp peer_bench.cpp speed_bench.cpp
            svg_plot.cpp)
target_include_directories(sphereguard_fcl_peer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sphereguard_fcl_peer PUBLIC sphereguard PRIVATE sphereguard_flags fcl)
# Debian's libfcl is built for baseline x86-64, where Eigen aligns 4x4 matrices (fcl::Transform3d,
# held inside fcl::CollisionObject) to 16 bytes; with AVX it would be 32. The one file that
# includes FCL must see libfcl's layout, so it is compiled without AVX (the project is baseline
# x86-64 but for its kernel objects, src/simd; these options also win over an -mavx in
# CMAKE_CXX_FLAGS, which comes before them) and its interface holds no Eigen type whose alignment
# depends on the ISA.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(fcl_peer.cpp PROPERTIES COMPILE_OPTIONS "-mno-avx;-mno-fma")
endif()

# The OMPL peer of `sphereguard bench --plan` (issue 14, docs/planning.md "Benchmark"): OMPL 1.5's
# RRTConnect with sphereguard's checks, the planning problem set and its benchmark harness. Only
# this library links OMPL (and Boost through it); sphereguard-bench and the tests link it, the
# sphereguard tool and libraries never do. It uses the FCL peer library's bench paths and machine
# line. Only ompl_peer.cpp includes OMPL, and its interface holds no OMPL or Boost type. No ISA
# flags as for FCL are needed: OMPL's headers hold Eigen only as dynamic vectors, and the project
# pins Eigen to 16-byte alignment with plain malloc (core/types.hpp), which is what Debian's
# baseline-x86-64 libompl was built with.
find_package(ompl REQUIRED)
# OMPL_LIBRARIES also names Boost's development libraries (libboost_serialization.so, ...), which
# Debian's libompl-dev does not install; libompl.so records its own dependencies, and the OMPL
# headers used here call no Boost library. So only libompl is linked.
find_library(SPHEREGUARD_OMPL_LIBRARY NAMES ompl HINTS ${OMPL_LIBRARY_DIRS} REQUIRED)
# The stored problem set is compiled in (stored_plan_problems()), so that every build plans the same
# problems: regenerating them solves cleaning paths with the pose solver, whose poses may differ
# between compilers.
file(READ ${PROJECT_SOURCE_DIR}/bench/data/plan_problems.csv SPHEREGUARD_PLAN_PROBLEMS)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/bench/data/plan_problems.csv)
configure_file(stored_plan_problems.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/stored_plan_problems.cpp
               @ONLY)
add_library(sphereguard_ompl_peer STATIC ompl_peer.cpp plan_problems.cpp plan_peer_bench.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/stored_plan_problems.cpp)
target_include_directories(sphereguard_ompl_peer PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(sphereguard_ompl_peer SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(sphereguard_ompl_peer PUBLIC sphereguard_fcl_peer sphereguard
                      PRIVATE sphereguard_flags ${SPHEREGUARD_OMPL_LIBRARY})

# Tests mirror the source tree: tests/<module>/<file>_test.cpp. One executable per module.
find_package(GTest REQUIRED)
include(GoogleTest)

# What every test translation unit is compiled with (the precompiled header needs them equal).
function(sphereguard_test_settings name)
  target_link_libraries(${name} PRIVATE sphereguard sphereguard_flags GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE
    SPHEREGUARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SPHEREGUARD_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
    SPHEREGUARD_CLI="$<TARGET_FILE:sphereguard_cli>"
    $<$<BOOL:${SPHEREGUARD_SANITIZE}>:SPHEREGUARD_SANITIZED=1>)
endfunction()

# One precompiled header for all test executables: GoogleTest, Eigen and nlohmann::json are parsed
# once per build instead of once per test file.
add_library(sphereguard_test_pch OBJECT support/precompiled.cpp)
sphereguard_test_settings(sphereguard_test_pch)
target_precompile_headers(sphereguard_test_pch PRIVATE <gtest/gtest.h> <Eigen/Core>
                          <Eigen/Geometry> <nlohmann/json.hpp> <random> <string> <vector>)

# sphereguard_add_test(<name> <sources...>): a GoogleTest executable registered with CTest.
function(sphereguard_add_test name)
  add_executable(${name} ${ARGN})
  sphereguard_test_settings(${name})
  target_precompile_headers(${name} REUSE_FROM sphereguard_test_pch)
  # GoogleTest's and Eigen's inline code is compiled once per unity source, not once per file.
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/sanitizers/lsan.supp")
endfunction()

# --- module test executables, in data-flow order (add new test files to the matching list) ---
sphereguard_add_test(core_test core/huge_page_allocator_test.cpp core/sha256_test.cpp
                     core/world_range_test.cpp core/atomic_file_test.cpp core/output_set_test.cpp)
sphereguard_add_test(simd_test simd/isa_kernels_test.cpp simd/grid_kernels_test.cpp)
# The AVX kernel objects share no inline code with the baseline objects (tests/simd/
# kernel_symbols.sh): checked in optimised builds, where common headers' inline functions are
# inlined into the kernels; -O0 builds emit them out of line (debugging on this CPU only).
if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug" AND "avx2" IN_LIST SPHEREGUARD_SIMD_ISAS)
  foreach(isa avx2 avx512)
    add_test(NAME simd_kernel_symbols_${isa}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/simd/kernel_symbols.sh ${isa}
                     "$<TARGET_OBJECTS:sphereguard_core_kernels_${isa}>")
  endforeach()
  add_test(NAME simd_kernel_symbols_self_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/simd/kernel_symbols.sh --self-test avx512
                   "$<TARGET_OBJECTS:sphereguard_core_kernels_avx2>")
endif()
sphereguard_add_test(geometry_test geometry/structure_test.cpp geometry/box_distance_test.cpp
                     geometry/mesh_distance_test.cpp geometry/enclosing_meshes_test.cpp)
sphereguard_add_test(spheres_test spheres/sphere_index_test.cpp spheres/candidate_grid_test.cpp)
sphereguard_add_test(query_test query/queries_test.cpp query/grid_collide_test.cpp
                     query/grid_distance_test.cpp)
sphereguard_add_test(spherize_test spherize/spacing_test.cpp spherize/face_lattice_test.cpp
                     spherize/exposed_faces_test.cpp spherize/spherize_test.cpp
                     spherize/safety_probe_test.cpp spherize/cloud_spherize_test.cpp
                     spherize/cloud_normals_test.cpp spherize/centre_merger_test.cpp
                     spherize/mesh_regions_test.cpp spherize/mesh_spherize_test.cpp
                     spherize/far_coordinates_test.cpp spherize/safety_property_test.cpp
                     spherize/scan_regions_test.cpp spherize/mesh_pieces_test.cpp)
sphereguard_add_test(surface_test surface/virtual_surface_test.cpp surface/mesh_io_test.cpp)
sphereguard_add_test(kinematics_test kinematics/dh_chain_test.cpp kinematics/jacobians_test.cpp
                     kinematics/axis_joint_test.cpp kinematics/block_kinematics_test.cpp)
sphereguard_add_test(robot_test robot/robot_spheres_test.cpp robot/covering_spheres_test.cpp
                     robot/geometry_spheres_test.cpp robot/robot_config_test.cpp
                     robot/configuration_queries_test.cpp)
sphereguard_add_test(pose_test pose/pose_test.cpp pose/pose_joints_test.cpp)
sphereguard_add_test(path_test path/surface_path_test.cpp path/trajectory_check_test.cpp
                     path/segment_check_test.cpp path/segment_certifier_test.cpp
                     path/joint_steps_test.cpp path/swept_index_test.cpp)
sphereguard_add_test(plan_test plan/motion_planner_test.cpp plan/time_parameterization_test.cpp
                     plan/joint_tree_test.cpp plan/path_shortcut_test.cpp
                     plan/plan_checker_test.cpp)
sphereguard_add_test(control_test control/dense_qp_test.cpp control/velocity_controller_test.cpp)
sphereguard_add_test(live_test live/live_index_test.cpp live/live_environment_test.cpp)
sphereguard_add_test(io_test io/scene_file_test.cpp io/urdf_robot_test.cpp io/link_meshes_test.cpp
                     io/point_cloud_file_test.cpp io/trajectory_file_test.cpp io/mesh_file_test.cpp
                     io/moveit_scene_test.cpp io/joint_trajectory_yaml_test.cpp
                     io/intruder_file_test.cpp io/targets_file_test.cpp)
target_link_libraries(io_test PRIVATE yaml-cpp)  # reads joint_trajectory.yaml back
sphereguard_add_test(job_test job/bridge_job_test.cpp job/bridge_job_joints_test.cpp
                     job/simulate_job_test.cpp job/targets_job_test.cpp job/replan_job_test.cpp
                     job/plan_target_job_test.cpp)
sphereguard_add_test(report_test report/html_report_test.cpp report/check_report_test.cpp
                     report/replan_report_test.cpp)

# --- the command-line tools ---
sphereguard_add_test(cli_test cli/cli_test.cpp cli/bad_files_test.cpp cli/cloud_cli_test.cpp
                     cli/output_set_cli_test.cpp cli/input_limits_test.cpp cli/helpful_cli_test.cpp)
add_dependencies(cli_test sphereguard_cli sphereguard_bench_cli)  # the tests run the built tools
# The tool links no peer (FCL, libccd, octomap, OMPL); sphereguard-bench does (the negative
# control).
if(NOT SPHEREGUARD_SANITIZE)
  set(peer_libraries "ldd \"$1\" | grep -E 'libfcl|libccd|liboctomap|libompl'")
  add_test(NAME cli_links_no_peer
           COMMAND sh -c "! (${peer_libraries})" sh $<TARGET_FILE:sphereguard_cli>)
  add_test(NAME bench_links_peer COMMAND sh -c "${peer_libraries}" sh
                                         $<TARGET_FILE:sphereguard_bench_cli>)
  add_test(NAME bench_links_ompl COMMAND sh -c "ldd \"$1\" | grep libompl" sh
                                         $<TARGET_FILE:sphereguard_bench_cli>)
  add_test(NAME cli_bench_forwards COMMAND $<TARGET_FILE:sphereguard_cli> bench --help)
  set_tests_properties(cli_bench_forwards PROPERTIES PASS_REGULAR_EXPRESSION "Usage: sphereguard-bench")
  # The `speed` object of the bench JSON (keys present, brute force agrees), with a negative control.
  find_program(SPHEREGUARD_BENCH_PYTHON3 python3 HINTS /usr/bin REQUIRED)
  add_test(NAME bench_speed_object COMMAND ${SPHEREGUARD_BENCH_PYTHON3}
           ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_speed_check.py $<TARGET_FILE:sphereguard_bench_cli>)
  add_test(NAME bench_speed_object_negative_control COMMAND ${SPHEREGUARD_BENCH_PYTHON3}
           ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_speed_check.py --self-test)
  set_tests_properties(bench_speed_object PROPERTIES TIMEOUT 300 COST 60)
endif()
# The FCL and OMPL peers of sphereguard-bench: tests/peer/ mirrors peer/.
if(NOT TARGET sphereguard_fcl_peer)
  add_subdirectory(${PROJECT_SOURCE_DIR}/peer ${PROJECT_BINARY_DIR}/peer)
endif()
sphereguard_add_test(bench_test peer/fcl_peer_test.cpp)
target_link_libraries(bench_test PRIVATE sphereguard_fcl_peer)
# The planning problem set and the OMPL peer of `sphereguard bench --plan`.
sphereguard_add_test(plan_bench_test peer/plan_problems_test.cpp peer/ompl_peer_test.cpp)
target_link_libraries(plan_bench_test PRIVATE sphereguard_ompl_peer)

# --- report.html of real runs in headless Chromium ---
if(NOT SPHEREGUARD_SANITIZE)
  find_program(SPHEREGUARD_CHROMIUM NAMES chromium chromium-browser)
  if(NOT SPHEREGUARD_CHROMIUM)
    set(SPHEREGUARD_CHROMIUM /usr/bin/chromium)  # the test then fails saying how to install it
  endif()
  set(browser_test ${SPHEREGUARD_NODE} ${PROJECT_SOURCE_DIR}/tests/report/browser_test.mjs
      --cli $<TARGET_FILE:sphereguard_cli> --chromium ${SPHEREGUARD_CHROMIUM})
  add_test(NAME report_browser_default
           COMMAND ${browser_test} --out ${PROJECT_BINARY_DIR}/report-artifacts/default
                   --expect SAFE --waypoint 70 --planned 2)
  add_test(NAME report_browser_plate_scene
           COMMAND ${browser_test} --out ${PROJECT_BINARY_DIR}/report-artifacts/plate
                   --scene ${PROJECT_SOURCE_DIR}/tests/data/report/plate.yaml --expect UNSAFE)
  add_test(NAME report_browser_no_webgl
           COMMAND ${browser_test} --out ${PROJECT_BINARY_DIR}/report-artifacts/no-webgl
                   --scene ${PROJECT_SOURCE_DIR}/tests/data/report/plate.yaml --expect UNSAFE
                   --no-webgl 1)
  # A mesh beam and two scans (9834 points each, all drawn), in WebGL and in the 2D fallback.
  # The largest page: up to 90 s on a loaded 2-core machine, hence 150 s of its own (ctest: 180).
  set(mixed_scene --timeout 150000 --scene ${PROJECT_SOURCE_DIR}/scenes/mixed_example.yaml --meshes 1
                  --cloud-points 19668 --scan-regions 2)
  add_test(NAME report_browser_mixed_scene
           COMMAND ${browser_test} --out ${PROJECT_BINARY_DIR}/report-artifacts/mixed ${mixed_scene})
  add_test(NAME report_browser_mixed_no_webgl
           COMMAND ${browser_test} --out ${PROJECT_BINARY_DIR}/report-artifacts/mixed-no-webgl
                   ${mixed_scene} --no-webgl 1)
  # `sphereguard plan`'s page: home -> waypoint 1 of the default job (deg), in WebGL and in 2D.
  set(plan_to --expect SAFE --planned 1
              --plan-to 91.555092,-13.523382,70.502701,93.888438,-3.148224,205.751708)
  add_test(NAME report_browser_plan
           COMMAND ${browser_test} --out ${PROJECT_BINARY_DIR}/report-artifacts/plan ${plan_to})
  add_test(NAME report_browser_plan_no_webgl
           COMMAND ${browser_test} --out ${PROJECT_BINARY_DIR}/report-artifacts/plan-no-webgl
                   ${plan_to} --no-webgl 1)
  # `sphereguard replan`'s page: the plate run updated with a bracket under the plate, in WebGL
  # and in 2D.
  set(replan_plate --scene ${PROJECT_SOURCE_DIR}/tests/data/report/plate.yaml --expect UNSAFE
                   --replan ${PROJECT_SOURCE_DIR}/tests/data/report/plate_bracket.yaml)
  add_test(NAME report_browser_replan
           COMMAND ${browser_test} --out ${PROJECT_BINARY_DIR}/report-artifacts/replan ${replan_plate})
  add_test(NAME report_browser_replan_no_webgl
           COMMAND ${browser_test} --out ${PROJECT_BINARY_DIR}/report-artifacts/replan-no-webgl
                   ${replan_plate} --no-webgl 1)
  # One Chromium at a time: each is heavy on a 2-core machine.
  set_tests_properties(report_browser_default report_browser_plate_scene report_browser_no_webgl
                       report_browser_mixed_scene report_browser_mixed_no_webgl report_browser_plan
                       report_browser_plan_no_webgl report_browser_replan
                       report_browser_replan_no_webgl
                       PROPERTIES TIMEOUT 180 RESOURCE_LOCK chromium)
  # The browser tests run one after another: started first (ctest runs costly tests first), they
  # overlap the unit tests instead of ending the run alone.
  set_tests_properties(report_browser_default report_browser_mixed_scene PROPERTIES COST 100)
endif()

# --- the layers: no module includes one above it (README "Layout"), with a negative control ---
find_program(SPHEREGUARD_PYTHON3 python3 HINTS /usr/bin REQUIRED)
add_test(NAME layers COMMAND ${SPHEREGUARD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py
                             ${PROJECT_SOURCE_DIR})
add_test(NAME layers_negative_control
         COMMAND ${SPHEREGUARD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py --self-test)

# --- the commands of README.md and docs/*.md run as written (shell blocks) and name only options
# their --help lists (inline spans), with negative controls. The docs run the CLI, the benchmarks
# and the Python module, so the test needs all three built.
if(NOT SPHEREGUARD_SANITIZE AND SPHEREGUARD_BUILD_APP AND SPHEREGUARD_BUILD_BENCH
   AND TARGET sphereguard_python)
  add_test(NAME doc_commands
           COMMAND ${SPHEREGUARD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/doc_commands.py
                   ${PROJECT_SOURCE_DIR} $<TARGET_FILE_DIR:sphereguard_cli>)
  set_tests_properties(doc_commands PROPERTIES TIMEOUT 300 COST 20)
endif()
add_test(NAME doc_commands_negative_control
         COMMAND ${SPHEREGUARD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/doc_commands.py --self-test)
# The README's C++ block is examples/distance_collide.cpp's marked region, with a negative control.
add_test(NAME readme_cpp_snippet
         COMMAND ${SPHEREGUARD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_snippet.py
                 ${PROJECT_SOURCE_DIR})
add_test(NAME readme_cpp_snippet_negative_control
         COMMAND ${SPHEREGUARD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_snippet.py --self-test)

# --- downstream use ---
# Downstream use: find_package after install (with the examples/ programs, run and checked), and
# add_subdirectory (Release builds only).
if(NOT SPHEREGUARD_SANITIZE)
  add_test(NAME consumer_find_package_and_subdirectory
           COMMAND ${PROJECT_SOURCE_DIR}/tests/consumer/run.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/consumer)
  set_tests_properties(consumer_find_package_and_subdirectory PROPERTIES TIMEOUT 600 COST 90)
endif()
# The Python module (python/), tested with Debian's interpreter against NumPy brute force.
if(TARGET sphereguard_python)
  add_test(NAME python_module
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_sphereguard.py -v)
  set_tests_properties(python_module PROPERTIES TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  # The same tests against the package as `pip install .` installs it (a venv, no PYTHONPATH).
  add_test(NAME python_installed
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/installed_test.sh ${Python_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(python_installed PROPERTIES TIMEOUT 300 COST 80)
  # The examples of docs/python.md (python/examples/), run as written and their output checked.
  add_test(NAME python_examples
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_examples.py -v)
  set_tests_properties(python_examples PROPERTIES TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()
# One clang-format for the whole tree: the tracked C++ files must be formatted with it.
find_program(SPHEREGUARD_CLANG_FORMAT clang-format)
if(SPHEREGUARD_CLANG_FORMAT AND NOT SPHEREGUARD_SANITIZE AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  add_test(NAME clang_format
           COMMAND sh -c "git ls-files -z '*.cpp' '*.hpp' | xargs -0 '${SPHEREGUARD_CLANG_FORMAT}' --dry-run --Werror"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

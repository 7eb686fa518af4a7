# libFuzzer targets, one per parser (issue 6). Configure with clang and -DSPHEREGUARD_FUZZ=ON (see
# `make fuzz`): the library is then sanitized, and its parsers (the io layer) are instrumented with
# -fsanitize=fuzzer-no-link for coverage.
# sphereguard_add_fuzzer(<name> <source>): a fuzz target linked with libFuzzer's main.
function(sphereguard_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE sphereguard sphereguard_flags)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

sphereguard_add_fuzzer(fuzz_scene scene_fuzz.cpp)
sphereguard_add_fuzzer(fuzz_urdf urdf_fuzz.cpp)
sphereguard_add_fuzzer(fuzz_curobo curobo_fuzz.cpp)
sphereguard_add_fuzzer(fuzz_mesh mesh_fuzz.cpp)
sphereguard_add_fuzzer(fuzz_cloud cloud_fuzz.cpp)
sphereguard_add_fuzzer(fuzz_trajectory trajectory_fuzz.cpp)
sphereguard_add_fuzzer(fuzz_moveit moveit_fuzz.cpp)
sphereguard_add_fuzzer(fuzz_targets targets_fuzz.cpp)

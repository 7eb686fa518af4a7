# The sphereguard libraries, one target per layer of the data flow (README "Layout"). Each layer
# links only the layers below it; tests/layers checks that no module includes one above it.
#
#   sphereguard::core    geometry, spheres, query, spherize, surface, kinematics, robot, pose,
#                        path, scene, plan, control, live (Eigen and TBB only; no JSON, YAML or file formats but PLY)
#   sphereguard::io      scene files, URDF, meshes, clouds, trajectories, JSON/CSV outputs
#   sphereguard::job     the bridge job
#   sphereguard::report  the HTML report and its viewer (node and npm at build time; optional)
#   sphereguard::abi     the public types' layouts, checked by consumers
#   sphereguard::sphereguard  all of the above

# sphereguard_layer(<name> <sources...>): a static layer library sphereguard_<name>, exported as
# sphereguard::<name>, with the project's headers and flags.
function(sphereguard_layer name)
  add_library(sphereguard_${name} STATIC ${ARGN})
  add_library(sphereguard::${name} ALIAS sphereguard_${name})
  set_target_properties(sphereguard_${name} PROPERTIES EXPORT_NAME ${name}
                        POSITION_INDEPENDENT_CODE ON)
  target_include_directories(sphereguard_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_include_directories(sphereguard_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(sphereguard_${name} PRIVATE sphereguard_flags)
  # Eigen is in nearly every file: parsed once per layer (a build-time saving only; one header per
  # layer, since the layers' compile definitions differ, TBB's debug setting among them).
  target_precompile_headers(sphereguard_${name} PRIVATE <Eigen/Core> <Eigen/Geometry> <string>
                            <vector>)
  # Unity sources of eight files: the inline code of Eigen, the standard library and the parsers'
  # headers is compiled once per unity source instead of once per file.
  set_target_properties(sphereguard_${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endfunction()

# sphereguard_simd_kernels(<target> <sources...>): the kernel sources compiled once per instruction
# set (an object library each, with that set's flags and SPHEREGUARD_SIMD_ISA, simd/isa.hpp), the
# objects added to <target>. Only the kernels and the headers they need are inside.
function(sphereguard_simd_kernels target)
  foreach(isa IN LISTS SPHEREGUARD_SIMD_ISAS)
    set(objects ${target}_kernels_${isa})
    add_library(${objects} OBJECT ${ARGN})
    set_target_properties(${objects} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_include_directories(${objects} PRIVATE ${PROJECT_SOURCE_DIR}/include
                               ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${objects} PRIVATE SPHEREGUARD_SIMD_ISA=${SPHEREGUARD_SIMD_LEVEL_${isa}}
                               EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=1)
    target_compile_options(${objects} PRIVATE ${SPHEREGUARD_SIMD_FLAGS_${isa}})
    target_link_libraries(${objects} PRIVATE sphereguard_flags Eigen3::Eigen)
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:${objects}>)
  endforeach()
endfunction()

# --- core: the geometry and the maths, in data-flow order ---
sphereguard_layer(core
  # core: errors, the coordinate rule, allocator, SHA-256, file reading and atomic writes
  core/error.cpp
  core/huge_page_allocator.cpp
  core/sha256.cpp
  core/world_range.cpp
  core/file_bytes.cpp
  core/atomic_file.cpp
  core/output_set.cpp
  # simd: the run-time choice of the kernels' instruction set
  simd/dispatch.cpp
  # geometry: boxes, I-beams, meshes, the bridge
  geometry/box.cpp
  geometry/structure.cpp
  geometry/bridge.cpp
  geometry/triangle_mesh.cpp
  geometry/mesh_distance.cpp
  geometry/enclosing_meshes.cpp
  # spheres: the SoA set, the 8-wide BVH, the candidate grid
  spheres/sphere_set.cpp
  spheres/sphere_index.cpp
  spheres/candidate_grid.cpp
  # query: collide, distance, surface distance, batches
  query/queries.cpp
  # spherize: spacing rule, lattices, certificate; meshes; point clouds
  spherize/spacing.cpp
  spherize/face_lattice.cpp
  spherize/exposed_faces.cpp
  spherize/coverage.cpp
  spherize/certificate.cpp
  spherize/spherize.cpp
  spherize/size_estimate.cpp
  spherize/mesh_regions.cpp
  spherize/mesh_coverage.cpp
  spherize/mesh_spherize.cpp
  spherize/point_grid.cpp
  spherize/cloud_sampling.cpp
  spherize/cloud_spherizer.cpp
  spherize/cloud_normals.cpp
  spherize/cloud_merge.cpp
  spherize/scan_regions.cpp
  # surface: the virtual surface as a mesh
  surface/virtual_surface.cpp
  surface/mesh_io.cpp
  # kinematics: DH and URDF joint chains, FK, Jacobians
  kinematics/robot_model.cpp
  kinematics/forward_kinematics.cpp
  kinematics/jacobians.cpp
  kinematics/block_kinematics.cpp
  # robot: sphere models of the arm
  robot/robot_spheres.cpp
  robot/paper_spheres.cpp
  robot/covering_spheres.cpp
  robot/link_frames.cpp
  robot/link_geometry.cpp
  robot/geometry_spheres.cpp
  robot/robot_config.cpp
  robot/sphere_models.cpp
  robot/configuration_queries.cpp
  # pose: residuals f0-f5, the LM solver, verification
  pose/pose_problem.cpp
  pose/pose_solver.cpp
  # path: surface path, certified segments, the tracker, trajectory checks
  path/surface_path.cpp
  path/segment_check.cpp
  path/segment_certifier.cpp
  path/joint_steps.cpp
  path/path_tracker.cpp
  path/trajectory_check.cpp
  path/swept_index.cpp
  # scene: a resolved scene (structure, sphere parameters, robot, task)
  scene/scene.cpp
  # plan: RRT-Connect with certified edges, shortcutting, time parameterisation
  plan/motion_plan.cpp
  plan/plan_checker.cpp
  plan/path_shortcut.cpp
  plan/motion_planner.cpp
  plan/time_parameterization.cpp
  # control: the dense QP and the velocity-level controller with velocity dampers
  control/dense_qp.cpp
  control/velocity_controller.cpp
  control/intruder.cpp
  # live: environment parts added and removed without a rebuild, each with its certificate
  live/live_index.cpp
  live/live_queries.cpp
  live/live_environment.cpp)
# One Eigen alignment for the library and its consumers, whatever their vector flags (the AVX
# kernels here, -mavx consumers):
# the public types' layout and their heap arrays do not depend on compiler flags
# (include/sphereguard/core/types.hpp).
target_compile_definitions(sphereguard_core PUBLIC EIGEN_MAX_ALIGN_BYTES=16
                           EIGEN_MALLOC_ALREADY_ALIGNED=1)
target_link_libraries(sphereguard_core PUBLIC Eigen3::Eigen PRIVATE TBB::tbb)

# The grid builder (a friend class, external linkage) runs lambdas over a file-local type: fine in
# a file of its own, a -Wsubobject-linkage warning from GCC inside a unity source.
set_source_files_properties(spheres/candidate_grid.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# The SIMD kernels: the query loops, the grid builder's loops and the block kinematics, once per
# instruction set.
sphereguard_simd_kernels(sphereguard_core query/query_kernels.cpp
                         spheres/candidate_grid_kernel.cpp kinematics/block_kinematics_kernel.cpp)
# The grid builder's kernels without contraction of a * b + c into one FMA rounding unless written
# (simd::fmadd): every instruction set computes the same floats as the scalar one, so the candidate
# grid is the same whichever runs. The query and kinematics kernels keep the contraction (2-3 %).
set_source_files_properties(spheres/candidate_grid_kernel.cpp PROPERTIES COMPILE_OPTIONS
                            -ffp-contract=off)
if("avx2" IN_LIST SPHEREGUARD_SIMD_ISAS)
  target_compile_definitions(sphereguard_core PRIVATE SPHEREGUARD_X86_KERNELS=1)
endif()
if("avx512" IN_LIST SPHEREGUARD_SIMD_ISAS)
  target_compile_definitions(sphereguard_core PRIVATE SPHEREGUARD_AVX512_KERNELS=1)
endif()

# --- io: files in and out ---
# The default scene file is compiled in (default_scene()).
file(READ ${PROJECT_SOURCE_DIR}/scenes/bridge.yaml SPHEREGUARD_DEFAULT_SCENE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/bridge.yaml)
configure_file(io/default_scene.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp @ONLY)
sphereguard_layer(io
  # scenes: YAML reading, the robot section, the default scene
  io/yaml_reader.cpp
  io/scene_file.cpp
  io/scene_robot.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp
  # robots from files: URDF chains, sphere sources, link meshes
  io/urdf_robot.cpp
  io/robot_sources.cpp
  io/link_meshes.cpp
  # structure meshes (STL/OBJ/PLY, assimp) and point clouds (PLY/PCD/XYZ)
  io/mesh_file.cpp
  io/moveit_scene.cpp
  io/point_cloud_file.cpp
  io/point_cloud_ply.cpp
  io/point_cloud_pcd.cpp
  io/point_cloud_xyz.cpp
  io/cloud_placement.cpp
  # outputs: trajectories, sphere sets, JSON records
  io/trajectory_file.cpp
  io/targets_file.cpp
  io/joint_trajectory_yaml.cpp
  io/intruder_file.cpp
  io/sphere_set_file.cpp
  io/scene_json.cpp
  io/certificate_json.cpp
  io/trajectory_check_json.cpp
  io/plan_json.cpp)
target_link_libraries(sphereguard_io
  PUBLIC sphereguard_core nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp urdfdom::urdfdom_model assimp::assimp)
# Fuzz builds: the parsers guide libFuzzer by their coverage (fuzz/README.md).
if(SPHEREGUARD_FUZZ)
  target_compile_options(sphereguard_io PRIVATE -fsanitize=fuzzer-no-link)
endif()

# --- job: the bridge job ---
sphereguard_layer(job job/bridge_job.cpp job/clearance_groups.cpp job/plan_job.cpp
  job/simulate_job.cpp job/simulate_replan.cpp job/check_run.cpp job/replan_job.cpp)
target_link_libraries(sphereguard_job PUBLIC sphereguard_io)

# --- report: report.html with the viewer bundle (viewer/, npm + esbuild) embedded ---
if(SPHEREGUARD_BUILD_REPORT)
  include(${PROJECT_SOURCE_DIR}/cmake/sphereguard_viewer.cmake)
  sphereguard_layer(report
    report/svg_plot.cpp
    report/surface_simplify.cpp
    report/report_data.cpp
    report/html_report.cpp
    report/simulation_report.cpp
    report/replan_report.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
  target_link_libraries(sphereguard_report PUBLIC sphereguard_job)
  # A generated file of string literals only, built on its own.
  set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp PROPERTIES
                              SKIP_UNITY_BUILD_INCLUSION ON)
endif()

# --- abi: the layouts of every public type of the layers built ---
sphereguard_layer(abi abi/layout.cpp)
target_link_libraries(sphereguard_abi PUBLIC sphereguard_job)
if(SPHEREGUARD_BUILD_REPORT)
  target_link_libraries(sphereguard_abi PUBLIC sphereguard_report)
  target_compile_definitions(sphereguard_abi PUBLIC SPHEREGUARD_HAS_REPORT=1)
endif()

# --- everything: sphereguard::sphereguard ---
add_library(sphereguard INTERFACE)
add_library(sphereguard::sphereguard ALIAS sphereguard)
target_link_libraries(sphereguard INTERFACE sphereguard_abi)

#pragma once
// Layout of every public type as compiled by the caller and as compiled inside the library: equal
// sizes and alignments prove that a consumer built with other compiler flags (-mavx2, say)
// shares the library's ABI (docs/design.md, "Conventions").
#include <cstddef>
#include <string>
#include <vector>

#include "sphereguard/core/file_bytes.hpp"
#include "sphereguard/geometry/box.hpp"
#include "sphereguard/geometry/mesh_distance.hpp"
#include "sphereguard/geometry/point_cloud_solid.hpp"
#include "sphereguard/geometry/structure.hpp"
#include "sphereguard/geometry/triangle_mesh.hpp"
#include "sphereguard/io/point_cloud_file.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/io/trajectory_file.hpp"
#include "sphereguard/io/urdf_robot.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/kinematics/robot_model.hpp"
#include "sphereguard/path/path_tracker.hpp"
#include "sphereguard/path/segment_check.hpp"
#include "sphereguard/path/surface_path.hpp"
#include "sphereguard/path/trajectory_check.hpp"
#include "sphereguard/plan/motion_plan.hpp"
#include "sphereguard/plan/time_parameterization.hpp"
#include "sphereguard/pose/pose_problem.hpp"
#include "sphereguard/pose/pose_solver.hpp"
#include "sphereguard/query/query_types.hpp"
#include "sphereguard/robot/configuration_queries.hpp"
#include "sphereguard/robot/geometry_spheres.hpp"
#include "sphereguard/robot/link_frames.hpp"
#include "sphereguard/robot/link_geometry.hpp"
#include "sphereguard/robot/robot_spheres.hpp"
#include "sphereguard/spheres/candidate_grid.hpp"
#include "sphereguard/spheres/sphere_index.hpp"
#include "sphereguard/spheres/sphere_set.hpp"
#include "sphereguard/spherize/certificate.hpp"
#include "sphereguard/spherize/cloud_normals.hpp"
#include "sphereguard/spherize/cloud_spherize.hpp"
#include "sphereguard/spherize/exposed_faces.hpp"
#include "sphereguard/spherize/face_lattice.hpp"
#include "sphereguard/spherize/scan_regions.hpp"
#include "sphereguard/spherize/spacing.hpp"
#include "sphereguard/spherize/spherize.hpp"
#include "sphereguard/surface/virtual_surface.hpp"
#ifdef SPHEREGUARD_HAS_REPORT  // defined by sphereguard::abi when sphereguard::report is built
#include "sphereguard/report/html_report.hpp"
#define SPHEREGUARD_REPORT_TYPES(X) X(ReportOptions)
#else
#define SPHEREGUARD_REPORT_TYPES(X)
#endif

namespace sphereguard {

/// X(type) for every public struct and class whose layout crosses the library boundary.
#define SPHEREGUARD_PUBLIC_TYPES(X) \
  X(Box)                            \
  X(MeshDistance)                   \
  X(PointCloudSolid)                \
  X(IBeamSpec)                      \
  X(MeshSolid)                      \
  X(PlateSpec)                      \
  X(Structure)                      \
  X(TriangleMesh)                   \
  X(FileBytes)                      \
  X(CloudPlacement)                 \
  X(PointCloud)                     \
  X(EnvSpheresConfig)               \
  X(RobotConfig)                    \
  X(Scene)                          \
  X(TaskConfig)                     \
  X(JointTrajectory)                \
  X(UrdfRobot)                      \
  X(BridgeJobOptions)               \
  X(BridgeRun)                      \
  X(CheckedTrajectory)              \
  X(KinematicsData)                 \
  X(DhJoint)                        \
  X(Joint)                          \
  X(RobotModel)                     \
  X(Tool)                           \
  X(SegmentResult)                  \
  X(TrackOptions)                   \
  X(TrackResult)                    \
  X(WaypointResult)                 \
  X(SegmentCheck)                   \
  X(SegmentCheckOptions)            \
  X(SurfacePathSpec)                \
  X(PathTarget)                     \
  X(PathMark)                       \
  X(Waypoint)                       \
  X(ConfigurationCheck)             \
  X(SegmentVerdict)                 \
  X(TrajectoryCheck)                \
  X(PlanOptions)                    \
  X(PlannedSegment)                 \
  X(MotionPlan)                     \
  X(JointDynamicsLimits)            \
  X(TimedPath)                      \
  X(PathState)                      \
  X(PoseProblem)                    \
  X(PoseTarget)                     \
  X(PoseTerms)                      \
  X(PoseTolerances)                 \
  X(PoseWeights)                    \
  X(PoseWorkspace)                  \
  X(PoseResult)                     \
  X(PoseSolverOptions)              \
  X(PoseVerification)               \
  X(BatchOptions)                   \
  X(CollideRequest)                 \
  X(DistanceRequest)                \
  X(DistanceResult)                 \
  X(QuerySphere)                    \
  X(SphereClearance)                \
  X(SurfaceDistance)                \
  X(CoverageReport)                 \
  X(GenerateOptions)                \
  X(LinkAttachment)                 \
  X(LinkFrames)                     \
  X(LinkGeometry)                   \
  X(BatchRobot)                     \
  X(ConfigurationDistance)          \
  X(CoveringOptions)                \
  X(LinkCapsule)                    \
  X(RobotSphere)                    \
  X(RobotSpheres)                   \
  X(CandidateGrid)                  \
  X(GridOptions)                    \
  X(SphereIndex)                    \
  X(SphereSet)                      \
  X(CloudCoverage)                  \
  X(FeatureCoverage)                \
  X(SafetyCertificate)              \
  X(NormalEstimate)                 \
  X(CloudSpherizeOptions)           \
  X(CloudSpherizer)                 \
  X(ScanAdditions)                  \
  X(ScanRegion)                     \
  X(ExposedRect)                    \
  X(FaceLattice)                    \
  X(SpacingRule)                    \
  X(SpherizeOptions)                \
  X(SpherizeResult)                 \
  X(VirtualSurfaceGrid)             \
  X(VirtualSurfaceOptions)          \
  SPHEREGUARD_REPORT_TYPES(X)

/// sizeof and alignof of one public type (bytes).
struct TypeLayout {
  const char* name = "";
  std::size_t size = 0;
  std::size_t align = 0;
};

/// The layouts as the library itself was compiled (src/abi/layout.cpp).
std::vector<TypeLayout> library_type_layouts();

/// The layouts as the calling translation unit compiles them (same order as the library's).
inline std::vector<TypeLayout> caller_type_layouts() {
#define SPHEREGUARD_LAYOUT_ROW(T) TypeLayout{#T, sizeof(T), alignof(T)},
  return {SPHEREGUARD_PUBLIC_TYPES(SPHEREGUARD_LAYOUT_ROW)};
#undef SPHEREGUARD_LAYOUT_ROW
}

/// The types whose layout differs between the caller and the library, as "name: size/align here
/// vs size/align in the library" lines; empty when the ABI matches.
std::vector<std::string> layout_mismatches(const std::vector<TypeLayout>& caller);

}  // namespace sphereguard

// A downstream program built with plain flags: checks that every public type has the library's
// layout, then spherizes the default bridge, queries it, runs forward kinematics and the pose
// solver on the Denso, and runs the bridge job, all through the installed package.
#include <cstdio>

#include "sphereguard/abi/layout.hpp"
#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/pose/pose_solver.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sg = sphereguard;

int main() {
  const std::vector<std::string> mismatches = sg::layout_mismatches(sg::caller_type_layouts());
  for (const std::string& m : mismatches) std::printf("ABI mismatch: %s\n", m.c_str());
  std::printf("layouts checked: %zu types\n", sg::caller_type_layouts().size());
  if (!mismatches.empty()) return 1;

  const sg::SpherizeResult result = sg::spherize(sg::default_bridge_structure(), {});
  const sg::SphereIndex index(result.spheres);
  const sg::QuerySphere body[1] = {{sg::Vec3(0.0, 0.0, 0.3), 0.1}};
  const double clearance = sg::distance(index, body).min_clearance;
  std::printf("spheres %zu safe %d clearance %.4f\n", index.spheres().size(),
              result.certificate.safe ? 1 : 0, clearance);

  // A RobotModel made here and used by the library: FK and a pose solve from the job's first pose.
  const sg::BridgeRun run = sg::run_bridge_job(sg::default_scene(), {});
  const sg::RobotModel model = sg::denso_vm6083(run.scene.robot.model.X_WB.translation());
  sg::KinematicsData data = sg::make_kinematics_data(model);
  const Eigen::VectorXd q0 = run.track.waypoints.at(0).q;
  sg::forward_kinematics(model, q0, data);
  const sg::PoseProblem problem{model, run.spheres, run.environment, {}, {}, 1.0};
  sg::PoseWorkspace ws = sg::make_pose_workspace(problem);
  sg::PoseTarget target;
  target.target = run.path.at(0).position;
  target.normal = run.path.at(0).normal;
  target.task = run.scene.task.options;
  const sg::PoseResult pose = sg::solve_pose(problem, target, q0, {}, ws);
  const double tip_moved = (data.X_WT.translation() - ws.kinematics.X_WT.translation()).norm();
  std::printf("bridge %s\npose %s (tip %.2e m from the job's)\n", sg::bridge_verdict(run).c_str(),
              pose.success ? "solved" : pose.verification.failure.c_str(), tip_moved);
  const bool ok = result.certificate.safe && clearance > 0.0 && run.track.collision_free &&
                  pose.success && tip_moved < 1e-3;
  return ok ? 0 : 1;
}

// Python: nozzle pose solves and checks against a scene's certified environment.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <random>

#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "records.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/io/plan_json.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/io/trajectory_check_json.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/path/trajectory_check.hpp"
#include "sphereguard/plan/motion_planner.hpp"
#include "sphereguard/plan/time_parameterization.hpp"
#include "sphereguard/pose/pose_solver.hpp"
#include "sphereguard/robot/sphere_models.hpp"

namespace sphereguard::python {

namespace {

// doc() entries of the target arguments of solve, solve_cold and verify.
constexpr const char* kTargetArg = "target: the point to aim at (3,) (m, world frame).";
constexpr const char* kNormalArg =
    "normal: the surface's outward unit normal at the target (3,) (world frame).";
constexpr const char* kStandoffArg =
    "standoff: the nozzle tip's distance from the target (m); None = the task's.";
constexpr const char* kConeArg =
    "cone: the largest angle of the nozzle axis to -normal (rad); None = the task's.";

/// A scene's robot, its spheres and its certified environment, with the task's weights and
/// tolerances: everything a pose solve reads. Not copyable (the problem refers to the members).
struct PoseSolver {
  RobotModel model;
  RobotSpheres spheres;
  SphereIndex environment;
  Structure structure;            // names the part a colliding sphere touches
  double certified_radius = 0.0;  // r of the environment's certificate (m)
  TaskConfig task;
  Eigen::VectorXd start;
  Eigen::VectorXd home;        // rad; empty when the scene has none
  JointDynamicsLimits limits;  // the scene's joint speed and acceleration limits
  std::unique_ptr<PoseProblem> problem;
  PoseWorkspace ws;
  std::mt19937 rng{1};

  PoseSolver(const SceneArg& scene, const std::optional<std::string>& kind) {
    std::optional<Scene> storage;
    const Scene& s = scene_arg(scene, storage);
    model = s.robot.model;
    spheres = robot_spheres_for(s.robot, sphere_model_arg(kind, "sphere_model"));
    SpherizeResult certified = certified_environment(s, spheres);
    certified_radius = certified.certificate.robot_radius;
    environment = SphereIndex(std::move(certified.spheres));
    structure = s.structure;
    task = s.task;
    start = s.robot.start.size() == model.num_joints() ? s.robot.start
                                                       : Eigen::VectorXd::Zero(model.num_joints());
    home = s.robot.home;
    limits = robot_dynamics_limits(s.robot);
    problem = std::make_unique<PoseProblem>(
        PoseProblem{model, spheres, environment, task.weights, task.tolerances, 1.0});
    problem->certified_robot_radius = certified_radius;
    problem->structure = &structure;
    ws = make_pose_workspace(*problem);
  }
  PoseSolver(const PoseSolver&) = delete;
  PoseSolver& operator=(const PoseSolver&) = delete;

  PoseTarget target(const Vec3& t, const Vec3& n, std::optional<double> standoff,
                    std::optional<double> cone) const {
    if (!t.allFinite() || !n.allFinite() || std::abs(n.norm() - 1.0) > 1e-6) {
      throw InputError("pose target: expected a finite point and a unit normal");
    }
    return {t, n, {standoff.value_or(task.options.standoff), cone.value_or(task.options.cone)}};
  }
};

/// One solve or check: the joint angles and every verification check.
struct PoseSolution {
  Eigen::VectorXd q;  // rad; the solver's last iterate when not a success
  bool success = false;
  std::string failure;
  PoseVerification verification;
  int iterations = 0;
};

PoseSolution solution(const PoseResult& r) {
  return {r.q, r.success, r.verification.failure, r.verification, r.iterations};
}

}  // namespace

void bind_pose(py::module_& m) {
  py::class_<PoseSolution>(m, "PoseSolution",
                           "A pose solve or check: q and the checks of docs/design.md section 5.")
      .def_readonly("q", &PoseSolution::q,
                    "Joint angles (dof,) (rad); not a usable pose unless success.")
      .def_readonly("success", &PoseSolution::success, "True when every check holds.")
      .def_readonly("failure", &PoseSolution::failure, "The first failed check, '' on success.")
      .def_readonly("iterations", &PoseSolution::iterations,
                    "Levenberg-Marquardt iterations used (0 for verify()).")
      .def_property_readonly(
          "aim_error", [](const PoseSolution& s) { return s.verification.aim_error; },
          "Distance of the target from the nozzle axis (m).")
      .def_property_readonly(
          "standoff_error", [](const PoseSolution& s) { return s.verification.standoff_error; },
          "| |target - tip| - standoff | (m).")
      .def_property_readonly(
          "cone_angle", [](const PoseSolution& s) { return s.verification.cone_angle; },
          "Angle between the nozzle axis and -normal (rad).")
      .def_property_readonly(
          "joints_in_limits", [](const PoseSolution& s) { return s.verification.joints_in_limits; },
          "Every joint angle within its limits (rad).")
      .def_property_readonly(
          "collision_free", [](const PoseSolution& s) { return s.verification.collision_free; },
          "No robot sphere collides with the environment.")
      .def_property_readonly(
          "min_clearance", [](const PoseSolution& s) { return s.verification.min_clearance; },
          "Smallest robot-sphere clearance (m), capped at 0.2.")
      .def(
          "__repr__",
          [](const PoseSolution& s) {
            return std::string("<sphereguard.PoseSolution ") +
                   (s.success ? "success" : "failed: " + s.failure) + "; " +
                   std::to_string(s.q.size()) + " joints, aim error " +
                   metres(s.verification.aim_error) + " m, min clearance " +
                   metres(s.verification.min_clearance) + " m, " + std::to_string(s.iterations) +
                   " iterations>";
          },
          "Success or the first failed check, the joint count, aim error and clearance (m).");

  py::class_<PoseSolver>(m, "PoseSolver",
                         "Nozzle poses for targets on a scene's structure: Levenberg-Marquardt on "
                         "the residuals f0..f5, then verification (docs/bridge.md).")
      .def(py::init<const SceneArg&, const std::optional<std::string>&>(),
           py::arg("scene") = py::none(), py::kw_only(), py::arg("sphere_model") = py::none(),
           doc("Spherizes the scene for its robot's spheres; ValueError if the set is not "
               "certified safe. Stand-off, cone, weights and tolerances come from the scene's "
               "task (0.10 m and 45 deg without one).",
               {kSceneArg, kSphereModelArg})
               .c_str())
      .def(
          "__repr__",
          [](const PoseSolver& s) {
            return "<sphereguard.PoseSolver " + s.model.name + ": " +
                   std::to_string(s.model.num_joints()) + " joints, " +
                   std::to_string(s.spheres.spheres.size()) + " robot spheres, " +
                   std::to_string(s.environment.spheres().size()) +
                   " environment spheres; standoff " + metres(s.task.options.standoff) +
                   " m, cone " + metres(s.task.options.cone * 180.0 / M_PI) + " deg>";
          },
          "The arm, the sphere counts, the task's stand-off (m) and cone (deg).")
      .def_property_readonly(
          "environment", [](const PoseSolver& s) -> const SphereIndex& { return s.environment; },
          py::return_value_policy::reference_internal,
          "The certified environment's SphereIndex (m, world frame).")
      .def(
          "solve",
          [](PoseSolver& s, const Vec3& target, const Vec3& normal,
             std::optional<Eigen::VectorXd> q_start, std::optional<double> standoff,
             std::optional<double> cone) {
            const PoseTarget t = s.target(target, normal, standoff, cone);
            const Eigen::VectorXd q0 = q_start.value_or(s.start);
            if (q0.size() != s.model.num_joints()) {
              throw py::value_error("q_start: expected " + std::to_string(s.model.num_joints()) +
                                    " joint values, got " + std::to_string(q0.size()));
            }
            return solution(solve_pose(*s.problem, t, q0, PoseSolverOptions{}, s.ws));
          },
          py::arg("target"), py::arg("normal"), py::arg("q_start") = py::none(), py::kw_only(),
          py::arg("standoff") = py::none(), py::arg("cone") = py::none(),
          doc("Warm-started solve for the nozzle aimed at a target: a PoseSolution.",
              {kTargetArg, kNormalArg,
               "q_start: the first iterate (dof,) (rad); None = the scene's start pose.",
               kStandoffArg, kConeArg})
              .c_str())
      .def(
          "solve_cold",
          [](PoseSolver& s, const Vec3& target, const Vec3& normal, int attempts,
             std::optional<double> standoff, std::optional<double> cone) {
            const PoseTarget t = s.target(target, normal, standoff, cone);
            return solution(
                solve_pose_cold(*s.problem, t, PoseSolverOptions{}, attempts, s.rng, s.ws));
          },
          py::arg("target"), py::arg("normal"), py::kw_only(), py::arg("attempts") = 16,
          py::arg("standoff") = py::none(), py::arg("cone") = py::none(),
          doc("Solve without a warm start: the middle of the joint ranges, then random restarts "
              "(reproducible per solver) until one verifies; a PoseSolution.",
              {kTargetArg, kNormalArg, "attempts: random restarts at most.", kStandoffArg,
               kConeArg})
              .c_str())
      .def(
          "verify",
          [](PoseSolver& s, const Eigen::VectorXd& q, const Vec3& target, const Vec3& normal,
             std::optional<double> standoff, std::optional<double> cone) {
            const PoseTarget t = s.target(target, normal, standoff, cone);
            PoseSolution out;
            out.q = q;
            out.verification = verify_pose(*s.problem, t, q, s.ws);
            out.success = out.verification.ok;
            out.failure = out.verification.failure;
            return out;
          },
          py::arg("q"), py::arg("target"), py::arg("normal"), py::kw_only(),
          py::arg("standoff") = py::none(), py::arg("cone") = py::none(),
          doc("Checks joint angles against a target and the environment without solving: a "
              "PoseSolution.",
              {"q: joint angles (dof,) (rad).", kTargetArg, kNormalArg, kStandoffArg, kConeArg})
              .c_str())
      .def(
          "check_trajectory",
          [](PoseSolver& s, const Doubles& qs) {
            const int dof = s.model.num_joints();
            if (qs.ndim() != 2 || qs.shape(1) != dof) {
              throw_shape("qs", "an array of shape (configs, " + std::to_string(dof) + ")", qs);
            }
            std::vector<std::optional<Eigen::VectorXd>> configurations;
            for (py::ssize_t c = 0; c < qs.shape(0); ++c) {
              const Eigen::Map<const Eigen::VectorXd> q(qs.data() + c * dof, dof);
              if (q.array().isNaN().all()) {
                configurations.emplace_back();  // a missing configuration
              } else {
                configurations.emplace_back(q);
              }
            }
            TrajectoryCheck check;
            {
              py::gil_scoped_release release;
              check = check_trajectory(*s.problem, configurations, {}, s.task.max_joint_step);
            }
            return TrajectoryCheckRecord{trajectory_check_json(check, s.spheres)};
          },
          py::arg("qs"),
          doc("Checks a joint trajectory as `sphereguard check` does, every configuration and "
              "every motion between neighbours: a TrajectoryCheck with its --json file's fields, "
              "'safe' and 'verdict' included.",
              {"qs: joint angles (configs, dof) (rad); an all-NaN row is a missing pose."})
              .c_str())
      .def_property_readonly(
          "home",
          [](const PoseSolver& s) -> std::optional<Eigen::VectorXd> {
            if (s.home.size() == 0) return std::nullopt;
            return s.home;
          },
          "The scene's home configuration (dof,) (rad), or None.")
      .def(
          "plan_motion",
          [](PoseSolver& s, const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
             std::uint64_t seed, double time_limit_ms, int max_iterations, double clearance) {
            PlanOptions options;
            options.seed = seed;
            options.time_limit_ms = time_limit_ms;
            options.max_iterations = max_iterations;
            options.clearance = clearance;
            MotionPlan plan;
            {
              py::gil_scoped_release release;
              plan = plan_motion(*s.problem, q_start, q_goal, options);
            }
            const int dof = s.model.num_joints();
            const py::ssize_t k = static_cast<py::ssize_t>(plan.waypoints.size());
            py::array_t<double> waypoints({k, static_cast<py::ssize_t>(dof)});
            for (py::ssize_t i = 0; i < k; ++i) {
              for (int j = 0; j < dof; ++j) waypoints.mutable_at(i, j) = plan.waypoints[i][j];
            }
            const py::ssize_t segments = static_cast<py::ssize_t>(plan.segments.size());
            py::array_t<double> clearances(segments);
            py::array_t<int> sub_segments(segments);
            for (py::ssize_t i = 0; i < segments; ++i) {
              clearances.mutable_at(i) = plan.segments[i].min_clearance;
              sub_segments.mutable_at(i) = plan.segments[i].sub_segments;
            }
            py::array_t<double> t_s(k);
            double duration = 0.0;
            if (plan.solved()) {
              const TimedPath timed = time_parameterize(plan.waypoints, s.limits);
              for (py::ssize_t i = 0; i < k; ++i) t_s.mutable_at(i) = timed.t_s[i];
              duration = timed.duration_s();
            }
            const nlohmann::json doc = motion_plan_json(plan);
            py::dict out;
            out["status"] = to_string(plan.status);
            out["solved"] = plan.solved();
            out["message"] = plan.message;
            out["waypoints"] = waypoints;
            out["t_s"] = t_s;
            out["duration_s"] = duration;
            out["min_clearance_m"] = clearances;
            out["sub_segments"] = sub_segments;
            out["length_rad"] = plan.length;
            out["timings_ms"] =
                py::dict(py::arg("plan") = plan.plan_ms, py::arg("shortcut") = plan.shortcut_ms,
                         py::arg("total") = plan.total_ms);
            out["iterations"] = plan.iterations;
            out["invalid_joint"] =
                plan.invalid_joint >= 0 ? py::object(py::int_(plan.invalid_joint)) : py::none();
            out["invalid_sphere"] =
                plan.invalid_sphere >= 0 ? py::object(py::int_(plan.invalid_sphere)) : py::none();
            out["segments_checked"] = doc["segments_checked"].get<int>();
            return out;
          },
          py::arg("q_start"), py::arg("q_goal"), py::kw_only(), py::arg("seed") = 1,
          py::arg("time_limit_ms") = 1000.0, py::arg("max_iterations") = 100000,
          py::arg("clearance") = 0.0,
          doc("Plans a collision-free motion with every straight segment certified "
              "(docs/planning.md); the GIL is released while it plans. A dict: status ('solved', "
              "'timeout', 'start_invalid', 'goal_invalid'), solved, message (names the colliding "
              "robot sphere for an invalid end), waypoints (k, dof) (rad; empty unless solved), "
              "t_s (k,) time stamps (s) within the scene's joint limits, duration_s, "
              "min_clearance_m (k-1,) and sub_segments (k-1,) per segment, length_rad, "
              "timings_ms {plan, shortcut, total}, iterations, invalid_joint / invalid_sphere "
              "(0-based or None), segments_checked. ValueError for wrong sizes or bad options.",
              {"q_start: the start's joint angles (dof,) (rad).",
               "q_goal: the goal's joint angles (dof,) (rad).",
               "seed: the sampler's seed; the same seed gives the same plan.",
               "time_limit_ms: the search's wall-clock budget (ms).",
               "max_iterations: samples drawn by the search at most.",
               "clearance: every robot sphere keeps at least this from every environment sphere "
               "along the whole motion (m)."})
              .c_str());
}

}  // namespace sphereguard::python

// Python: the bridge job (spherize, track the cleaning path, verdict) and its outputs.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "sphereguard/core/output_set.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/job/replan_job.hpp"
#include "sphereguard/report/html_report.hpp"
#include "sphereguard/report/replan_report.hpp"

namespace sphereguard::python {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Rows per waypoint; a failed waypoint's row is NaN (its last iterate is no pose to use).
template <class Row>
py::array_t<double> waypoint_rows(const BridgeRun& run, std::size_t width, Row row) {
  const auto& waypoints = run.track.waypoints;
  py::array_t<double> out(
      {static_cast<py::ssize_t>(waypoints.size()), static_cast<py::ssize_t>(width)});
  double* o = out.mutable_data();
  for (std::size_t w = 0; w < waypoints.size(); ++w) {
    for (std::size_t k = 0; k < width; ++k) {
      o[w * width + k] = waypoints[w].solved ? row(waypoints[w], k) : kNaN;
    }
  }
  return out;
}

// The rows of an (N, 6) array [x, y, z, nx, ny, nz] (m, W) as targets, normals normalised;
// ValueError for another shape, a non-finite value or a zero normal (naming targets[i]).
std::vector<PathTarget> targets_arg(const Doubles& rows) {
  if (rows.ndim() != 2 || rows.shape(1) != 6) {
    throw_shape("targets", "an array of shape (n, 6): x, y, z, nx, ny, nz (m)", rows);
  }
  std::vector<PathTarget> out;
  const double* v = rows.data();
  for (py::ssize_t i = 0; i < rows.shape(0); ++i, v += 6) {
    out.push_back(make_path_target(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]),
                                   "targets[" + std::to_string(i) + "]"));
  }
  return out;
}

}  // namespace

void bind_job(py::module_& m) {
  py::class_<BridgeRun>(m, "BridgeRun", "The result of run_bridge(): poses, distances, verdict.")
      .def_property_readonly("verdict", &bridge_verdict,
                             "One line: 'SAFE: ...' or 'UNSAFE: ...' with what failed.")
      .def(
          "__repr__",
          [](const BridgeRun& run) {
            return "<sphereguard.BridgeRun " + std::to_string(run.track.waypoints.size()) +
                   " waypoints, " + std::to_string(run.spheres.spheres.size()) +
                   " robot spheres, " + std::to_string(run.environment.spheres().size()) +
                   " environment spheres; " + bridge_verdict(run) + ">";
          },
          "The waypoint and sphere counts and the verdict.")
      .def_property_readonly(
          "safe", [](const BridgeRun& run) { return bridge_safe(run); },
          "True when every waypoint is solved and verified and every segment certified.")
      .def_property_readonly(
          "summary", [](const BridgeRun& run) { return to_python(bridge_summary(run)); },
          "summary.json as written (docs/formats.md), a dict.")
      .def_property_readonly(
          "trajectory",
          [](const BridgeRun& run) {
            const std::size_t dof = static_cast<std::size_t>(run.scene.robot.model.num_joints());
            return waypoint_rows(run, dof,
                                 [](const WaypointResult& w, std::size_t k) { return w.q[k]; });
          },
          "Joint angles (waypoints, dof) (rad); NaN rows for failed waypoints.")
      .def_property_readonly(
          "distances",
          [](const BridgeRun& run) {
            const std::size_t width = run.spheres.spheres.size() + 2;
            return waypoint_rows(run, width, [](const WaypointResult& w, std::size_t k) {
              return k < w.distances.size() ? w.distances[k] : kNaN;
            });
          },
          "Distances (waypoints, k + 2) (m) to the environment: d1..dk (robot spheres), flange, "
          "nozzle tip; NaN rows for failed waypoints.")
      .def_property_readonly(
          "solved",
          [](const BridgeRun& run) {
            return array_of<bool>(run.track.waypoints,
                                  [](const WaypointResult& w) { return w.solved; });
          },
          "A bool array (waypoints,): the waypoint's pose was solved and verified.")
      .def_property_readonly(
          "failures",
          [](const BridgeRun& run) {
            std::vector<std::string> out;
            for (const auto& w : run.track.waypoints) out.push_back(w.failure);
            return out;
          },
          "Per waypoint: '' when solved, else why it failed.")
      .def_property_readonly(
          "segments_certified",
          [](const BridgeRun& run) {
            return array_of<bool>(run.track.segments,
                                  [](const SegmentResult& s) { return s.certified; });
          },
          "A bool array (waypoints - 1,): the motion bound holds on all of the segment between "
          "waypoints w and w + 1.")
      .def(
          "write",
          [](const BridgeRun& run, const std::filesystem::path& dir, bool report) {
            py::gil_scoped_release release;
            OutputSet set(dir);
            add_bridge_outputs(run, set);
            if (report) add_bridge_report(run, set);
            set.commit();
          },
          py::arg("dir"), py::kw_only(), py::arg("report") = true,
          doc("Writes the files of `sphereguard bridge --out dir` as one output set "
              "(docs/formats.md): trajectory.csv, distances.csv, summary.json, env_spheres.csv, "
              "certificate.json, scene.json (scan_additions.csv when scans added spheres), and "
              "report.html, joints.svg, distances.svg. IoError (an OSError) when they cannot be "
              "written.",
              {"dir: the directory, str or pathlib.Path; made when missing.",
               "report: False leaves out report.html and the two SVG plots (faster)."})
              .c_str())
      .def(
          "replan",
          [](const BridgeRun& run, const SceneArg& scene) {
            std::optional<Scene> storage;
            const Scene& updated = scene_arg(scene, storage);
            py::gil_scoped_release release;
            return replan_bridge_run(run, updated, {});
          },
          py::arg("scene"),
          doc("`sphereguard replan`: this run brought up to date with an updated scene (the same "
              "robot, robot spheres and cleaning path, a changed structure): only what the change "
              "broke is solved or planned again, the rest kept bit for bit; every pose and motion "
              "is checked in the updated environment (docs/changes.md). A Replan. ValueError for "
              "another robot or path, or an unsafe set.",
              {kSceneArg})
              .c_str());

  py::class_<ReplanResult>(m, "Replan",
                           "The result of BridgeRun.replan(): the updated run and "
                           "what changed.")
      .def_property_readonly(
          "run", [](const ReplanResult& r) -> const BridgeRun& { return r.run; },
          py::return_value_policy::reference_internal, "The updated BridgeRun.")
      .def_property_readonly(
          "changes", [](const ReplanResult& r) { return to_python(replan_json(r)); },
          "summary.json's replan object (docs/formats.md), a dict: spheres added and removed, "
          "the swept lookup's counts, waypoints broken and solved again, segments broken, "
          "motions kept and planned, timings.")
      .def(
          "__repr__",
          [](const ReplanResult& r) {
            return "<sphereguard.Replan " + std::to_string(r.changes.added.size()) +
                   " spheres added, " + std::to_string(r.changes.resolved_waypoints.size()) +
                   " waypoints solved again, " +
                   std::to_string(r.changes.replanned_motions.size()) + " motions planned; " +
                   bridge_verdict(r.run) + ">";
          },
          "The counts of what changed and the updated run's verdict.")
      .def(
          "write",
          [](const ReplanResult& r, const std::filesystem::path& dir, bool report) {
            py::gil_scoped_release release;
            OutputSet set(dir);
            add_replan_outputs(r, set);
            if (report) add_replan_report(r, set);
            set.commit();
          },
          py::arg("dir"), py::kw_only(), py::arg("report") = true,
          doc("Writes the files of `sphereguard replan --out dir` as one output set: those of "
              "BridgeRun.write, with summary.json's replan object and added_spheres.csv, and the "
              "replan's report.html (the change drawn on it). IoError "
              "(an OSError) when they cannot be written.",
              {"dir: the directory, str or pathlib.Path; made when missing.",
               "report: False leaves out report.html and the two SVG plots (faster)."})
              .c_str());

  m.def(
      "run_bridge",
      [](const SceneArg& scene, const std::optional<std::string>& robot_spheres,
         const std::optional<Doubles>& targets) {
        std::optional<Scene> storage;
        const Scene& given = scene_arg(scene, storage);
        std::optional<Scene> with_targets;
        if (targets) {
          with_targets = given;
          set_task_targets(*with_targets, targets_arg(*targets));
        }
        BridgeJobOptions options;
        options.robot_spheres = sphere_model_arg(robot_spheres, "robot_spheres");
        py::gil_scoped_release release;
        return run_bridge_job(with_targets ? *with_targets : given, options);
      },
      py::arg("scene") = py::none(), py::kw_only(), py::arg("robot_spheres") = py::none(),
      py::arg("targets") = py::none(),
      doc("The main job (`sphereguard bridge`) on a scene with a task: spherize, solve and verify "
          "every waypoint, certify the motion between them; a BridgeRun. ValueError for a scene "
          "without a task (and no targets), bad targets or an unsafe set.",
          {kSceneArg,
           "robot_spheres: 'paper', 'covering' or the scene's own model name; None = the "
           "scene's.",
           "targets: your own targets instead of the scene's path, an (N, 6) array of x, y, z, "
           "nx, ny, nz (m, world frame; normals normalised, a zero one refused), N >= 2; None = "
           "the scene's path."})
          .c_str());
}

}  // namespace sphereguard::python

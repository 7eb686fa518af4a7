// Python: the robot of a scene, its joint limits and its collision spheres in the world frame.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <optional>
#include <span>

#include "bindings.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/io/robot_sources.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/io/urdf_robot.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/robot/configuration_queries.hpp"
#include "sphereguard/robot/robot_spheres.hpp"
#include "sphereguard/robot/sphere_models.hpp"

namespace sphereguard::python {

namespace {

/// A scene's (or a URDF's) arm: the immutable model, the sphere model's spheres and one FK
/// workspace.
struct Robot {
  RobotModel model;
  RobotSpheres spheres;
  std::string sphere_model;
  KinematicsData data;
  std::vector<Vec3> centers_W;
  std::shared_ptr<const BatchRobot> batch;  // the float block kinematics of the batch queries

  // The arm of `config` with sphere model `kind` (nullopt: the config's own).
  Robot(const RobotConfig& config, std::optional<SphereModel> kind)
      : model(config.model),
        spheres(robot_spheres_for(config, kind)),
        sphere_model(to_string(kind.value_or(config.sphere_model))),
        data(make_kinematics_data(model)),
        batch(std::make_shared<const BatchRobot>(model, spheres)) {}

  static Robot of_scene(const SceneArg& scene, const std::optional<std::string>& kind) {
    std::optional<Scene> storage;
    return Robot(scene_arg(scene, storage).robot, sphere_model_arg(kind, "sphere_model"));
  }

  // The chain base_link..tip_link of a URDF file at X_WB = I with the default tool, as
  // `sphereguard robot --urdf` loads it; its spheres made for `kind` (default: its <sphere>s).
  static Robot of_urdf(const std::filesystem::path& path, const std::string& tip_link,
                       const std::string& base_link, const std::string& kind) {
    RobotConfig config;
    config.model.X_WB = Eigen::Isometry3d::Identity();
    config.model.tool = Tool{};
    use_urdf_robot(config, load_urdf_robot(path, base_link, tip_link));
    load_robot_spheres(config, parse_sphere_model(kind, "sphere_model"));
    for (const std::string& note : config.notes) {
      py::module_::import("warnings").attr("warn")("sphereguard.Robot.from_urdf: " + note);
    }
    return Robot(config, std::nullopt);
  }

  // The rows of qs, shape (configs, dof) (rad), as one row-major span.
  std::span<const double> rows(const Doubles& qs) const {
    if (qs.ndim() != 2 || qs.shape(1) != model.num_joints()) {
      throw_shape("qs", "an array of shape (configs, " + std::to_string(model.num_joints()) + ")",
                  qs);
    }
    return {qs.data(), static_cast<std::size_t>(qs.size())};
  }

  // Forward kinematics for q of shape (dof,) (rad).
  void solve(const Doubles& q) {
    if (q.ndim() != 1 || q.shape(0) != model.num_joints()) {
      throw_shape("q", "an array of shape (" + std::to_string(model.num_joints()) + ",)", q);
    }
    solve(q.data());
  }
  // Forward kinematics for the dof angles at q (rad).
  void solve(const double* q) {
    forward_kinematics(model, Eigen::Map<const Eigen::VectorXd>(q, model.num_joints()), data);
  }
  // The sphere centres (m, W) after solve(), written to out[0 .. 3k).
  void write_centers(double* out) {
    sphere_centres(spheres, data, centers_W);
    for (std::size_t i = 0; i < centers_W.size(); ++i) {
      for (int k = 0; k < 3; ++k) out[3 * i + k] = centers_W[i][k];
    }
  }
};

constexpr const char* kQArg = "q: joint angles (dof,) (rad).";
constexpr const char* kQsArg = "qs: joint angles (configs, dof) (rad).";
constexpr const char* kIndexArg = "index: the environment's SphereIndex.";

py::array_t<double> pose_array(const Eigen::Isometry3d& X) {
  py::array_t<double> out({py::ssize_t{4}, py::ssize_t{4}});
  auto o = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) o(r, c) = X.matrix()(r, c);
  }
  return out;
}

/// Per configuration: the smallest clearance of the robot's spheres and where it is.
struct ConfigurationDistances {
  py::array_t<double> min_clearance;  // m; cutoff where beyond
  py::array_t<std::int64_t> min_body;
  py::array_t<std::int64_t> witness;
  py::array_t<bool> beyond_cutoff;
};

ConfigurationDistances distance_arrays(const std::vector<ConfigurationDistance>& d) {
  const auto n = static_cast<py::ssize_t>(d.size());
  ConfigurationDistances out{py::array_t<double>(n), py::array_t<std::int64_t>(n),
                             py::array_t<std::int64_t>(n), py::array_t<bool>(n)};
  for (py::ssize_t c = 0; c < n; ++c) {
    out.min_clearance.mutable_data()[c] = d[c].min_clearance;
    out.min_body.mutable_data()[c] = d[c].min_body;
    out.witness.mutable_data()[c] = d[c].witness;
    out.beyond_cutoff.mutable_data()[c] = d[c].beyond_cutoff;
  }
  return out;
}

}  // namespace

void bind_robot(py::module_& m) {
  py::class_<ConfigurationDistances>(
      m, "ConfigurationDistances",
      "Per configuration the smallest clearance |c - e| - r - R of the robot's spheres "
      "(Robot.distance_configurations).")
      .def_readonly("min_clearance", &ConfigurationDistances::min_clearance,
                    "(configs,) smallest clearance of each configuration (m); the cutoff where "
                    "beyond it.")
      .def_readonly("min_body", &ConfigurationDistances::min_body,
                    "(configs,) the robot sphere with the minimum (first of equals).")
      .def_readonly("witness", &ConfigurationDistances::witness,
                    "(configs,) its nearest environment sphere (a row of SphereIndex.centers), -1 "
                    "beyond the cutoff.")
      .def_readonly("beyond_cutoff", &ConfigurationDistances::beyond_cutoff,
                    "(configs,) True where no environment sphere is within the cutoff of any "
                    "robot sphere.")
      .def(
          "__repr__",
          [](const ConfigurationDistances& d) {
            return "<sphereguard.ConfigurationDistances " + std::to_string(d.min_clearance.size()) +
                   " configurations>";
          },
          "The configuration count.");
  py::class_<Robot>(m, "Robot",
                    "A scene's arm (default: the Denso VM-6083 of the built-in bridge), or a URDF "
                    "file's (Robot.from_urdf), with its collision spheres. Joint angles in rad; "
                    "poses and centres in the world frame.")
      .def(py::init(&Robot::of_scene), py::arg("scene") = py::none(), py::kw_only(),
           py::arg("sphere_model") = py::none(),
           doc("The robot of a scene with its collision spheres.", {kSceneArg, kSphereModelArg})
               .c_str())
      .def_static("from_urdf", &Robot::of_urdf, py::arg("path"), py::arg("tip_link"), py::kw_only(),
                  py::arg("base_link") = "base_link", py::arg("sphere_model") = "urdf",
                  doc("The arm of a URDF file without a scene, as `sphereguard robot --urdf` "
                      "loads it (docs/robot.md): its base frame is the world frame, the nozzle "
                      "tip at the tip link's origin along its z. ValueError naming the file for "
                      "a bad URDF or link name; urdfdom's warnings and the coverage of generated "
                      "spheres come as UserWarnings.",
                      {"path: the URDF file, str or pathlib.Path (meshes are relative to it).",
                       "tip_link: the chain's last link (the flange).",
                       "base_link: the chain's first link, fixed in the world.",
                       "sphere_model: 'urdf' (its <sphere> collision elements) or 'generate' "
                       "(spheres covering its collision geometry, meshes included)."})
                      .c_str())
      .def_property_readonly(
          "name", [](const Robot& r) { return r.model.name; }, "The arm's name.")
      .def_property_readonly(
          "dof", [](const Robot& r) { return r.model.num_joints(); }, "The number of joints.")
      .def_readonly("sphere_model", &Robot::sphere_model,
                    "The sphere model in use: 'paper', 'covering' or the scene's file-based one.")
      .def(
          "__repr__",
          [](const Robot& r) {
            return "<sphereguard.Robot " + r.model.name + ": " +
                   std::to_string(r.model.num_joints()) + " joints, " +
                   std::to_string(r.spheres.spheres.size()) + " spheres (" + r.sphere_model +
                   "), smallest radius " + metres(r.spheres.min_radius()) + " m>";
          },
          "The arm, its joint count, its spheres and the smallest radius (m).")
      .def_property_readonly(
          "joint_limits",
          [](const Robot& r) {
            py::array_t<double> out({py::ssize_t{r.model.num_joints()}, py::ssize_t{2}});
            auto o = out.mutable_unchecked<2>();
            for (int j = 0; j < r.model.num_joints(); ++j) {
              o(j, 0) = r.model.joints[j].min;
              o(j, 1) = r.model.joints[j].max;
            }
            return out;
          },
          "(dof, 2): lower and upper limit of each joint (rad)")
      .def_property_readonly(
          "sphere_names",
          [](const Robot& r) {
            std::vector<std::string> names;
            for (const RobotSphere& s : r.spheres.spheres) names.push_back(s.name);
            return names;
          },
          "The collision spheres' names, in the order of sphere_radii.")
      .def_property_readonly(
          "sphere_radii",
          [](const Robot& r) {
            return array_of<double>(r.spheres.spheres,
                                    [](const RobotSphere& s) { return s.radius; });
          },
          "(k,) radii (m), in the order of the clearances d1, d2, ...")
      .def(
          "sphere_centers",
          [](Robot& r, const Doubles& q) {
            r.solve(q);
            py::array_t<double> out(
                {static_cast<py::ssize_t>(r.spheres.spheres.size()), py::ssize_t{3}});
            r.write_centers(out.mutable_data());
            return out;
          },
          py::arg("q"),
          doc("Sphere centres (k, 3) (m, world frame), in the order of sphere_radii.", {kQArg})
              .c_str())
      .def(
          "sphere_centers_batch",
          [](Robot& r, const Doubles& qs) {
            if (qs.ndim() != 2 || qs.shape(1) != r.model.num_joints()) {
              throw_shape(
                  "qs", "an array of shape (configs, " + std::to_string(r.model.num_joints()) + ")",
                  qs);
            }
            const auto k = static_cast<py::ssize_t>(r.spheres.spheres.size());
            py::array_t<double> out({qs.shape(0), k, py::ssize_t{3}});
            for (py::ssize_t c = 0; c < qs.shape(0); ++c) {
              r.solve(qs.data() + c * qs.shape(1));
              r.write_centers(out.mutable_data() + 3 * k * c);
            }
            return out;
          },
          py::arg("qs"),
          doc("Sphere centres (configs, k, 3) (m, world frame), the layout of "
              "SphereIndex.collide_batch and distance_batch.",
              {kQsArg})
              .c_str())
      .def(
          "collide_configurations",
          [](const Robot& r, const SphereIndex& index, const Doubles& qs, double padding,
             double contact_tolerance, int threads) {
            const std::span<const double> q = r.rows(qs);
            std::vector<std::uint8_t> hits;
            {
              py::gil_scoped_release release;
              hits = collide_configurations(index, *r.batch, q,
                                            CollideRequest{padding, contact_tolerance},
                                            BatchOptions{threads});
            }
            return array_of<bool>(hits, [](std::uint8_t hit) { return hit != 0; });
          },
          py::arg("index"), py::arg("qs"), py::kw_only(), py::arg("padding") = 0.0,
          py::arg("contact_tolerance") = 1e-6, py::arg("threads") = 0,
          doc("Forward kinematics + collide for configurations qs against `index`: a bool array "
              "(configs,), True where a robot sphere comes closer than padding (+ "
              "contact_tolerance + the float kinematics' bound) (m). Never False where the exact "
              "kinematics overlap.",
              {kIndexArg, kQsArg, "padding: clearance demanded on top of contact (m).",
               "contact_tolerance: extra allowance counted as contact (m).", kThreadsArg})
              .c_str())
      .def(
          "distance_configurations",
          [](const Robot& r, const SphereIndex& index, const Doubles& qs, double cutoff,
             int threads) {
            const std::span<const double> q = r.rows(qs);
            std::vector<ConfigurationDistance> d;
            {
              py::gil_scoped_release release;
              d = distance_configurations(index, *r.batch, q, DistanceRequest{cutoff},
                                          BatchOptions{threads});
            }
            return distance_arrays(d);
          },
          py::arg("index"), py::arg("qs"), py::kw_only(), py::arg("cutoff") = 1.0,
          py::arg("threads") = 0,
          doc("Forward kinematics + distance for configurations qs: a ConfigurationDistances, "
              "clearances within ~1e-5 m of the exact kinematics'.",
              {kIndexArg, kQsArg,
               "cutoff: clearances are exact below it, reported as it beyond (m).", kThreadsArg})
              .c_str())
      .def(
          "tool_pose",
          [](Robot& r, const Doubles& q) {
            r.solve(q);
            return pose_array(r.data.X_WT);
          },
          py::arg("q"),
          doc("X_WT (4, 4): the nozzle tip frame in the world frame W (translation in m, z along "
              "the nozzle).",
              {kQArg})
              .c_str())
      .def(
          "link_poses",
          [](Robot& r, const Doubles& q) {
            r.solve(q);
            py::list out;
            for (const Eigen::Isometry3d& X : r.data.X_WL) out.append(pose_array(X));
            return out;
          },
          py::arg("q"),
          doc("X_WL (4, 4) for link 0 (the base) to link dof (the flange): a list of dof + 1 "
              "poses in the world frame W (translations in m).",
              {kQArg})
              .c_str());
}

}  // namespace sphereguard::python

// Python: the spacing rule, scenes and spherize.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>

#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/io/certificate_json.hpp"
#include "sphereguard/io/robot_sources.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/io/scene_json.hpp"
#include "sphereguard/io/sphere_set_file.hpp"
#include "sphereguard/robot/sphere_models.hpp"
#include "sphereguard/spherize/spherize.hpp"
#include "sphereguard/surface/virtual_surface.hpp"

namespace sphereguard::python {

void bind_spherize(py::module_& m) {
  m.def(
      "spacing",
      [](double env_radius, double robot_radius, double safety) {
        return spacing_rule(env_radius, robot_radius, safety);
      },
      py::arg("env_radius") = 0.02, py::arg("robot_radius") = 0.044, py::arg("safety") = 0.006,
      doc("The spacing rule (docs/safety.md): a SpacingRule with the bound s and the largest safe "
          "spacings (m) for a line of spheres, a square grid and a hexagonal lattice. ValueError "
          "unless 0 < Ds < R and r > 0.",
          {"env_radius: R, the environment spheres' radius (m).",
           "robot_radius: r, the smallest robot sphere's radius (m).",
           "safety: Ds, the clearance to prove (m)."})
          .c_str());

  py::class_<Scene>(m, "Scene",
                    "A resolved scene file (docs/formats.md): structure, R, r, Ds, robot.")
      .def_static("default", &default_scene, "The built-in default bridge (scenes/bridge.yaml).")
      .def_static("load", &load_scene_file, py::arg("path"),
                  doc("Reads a scene YAML file (docs/formats.md). ValueError naming the file, "
                      "line and key on bad input.",
                      {"path: the file, str or pathlib.Path; the meshes, clouds and URDFs it names "
                       "are relative to its folder."})
                      .c_str())
      .def_static("parse", &parse_scene, py::arg("text"), py::arg("source") = "<string>",
                  doc("Parses scene YAML text (docs/formats.md).",
                      {"text: the YAML; the files it names are relative to the working "
                       "directory.",
                       "source: its name in error messages."})
                      .c_str())
      .def_readonly("source", &Scene::source, "The file (or `source` name) it was read from.")
      .def_property_readonly(
          "env_radius", [](const Scene& s) { return s.env.radius; },
          "R, the environment sphere radius (m).")
      .def_property_readonly(
          "robot_radius", [](const Scene& s) { return s.env.robot_radius; },
          "r, the smallest robot sphere radius the spacing is proven for (m).")
      .def_property_readonly(
          "safety", [](const Scene& s) { return s.env.safety; }, "Ds, the required clearance (m).")
      .def_property_readonly(
          "layout", [](const Scene& s) { return layout_name(s.env.layout); },
          "The face layout: 'hex' or 'square'.")
      .def_property_readonly(
          "structure", [](const Scene& s) { return to_python(structure_to_json(s.structure)); },
          "The structure as scene.json writes it (boxes, meshes, clouds; m, world frame), a dict.")
      .def_property_readonly(
          "notes", [](const Scene& s) { return s.robot.notes; }, "The robot's notes from the file.")
      .def(
          "__repr__",
          [](const Scene& s) {
            return "<sphereguard.Scene " + s.source + ": " +
                   std::to_string(s.structure.boxes.size()) + " boxes, " +
                   std::to_string(s.structure.meshes.size()) + " meshes, " +
                   std::to_string(s.structure.clouds.size()) + " clouds; robot " +
                   s.robot.model.name + " (" + std::to_string(s.robot.model.num_joints()) +
                   " joints); " + (s.has_task ? "a task" : "no task") + ">";
          },
          "The source, the structure's parts, the robot and whether it has a task.");

  py::class_<SpherizeResult>(m, "SpherizeResult",
                             "Environment spheres (m, world frame) and the safety certificate "
                             "measured on them.")
      .def_property_readonly(
          "centers", [](const SpherizeResult& r) { return centers_array(r.spheres); },
          "Sphere centres, shape (n, 3), m, world frame (a copy of the float storage).")
      .def_property_readonly(
          "radius", [](const SpherizeResult& r) { return r.spheres.radius(); },
          "R, the common sphere radius (m).")
      .def(
          "__len__", [](const SpherizeResult& r) { return r.spheres.size(); },
          "The number of spheres.")
      .def_property_readonly(
          "safe", [](const SpherizeResult& r) { return r.certificate.safe; },
          "True when the measured guaranteed clearance is at least Ds.")
      .def_property_readonly(
          "guaranteed_clearance",
          [](const SpherizeResult& r) { return r.certificate.guaranteed_clearance; },
          "Proven clearance (m) of any robot sphere of radius >= r that touches no sphere.")
      .def_property_readonly(
          "certificate",
          [](const SpherizeResult& r) { return to_python(certificate_to_json(r.certificate)); },
          "The certificate as certificate.json writes it, a dict.")
      .def(
          "__repr__",
          [](const SpherizeResult& r) {
            return "<sphereguard.SpherizeResult " + std::to_string(r.spheres.size()) +
                   " spheres, radius " + metres(r.spheres.radius()) + " m, " +
                   (r.certificate.safe ? "safe" : "UNSAFE") + ": guaranteed clearance " +
                   metres(r.certificate.guaranteed_clearance) + " m>";
          },
          "The sphere count, radius, verdict and guaranteed clearance (m).");

  m.def(
      "virtual_surface",
      [](const SpherizeResult& result, double resolution) {
        VirtualSurfaceOptions options;
        options.resolution = resolution;
        TriangleMesh mesh;
        {
          py::gil_scoped_release release;
          mesh = virtual_surface_mesh(result.spheres, options);
        }
        py::array_t<double> vertices(
            {static_cast<py::ssize_t>(mesh.vertices.size()), py::ssize_t{3}});
        py::array_t<std::uint32_t> triangles(
            {static_cast<py::ssize_t>(mesh.triangles.size()), py::ssize_t{3}});
        for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
          for (int k = 0; k < 3; ++k) vertices.mutable_data()[3 * v + k] = mesh.vertices[v][k];
        }
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
          for (int k = 0; k < 3; ++k) triangles.mutable_data()[3 * t + k] = mesh.triangles[t][k];
        }
        return py::make_tuple(vertices, triangles);
      },
      py::arg("spheres"), py::kw_only(), py::arg("resolution") = VirtualSurfaceOptions{}.resolution,
      doc("The virtual surface (boundary of the union of the spheres) as (vertices (n, 3) m, "
          "triangles (t, 3) indices, counter-clockwise from outside), as `sphereguard surface` "
          "writes it.",
          {"spheres: a spherize() result.",
           "resolution: the sampling grid's spacing (m); keep it below R."})
          .c_str());

  m.def(
      "spherize",
      [](const SceneArg& scene, std::optional<double> env_radius,
         std::optional<double> robot_radius, std::optional<double> safety,
         std::optional<std::string> layout, double spacing, bool allow_unsafe) {
        std::optional<Scene> storage;
        const Scene& s = scene_arg(scene, storage);
        EnvSpheresConfig env = s.env;
        if (robot_radius) env.robot_radius = *robot_radius;
        // Spaced for the scene robot's smallest sphere when it is below the requested r.
        const SpacingRadius r = spacing_robot_radius(env, robot_spheres_for(s.robot));
        if (!r.note.empty()) {
          py::module_::import("warnings").attr("warn")("sphereguard.spherize: " + r.note);
        }
        env.robot_radius = r.radius;
        SpherizeOptions options = spherize_options(env);
        if (env_radius) options.env_radius = *env_radius;
        if (safety) options.safety = *safety;
        if (layout) options.layout = parse_layout(layout->c_str());
        options.spacing = spacing;
        SpherizeResult result;
        {
          py::gil_scoped_release release;
          result = spherize(s.structure, options);
        }
        if (!result.certificate.safe && !allow_unsafe) {
          throw InputError("spherize: the set's guaranteed clearance " +
                           std::to_string(result.certificate.guaranteed_clearance) +
                           " m is below the requested safety " + std::to_string(options.safety) +
                           " m; pass allow_unsafe=True to keep it (marked unsafe)");
        }
        return result;
      },
      py::arg("scene") = py::none(), py::kw_only(), py::arg("env_radius") = py::none(),
      py::arg("robot_radius") = py::none(), py::arg("safety") = py::none(),
      py::arg("layout") = py::none(), py::arg("spacing") = 0.0, py::arg("allow_unsafe") = false,
      doc("Covers the scene's structure with environment spheres and measures their "
          "certificate on them: a SpherizeResult. ValueError when the certificate is unsafe, "
          "unless allow_unsafe.",
          {kSceneArg, "env_radius: R, the spheres' radius (m); None = the scene's.",
           "robot_radius: r, the smallest robot sphere to prove the spacing for (m); None = the "
           "scene's. Lowered to the scene robot's smallest sphere when that is smaller (a "
           "UserWarning names both).",
           "safety: Ds, the clearance to prove (m); None = the scene's.",
           "layout: 'hex' or 'square' face lattices; None = the scene's.",
           "spacing: a fixed face spacing (m); 0 fits each face to the spacing rule.",
           "allow_unsafe: keep a set whose certificate is unsafe (safe is then False) instead of "
           "raising ValueError."})
          .c_str());

  m.def(
      "read_sphere_set",
      [](const std::filesystem::path& dir) {
        SphereSetFiles set;
        {
          py::gil_scoped_release release;
          set = read_sphere_set(dir);
        }
        return set;
      },
      py::arg("dir"),
      doc("The environment spheres of an output set: a SphereSetFiles, centers (n, 3) (m, world "
          "frame), radius (m) and certificate (dict). ValueError naming both files unless "
          "env_spheres.csv is the file certificate.json names (count and SHA-256), or when the "
          "set is incomplete.",
          {"dir: the set's directory (str or pathlib.Path), as `sphereguard spherize/bridge "
           "--out dir` or BridgeRun.write wrote it."})
          .c_str());
}

}  // namespace sphereguard::python

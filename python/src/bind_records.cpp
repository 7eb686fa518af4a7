// Python: the read-only records returned by spacing(), read_sphere_set() and
// PoseSolver.check_trajectory(), with readable reprs.
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <utility>

#include "bindings.hpp"
#include "records.hpp"
#include "sphereguard/io/sphere_set_file.hpp"
#include "sphereguard/spherize/spacing.hpp"

namespace sphereguard::python {

namespace {

using nlohmann::json;

/// One configuration entry of check.json ("per_configuration").
struct ConfigurationRecord {
  json document;
};

/// One segment entry of check.json ("per_segment").
struct SegmentRecord {
  json document;
};

/// `key` of `entry` as T, or None when the key is missing or null.
template <class T>
std::optional<T> optional_field(const json& entry, const char* key) {
  const auto it = entry.find(key);
  if (it == entry.end() || it->is_null()) return std::nullopt;
  return it->get<T>();
}

}  // namespace

void bind_records(py::module_& m) {
  py::class_<SpacingRule>(m, "SpacingRule",
                          "The spacing rule of docs/safety.md for R, r and Ds (all m), as "
                          "`sphereguard spacing --json` writes it. Read-only.")
      .def_readonly("env_radius", &SpacingRule::env_radius, "R, the environment radius (m)")
      .def_readonly("robot_radius", &SpacingRule::robot_radius,
                    "r, the smallest robot sphere's radius (m)")
      .def_readonly("safety", &SpacingRule::safety, "Ds, the required clearance (m)")
      .def_readonly("s", &SpacingRule::s,
                    "sqrt((R + r)^2 - (r + Ds)^2), the largest covering radius allowed (m)")
      .def_readonly("line_spacing", &SpacingRule::line,
                    "2 s, the largest spacing of spheres along an edge (m)")
      .def_readonly("square_spacing", &SpacingRule::square,
                    "sqrt(2) s, the largest square-grid spacing on a face (m)")
      .def_readonly("hex_spacing", &SpacingRule::hex,
                    "sqrt(3) s, the largest hexagonal-lattice spacing on a face (m)")
      .def(
          "__repr__",
          [](const SpacingRule& r) {
            return "SpacingRule(env_radius=" + metres(r.env_radius) +
                   ", robot_radius=" + metres(r.robot_radius) + ", safety=" + metres(r.safety) +
                   ", s=" + metres(r.s) + ", line_spacing=" + metres(r.line) +
                   ", square_spacing=" + metres(r.square) + ", hex_spacing=" + metres(r.hex) + ")";
          },
          "The fields in metres.");

  py::class_<SphereSetFiles>(m, "SphereSetFiles",
                             "The environment spheres of an output set read by read_sphere_set(): "
                             "env_spheres.csv verified against certificate.json. Read-only.")
      .def_property_readonly(
          "centers", [](const SphereSetFiles& set) { return centers_array(set.spheres); },
          "Sphere centres (n, 3) in file order (m, world frame), a new float64 array.")
      .def_property_readonly(
          "radius", [](const SphereSetFiles& set) { return set.spheres.radius(); },
          "The common sphere radius R (m).")
      .def_property_readonly(
          "certificate", [](const SphereSetFiles& set) { return to_python(set.certificate); },
          "certificate.json as written (docs/formats.md), a dict.")
      .def(
          "__len__", [](const SphereSetFiles& set) { return set.spheres.size(); },
          "The number of spheres.")
      .def(
          "__repr__",
          [](const SphereSetFiles& set) {
            return "SphereSetFiles(" + std::to_string(set.spheres.size()) +
                   " spheres, radius=" + metres(set.spheres.radius()) + ")";
          },
          "The sphere count and radius (m).");

  py::class_<ConfigurationRecord>(m, "ConfigurationCheck",
                                  "One configuration of PoseSolver.check_trajectory() (an entry "
                                  "of check.json's per_configuration). Read-only.")
      .def_property_readonly(
          "configuration",
          [](const ConfigurationRecord& r) { return r.document.at("configuration").get<int>(); },
          "Its number in the trajectory, 1-based.")
      .def_property_readonly(
          "present",
          [](const ConfigurationRecord& r) { return r.document.at("present").get<bool>(); },
          "False for a missing pose (an all-NaN row), which is never checked.")
      .def_property_readonly(
          "joints_in_limits",
          [](const ConfigurationRecord& r) {
            return optional_field<bool>(r.document, "joints_in_limits");
          },
          "Every joint angle within its limits (rad); None when not present.")
      .def_property_readonly(
          "collision_free",
          [](const ConfigurationRecord& r) {
            return optional_field<bool>(r.document, "collision_free");
          },
          "No robot sphere collides with the environment; None when not present.")
      .def_property_readonly(
          "min_clearance_m",
          [](const ConfigurationRecord& r) {
            return optional_field<double>(r.document, "min_clearance_m");
          },
          "Smallest robot-sphere clearance (m), up to the cutoff; None when not present.")
      .def_property_readonly(
          "min_sphere",
          [](const ConfigurationRecord& r) {
            return optional_field<std::string>(r.document, "min_sphere");
          },
          "The robot sphere with it ('' if none); None when not present.")
      .def(
          "__repr__",
          [](const ConfigurationRecord& r) {
            const json& d = r.document;
            std::string out =
                "ConfigurationCheck(" + std::to_string(d.at("configuration").get<int>());
            if (!d.at("present").get<bool>()) return out + ": missing)";
            out += d.at("collision_free").get<bool>() ? ": collision-free" : ": COLLIDES";
            out += d.at("joints_in_limits").get<bool>() ? ", in limits" : ", OUT OF LIMITS";
            return out + ", min_clearance_m=" + metres(d.at("min_clearance_m").get<double>()) +
                   " at '" + d.at("min_sphere").get<std::string>() + "')";
          },
          "The configuration's number, its checks and its smallest clearance (m).");

  py::class_<SegmentRecord>(m, "SegmentCheck",
                            "The joint-space motion between two neighbouring configurations (an "
                            "entry of check.json's per_segment). Read-only.")
      .def_property_readonly(
          "from_", [](const SegmentRecord& r) { return r.document.at("from").get<int>(); },
          "The first configuration's number, 1-based (check.json's 'from').")
      .def_property_readonly(
          "to", [](const SegmentRecord& r) { return r.document.at("to").get<int>(); },
          "The second configuration's number, 1-based.")
      .def_property_readonly(
          "checked", [](const SegmentRecord& r) { return r.document.at("checked").get<bool>(); },
          "Both ends present, so the motion was certified or refuted.")
      .def_property_readonly(
          "certified",
          [](const SegmentRecord& r) { return r.document.at("certified").get<bool>(); },
          "The motion bound holds on the whole segment.")
      .def_property_readonly(
          "min_clearance_m",
          [](const SegmentRecord& r) {
            return optional_field<double>(r.document, "min_clearance_m");
          },
          "Smallest robot-sphere clearance at the checked configurations (m); None unless "
          "checked.")
      .def_property_readonly(
          "sub_segments",
          [](const SegmentRecord& r) { return optional_field<int>(r.document, "sub_segments"); },
          "Certified sub-segments; None unless checked.")
      .def_property_readonly(
          "evaluations",
          [](const SegmentRecord& r) { return optional_field<int>(r.document, "evaluations"); },
          "Configurations whose clearances were queried (ends included); None unless checked.")
      .def(
          "__repr__",
          [](const SegmentRecord& r) {
            const json& d = r.document;
            std::string out = "SegmentCheck(" + std::to_string(d.at("from").get<int>()) + " -> " +
                              std::to_string(d.at("to").get<int>());
            if (!d.at("checked").get<bool>()) return out + ": not checked)";
            return out + (d.at("certified").get<bool>() ? ": certified" : ": NOT certified") +
                   ", min_clearance_m=" + metres(d.at("min_clearance_m").get<double>()) + ", " +
                   std::to_string(d.at("sub_segments").get<int>()) + " sub-segments)";
          },
          "The two configurations' numbers, whether the motion is certified, its clearance (m).");

  py::class_<TrajectoryCheckRecord>(
      m, "TrajectoryCheck",
      "PoseSolver.check_trajectory(): `sphereguard check` on a joint trajectory, its check.json "
      "(docs/formats.md) as read-only properties named as the file's keys.")
      .def_property_readonly(
          "configurations",
          [](const TrajectoryCheckRecord& r) { return r.document.at("configurations").get<int>(); },
          "The number of configurations (rows) checked.")
      .def_property_readonly(
          "collision_free",
          [](const TrajectoryCheckRecord& r) { return r.document.at("collision_free").get<int>(); },
          "Present configurations that are collision-free.")
      .def_property_readonly(
          "joints_in_limits",
          [](const TrajectoryCheckRecord& r) {
            return r.document.at("joints_in_limits").get<int>();
          },
          "Present configurations inside the joint limits.")
      .def_property_readonly(
          "segments",
          [](const TrajectoryCheckRecord& r) { return r.document.at("segments").get<int>(); },
          "The number of segments (configurations - 1).")
      .def_property_readonly(
          "segments_certified",
          [](const TrajectoryCheckRecord& r) {
            return r.document.at("segments_certified").get<int>();
          },
          "Segments whose motion bound holds.")
      .def_property_readonly(
          "min_clearance_m",
          [](const TrajectoryCheckRecord& r) {
            return optional_field<double>(r.document, "min_clearance_m");
          },
          "Smallest robot-sphere clearance over the present configurations (m); None if none is "
          "present.")
      .def_property_readonly(
          "min_clearance_at",
          [](const TrajectoryCheckRecord& r) -> std::optional<std::pair<int, std::string>> {
            const json& at = r.document.at("min_clearance_at");
            if (at.is_null()) return std::nullopt;
            return std::pair{at.at("configuration").get<int>(), at.at("sphere").get<std::string>()};
          },
          "(configuration number, 1-based; robot sphere name) of min_clearance_m, or None.")
      .def_property_readonly(
          "safe", [](const TrajectoryCheckRecord& r) { return r.document.at("safe").get<bool>(); },
          "Every configuration present, in its limits and collision-free, every segment certified.")
      .def_property_readonly(
          "verdict",
          [](const TrajectoryCheckRecord& r) {
            return r.document.at("verdict").get<std::string>();
          },
          "One line: 'SAFE: ...' or 'UNSAFE: ...' with the first failure.")
      .def_property_readonly(
          "per_configuration",
          [](const TrajectoryCheckRecord& r) {
            std::vector<ConfigurationRecord> out;
            for (const json& entry : r.document.at("per_configuration")) out.push_back({entry});
            return out;
          },
          "One ConfigurationCheck per configuration, in trajectory order.")
      .def_property_readonly(
          "per_segment",
          [](const TrajectoryCheckRecord& r) {
            std::vector<SegmentRecord> out;
            for (const json& entry : r.document.at("per_segment")) out.push_back({entry});
            return out;
          },
          "One SegmentCheck per segment, in trajectory order.")
      .def(
          "to_dict", [](const TrajectoryCheckRecord& r) { return to_python(r.document); },
          "check.json as a dict, as `sphereguard check --json` writes it.")
      .def(
          "__repr__",
          [](const TrajectoryCheckRecord& r) {
            return "TrajectoryCheck(" + std::to_string(r.document.at("configurations").get<int>()) +
                   " configurations, " + std::to_string(r.document.at("segments").get<int>()) +
                   " segments; " + r.document.at("verdict").get<std::string>() + ")";
          },
          "The configuration and segment counts and the verdict.");
}

}  // namespace sphereguard::python

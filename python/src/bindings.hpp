#pragma once
// Shared pieces of the Python module: NumPy array conversions and the per-module bind functions.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>
#include <vector>

#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/query/query_types.hpp"
#include "sphereguard/spheres/sphere_set.hpp"

namespace sphereguard::python {

namespace py = pybind11;

/// A C-contiguous float64 view of any array-like (lists, float32 arrays are converted).
using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// ValueError "<what>: expected <expected>, got shape (a, b, ...)".
[[noreturn]] void throw_shape(const std::string& what, const std::string& expected,
                              const py::array& got);

/// Query bodies from centres of shape (..., 3) (m, world frame) and radii: a number for all, or an
/// array of the centres' leading shape, or of its last leading dimension (the same radii for every
/// configuration of a batch). Radius 0 is a point.
std::vector<QuerySphere> query_bodies(const Doubles& centers, const py::object& radii);

/// The set's centres (n, 3) as a new float64 array (m, world frame).
py::array_t<double> centers_array(const SphereSet& set);

/// A 1-D array of value(item) for each of `items`.
template <class T, class Items, class Value>
py::array_t<T> array_of(const Items& items, Value value) {
  py::array_t<T> out(static_cast<py::ssize_t>(items.size()));
  T* o = out.mutable_data();
  for (const auto& item : items) *o++ = value(item);
  return out;
}

/// A JSON value as Python objects (dicts, lists, numbers), through the json module.
py::object to_python(const nlohmann::json& value);

/// `scene`, or (when null) the built-in default scene, made into `storage`.
const Scene& scene_or_default(const Scene* scene, std::optional<Scene>& storage);

void bind_records(py::module_& m);
void bind_spherize(py::module_& m);
void bind_index(py::module_& m);
void bind_robot(py::module_& m);
void bind_job(py::module_& m);
void bind_pose(py::module_& m);

}  // namespace sphereguard::python

#pragma once
// Shared pieces of the Python module: NumPy array conversions and the per-module bind functions.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <variant>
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

/// The doc() entry of a `sphere_model` argument (Robot, PoseSolver).
inline constexpr const char* kSphereModelArg =
    "sphere_model: 'paper', 'covering' (the Denso's DH frames) or the scene's file-based model "
    "('urdf', 'generate', 'list', 'curobo'); None = the scene's.";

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

/// A number (a length in m, in reprs) with 6 significant digits: 0.02, 0.0358123.
std::string metres(double value);

/// A JSON value as Python objects (dicts, lists, numbers), through the json module.
py::object to_python(const nlohmann::json& value);

/// A `scene` argument: a Scene, a scene file's path (str or os.PathLike), or None (nullptr).
using SceneArg = std::variant<const Scene*, std::filesystem::path>;

/// The scene `scene` names: the Scene itself, the file read with load_scene_file, or (None) the
/// built-in default scene; the last two are made into `storage`.
const Scene& scene_arg(const SceneArg& scene, std::optional<Scene>& storage);

/// A function's docstring as help() shows it: `summary`, then "Args:" with one "name: what it
/// is" entry per argument, in signature order (tests/python checks that every argument has one),
/// each paragraph wrapped at 92 columns.
std::string doc(const std::string& summary, const std::vector<std::string>& args);

/// The doc() entry of a `scene` argument (every function that takes one).
inline constexpr const char* kSceneArg =
    "scene: a Scene, a scene file's path (str or pathlib.Path, read as Scene.load), or None for "
    "the built-in bridge (scenes/bridge.yaml).";

/// The doc() entry of a batch query's `threads` argument.
inline constexpr const char* kThreadsArg =
    "threads: worker threads, 0 = all cores; ValueError when negative.";

void bind_records(py::module_& m);
/// The sphere model a Python argument names (None = nullopt, the scene's); ValueError naming
/// `field` and the accepted names for an unknown one.
std::optional<SphereModel> sphere_model_arg(const std::optional<std::string>& name,
                                            const std::string& field);

void bind_spherize(py::module_& m);
void bind_index(py::module_& m);
void bind_live_index(py::module_& m);
void bind_robot(py::module_& m);
void bind_job(py::module_& m);
void bind_pose(py::module_& m);

}  // namespace sphereguard::python

#include <sstream>

#include <nlohmann/json.hpp>

#include "bindings.hpp"

namespace sphereguard::python {

void throw_shape(const std::string& what, const std::string& expected, const py::array& got) {
  std::ostringstream shape;
  shape << "(";
  for (py::ssize_t k = 0; k < got.ndim(); ++k) shape << (k ? ", " : "") << got.shape(k);
  shape << (got.ndim() == 1 ? ",)" : ")");
  throw py::value_error(what + ": expected " + expected + ", got shape " + shape.str());
}

std::vector<QuerySphere> query_bodies(const Doubles& centers, const py::object& radii) {
  if (centers.ndim() < 2 || centers.shape(centers.ndim() - 1) != 3) {
    throw_shape("centers", "an array of shape (n, 3) or (configs, n, 3)", centers);
  }
  const std::size_t n = static_cast<std::size_t>(centers.size() / 3);
  const std::size_t per_config = static_cast<std::size_t>(centers.shape(centers.ndim() - 2));
  std::vector<QuerySphere> bodies(n);
  const double* c = centers.data();
  for (std::size_t i = 0; i < n; ++i) bodies[i].center = Vec3(c[3 * i], c[3 * i + 1], c[3 * i + 2]);
  if (py::isinstance<py::float_>(radii) || py::isinstance<py::int_>(radii)) {
    const double r = radii.cast<double>();
    for (QuerySphere& body : bodies) body.radius = r;
    return bodies;
  }
  const Doubles r = Doubles::ensure(radii);
  if (!r) throw py::type_error("radii: expected a number or an array of numbers");
  if (r.ndim() == 0) {  // a NumPy scalar
    for (QuerySphere& body : bodies) body.radius = r.data()[0];
  } else if (static_cast<std::size_t>(r.size()) == n && r.ndim() == centers.ndim() - 1) {
    for (std::size_t i = 0; i < n; ++i) bodies[i].radius = r.data()[i];
  } else if (r.ndim() == 1 && static_cast<std::size_t>(r.size()) == per_config) {
    for (std::size_t i = 0; i < n; ++i) bodies[i].radius = r.data()[i % per_config];
  } else {
    throw_shape("radii", "a number, one radius per centre, or one per body of a configuration", r);
  }
  return bodies;
}

py::array_t<double> centers_array(const SphereSet& set) {
  const auto n = static_cast<py::ssize_t>(set.size());
  py::array_t<double> out({n, py::ssize_t{3}});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const Vec3 c_W = set.center(i);
    o(i, 0) = c_W.x();
    o(i, 1) = c_W.y();
    o(i, 2) = c_W.z();
  }
  return out;
}

namespace {

// `text` in lines of at most `width` columns (longer words stay whole), every line after the
// first indented by `indent`.
std::string wrap(const std::string& text, std::size_t width, const std::string& indent) {
  std::istringstream words(text);
  std::string out, line, word;
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += line + "\n";
      line = indent;
    } else if (!line.empty() && line != indent) {
      line += ' ';
    }
    line += word;
  }
  return out + line;
}

}  // namespace

std::string doc(const std::string& summary, const std::vector<std::string>& args) {
  std::string out = wrap(summary, 92, "");
  if (!args.empty()) out += "\n\nArgs:";
  for (const std::string& arg : args) out += "\n    " + wrap(arg, 88, "        ");
  return out;
}

std::string metres(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

py::object to_python(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

const Scene& scene_arg(const SceneArg& scene, std::optional<Scene>& storage) {
  if (const auto* path = std::get_if<std::filesystem::path>(&scene)) {
    storage = load_scene_file(*path);
  } else if (const Scene* given = std::get<const Scene*>(scene)) {
    return *given;
  } else {
    storage = default_scene();
  }
  return *storage;
}

std::optional<SphereModel> sphere_model_arg(const std::optional<std::string>& name,
                                            const std::string& field) {
  if (!name) return std::nullopt;
  return parse_sphere_model(*name, field);
}

}  // namespace sphereguard::python

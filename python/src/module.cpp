// The `sphereguard` Python module: spacing rule, spherize, index queries, robot spheres, the job.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "sphereguard/core/error.hpp"

#ifndef SPHEREGUARD_VERSION
#define SPHEREGUARD_VERSION "unknown"
#endif

PYBIND11_MODULE(sphereguard, m) {
  namespace sgp = sphereguard::python;
  m.doc() =
      "Sphere-based collision detection and clearance queries with a proven safety buffer "
      "(docs/python.md). Lengths in metres, angles in radians, points in the world frame.";
  m.attr("__version__") = SPHEREGUARD_VERSION;
  pybind11::register_exception<sphereguard::InputError>(m, "InputError", PyExc_ValueError);
  pybind11::register_exception<sphereguard::IoError>(m, "IoError", PyExc_OSError);
  sgp::bind_spherize(m);
  sgp::bind_index(m);
  sgp::bind_robot(m);
  sgp::bind_job(m);
  sgp::bind_pose(m);
}

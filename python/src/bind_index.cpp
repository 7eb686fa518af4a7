// Python: the sphere index and its collide, distance and surface-distance queries.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "bindings.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/world_range.hpp"
#include "sphereguard/live/live_queries.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard::python {

namespace {

/// Clearances of query bodies (m), in arrays of the centres' leading shape.
struct Clearances {
  py::array_t<double> clearance;      // m; == cutoff where beyond_cutoff
  py::array_t<std::int64_t> witness;  // nearest environment sphere (index order), -1 if none
  py::array_t<bool> beyond_cutoff;
  py::object min_clearance;  // float, or an array per configuration for batches
  py::object min_body;       // int, or an array per configuration
};

/// Signed distances to the virtual surface at points.
struct SurfaceDistances {
  py::array_t<double> distance;  // m, exact outside the union of spheres
  py::array_t<double> gradient;  // (n, 3) unit vectors
  py::array_t<std::int64_t> witness;
  py::array_t<bool> beyond_cutoff;
};

std::vector<py::ssize_t> leading_shape(const Doubles& centers) {
  return {centers.shape(), centers.shape() + centers.ndim() - 1};
}

// The per-body arrays of `bodies`, shaped like the centres less their last axis.
Clearances clearance_arrays(std::span<const SphereClearance> bodies,
                            const std::vector<py::ssize_t>& shape) {
  Clearances out{py::array_t<double>(shape), py::array_t<std::int64_t>(shape),
                 py::array_t<bool>(shape), py::none(), py::none()};
  double* c = out.clearance.mutable_data();
  std::int64_t* w = out.witness.mutable_data();
  bool* b = out.beyond_cutoff.mutable_data();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    c[i] = bodies[i].clearance;
    w[i] = bodies[i].witness;
    b[i] = bodies[i].beyond_cutoff;
  }
  return out;
}

SphereIndex index_from_centers(const Doubles& centers, double radius) {
  if (centers.ndim() != 2 || centers.shape(1) != 3) {
    throw_shape("centers", "an array of shape (n, 3)", centers);
  }
  const double* c = centers.data();
  // The index frame at the centre of the centres' bounds, in whole metres (as spherize chooses).
  Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
  for (py::ssize_t i = 0; i < centers.shape(0); ++i) {
    const Vec3 p(c[3 * i], c[3 * i + 1], c[3 * i + 2]);
    if (!p.allFinite()) continue;  // add() below names it
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  SphereSet set(radius, index_origin_of_bounds(lo, hi));
  set.reserve(static_cast<std::size_t>(centers.shape(0)));
  for (py::ssize_t i = 0; i < centers.shape(0); ++i)
    set.add(Vec3(c[3 * i], c[3 * i + 1], c[3 * i + 2]));
  py::gil_scoped_release release;
  return SphereIndex(std::move(set));
}

// doc() entries of the query arguments.
constexpr const char* kRadiiArg =
    "radii: the bodies' radii (m): a number for all or one per body (n,); 0 = points.";
constexpr const char* kCutoffArg =
    "cutoff: clearances are exact below it, reported as it beyond (m).";
constexpr const char* kBatchCentersArg =
    "centers: (configs, bodies, 3) body centres (m, world frame).";
constexpr const char* kBatchRadiiArg =
    "radii: the bodies' radii (m): a number, one per body of a configuration (bodies,), or "
    "(configs, bodies).";

void require_batch(const Doubles& centers) {
  if (centers.ndim() != 3 || centers.shape(2) != 3) {
    throw_shape("centers", "an array of shape (configs, bodies, 3)", centers);
  }
}

// Spheres (n, 3) (m, world frame) of one radius in the frame I at origin_W, for LiveIndex.add.
SphereSet set_from_centers(const Doubles& centers, double radius, const Vec3& origin_W) {
  if (centers.ndim() != 2 || centers.shape(1) != 3) {
    throw_shape("centers", "an array of shape (n, 3)", centers);
  }
  const double* c = centers.data();
  SphereSet set(radius, origin_W);
  set.reserve(static_cast<std::size_t>(centers.shape(0)));
  for (py::ssize_t i = 0; i < centers.shape(0); ++i)
    set.add(Vec3(c[3 * i], c[3 * i + 1], c[3 * i + 2]));
  return set;
}

// collide() of an index (SphereIndex or LiveIndex) for (n, 3) centres; `release`: drop the GIL.
template <class Index>
bool collide_bodies(const Index& index, const Doubles& centers, const py::object& radii,
                    double padding, double contact_tolerance, bool release) {
  if (centers.ndim() != 2) throw_shape("centers", "an array of shape (n, 3)", centers);
  const std::vector<QuerySphere> bodies = query_bodies(centers, radii);
  std::optional<py::gil_scoped_release> unlocked;
  if (release) unlocked.emplace();
  return collide(index, bodies, CollideRequest{padding, contact_tolerance});
}

// distance() of an index for (n, 3) centres as Clearances; `release`: drop the GIL.
template <class Index>
Clearances distance_bodies(const Index& index, const Doubles& centers, const py::object& radii,
                           double cutoff, bool release) {
  if (centers.ndim() != 2) throw_shape("centers", "an array of shape (n, 3)", centers);
  const std::vector<QuerySphere> bodies = query_bodies(centers, radii);
  DistanceResult result;
  {
    std::optional<py::gil_scoped_release> unlocked;
    if (release) unlocked.emplace();
    result = distance(index, bodies, DistanceRequest{cutoff});
  }
  Clearances out = clearance_arrays(result.bodies, leading_shape(centers));
  out.min_clearance = py::float_(result.min_clearance);
  out.min_body = py::int_(result.min_body);
  return out;
}

constexpr const char* kCentersArg = "centers: (n, 3) body centres (m, world frame).";
constexpr const char* kPaddingArg = "padding: the clearance a body must keep (m).";
constexpr const char* kToleranceArg =
    "contact_tolerance: how close counts as touching (m); conservative.";
constexpr const char* kCollideDoc =
    "True when some body comes closer than padding (+ contact_tolerance) to an environment "
    "sphere; touching collides.";

}  // namespace

void bind_index(py::module_& m) {
  py::class_<Clearances>(
      m, "Clearances", "Clearance |c - e| - r - R of each body to its nearest environment sphere.")
      .def_readonly("clearance", &Clearances::clearance,
                    "Clearance of each body (m), shaped like the centres less their last axis; "
                    "equals the cutoff where beyond it.")
      .def_readonly("witness", &Clearances::witness,
                    "Each body's nearest environment sphere (a row of SphereIndex.centers), -1 "
                    "beyond the cutoff.")
      .def_readonly("beyond_cutoff", &Clearances::beyond_cutoff,
                    "True where no environment sphere is within the cutoff (clearance = cutoff).")
      .def_readonly("min_clearance", &Clearances::min_clearance,
                    "Minimum clearance over the bodies (m): a float, or an array (configs,) for "
                    "distance_batch().")
      .def_readonly("min_body", &Clearances::min_body,
                    "The body with the minimum, -1 if none: an int, or an array (configs,) for "
                    "distance_batch().")
      .def(
          "__repr__",
          [](const Clearances& c) {
            if (c.clearance.ndim() == 2) {  // a batch: one minimum per configuration
              return "Clearances(configs=" + std::to_string(c.clearance.shape(0)) +
                     ", bodies=" + std::to_string(c.clearance.shape(1)) + ")";
            }
            return "Clearances(bodies=" + std::to_string(c.clearance.size()) +
                   ", min_clearance=" + metres(c.min_clearance.cast<double>()) +
                   ", min_body=" + std::to_string(c.min_body.cast<int>()) + ")";
          },
          "The body count and the minimum (m), or the batch's shape.");
  py::class_<SurfaceDistances>(m, "SurfaceDistances",
                               "Signed distance and gradient of the virtual surface at points.")
      .def_readonly("distance", &SurfaceDistances::distance,
                    "Signed distance (n,) of each point to the virtual surface (m); negative "
                    "inside the spheres, equal to the cutoff where beyond it.")
      .def_readonly("gradient", &SurfaceDistances::gradient,
                    "(n, 3) unit gradients of the distance (world frame): away from the nearest "
                    "sphere's centre.")
      .def_readonly("witness", &SurfaceDistances::witness,
                    "Each point's nearest environment sphere (a row of SphereIndex.centers), -1 "
                    "beyond the cutoff.")
      .def_readonly("beyond_cutoff", &SurfaceDistances::beyond_cutoff,
                    "True where no environment sphere is within the cutoff.")
      .def(
          "__repr__",
          [](const SurfaceDistances& d) {
            const auto n = static_cast<std::size_t>(d.distance.size());
            const double nearest =
                n ? *std::min_element(d.distance.data(), d.distance.data() + n) : NAN;
            return "SurfaceDistances(points=" + std::to_string(n) +
                   ", min_distance=" + metres(nearest) + ")";
          },
          "The point count and the smallest signed distance (m).");

  py::class_<SphereIndex>(m, "SphereIndex",
                          "Spatial index over equal-radius environment spheres (docs/queries.md). "
                          "Immutable; queries may run from several threads.")
      .def(py::init(&index_from_centers), py::arg("centers"), py::arg("radius"),
           doc("Indexes spheres of one radius. ValueError for a bad shape, non-finite centres or a "
               "radius that is not positive.",
               {"centers: (n, 3) sphere centres (m, world frame).",
                "radius: R, the spheres' common radius (m)."})
               .c_str())
      .def(py::init([](const SpherizeResult& result) {
             SphereSet set = result.spheres;
             py::gil_scoped_release release;
             return SphereIndex(std::move(set));
           }),
           py::arg("spheres"),
           doc("Indexes the spheres of a spherize() result.",
               {"spheres: the SpherizeResult (m, world frame)."})
               .c_str())
      .def(
          "__len__", [](const SphereIndex& index) { return index.spheres().size(); },
          "The number of environment spheres.")
      .def(
          "__repr__",
          [](const SphereIndex& index) {
            return "<sphereguard.SphereIndex " + std::to_string(index.spheres().size()) +
                   " spheres, radius " + py::repr(py::float_(index.radius())).cast<std::string>() +
                   " m>";
          },
          "The sphere count and radius (m).")
      .def_property_readonly("radius", &SphereIndex::radius,
                             "The common radius R of the environment spheres (m).")
      .def_property_readonly(
          "centers", [](const SphereIndex& index) { return centers_array(index.spheres()); },
          "Centres (n, 3) in index order (m, world frame); witnesses are rows of it.")
      .def_property_readonly(
          "memory_bytes",
          [](const SphereIndex& index) {
            return index.memory_bytes() + index.spheres().memory_bytes();
          },
          "Bytes held by the index and its sphere storage.")
      .def(
          "collide",
          [](const SphereIndex& index, const Doubles& centers, const py::object& radii,
             double padding, double contact_tolerance) {
            return collide_bodies(index, centers, radii, padding, contact_tolerance, true);
          },
          py::arg("centers"), py::arg("radii") = 0.0, py::kw_only(), py::arg("padding") = 0.0,
          py::arg("contact_tolerance") = 1e-6,
          doc(kCollideDoc, {kCentersArg, kRadiiArg, kPaddingArg, kToleranceArg}).c_str())
      .def(
          "distance",
          [](const SphereIndex& index, const Doubles& centers, const py::object& radii,
             double cutoff) { return distance_bodies(index, centers, radii, cutoff, true); },
          py::arg("centers"), py::arg("radii") = 0.0, py::kw_only(), py::arg("cutoff") = 1.0,
          doc("Clearances of bodies to their nearest environment spheres: a Clearances.",
              {kCentersArg, kRadiiArg, kCutoffArg})
              .c_str())
      .def(
          "collide_batch",
          [](const SphereIndex& index, const Doubles& centers, const py::object& radii,
             double padding, double contact_tolerance, int threads) {
            require_batch(centers);
            const std::vector<QuerySphere> bodies = query_bodies(centers, radii);
            const auto per_config = static_cast<std::size_t>(centers.shape(1));
            std::vector<std::uint8_t> hits;
            {
              py::gil_scoped_release release;
              hits =
                  collide_batch(index, bodies, per_config,
                                CollideRequest{padding, contact_tolerance}, BatchOptions{threads});
            }
            return array_of<bool>(hits, [](std::uint8_t hit) { return hit != 0; });
          },
          py::arg("centers"), py::arg("radii") = 0.0, py::kw_only(), py::arg("padding") = 0.0,
          py::arg("contact_tolerance") = 1e-6, py::arg("threads") = 0,
          doc("collide() for many configurations: a bool array (configs,).",
              {kBatchCentersArg, kBatchRadiiArg, "padding: as collide() (m).",
               "contact_tolerance: as collide() (m).", kThreadsArg})
              .c_str())
      .def(
          "distance_batch",
          [](const SphereIndex& index, const Doubles& centers, const py::object& radii,
             double cutoff, int threads) {
            require_batch(centers);
            const std::vector<QuerySphere> bodies = query_bodies(centers, radii);
            const auto configs = static_cast<std::size_t>(centers.shape(0));
            const auto per_config = static_cast<std::size_t>(centers.shape(1));
            std::vector<SphereClearance> all;
            {
              py::gil_scoped_release release;
              all = distance_batch(index, bodies, per_config, DistanceRequest{cutoff},
                                   BatchOptions{threads});
            }
            Clearances out = clearance_arrays(all, leading_shape(centers));
            py::array_t<double> minimum(static_cast<py::ssize_t>(configs));
            py::array_t<std::int64_t> body(static_cast<py::ssize_t>(configs));
            for (std::size_t c = 0; c < configs; ++c) {
              const std::span<const SphereClearance> config(all.data() + c * per_config,
                                                            per_config);
              const int nearest = nearest_body(config);
              minimum.mutable_data()[c] = nearest < 0 ? cutoff : config[nearest].clearance;
              body.mutable_data()[c] = nearest;
            }
            out.min_clearance = minimum;
            out.min_body = body;
            return out;
          },
          py::arg("centers"), py::arg("radii") = 0.0, py::kw_only(), py::arg("cutoff") = 1.0,
          py::arg("threads") = 0,
          doc("distance() for many configurations: a Clearances with arrays (configs, bodies), "
              "and min_clearance (m) and min_body per configuration.",
              {kBatchCentersArg, kBatchRadiiArg, kCutoffArg, kThreadsArg})
              .c_str())
      .def(
          "surface_distance",
          [](const SphereIndex& index, const Doubles& points, double cutoff) {
            if (points.ndim() != 2 || points.shape(1) != 3) {
              throw_shape("points", "an array of shape (n, 3)", points);
            }
            const py::ssize_t n = points.shape(0);
            SurfaceDistances out{py::array_t<double>(n), py::array_t<double>({n, py::ssize_t{3}}),
                                 py::array_t<std::int64_t>(n), py::array_t<bool>(n)};
            std::vector<SurfaceDistance> results(static_cast<std::size_t>(n));
            {
              py::gil_scoped_release release;
              const double* p = points.data();
              for (py::ssize_t i = 0; i < n; ++i) {
                results[i] = surface_distance(index, Vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]),
                                              DistanceRequest{cutoff});
              }
            }
            for (py::ssize_t i = 0; i < n; ++i) {
              out.distance.mutable_data()[i] = results[i].distance;
              for (int k = 0; k < 3; ++k)
                out.gradient.mutable_data()[3 * i + k] = results[i].gradient[k];
              out.witness.mutable_data()[i] = results[i].witness;
              out.beyond_cutoff.mutable_data()[i] = results[i].beyond_cutoff;
            }
            return out;
          },
          py::arg("points"), py::kw_only(), py::arg("cutoff") = 1.0,
          doc("Signed distance (m) and gradient of the virtual surface at points: a "
              "SurfaceDistances.",
              {"points: (n, 3) query points (m, world frame).",
               "cutoff: distances are exact below it, reported as it beyond (m)."})
              .c_str());
  bind_live_index(m);
}

void bind_live_index(py::module_& m) {
  py::class_<LiveIndex>(m, "LiveIndex",
                        "Environment spheres in parts (the CAD, scan patches, objects) added and "
                        "removed without a rebuild (docs/queries.md, Live updates). Its calls hold "
                        "the GIL: updates and queries never overlap.")
      .def(py::init([](double radius, const std::optional<std::vector<double>>& origin) {
             Vec3 o = Vec3::Zero();
             if (origin) {
               if (origin->size() != 3) throw InputError("origin: expected 3 numbers (m)");
               o = Vec3((*origin)[0], (*origin)[1], (*origin)[2]);
             }
             return LiveIndex(radius, o);
           }),
           py::arg("radius"), py::arg("origin") = py::none(),
           doc("An empty live index of spheres of one radius.",
               {"radius: R, the spheres' common radius (m).",
                "origin: its float frame's origin (3,) (m, world frame), near the spheres; None "
                "= (0, 0, 0)."})
               .c_str())
      .def(
          "add",
          [](LiveIndex& index, const Doubles& centers) {
            return index.add(set_from_centers(centers, index.radius(), index.origin()));
          },
          py::arg("centers"),
          doc("Adds a part and returns its id (int); a rebuild it makes due runs in the "
              "background.",
              {"centers: (n, 3) sphere centres of the part (m, world frame), n >= 1."})
              .c_str())
      .def("remove", &LiveIndex::remove, py::arg("part"),
           doc("Removes a part (its object is gone); ValueError for an unknown one.",
               {"part: the id add() returned."})
               .c_str())
      .def("compact", &LiveIndex::compact, "Rebuilds every live part into one gridded run now.")
      .def("wait_for_compaction", &LiveIndex::wait_for_compaction,
           "Waits until no background rebuild runs or is due.")
      .def(
          "__len__", [](const LiveIndex& index) { return index.size(); },
          "The number of live spheres.")
      .def(
          "__repr__",
          [](const LiveIndex& index) {
            return "<sphereguard.LiveIndex " + std::to_string(index.size()) + " spheres in " +
                   std::to_string(index.parts().size()) + " parts, " +
                   std::to_string(index.runs().size()) + " runs>";
          },
          "The live sphere, part and run counts.")
      .def_property_readonly("parts", &LiveIndex::parts, "The live parts' ids, ascending.")
      .def(
          "part_centers",
          [](const LiveIndex& index, PartId part) {
            return centers_array(index.part_spheres(part));
          },
          py::arg("part"),
          doc("Centres (n, 3) of a part as stored (m, world frame); sphere k of the part has the "
              "witness id part * 2**32 + k.",
              {"part: the id add() returned."})
              .c_str())
      .def(
          "collide",
          [](const LiveIndex& index, const Doubles& centers, const py::object& radii,
             double padding, double contact_tolerance) {
            return collide_bodies(index, centers, radii, padding, contact_tolerance, false);
          },
          py::arg("centers"), py::arg("radii") = 0.0, py::kw_only(), py::arg("padding") = 0.0,
          py::arg("contact_tolerance") = 1e-6,
          doc(kCollideDoc, {kCentersArg, kRadiiArg, kPaddingArg, kToleranceArg}).c_str())
      .def(
          "distance",
          [](const LiveIndex& index, const Doubles& centers, const py::object& radii,
             double cutoff) { return distance_bodies(index, centers, radii, cutoff, false); },
          py::arg("centers"), py::arg("radii") = 0.0, py::kw_only(), py::arg("cutoff") = 1.0,
          doc("Clearances of bodies to their nearest live spheres: a Clearances whose witnesses "
              "are live ids, part * 2**32 + k (k: the row of part_centers(part)).",
              {kCentersArg, kRadiiArg, kCutoffArg})
              .c_str());
}

}  // namespace sphereguard::python

#pragma once
// The adversarial probe of the safety rule, shared by the probe tests.
//
// A probe sphere of the smallest robot radius r starts outside the structure and moves in a
// straight line toward a point of the real surface. It stops at its first contact with an
// environment sphere. Up to there it must never have come closer than Ds to the exact solid (the
// union of boxes and triangle meshes), and it must never reach the surface untouched. Targets: face
// interiors (grid and random on boxes, random on triangles), box and mesh edges, vertices;
// directions: the normal, oblique ones up to 80 deg, and for edges and vertices directions spread
// over the exterior; then a hill climb from the worst cases found.
//
// Everything here is a plain reference written for the tests: exact box and triangle distances,
// winding numbers for the inside of closed meshes, ray/sphere roots, a uniform grid of the centres
// (checked against brute force), all in double precision on the world centres SphereSet::center()
// returns. The library only builds the sphere sets under test.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <thread>
#include <vector>

#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/geometry/structure.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard::testing::probe {

inline constexpr double kEnvRadius = 0.02, kRobotRadius = 0.044, kSafety = 0.006;
inline constexpr double kRho = kEnvRadius + kRobotRadius;  // contact distance of the two centres
inline constexpr double kNone = std::numeric_limits<double>::infinity();
inline constexpr double kProbeLength = 0.25;  // m: the longest approach

// Plain double 3-vectors: the hot loops stay fast in Debug + sanitizer builds.
struct V {
  double x = 0, y = 0, z = 0;
  double operator[](int k) const { return k == 0 ? x : k == 1 ? y : z; }
};
inline V operator+(V a, V b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V operator-(V a, V b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline V operator*(double s, V a) {
  return {s * a.x, s * a.y, s * a.z};
}
inline double dot(V a, V b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline double norm(V a) {
  return std::sqrt(dot(a, a));
}
inline V unit(V a) {
  return (1.0 / norm(a)) * a;
}
inline V from(const Vec3& p) {
  return {p.x(), p.y(), p.z()};
}
inline V cross(V a, V b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// ---- the exact solid: a union of oriented boxes ------------------------------------------------

struct LocalBox {
  V center;
  V axis[3];  // box axes in W (columns of R_WB)
  double half[3];
  V to_local(V p) const {
    const V d = p - center;
    return {dot(axis[0], d), dot(axis[1], d), dot(axis[2], d)};
  }
  V dir_local(V d) const { return {dot(axis[0], d), dot(axis[1], d), dot(axis[2], d)}; }
  // Distance from a point in box coordinates to the closed box (0 inside).
  double distance_local(V l) const {
    const double ex = std::max(std::abs(l.x) - half[0], 0.0);
    const double ey = std::max(std::abs(l.y) - half[1], 0.0);
    const double ez = std::max(std::abs(l.z) - half[2], 0.0);
    return std::sqrt(ex * ex + ey * ey + ez * ez);
  }
};

// ---- the exact solid: triangle meshes ----------------------------------------------------------

struct LocalTriangle {
  V a, b, c;
  V n;  // unit right-hand normal (outward for a closed mesh)
  // Closest point of the closed triangle to p (Ericson, Real-Time Collision Detection 5.1.5).
  V closest(V p) const {
    const V ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const V bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
    const V cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
      return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const double den = 1.0 / (va + vb + vc);
    return a + (vb * den) * ab + (vc * den) * ac;
  }
  double distance(V p) const { return norm(p - closest(p)); }
  // Ray p + t d against the closed triangle (Moller-Trumbore): t, or kNone.
  double ray(V p, V d) const {
    const V e1 = b - a, e2 = c - a, h = cross(d, e2);
    const double det = dot(e1, h);
    if (std::abs(det) < 1e-300) return kNone;
    const double f = 1.0 / det;
    const V s = p - a;
    const double u = f * dot(s, h);
    if (u < -1e-12 || u > 1.0 + 1e-12) return kNone;
    const V q = cross(s, e1);
    const double v = f * dot(d, q);
    if (v < -1e-12 || u + v > 1.0 + 1e-12) return kNone;
    return f * dot(e2, q);
  }
  // Signed solid angle of the triangle seen from p (van Oosterom and Strackee).
  double solid_angle(V p) const {
    const V x = a - p, y = b - p, z = c - p;
    const double lx = norm(x), ly = norm(y), lz = norm(z);
    const double num = dot(x, cross(y, z));
    const double den = lx * ly * lz + dot(x, y) * lz + dot(x, z) * ly + dot(y, z) * lx;
    return 2.0 * std::atan2(num, den);
  }
};

struct LocalMesh {
  std::vector<LocalTriangle> triangles;
  std::vector<std::array<V, 2>> edges;  // each edge once
  std::vector<V> vertices;              // the vertices used by a triangle
  bool closed = false;                  // every edge shared by exactly two triangles

  explicit LocalMesh(const TriangleMesh& mesh) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
    std::vector<char> used(mesh.vertices.size(), 0);
    for (const auto& t : mesh.triangles) {
      LocalTriangle lt{
          from(mesh.vertices[t[0]]), from(mesh.vertices[t[1]]), from(mesh.vertices[t[2]]), {}};
      lt.n = unit(cross(lt.b - lt.a, lt.c - lt.a));
      triangles.push_back(lt);
      for (int k = 0; k < 3; ++k) {
        used[t[k]] = 1;
        ++uses[std::minmax(t[k], t[(k + 1) % 3])];
      }
    }
    closed = true;
    for (const auto& [edge, count] : uses) {
      edges.push_back({from(mesh.vertices[edge.first]), from(mesh.vertices[edge.second])});
      closed = closed && count == 2;
    }
    for (std::size_t i = 0; i < used.size(); ++i) {
      if (used[i]) vertices.push_back(from(mesh.vertices[i]));
    }
  }
  // Inside a closed mesh: winding number (the solid angles' sum over 4 pi) away from 0.
  bool inside(V p) const {
    if (!closed) return false;
    double w = 0.0;
    for (const LocalTriangle& t : triangles) w += t.solid_angle(p);
    return std::abs(w) > 2.0 * M_PI;
  }
  double surface_distance(V p) const {
    double d = kNone;
    for (const LocalTriangle& t : triangles) d = std::min(d, t.distance(p));
    return d;
  }
};

// min over t in [0, t1] of a convex f by golden-section search; stops early once it reaches 0.
template <class F>
double golden_min(F f, double t1) {
  constexpr double g = 0.6180339887498949;
  double lo = 0.0, hi = t1;
  double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
  double f1 = f(m1), f2 = f(m2);
  double best = std::min({f(0.0), f(t1), f1, f2});
  for (int it = 0; it < 64 && best > 0.0; ++it) {
    if (f1 <= f2) {
      hi = m2, m2 = m1, f2 = f1;
      m1 = hi - g * (hi - lo), f1 = f(m1);
    } else {
      lo = m1, m1 = m2, f1 = f2;
      m2 = lo + g * (hi - lo), f2 = f(m2);
    }
    best = std::min({best, f1, f2});
  }
  return best;
}

// The union of the boxes and meshes of a structure (its clouds are not exact: a test that scans a
// known surface passes that surface as boxes or meshes).
class Solid {
 public:
  explicit Solid(const Structure& s) {
    for (const Box& b : s.boxes) {
      LocalBox lb;
      lb.center = from(b.center);
      for (int k = 0; k < 3; ++k) {
        lb.axis[k] = from(b.rotation.col(k));
        lb.half[k] = b.half_extents[k];
      }
      boxes_.push_back(lb);
    }
    for (const MeshSolid& m : s.meshes) meshes_.emplace_back(m.mesh);
  }
  const std::vector<LocalBox>& boxes() const { return boxes_; }
  const std::vector<LocalMesh>& meshes() const { return meshes_; }

  // Distance from p to the union (0 inside).
  double distance(V p) const {
    double d = kNone;
    for (const LocalBox& b : boxes_) d = std::min(d, b.distance_local(b.to_local(p)));
    for (const LocalMesh& m : meshes_) {
      if (d == 0.0) break;
      d = std::min(d, m.inside(p) ? 0.0 : m.surface_distance(p));
    }
    return d;
  }

  // min over t in [0, t1] of distance(p0 + t d). Each box distance is convex along a line, so a
  // golden-section search per box finds its minimum; the union's is the smallest of those. A box
  // is skipped when its distances at the two ends already rule it out: the distance is 1-Lipschitz,
  // so on the segment it is >= (f(0) + f(t1) - t1 |d|) / 2.
  double min_distance_on_segment(V p0, V d, double t1) const {
    const double length = t1 * norm(d);
    struct Candidate {
      double bound;
      std::size_t box;
    };
    Candidate order[16];
    std::vector<Candidate> many;
    Candidate* candidates = order;
    if (boxes_.size() > 16) {
      many.resize(boxes_.size());
      candidates = many.data();
    }
    for (std::size_t i = 0; i < boxes_.size(); ++i) {
      const LocalBox& b = boxes_[i];
      const double f0 = b.distance_local(b.to_local(p0)),
                   f1 = b.distance_local(b.to_local(p0 + t1 * d));
      candidates[i] = {0.5 * (f0 + f1 - length), i};
    }
    std::sort(candidates, candidates + boxes_.size(),
              [](const Candidate& a, const Candidate& c) { return a.bound < c.bound; });
    double best = kNone;
    for (std::size_t n = 0; n < boxes_.size() && candidates[n].bound < best; ++n) {
      const LocalBox& b = boxes_[candidates[n].box];
      const V l0 = b.to_local(p0), ld = b.dir_local(d);
      const double box_best =
          golden_min([&](double t) { return b.distance_local(l0 + t * ld); }, t1);
      best = std::min(best, box_best);
    }
    // Triangles: the distance to a triangle is convex along a line as well. A segment that starts
    // outside a mesh and enters it crosses its surface (distance 0 there).
    std::vector<std::pair<double, const LocalTriangle*>> triangles;
    for (const LocalMesh& m : meshes_) {
      if (best > 0.0 && m.inside(p0)) return 0.0;
      for (const LocalTriangle& tri : m.triangles) {
        const double bound = 0.5 * (tri.distance(p0) + tri.distance(p0 + t1 * d) - length);
        if (bound < best) triangles.emplace_back(bound, &tri);
      }
    }
    std::sort(triangles.begin(), triangles.end(),
              [](const auto& a, const auto& c) { return a.first < c.first; });
    for (const auto& entry : triangles) {  // (clang 14 cannot capture structured bindings)
      if (entry.first >= best) break;
      const LocalTriangle* tri = entry.second;
      best = std::min(best, golden_min([&](double t) { return tri->distance(p0 + t * d); }, t1));
    }
    return best;
  }

  // First t > t_min at which the ray p + t d is inside the closed solid; kNone if never.
  double ray_entry(V p, V d, double t_min) const {
    double first = kNone;
    for (const LocalBox& b : boxes_) {
      const V l = b.to_local(p), ld = b.dir_local(d);
      double tin = -kNone, tout = kNone;
      bool miss = false;
      for (int k = 0; k < 3 && !miss; ++k) {
        if (std::abs(ld[k]) < 1e-300) {
          miss = std::abs(l[k]) > b.half[k];
          continue;
        }
        double t0 = (-b.half[k] - l[k]) / ld[k], t1 = (b.half[k] - l[k]) / ld[k];
        if (t0 > t1) std::swap(t0, t1);
        tin = std::max(tin, t0);
        tout = std::min(tout, t1);
      }
      if (miss || tin > tout || tout <= t_min) continue;
      first = std::min(first, std::max(tin, t_min));
    }
    for (const LocalMesh& m : meshes_) {
      for (const LocalTriangle& tri : m.triangles) {
        const double t = tri.ray(p, d);
        if (t > t_min) first = std::min(first, t);
      }
    }
    return first;
  }

  // True if p + eps d is strictly outside the solid (by more than eps / 10 * cos80).
  bool leaves(V p, V d) const { return distance(p + 1e-5 * d) > 1e-6; }

 private:
  std::vector<LocalBox> boxes_;
  std::vector<LocalMesh> meshes_;
};

// ---- environment spheres: first contact along a segment ----------------------------------------

// Smallest t in [0, 1] with |p0 + t d - e| <= rho, or kNone.
inline double segment_sphere_entry(V p0, V d, V e, double rho2) {
  const V m = p0 - e;
  const double c = dot(m, m) - rho2;
  if (c <= 0.0) return 0.0;  // already touching at the start
  const double b = dot(m, d);
  if (b >= 0.0) return kNone;  // moving away
  const double a = dot(d, d), disc = b * b - a * c;
  if (disc < 0.0) return kNone;
  const double t = (-b - std::sqrt(disc)) / a;
  return t <= 1.0 ? t : kNone;
}

// Uniform grid of the centres. A sphere within rho of the segment has its centre in the segment's
// bounding box grown by rho, so it lies in one of the cells overlapping that box.
class CentreGrid {
 public:
  CentreGrid(const SphereSet& set, double cell) : cell_(cell) {
    for (std::size_t i = 0; i < set.size(); ++i) centres_.push_back(from(set.center(i)));
    V lo{kNone, kNone, kNone}, hi{-kNone, -kNone, -kNone};
    for (const V& c : centres_) {
      lo = {std::min(lo.x, c.x), std::min(lo.y, c.y), std::min(lo.z, c.z)};
      hi = {std::max(hi.x, c.x), std::max(hi.y, c.y), std::max(hi.z, c.z)};
    }
    lo_ = lo;
    for (int k = 0; k < 3; ++k) n_[k] = std::max(1, int(std::floor((hi[k] - lo[k]) / cell)) + 1);
    const std::size_t cells = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];
    std::vector<std::uint32_t> count(cells + 1, 0);
    std::vector<std::uint32_t> cell_of(centres_.size());
    for (std::size_t i = 0; i < centres_.size(); ++i) {
      cell_of[i] = index(coord(centres_[i].x, 0), coord(centres_[i].y, 1), coord(centres_[i].z, 2));
      ++count[cell_of[i] + 1];
    }
    for (std::size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
    start_ = count;
    items_.resize(centres_.size());
    for (std::size_t i = 0; i < centres_.size(); ++i)
      items_[count[cell_of[i]]++] = std::uint32_t(i);
  }

  double first_contact(V p0, V d, double rho) const {
    const V p1 = p0 + d;
    int lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = coord(std::min(p0[k], p1[k]) - rho, k);
      hi[k] = coord(std::max(p0[k], p1[k]) + rho, k);
    }
    double best = kNone;
    for (int i = lo[0]; i <= hi[0]; ++i) {
      for (int j = lo[1]; j <= hi[1]; ++j) {
        for (int k = lo[2]; k <= hi[2]; ++k) {
          const std::uint32_t c = index(i, j, k);
          for (std::uint32_t n = start_[c]; n < start_[c + 1]; ++n) {
            best = std::min(best, segment_sphere_entry(p0, d, centres_[items_[n]], rho * rho));
          }
        }
      }
    }
    return best;
  }

  double first_contact_brute(V p0, V d, double rho) const {
    double best = kNone;
    for (const V& e : centres_) best = std::min(best, segment_sphere_entry(p0, d, e, rho * rho));
    return best;
  }

 private:
  int coord(double x, int k) const {
    return std::clamp(int(std::floor((x - lo_[k]) / cell_)), 0, n_[k] - 1);
  }
  std::uint32_t index(int i, int j, int k) const {
    return std::uint32_t((std::size_t(k) * n_[1] + j) * n_[0] + i);
  }
  double cell_;
  V lo_;
  int n_[3];
  std::vector<V> centres_;
  std::vector<std::uint32_t> start_, items_;
};

// ---- probes ------------------------------------------------------------------------------------

enum Kind { kFace = 0, kEdge = 1, kVertex = 2 };

struct Probe {
  V target;  // on the real surface
  V dir;     // unit, pointing out of the solid: the probe starts at target + length * dir
  double length = 0.0;
  Kind kind = kFace;
  bool normal = false;  // dir is the face normal
  V u, v;               // face probes: in-plane axes (for the hill climb)
  std::size_t target_id = 0;
};

// The contact distance of a probe and an environment centre (R + r) and the probe radius r (m).
struct Reach {
  double rho = kRho;
  double robot_radius = kRobotRadius;
};
inline Reach reach_of(const SphereSet& set, double robot_radius) {
  return {set.radius() + robot_radius, robot_radius};
}

struct Outcome {
  bool valid = false;        // started outside the solid and touching no sphere
  bool contact = false;      // touched a sphere before reaching the target
  double clearance = kNone;  // min over the path up to contact of distance to the solid - r
};

inline Outcome run_probe(const Solid& solid, const CentreGrid& grid, const Probe& p,
                         const Reach& reach = {}) {
  Outcome out;
  const V p0 = p.target + p.length * p.dir, d = (-p.length) * p.dir;
  if (!(solid.distance(p0) > 0.0)) return out;
  const double t = grid.first_contact(p0, d, reach.rho);
  if (t == 0.0) return out;
  out.valid = true;
  out.contact = t <= 1.0;
  out.clearance = solid.min_distance_on_segment(p0, d, out.contact ? t : 1.0) - reach.robot_radius;
  return out;
}

// Completes a probe whose target and direction are set: length up to the next obstacle.
inline bool finish_probe(const Solid& solid, Probe& p) {
  if (!solid.leaves(p.target, p.dir)) return false;
  const double entry = solid.ray_entry(p.target, p.dir, 1e-5);
  p.length = std::min(kProbeLength, 0.5 * entry);
  return p.length > 2e-3;
}

inline V random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  for (;;) {
    const V d{g(rng), g(rng), g(rng)};
    if (norm(d) > 1e-6) return unit(d);
  }
}

struct ProbeSet {
  std::vector<Probe> probes;
  std::size_t targets[3] = {0, 0, 0};  // per kind
  std::size_t target_count = 0;
};

// Probes of every box and mesh of `solid`: face targets on a grid of grid_step (boxes) and at
// random (random_per_m2, at least one per triangle), edge targets every edge_step (m) plus random
// ones, each with edge_dirs directions, and vertex_dirs directions per vertex.
inline ProbeSet make_probes(const Solid& solid, std::uint32_t seed, double grid_step,
                            double random_per_m2, int edge_dirs, int vertex_dirs,
                            double edge_step = 0.005) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit01(0.0, 1.0);
  ProbeSet set;
  const double deg = M_PI / 180.0;
  // An edge target: edge_dirs directions drawn over the whole sphere, kept where they lead out.
  auto edge_target = [&](V q) {
    Probe p;
    p.target = q;
    p.kind = kEdge;
    p.target_id = set.target_count;
    int found = 0;
    for (int tries = 0; tries < 40 && found < edge_dirs; ++tries) {
      p.dir = random_unit(rng);
      if (!finish_probe(solid, p)) continue;
      set.probes.push_back(p);
      ++found;
    }
    if (found > 0) ++set.targets[kEdge], ++set.target_count;
  };
  // A vertex target: vertex_dirs directions over its exterior.
  auto vertex_target = [&](V q) {
    Probe p;
    p.target = q;
    p.kind = kVertex;
    p.target_id = set.target_count;
    int found = 0;
    for (int tries = 0; tries < 40 * vertex_dirs && found < vertex_dirs; ++tries) {
      p.dir = random_unit(rng);
      if (!finish_probe(solid, p)) continue;
      set.probes.push_back(p);
      ++found;
    }
    if (found > 0) ++set.targets[kVertex], ++set.target_count;
  };
  for (const LocalBox& b : solid.boxes()) {
    auto world = [&](double l0, double l1, double l2) {
      return b.center + l0 * b.axis[0] + l1 * b.axis[1] + l2 * b.axis[2];
    };
    // Faces: a grid from corner to corner (it hits the cell centres of lattices that fit a
    // multiple of 2 * grid_step exactly), plus uniform random points.
    for (int axis = 0; axis < 3; ++axis) {
      const int iu = (axis + 1) % 3, iv = (axis + 2) % 3;
      for (const int sign : {1, -1}) {
        const V n = double(sign) * b.axis[axis];
        auto face_target = [&](double a, double c) {
          double l[3];
          l[axis] = sign * b.half[axis];
          l[iu] = a;
          l[iv] = c;
          const V q = world(l[0], l[1], l[2]);
          Probe p;
          p.target = q;
          p.kind = kFace;
          p.u = b.axis[iu];
          p.v = b.axis[iv];
          p.dir = n;
          p.normal = true;
          if (!finish_probe(solid, p)) return;  // buried (or no room to approach)
          p.target_id = set.target_count++;
          ++set.targets[kFace];
          set.probes.push_back(p);
          // One oblique approach, 5..80 deg from the normal, any azimuth.
          const double theta = (5.0 + 75.0 * unit01(rng)) * deg, phi = 2 * M_PI * unit01(rng);
          p.dir = std::cos(theta) * n +
                  std::sin(theta) * (std::cos(phi) * b.axis[iu] + std::sin(phi) * b.axis[iv]);
          p.normal = false;
          if (finish_probe(solid, p)) set.probes.push_back(p);
        };
        const double hu = b.half[iu], hv = b.half[iv];
        const int nu = int(std::floor(2 * hu / grid_step + 1e-9)),
                  nv = int(std::floor(2 * hv / grid_step + 1e-9));
        for (int i = 0; i <= nu + 1; ++i) {
          for (int j = 0; j <= nv + 1; ++j) {
            face_target(std::min(-hu + i * grid_step, hu), std::min(-hv + j * grid_step, hv));
          }
        }
        const int random_count = int(random_per_m2 * 4 * hu * hv);
        for (int k = 0; k < random_count; ++k) {
          face_target(hu * (2 * unit01(rng) - 1), hv * (2 * unit01(rng) - 1));
        }
      }
    }
    // Edges: every edge_step plus random points.
    for (int axis = 0; axis < 3; ++axis) {
      const int i1 = (axis + 1) % 3, i2 = (axis + 2) % 3;
      for (const int s1 : {1, -1}) {
        for (const int s2 : {1, -1}) {
          auto box_edge = [&](double a) {
            double l[3];
            l[axis] = a;
            l[i1] = s1 * b.half[i1];
            l[i2] = s2 * b.half[i2];
            edge_target(world(l[0], l[1], l[2]));
          };
          const double h = b.half[axis];
          const int steps = int(std::ceil(2 * h / edge_step));
          for (int k = 0; k <= steps; ++k) box_edge(-h + 2 * h * k / steps);
          for (int k = 0; k < int(h / edge_step); ++k) box_edge(h * (2 * unit01(rng) - 1));
        }
      }
    }
    // Vertices: many directions over the exterior.
    for (int corner = 0; corner < 8; ++corner) {
      vertex_target(world((corner & 1 ? 1 : -1) * b.half[0], (corner & 2 ? 1 : -1) * b.half[1],
                          (corner & 4 ? 1 : -1) * b.half[2]));
    }
  }
  for (const LocalMesh& m : solid.meshes()) {
    // Triangle interiors: uniform random points, each approached along both normals (one leads
    // out of a closed mesh) and once obliquely.
    for (const LocalTriangle& t : m.triangles) {
      const double area = 0.5 * norm(cross(t.b - t.a, t.c - t.a));
      const int count = std::max(1, int(random_per_m2 * area));
      const V u = unit(t.b - t.a), v = cross(t.n, u);
      for (int k = 0; k < count; ++k) {
        double x = unit01(rng), y = unit01(rng);
        if (x + y > 1.0) x = 1.0 - x, y = 1.0 - y;
        for (const double sign : {1.0, -1.0}) {
          Probe p;
          p.target = t.a + x * (t.b - t.a) + y * (t.c - t.a);
          p.kind = kFace;
          p.u = u;
          p.v = v;
          const V n = sign * t.n;
          p.dir = n;
          p.normal = true;
          if (!finish_probe(solid, p)) continue;
          p.target_id = set.target_count++;
          ++set.targets[kFace];
          set.probes.push_back(p);
          const double theta = (5.0 + 75.0 * unit01(rng)) * deg, phi = 2 * M_PI * unit01(rng);
          p.dir = std::cos(theta) * n + std::sin(theta) * (std::cos(phi) * u + std::sin(phi) * v);
          p.normal = false;
          if (finish_probe(solid, p)) set.probes.push_back(p);
        }
      }
    }
    for (const auto& [a, c] : m.edges) {
      const double length = norm(c - a);
      const int steps = std::max(1, int(std::ceil(length / edge_step)));
      for (int k = 0; k <= steps; ++k) edge_target(a + (double(k) / steps) * (c - a));
      for (int k = 0; k < int(length / (2 * edge_step)); ++k)
        edge_target(a + unit01(rng) * (c - a));
    }
    for (const V& q : m.vertices) vertex_target(q);
  }
  return set;
}

struct Stats {
  std::size_t run = 0, valid = 0, no_contact = 0, too_close = 0;
  std::size_t valid_kind[3] = {0, 0, 0};
  std::size_t valid_targets = 0;  // targets approached by at least one valid probe
  double worst = kNone;
  double worst_kind[3] = {kNone, kNone, kNone};
  Probe worst_probe;
  std::vector<Outcome> outcomes;
};

inline Stats run_all(const Solid& solid, const CentreGrid& grid, const std::vector<Probe>& probes,
                     double min_allowed, const Reach& reach = {}) {
  Stats stats;
  stats.outcomes.resize(probes.size());
  const unsigned threads = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      for (std::size_t i = t; i < probes.size(); i += threads) {
        stats.outcomes[i] = run_probe(solid, grid, probes[i], reach);
      }
    });
  }
  for (auto& th : pool) th.join();
  std::vector<char> approached;
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const Outcome& o = stats.outcomes[i];
    ++stats.run;
    if (!o.valid) continue;
    ++stats.valid;
    ++stats.valid_kind[probes[i].kind];
    if (probes[i].target_id >= approached.size()) approached.resize(probes[i].target_id + 1, 0);
    stats.valid_targets += !approached[probes[i].target_id];
    approached[probes[i].target_id] = 1;
    stats.no_contact += !o.contact;
    stats.too_close += o.clearance < min_allowed;
    double& kind_worst = stats.worst_kind[probes[i].kind];
    kind_worst = std::min(kind_worst, o.clearance);
    if (o.clearance < stats.worst) {
      stats.worst = o.clearance;
      stats.worst_probe = probes[i];
    }
  }
  return stats;
}

// Hill climb from the worst face-normal probes: move the target in its face, keep improvements.
inline Stats refine(const Solid& solid, const CentreGrid& grid, const std::vector<Probe>& probes,
                    const std::vector<Outcome>& outcomes, int seeds, int iterations,
                    double min_allowed, const Reach& reach = {}) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < probes.size(); ++i) {
    if (outcomes[i].valid && probes[i].kind == kFace && probes[i].normal) order.push_back(i);
  }
  const std::size_t count = std::min<std::size_t>(std::size_t(seeds), order.size());
  std::partial_sort(
      order.begin(), order.begin() + count, order.end(),
      [&](std::size_t a, std::size_t b) { return outcomes[a].clearance < outcomes[b].clearance; });
  std::mt19937 rng(99);
  std::normal_distribution<double> g(0.0, 1.0);
  Stats stats;
  for (std::size_t s = 0; s < count; ++s) {
    Probe best = probes[order[s]];
    double best_clearance = outcomes[order[s]].clearance;
    for (int it = 0; it < iterations; ++it) {
      const double sigma = 5e-3 * std::pow(1e-2, double(it) / iterations);  // 5 mm -> 0.05 mm
      Probe p = best;
      p.target = p.target + (sigma * g(rng)) * p.u + (sigma * g(rng)) * p.v;
      // Off the face (1e-7 m: far from the origin a moved target rounds to ~1e-9 m off its plane).
      if (solid.distance(p.target) > 1e-7 || !finish_probe(solid, p)) continue;
      const Outcome o = run_probe(solid, grid, p, reach);
      ++stats.run;
      if (!o.valid) continue;
      ++stats.valid;
      stats.no_contact += !o.contact;
      stats.too_close += o.clearance < min_allowed;
      if (o.clearance < best_clearance) best = p, best_clearance = o.clearance;
    }
    if (best_clearance < stats.worst) stats.worst = best_clearance, stats.worst_probe = best;
  }
  return stats;
}

inline std::ostream& operator<<(std::ostream& os, V v) {
  return os << "(" << v.x << ", " << v.y << ", " << v.z << ")";
}

inline void report(const char* name, const ProbeSet& set, const Stats& stats, const Stats& refined,
                   double seconds, double certified) {
  std::cout << "[probe] " << name << ": targets face " << set.targets[kFace] << ", edge "
            << set.targets[kEdge] << ", vertex " << set.targets[kVertex] << "; probes " << stats.run
            << " (valid: face " << stats.valid_kind[kFace] << ", edge " << stats.valid_kind[kEdge]
            << ", vertex " << stats.valid_kind[kVertex] << "; " << stats.valid_targets
            << " targets) + " << refined.run << " hill-climb; " << seconds << " s\n"
            << "[probe] " << name << ": worst clearance "
            << 1e3 * std::min(stats.worst, refined.worst) << " mm (sweep " << 1e3 * stats.worst
            << " mm: face " << 1e3 * stats.worst_kind[kFace] << ", edge "
            << 1e3 * stats.worst_kind[kEdge] << ", vertex " << 1e3 * stats.worst_kind[kVertex]
            << "; hill climb " << 1e3 * refined.worst << " mm at target "
            << refined.worst_probe.target << "); certificate " << 1e3 * certified << " mm\n";
}

inline std::vector<Probe> every_nth(const std::vector<Probe>& probes, std::size_t n) {
  std::vector<Probe> out;
  for (std::size_t i = 0; i < probes.size(); i += n) out.push_back(probes[i]);
  return out;
}

inline SpherizeResult bridge_set(Layout layout, double spacing) {
  SpherizeOptions options;
  options.env_radius = kEnvRadius;
  options.robot_radius = kRobotRadius;
  options.safety = kSafety;
  options.layout = layout;
  options.spacing = spacing;
  return spherize(default_bridge_structure(), options);
}

}  // namespace sphereguard::testing::probe

#include "spherize/mesh_spherize.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

#include <tbb/parallel_for.h>

#include "sphereguard/core/error.hpp"
#include "spherize/mesh_coverage.hpp"

namespace sphereguard::internal {

namespace {

using Vec2 = Eigen::Vector2d;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSharpSin = 0.17364817766693033;  // sin(10 deg): sharper features get centres
constexpr int kMaxRefineRounds = 64;

enum class RegionKind : std::uint8_t { kSmall, kRect, kPolygon };
enum class ElementType : std::uint8_t { kTriangle, kEdge, kVertex };

// One certificate entry: a planar face (with its inner edges and vertices) or an aggregate.
struct Entry {
  std::string label;
  ElementType list = ElementType::kTriangle;  // which certificate list it goes to
  double clearance = kInf, covering = 0.0, off = 0.0;
  std::size_t count = 0, worst = 0;
  ElementType worst_type = ElementType::kTriangle;
  std::uint32_t mesh = 0;
};

// An element's proven clearance and the covering and offset figures of its worst piece (m).
struct Measured {
  double clearance = kInf, covering = 0.0, off = 0.0;
};

struct MeshWork {
  const MeshSolid* solid = nullptr;
  MeshTopology topo;
  std::vector<MeshRegion> regions;
  std::vector<std::uint32_t> region_of;
  std::vector<RegionKind> kind;
  std::vector<NormalCap> vertex_caps;
  std::vector<char> covered_vertex;  // on a rectangle or polygon face: it places their centres
  std::vector<std::uint32_t> tri_entry, edge_entry, vertex_entry;
  std::vector<Measured> tri_clear, edge_clear, vertex_clear;
};

struct Element {
  std::uint32_t mesh, index;
  ElementType type;
};

// The centres a refinement round has added, hashed by cells of the gap (m, W) that keeps new
// centres apart: whether a point lies within the gap of one of them, in constant time.
class AddedPoints {
 public:
  explicit AddedPoints(double gap) : gap_(gap) {}
  bool near(const Vec3& p) const {
    const std::array<std::int64_t, 3> c = cell(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == cells_.end()) continue;
          for (const Vec3& q : it->second) {
            if ((q - p).squaredNorm() < gap_ * gap_) return true;
          }
        }
      }
    }
    return false;
  }
  void add(const Vec3& p) { cells_[key(cell(p))].push_back(p); }

 private:
  std::array<std::int64_t, 3> cell(const Vec3& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x() / gap_)),
            static_cast<std::int64_t>(std::floor(p.y() / gap_)),
            static_cast<std::int64_t>(std::floor(p.z() / gap_))};
  }
  static std::uint64_t key(const std::array<std::int64_t, 3>& c) {
    std::uint64_t h = static_cast<std::uint64_t>(c[0]);
    h = h * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(c[1]);
    h = h * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(c[2]);
    return h;
  }
  double gap_;
  std::unordered_map<std::uint64_t, std::vector<Vec3>> cells_;  // hash collisions share a list
};

std::string format_length(double metres) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", metres);
  return buffer;
}

// Points along a polyline through `points` (closed if `closed`), at every corner (turn above
// `corner_sin`) and evenly between corners with steps <= step.
void sample_polyline(const std::vector<Vec3>& points, bool closed, double step, double corner_sin,
                     std::vector<Vec3>& out) {
  const std::size_t n = points.size();
  if (n == 0) return;
  std::vector<std::size_t> corners;
  for (std::size_t i = 0; i < n; ++i) {
    if (!closed && (i == 0 || i + 1 == n)) {
      corners.push_back(i);
      continue;
    }
    const Vec3 a = (points[i] - points[(i + n - 1) % n]).normalized();
    const Vec3 b = (points[(i + 1) % n] - points[i]).normalized();
    if (a.cross(b).norm() > corner_sin || a.dot(b) < 0.0) corners.push_back(i);
  }
  if (corners.empty()) corners.push_back(0);
  const std::size_t runs = closed ? corners.size() : corners.size() - 1;
  for (std::size_t c = 0; c < runs; ++c) {
    const std::size_t from = corners[c], to = corners[(c + 1) % corners.size()];
    std::vector<Vec3> run = {points[from]};
    for (std::size_t i = (from + 1) % n;; i = (i + 1) % n) {
      run.push_back(points[i]);
      if (i == to) break;
    }
    double length = 0.0;
    for (std::size_t i = 1; i < run.size(); ++i) length += (run[i] - run[i - 1]).norm();
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / step - 1e-9)));
    out.push_back(run.front());
    double travelled = 0.0;
    std::size_t seg = 1;
    for (int k = 1; k < pieces; ++k) {
      const double at = length * k / pieces;
      while (seg + 1 < run.size() && travelled + (run[seg] - run[seg - 1]).norm() < at) {
        travelled += (run[seg] - run[seg - 1]).norm();
        ++seg;
      }
      const double piece = (run[seg] - run[seg - 1]).norm();
      const double f = piece > 0.0 ? std::clamp((at - travelled) / piece, 0.0, 1.0) : 0.0;
      out.push_back(run[seg - 1] + f * (run[seg] - run[seg - 1]));
    }
    if (!closed && c + 1 == runs) out.push_back(run.back());
  }
}

double segment_distance_2d(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// A planar face that is not a union of rectangles: points along its boundary loops and a
// lattice in its interior, kept away from the boundary.
void place_polygon(const TriangleMesh& mesh, const MeshRegion& region, const MeshSpherizeParams& p,
                   CentreMerger& merger) {
  const double spacing = p.face_spacing;
  std::vector<Vec3> boundary;
  for (const auto& loop : region.loops) {
    std::vector<Vec3> points;
    for (const std::uint32_t w : loop) points.push_back(mesh.vertices[w]);
    sample_polyline(points, true, spacing, kSharpSin, boundary);
  }
  for (const Vec3& q : boundary) merger.add(q, true);
  const bool hex = p.lattice.layout == Layout::kHex;
  const double row = hex ? spacing * std::sqrt(3.0) / 2.0 : spacing;
  const double keep_off = 0.35 * spacing;
  for (int j = 0;; ++j) {
    const double b = region.lo.y() + keep_off + j * row;
    if (b > region.hi.y() - keep_off) break;
    const double shift = hex && (j % 2 == 1) ? 0.5 * spacing : 0.0;
    for (int i = 0;; ++i) {
      const double a = region.lo.x() + keep_off + shift + i * spacing;
      if (a > region.hi.x() - keep_off) break;
      const Vec2 ab(a, b);
      if (!region_contains(mesh, region, ab)) continue;
      double nearest = kInf;
      for (const auto& loop : region.loops) {
        for (std::size_t k = 0; k < loop.size() && nearest >= keep_off; ++k) {
          nearest = std::min(
              nearest,
              segment_distance_2d(ab, region.coords(mesh.vertices[loop[k]]),
                                  region.coords(mesh.vertices[loop[(k + 1) % loop.size()]])));
        }
      }
      if (nearest >= keep_off) merger.add(region.point(a, b), false);
    }
  }
}

class Spherizer {
 public:
  Spherizer(const std::vector<MeshSolid>& meshes, const MeshSpherizeParams& params,
            CentreMerger& merger, SphereSet& spheres, SafetyCertificate& cert)
      : meshes_(meshes), params_(params), merger_(merger), spheres_(spheres), cert_(cert) {
    bounds_.env_radius = cert.env_radius;
    bounds_.robot_radius = cert.robot_radius;
    bounds_.target = params.target_clearance;  // file rounding included (spherize_cad)
  }

  void run() {
    work_.resize(meshes_.size());
    for (std::size_t m = 0; m < meshes_.size(); ++m) analyse(m);
    for (std::size_t m = 0; m < meshes_.size(); ++m) place_faces(m);
    make_grid();
    for (std::size_t m = 0; m < meshes_.size(); ++m) place_rest(m);
    if (params_.progress) {
      std::size_t triangles = 0;
      for (const MeshSolid& solid : meshes_) triangles += solid.mesh.triangles.size();
      say("mesh certificate: %zu meshes, %zu triangles, %zu centres placed", meshes_.size(),
          triangles, spheres_.size());
    }
    measure_and_refine();
    report();
  }

 private:
  void analyse(std::size_t m) {
    MeshWork& w = work_[m];
    w.solid = &meshes_[m];
    const TriangleMesh& mesh = w.solid->mesh;
    validate_mesh(mesh, "mesh '" + w.solid->name + "'");
    w.topo = build_topology(mesh);
    RegionTolerance tolerance = params_.tolerance;
    tolerance.min_extent = 0.5 * params_.face_spacing;  // smaller faces are covered as curved
    w.regions = coplanar_regions(mesh, w.topo, tolerance, w.region_of);
    const double large = 0.5 * params_.face_spacing;
    w.kind.resize(w.regions.size());
    w.covered_vertex.assign(mesh.vertices.size(), 0);
    for (std::size_t k = 0; k < w.regions.size(); ++k) {
      const MeshRegion& r = w.regions[k];
      const Vec2 extent = r.hi - r.lo;
      // A rectangle gets a lattice if it is long or large (a flange's 2 x 0.02 m side: yes; a
      // 3 mm facet of a curved mesh: no); other faces only if large both ways.
      const bool rect_sized = extent.maxCoeff() >= params_.face_spacing || r.area >= large * large;
      w.kind[k] = !r.rects.empty() && rect_sized ? RegionKind::kRect
                  : !r.loops.empty() && extent.minCoeff() >= large && r.area >= large * large
                      ? RegionKind::kPolygon
                      : RegionKind::kSmall;
      if (w.kind[k] == RegionKind::kSmall) continue;
      for (const std::uint32_t t : r.triangles) {
        for (const std::uint32_t v : mesh.triangles[t]) w.covered_vertex[v] = 1;
      }
    }
    w.vertex_caps.resize(mesh.vertices.size());
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      w.vertex_caps[v] = vertex_cap(mesh, w.topo, v, vertex_normal(mesh, w.topo, v));
    }
  }

  void place_faces(std::size_t m) {
    MeshWork& w = work_[m];
    const TriangleMesh& mesh = w.solid->mesh;
    std::vector<std::uint32_t> ids;
    for (std::size_t k = 0; k < w.regions.size(); ++k) {
      const MeshRegion& r = w.regions[k];
      if (w.kind[k] == RegionKind::kRect) {
        for (const RegionRect& rect : r.rects) {
          place_lattice(merger_, r.point(rect.a0, rect.b0), r.u, r.v, rect.a1 - rect.a0,
                        rect.b1 - rect.b0, params_.lattice, ids);
        }
      } else if (w.kind[k] == RegionKind::kPolygon) {
        place_polygon(mesh, r, params_, merger_);
      }
    }
    // Sharp vertices off those faces carry their own centre (the vertex rule).
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      const NormalCap& cap = w.vertex_caps[v];
      const bool used = w.topo.vertex_start[v + 1] > w.topo.vertex_start[v];
      if (used && !w.covered_vertex[v] && (!cap.valid || cap.sin_theta > kSharpSin)) {
        merger_.add(mesh.vertices[v], true);
      }
    }
  }

  // One progress line (printf-style format) when the caller asked for them.
  template <typename... Args>
  void say(const char* format, Args... args) const {
    if (!params_.progress) return;
    char line[256];
    std::snprintf(line, sizeof line, format, args...);
    params_.progress(line);
  }
  static double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  void make_grid() {
    Vec3 lo = Vec3::Constant(kInf), hi = -lo;
    for (const MeshWork& w : work_) {
      const auto [a, b] = mesh_bounds(w.solid->mesh);
      lo = lo.cwiseMin(a);
      hi = hi.cwiseMax(b);
    }
    const double reach = bounds_.reach();
    grid_.emplace(lo - Vec3::Constant(reach), hi + Vec3::Constant(reach), reach);
    for (std::size_t i = 0; i < spheres_.size(); ++i) grid_->insert(spheres_.center(i));
  }

  // Adds p unless a centre lies within `radius` (Poisson-disk sampling of candidates).
  void offer(const Vec3& p, double radius) {
    scratch_.clear();
    grid_->gather(p, radius, scratch_);
    if (!scratch_.empty()) return;
    add_centre(p);
  }
  void add_centre(const Vec3& p) {
    spheres_.add(p);
    grid_->insert(spheres_.center(spheres_.size() - 1));  // measured as stored (float)
  }

  // Sharp edges and small faces (curved or finely faceted parts): Poisson-disk samples.
  void place_rest(std::size_t m) {
    MeshWork& w = work_[m];
    const TriangleMesh& mesh = w.solid->mesh;
    const double edge_radius = 0.9 * params_.face_covering;
    const double face_radius = 0.95 * params_.face_covering;
    auto on_large = [&](std::uint32_t t) { return w.kind[w.region_of[t]] != RegionKind::kSmall; };
    for (std::size_t e = 0; e < w.topo.edges.size(); ++e) {
      bool large = false;
      for (std::uint32_t i = w.topo.edge_start[e]; i < w.topo.edge_start[e + 1]; ++i) {
        large = large || on_large(w.topo.edge_tris[i]);
      }
      if (large) continue;
      const NormalCap cap = edge_cap(mesh, w.topo, e);
      if (cap.valid && cap.sin_theta <= kSharpSin) continue;
      const Vec3& a = mesh.vertices[w.topo.edges[e][0]];
      const Vec3& b = mesh.vertices[w.topo.edges[e][1]];
      const int pieces =
          std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * edge_radius))));
      for (int k = 0; k <= pieces; ++k) offer(a + (double(k) / pieces) * (b - a), edge_radius);
    }
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      if (on_large(static_cast<std::uint32_t>(t))) continue;
      const auto& tri = mesh.triangles[t];
      const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
      const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
      const int n = std::max(1, static_cast<int>(std::ceil(longest / (0.5 * face_radius))));
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; i + j <= n; ++j) {
          offer(a + (double(i) / n) * (b - a) + (double(j) / n) * (c - a), face_radius);
        }
      }
    }
  }

  void make_entries() {
    for (std::size_t m = 0; m < work_.size(); ++m) {
      MeshWork& w = work_[m];
      current_mesh_ = static_cast<std::uint32_t>(m);
      const std::string& name = w.solid->name;
      const TriangleMesh& mesh = w.solid->mesh;
      std::vector<std::uint32_t> region_entry(w.regions.size(), 0);
      const std::uint32_t small_entry =
          new_entry(name + " curved or small faces", ElementType::kTriangle);
      for (std::size_t k = 0; k < w.regions.size(); ++k) {
        const MeshRegion& r = w.regions[k];
        if (w.kind[k] == RegionKind::kSmall) {
          region_entry[k] = small_entry;
          continue;
        }
        const std::string shape = w.kind[k] == RegionKind::kRect
                                      ? std::to_string(r.rects.size()) + " rectangle(s)"
                                      : "polygon";
        region_entry[k] = new_entry(name + " face #" + std::to_string(k) + " (" + shape + ", " +
                                        format_length(r.hi.x() - r.lo.x()) + " x " +
                                        format_length(r.hi.y() - r.lo.y()) + " m, " +
                                        std::to_string(r.triangles.size()) + " triangles)",
                                    ElementType::kTriangle);
      }
      const std::uint32_t edge_entry = new_entry(name + " edges", ElementType::kEdge);
      const std::uint32_t vertex_entry = new_entry(name + " vertices", ElementType::kVertex);
      w.tri_entry.resize(mesh.triangles.size());
      for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        w.tri_entry[t] = region_entry[w.region_of[t]];
      }
      // Edges and vertices inside one face belong to it: they are no edges of the solid.
      w.edge_entry.resize(w.topo.edges.size());
      for (std::size_t e = 0; e < w.topo.edges.size(); ++e) {
        const std::uint32_t s = w.topo.edge_start[e];
        const bool inner = w.topo.edge_degree(e) == 2 &&
                           w.region_of[w.topo.edge_tris[s]] == w.region_of[w.topo.edge_tris[s + 1]];
        w.edge_entry[e] = inner ? region_entry[w.region_of[w.topo.edge_tris[s]]] : edge_entry;
      }
      w.vertex_entry.assign(mesh.vertices.size(), vertex_entry);
      for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
        const std::uint32_t s = w.topo.vertex_start[v], e = w.topo.vertex_start[v + 1];
        if (s == e) continue;
        bool inner = true;
        for (std::uint32_t i = s + 1; i < e && inner; ++i) {
          inner = w.region_of[w.topo.vertex_tris[i]] == w.region_of[w.topo.vertex_tris[s]];
        }
        // A vertex inside one face has all its edges inside it too (else it is on the boundary).
        if (inner) {
          for (std::uint32_t i = s; i < e && inner; ++i) {
            const std::uint32_t t = w.topo.vertex_tris[i];
            for (int k = 0; k < 3; ++k) {
              const std::uint32_t edge = w.topo.tri_edges[t][k];
              const auto& ends = w.topo.edges[edge];
              if ((ends[0] == v || ends[1] == v) && w.edge_entry[edge] == edge_entry) inner = false;
            }
          }
        }
        if (inner) w.vertex_entry[v] = region_entry[w.region_of[w.topo.vertex_tris[s]]];
      }
      w.tri_clear.assign(mesh.triangles.size(), Measured{});
      w.edge_clear.assign(w.topo.edges.size(), Measured{});
      w.vertex_clear.assign(mesh.vertices.size(), Measured{});
    }
  }

  std::uint32_t new_entry(std::string label, ElementType list) {
    Entry entry;
    entry.mesh = current_mesh_;
    entry.label = std::move(label);
    entry.list = list;
    entries_.push_back(std::move(entry));
    return static_cast<std::uint32_t>(entries_.size() - 1);
  }

  // The ball (centre, radius; m, W) that holds the element: a centre can help some point of it
  // only within reach of that ball.
  std::pair<Vec3, double> element_ball(const Element& el) const {
    const MeshWork& w = work_[el.mesh];
    const TriangleMesh& mesh = w.solid->mesh;
    if (el.type == ElementType::kTriangle) {
      const auto& tri = mesh.triangles[el.index];
      const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
      const Vec3 centre = (a + b + c) / 3.0;
      return {centre, std::sqrt(std::max({(a - centre).squaredNorm(), (b - centre).squaredNorm(),
                                          (c - centre).squaredNorm()}))};
    }
    if (el.type == ElementType::kEdge) {
      const Vec3& a = mesh.vertices[w.topo.edges[el.index][0]];
      const Vec3& b = mesh.vertices[w.topo.edges[el.index][1]];
      return {0.5 * (a + b), 0.5 * (b - a).norm()};
    }
    return {mesh.vertices[el.index], 0.0};
  }

  // Measures one element with `upper` the entries' running minima; records its clearance.
  FeatureResult measure(const Element& el, const BoundParams& bounds, std::vector<Vec3>& scratch_,
                        double* upper, double& all) {
    MeshWork& w = work_[el.mesh];
    const TriangleMesh& mesh = w.solid->mesh;
    const auto [centre, radius] = element_ball(el);
    scratch_.clear();
    grid_->gather(centre, bounds.reach() + radius, scratch_);
    FeatureResult result;
    if (el.type == ElementType::kTriangle) {
      const auto& tri = mesh.triangles[el.index];
      const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
      result = measure_triangle(a, b, c, w.topo.normals[el.index], scratch_, bounds,
                                {upper[w.tri_entry[el.index]], all});
      w.tri_clear[el.index] = {result.clearance, result.covering, result.off};
    } else if (el.type == ElementType::kEdge) {
      const Vec3& a = mesh.vertices[w.topo.edges[el.index][0]];
      const Vec3& b = mesh.vertices[w.topo.edges[el.index][1]];
      result = measure_edge(a, b, edge_cap(mesh, w.topo, el.index), scratch_, bounds,
                            {upper[w.edge_entry[el.index]], all});
      w.edge_clear[el.index] = {result.clearance, result.covering, result.off};
    } else {
      const Vec3& p = mesh.vertices[el.index];
      result = measure_vertex(p, w.vertex_caps[el.index], vertex_line(mesh, w.topo, el.index),
                              scratch_, bounds, {upper[w.vertex_entry[el.index]], all});
      w.vertex_clear[el.index] = {result.clearance, result.covering, result.off};
    }
    return result;
  }

  struct Failure {
    double clearance;
    Vec3 point;
    Element element;
  };

  // Measures the elements in parallel. Each fixed chunk starts from the pass's entry minima and
  // keeps its own, so the result does not depend on the threads; the minima merge afterwards.
  std::vector<Failure> measure_all(const std::vector<Element>& elements,
                                   const BoundParams& bounds) {
    constexpr std::size_t kChunk = 2048;
    const std::vector<double> start = uppers_;
    const std::size_t chunks = (elements.size() + kChunk - 1) / kChunk;
    std::vector<std::vector<Failure>> failures(chunks);
    std::vector<std::vector<double>> minima(chunks);
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t k) {
      std::vector<Vec3> scratch;
      std::vector<double> upper = start;
      double all = *std::min_element(start.begin(), start.end());
      for (std::size_t i = k * kChunk; i < std::min(elements.size(), (k + 1) * kChunk); ++i) {
        const FeatureResult r = measure(elements[i], bounds, scratch, upper.data(), all);
        if (r.failing) failures[k].push_back({r.clearance, *r.failing, elements[i]});
        for (const Vec3& more : r.more_failing)
          failures[k].push_back({r.clearance, more, elements[i]});
      }
      minima[k] = std::move(upper);
    });
    std::vector<Failure> all;
    for (std::size_t k = 0; k < chunks; ++k) {
      for (std::size_t e = 0; e < uppers_.size(); ++e)
        uppers_[e] = std::min(uppers_[e], minima[k][e]);
      all.insert(all.end(), failures[k].begin(), failures[k].end());
    }
    return all;
  }

  void measure_and_refine() {
    make_entries();
    uppers_.assign(entries_.size(), kInf);
    std::vector<Element> pending;
    for (std::uint32_t m = 0; m < work_.size(); ++m) {
      const MeshWork& w = work_[m];
      for (std::uint32_t t = 0; t < w.tri_clear.size(); ++t)
        pending.push_back({m, t, ElementType::kTriangle});
      for (std::uint32_t e = 0; e < w.edge_clear.size(); ++e)
        pending.push_back({m, e, ElementType::kEdge});
      for (std::uint32_t v = 0; v < w.vertex_clear.size(); ++v) {
        if (w.topo.vertex_start[v + 1] > w.topo.vertex_start[v])
          pending.push_back({m, v, ElementType::kVertex});
      }
    }
    const std::vector<Element> every = pending;
    const std::size_t placed = spheres_.size();
    bool refined = false;
    // Rounds: measure, then put a centre at each failing point not already near a new one.
    const double new_gap = 0.25 * params_.face_covering;
    for (int round = 0; round < kMaxRefineRounds && !pending.empty(); ++round) {
      const auto start = std::chrono::steady_clock::now();
      const std::size_t measured = pending.size(), before = spheres_.size();
      std::vector<Failure> failures = measure_all(pending, bounds_);
      std::stable_sort(failures.begin(), failures.end(), [](const Failure& a, const Failure& b) {
        return a.clearance < b.clearance;
      });
      AddedPoints added(new_gap);
      pending.clear();
      for (const Failure& f : failures) {
        pending.push_back(f.element);
        if (added.near(f.point)) continue;
        add_centre(f.point);
        added.add(f.point);
        refined = true;
      }
      // An element with several failing points: measured once in the next round.
      auto key = [](const Element& e) { return std::tuple(e.mesh, e.type, e.index); };
      std::sort(pending.begin(), pending.end(),
                [&](const Element& a, const Element& b) { return key(a) < key(b); });
      pending.erase(
          std::unique(pending.begin(), pending.end(),
                      [&](const Element& a, const Element& b) { return key(a) == key(b); }),
          pending.end());
      say("mesh certificate round %d: %zu elements measured in %.2f s, %zu below the %.3f mm "
          "target, %zu centres added",
          round + 1, measured, seconds_since(start), pending.size(), 1e3 * bounds_.target,
          spheres_.size() - before);
    }
    // Whatever still fails gets its proven bound (no target): the certificate says so. Once
    // centres were added, the elements within reach of one are measured again against minima
    // sampled on the final set: an element accepted earlier near a minimum that refinement has
    // since raised keeps a valid but loose bound (docs/safety.md section 7). The others saw every
    // centre that can help them when they passed, and keep that bound.
    BoundParams final_bounds = bounds_;
    final_bounds.stop_at_failure = false;
    if (refined) uppers_.assign(entries_.size(), kInf);
    const auto start = std::chrono::steady_clock::now();
    const std::vector<Element> last = refined ? near_added(every, pending, placed) : pending;
    (void)measure_all(last, final_bounds);
    if (!last.empty())
      say("mesh certificate: final measure of %zu elements in %.2f s", last.size(),
          seconds_since(start));
  }

  // The elements of `every` within reach of a centre added since `placed` (as stored, float),
  // together with those of `failing` (last measured with a failure), in the order of `every`.
  std::vector<Element> near_added(const std::vector<Element>& every,
                                  const std::vector<Element>& failing, std::size_t placed) const {
    Vec3 lo = Vec3::Constant(kInf), hi = -lo;
    for (std::size_t i = placed; i < spheres_.size(); ++i) {
      lo = lo.cwiseMin(spheres_.center(i));
      hi = hi.cwiseMax(spheres_.center(i));
    }
    const double reach = bounds_.reach();
    CentreGrid added(lo, hi, reach);
    for (std::size_t i = placed; i < spheres_.size(); ++i) added.insert(spheres_.center(i));
    auto key = [](const Element& e) { return std::tuple(e.mesh, e.type, e.index); };
    std::vector<char> keep(every.size(), 0);
    tbb::parallel_for(std::size_t{0}, every.size(), [&](std::size_t i) {
      std::vector<Vec3> found;
      const auto [centre, radius] = element_ball(every[i]);
      added.gather(centre, reach + radius, found);
      keep[i] = !found.empty() || std::binary_search(failing.begin(), failing.end(), every[i],
                                                     [&](const Element& a, const Element& b) {
                                                       return key(a) < key(b);
                                                     });
    });
    std::vector<Element> out;
    for (std::size_t i = 0; i < every.size(); ++i)
      if (keep[i]) out.push_back(every[i]);
    return out;
  }

  void collect(ElementType type, std::size_t m, const std::vector<Measured>& clear,
               const std::vector<std::uint32_t>& entry_of) {
    const MeshWork& w = work_[m];
    for (std::size_t i = 0; i < clear.size(); ++i) {
      if (type == ElementType::kVertex && w.topo.vertex_start[i + 1] == w.topo.vertex_start[i])
        continue;
      Entry& e = entries_[entry_of[i]];
      ++e.count;
      if (clear[i].clearance < e.clearance) {
        e.clearance = clear[i].clearance;
        e.covering = clear[i].covering;
        e.off = clear[i].off;
        e.worst = i;
        e.worst_type = type;
      }
    }
  }

  void report() {
    for (std::size_t m = 0; m < work_.size(); ++m) {
      collect(ElementType::kTriangle, m, work_[m].tri_clear, work_[m].tri_entry);
      collect(ElementType::kEdge, m, work_[m].edge_clear, work_[m].edge_entry);
      collect(ElementType::kVertex, m, work_[m].vertex_clear, work_[m].vertex_entry);
    }
    // Each entry's covering and offset figures are its worst element's, from its last measure.
    for (Entry& e : entries_) {
      if (e.count == 0) continue;
      static const char* names[] = {"triangle", "edge", "vertex"};
      // The file's surface lies within the reader's rounding of the mesh measured here.
      const MeshSolid& solid = meshes_[e.mesh];
      const double rounding = solid.mesh.file_rounding;
      std::string lowered;
      if (rounding > 0.0) {
        char text[64];
        std::snprintf(text, sizeof text, "; file rounding %.3g mm", 1e3 * rounding);
        lowered = text;
        // The file named (its name only), so that a refusal for its rounding says which.
        if (!solid.source.empty())
          lowered += " in " + std::filesystem::path(solid.source).filename().string();
      }
      FeatureCoverage f{e.label + " (" + std::to_string(e.count) + " elements; worst " +
                            names[static_cast<int>(e.worst_type)] + " #" + std::to_string(e.worst) +
                            lowered + ")",
                        e.covering, e.off, e.clearance - rounding, rounding};
      auto& list = e.list == ElementType::kTriangle ? cert_.faces
                   : e.list == ElementType::kEdge   ? cert_.edges
                                                    : cert_.vertices;
      list.push_back(std::move(f));
    }
  }

  const std::vector<MeshSolid>& meshes_;
  const MeshSpherizeParams& params_;
  CentreMerger& merger_;
  SphereSet& spheres_;
  SafetyCertificate& cert_;
  BoundParams bounds_;
  std::vector<MeshWork> work_;
  std::vector<Entry> entries_;
  std::uint32_t current_mesh_ = 0;
  std::optional<CentreGrid> grid_;
  std::vector<Vec3> scratch_;   // for the serial placement
  std::vector<double> uppers_;  // per entry: smallest sampled clearance so far
};

}  // namespace

void spherize_meshes(const std::vector<MeshSolid>& meshes, const MeshSpherizeParams& params,
                     CentreMerger& merger, SphereSet& spheres, SafetyCertificate& cert) {
  Spherizer(meshes, params, merger, spheres, cert).run();
}

}  // namespace sphereguard::internal

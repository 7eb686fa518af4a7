#include "spherize/mesh_regions.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sphereguard::internal {

namespace {

using Vec2 = Eigen::Vector2d;

// Counting sort of (key, value) pairs into CSR form: start has n + 1 entries.
void build_csr(std::size_t n, const std::vector<std::uint32_t>& keys,
               const std::vector<std::uint32_t>& values, std::vector<std::uint32_t>& start,
               std::vector<std::uint32_t>& items) {
  start.assign(n + 1, 0);
  for (const std::uint32_t k : keys) ++start[k + 1];
  for (std::size_t i = 1; i <= n; ++i) start[i] += start[i - 1];
  items.resize(keys.size());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < keys.size(); ++i) items[fill[keys[i]]++] = values[i];
}

// Boundary loops of a region: its edges with exactly one region triangle, directed as in that
// triangle and chained end to start. Returns false if a chain does not close.
bool boundary_loops(const TriangleMesh& mesh, const MeshTopology& topo,
                    const std::vector<std::uint32_t>& region_of, std::uint32_t id,
                    MeshRegion& region) {
  struct Directed {
    std::uint32_t from, to;
  };
  std::vector<Directed> boundary;
  for (const std::uint32_t t : region.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t e = topo.tri_edges[t][k];
      int inside = 0;
      for (std::uint32_t i = topo.edge_start[e]; i < topo.edge_start[e + 1]; ++i) {
        inside += region_of[topo.edge_tris[i]] == id;
      }
      if (inside == 1) boundary.push_back({mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]});
    }
  }
  std::sort(boundary.begin(), boundary.end(),
            [](const Directed& x, const Directed& y) { return x.from < y.from; });
  std::vector<char> used(boundary.size(), 0);
  auto next_from = [&](std::uint32_t vertex) -> std::size_t {
    auto it = std::lower_bound(boundary.begin(), boundary.end(), vertex,
                               [](const Directed& d, std::uint32_t v) { return d.from < v; });
    for (; it != boundary.end() && it->from == vertex; ++it) {
      const std::size_t i = static_cast<std::size_t>(it - boundary.begin());
      if (!used[i]) return i;
    }
    return boundary.size();
  };
  for (std::size_t first = 0; first < boundary.size(); ++first) {
    if (used[first]) continue;
    std::vector<std::uint32_t> loop;
    std::size_t i = first;
    while (i < boundary.size()) {
      used[i] = 1;
      loop.push_back(boundary[i].from);
      if (boundary[i].to == boundary[first].from) break;
      i = next_from(boundary[i].to);
    }
    if (i >= boundary.size()) return false;  // open chain: a non-manifold region boundary
    region.loops.push_back(std::move(loop));
  }
  return true;
}

// Sorted distinct values, merging values closer than `tol` into their first.
std::vector<double> distinct(std::vector<double> values, double tol) {
  std::sort(values.begin(), values.end());
  std::vector<double> out;
  for (const double x : values) {
    if (out.empty() || x - out.back() > tol) out.push_back(x);
  }
  return out;
}

// Rectangles covering the inside cells of a grid (cell (i, j) spans as[i..i+1] x bs[j..j+1]):
// runs of cells along one axis, merged with equal runs of the next row. `transpose`: runs along b.
std::vector<RegionRect> cell_rectangles(const std::vector<double>& as,
                                        const std::vector<double>& bs,
                                        const std::vector<char>& inside, bool transpose) {
  const std::size_t na = as.size() - 1, nb = bs.size() - 1;
  const std::size_t n_run = transpose ? nb : na, n_row = transpose ? na : nb;
  auto cell = [&](std::size_t run, std::size_t row) {
    return transpose ? inside[run * na + row] : inside[row * na + run];
  };
  auto make = [&](std::size_t r0, std::size_t r1, std::size_t w0, std::size_t w1) {
    // runs [r0, r1) of rows [w0, w1)
    return transpose ? RegionRect{as[w0], as[w1], bs[r0], bs[r1]}
                     : RegionRect{as[r0], as[r1], bs[w0], bs[w1]};
  };
  struct Strip {
    std::size_t r0, r1, w0;
  };
  std::vector<RegionRect> rects;
  std::vector<Strip> open, current;
  for (std::size_t w = 0; w < n_row; ++w) {
    current.clear();
    for (std::size_t r = 0; r < n_run;) {
      if (!cell(r, w)) {
        ++r;
        continue;
      }
      std::size_t k = r + 1;
      while (k < n_run && cell(k, w)) ++k;
      current.push_back({r, k, w});
      r = k;
    }
    // A run continues an open strip with the same extent; the other open strips are finished.
    for (Strip& c : current) {
      for (Strip& o : open) {
        if (o.r0 == c.r0 && o.r1 == c.r1) {
          c.w0 = o.w0;
          o.r0 = o.r1 = SIZE_MAX;
        }
      }
    }
    for (const Strip& o : open) {
      if (o.r0 != SIZE_MAX) rects.push_back(make(o.r0, o.r1, o.w0, w));
    }
    open.swap(current);
  }
  for (const Strip& o : open) rects.push_back(make(o.r0, o.r1, o.w0, n_row));
  return rects;
}

// Exact tiling of a rectilinear region (every boundary edge along u or v) by rectangles: the grid
// of its vertex coordinates, inside cells merged into row strips, strips merged across rows.
void rectangle_tiling(const TriangleMesh& mesh, MeshRegion& region) {
  constexpr double kParallel = 1e-5;  // |sin| of the angle between an edge and u or v
  constexpr double kSnap = 1e-6;      // m: coordinates this close are one grid line
  constexpr std::size_t kMaxCells = 4096;
  std::vector<double> as, bs;
  for (const auto& loop : region.loops) {
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Vec2 p = region.coords(mesh.vertices[loop[i]]);
      const Vec2 d = region.coords(mesh.vertices[loop[(i + 1) % loop.size()]]) - p;
      if (std::abs(d.x()) > kParallel * d.norm() && std::abs(d.y()) > kParallel * d.norm()) return;
      as.push_back(p.x());
      bs.push_back(p.y());
    }
  }
  as = distinct(std::move(as), kSnap);
  bs = distinct(std::move(bs), kSnap);
  if (as.size() < 2 || bs.size() < 2 || (as.size() - 1) * (bs.size() - 1) > kMaxCells) return;
  const std::size_t na = as.size() - 1, nb = bs.size() - 1;
  std::vector<char> inside(na * nb);
  for (std::size_t j = 0; j < nb; ++j) {
    for (std::size_t i = 0; i < na; ++i) {
      inside[j * na + i] =
          region_contains(mesh, region, {0.5 * (as[i] + as[i + 1]), 0.5 * (bs[j] + bs[j + 1])});
    }
  }
  // Both strip directions; the one with fewer rectangles wins (an I-shape: 3, not 5).
  std::vector<RegionRect> rects = cell_rectangles(as, bs, inside, false);
  std::vector<RegionRect> other = cell_rectangles(as, bs, inside, true);
  if (other.size() < rects.size()) rects.swap(other);
  double area = 0.0;
  for (const RegionRect& r : rects) area += (r.a1 - r.a0) * (r.b1 - r.b0);
  if (std::abs(area - region.area) <= 1e-6 * region.area) region.rects = std::move(rects);
}

}  // namespace

MeshTopology build_topology(const TriangleMesh& mesh) {
  MeshTopology topo;
  const std::size_t nt = mesh.triangles.size(), nv = mesh.vertices.size();
  topo.normals.resize(nt);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> half(3 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3& a = mesh.vertices[tri[0]];
    topo.normals[t] = (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a).normalized();
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t p = tri[k], q = tri[(k + 1) % 3];
      const std::uint64_t key = (std::uint64_t{std::min(p, q)} << 32) | std::max(p, q);
      half[3 * t + k] = {key, static_cast<std::uint32_t>(3 * t + k)};
    }
  }
  std::sort(half.begin(), half.end());
  topo.tri_edges.resize(nt);
  std::vector<std::uint32_t> keys, values;
  keys.reserve(half.size());
  values.reserve(half.size());
  for (std::size_t i = 0; i < half.size(); ++i) {
    if (i == 0 || half[i].first != half[i - 1].first) {
      topo.edges.push_back({static_cast<std::uint32_t>(half[i].first >> 32),
                            static_cast<std::uint32_t>(half[i].first & 0xffffffffu)});
    }
    const std::uint32_t e = static_cast<std::uint32_t>(topo.edges.size() - 1);
    topo.tri_edges[half[i].second / 3][half[i].second % 3] = e;
    keys.push_back(e);
    values.push_back(half[i].second / 3);
  }
  build_csr(topo.edges.size(), keys, values, topo.edge_start, topo.edge_tris);
  keys.clear();
  values.clear();
  for (std::size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      keys.push_back(mesh.triangles[t][k]);
      values.push_back(static_cast<std::uint32_t>(t));
    }
  }
  build_csr(nv, keys, values, topo.vertex_start, topo.vertex_tris);
  return topo;
}

NormalCap edge_cap(const TriangleMesh& mesh, const MeshTopology& topo, std::size_t edge) {
  NormalCap cap;
  if (topo.edge_degree(edge) != 2) return cap;
  const Vec3& p0 = mesh.vertices[topo.edges[edge][0]];
  const Vec3 t = (mesh.vertices[topo.edges[edge][1]] - p0).normalized();
  Vec3 u[2];
  for (int i = 0; i < 2; ++i) {
    const auto& tri = mesh.triangles[topo.edge_tris[topo.edge_start[edge] + i]];
    Vec3 opposite = Vec3::Zero();
    for (const std::uint32_t w : tri) {
      if (w != topo.edges[edge][0] && w != topo.edges[edge][1]) opposite = mesh.vertices[w];
    }
    const Vec3 d = opposite - p0;
    u[i] = (d - d.dot(t) * t).normalized();
  }
  // The wedge n . u_i <= 0 has bisector -(u_0 + u_1) and half-angle (pi - angle(u_0, u_1)) / 2,
  // whose sine is |u_0 + u_1| / 2 (exact for unit vectors, stable when they are nearly opposite).
  const Vec3 sum = u[0] + u[1];
  cap.sin_theta = 0.5 * sum.norm();
  if (cap.sin_theta > 0.999 || !std::isfinite(cap.sin_theta)) return cap;  // a fold: no bound
  // The bisector is along u_0 + u_1, which is t x (u_0 - u_1) up to its sign (the bounds use
  // |axis . d|, either sign). That form stays accurate where the edge is nearly flat: there
  // u_0 + u_1 is rounding noise (a 200 m by 2 cm rectangle's diagonal: |sum| ~ 1e-12), and its
  // direction would put the cap across the face instead of along its normal.
  cap.axis = t.cross(u[0] - u[1]).normalized();
  cap.valid = cap.axis.allFinite();
  return cap;
}

VertexLine vertex_line(const TriangleMesh& mesh, const MeshTopology& topo, std::size_t vertex) {
  VertexLine line;
  const Vec3& p = mesh.vertices[vertex];
  double best = 2.0;  // |e_i + e_j|: 0 for exactly opposite directions
  // Pairs of edge directions over the vertex's triangles (each edge appears in two of them; the
  // repeats do not change the minimum).
  for (std::uint32_t i = topo.vertex_start[vertex]; i < topo.vertex_start[vertex + 1]; ++i) {
    for (const std::uint32_t a : mesh.triangles[topo.vertex_tris[i]]) {
      if (a == vertex) continue;
      const Vec3 ea = (mesh.vertices[a] - p).normalized();
      for (std::uint32_t j = i + 1; j < topo.vertex_start[vertex + 1]; ++j) {
        for (const std::uint32_t b : mesh.triangles[topo.vertex_tris[j]]) {
          if (b == vertex || b == a) continue;
          const Vec3 eb = (mesh.vertices[b] - p).normalized();
          const double gap = (ea + eb).norm();
          if (gap < best) best = gap, line.t = (ea - eb).normalized();
        }
      }
    }
  }
  // With 2 alpha the deviation from opposite: 1 - cos(2 alpha) = |e_i + e_j|^2 / 2.
  const double one_minus = 0.5 * best * best;
  if (one_minus > 1e-3) return line;
  line.slack = std::sqrt(one_minus / (2.0 - one_minus));
  line.valid = line.t.allFinite();
  return line;
}

Vec3 vertex_normal(const TriangleMesh& mesh, const MeshTopology& topo, std::size_t vertex) {
  Vec3 sum = Vec3::Zero();
  for (std::uint32_t i = topo.vertex_start[vertex]; i < topo.vertex_start[vertex + 1]; ++i) {
    const auto& tri = mesh.triangles[topo.vertex_tris[i]];
    const Vec3& a = mesh.vertices[tri[0]];
    sum += (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a);
  }
  const double n = sum.norm();
  return n > 0.0 ? Vec3(sum / n) : Vec3::Zero();
}

NormalCap vertex_cap(const TriangleMesh& mesh, const MeshTopology& topo, std::size_t vertex,
                     const Vec3& axis) {
  NormalCap cap;
  if (!(axis.squaredNorm() > 0.5)) return cap;
  const Vec3 x = axis.unitOrthogonal(), y = axis.cross(x);
  const Vec3& p = mesh.vertices[vertex];
  double tan_beta = 0.0;
  double angles[64];
  std::vector<double> many;
  std::size_t count = 0;
  for (std::uint32_t i = topo.vertex_start[vertex]; i < topo.vertex_start[vertex + 1]; ++i) {
    for (const std::uint32_t w : mesh.triangles[topo.vertex_tris[i]]) {
      if (w == vertex) continue;
      const Vec3 e = mesh.vertices[w] - p;
      const double along = e.dot(axis);
      const Vec3 flat = e - along * axis;
      const double flat_norm = flat.norm();
      if (!(flat_norm > 1e-12 * e.norm())) return cap;  // an edge along the axis
      tan_beta = std::max(tan_beta, std::abs(along) / flat_norm);
      const double angle = std::atan2(flat.dot(y), flat.dot(x));
      if (count < 64) {
        angles[count] = angle;
      } else {
        if (many.empty()) many.assign(angles, angles + 64);
        many.push_back(angle);
      }
      ++count;
    }
  }
  double* begin = many.empty() ? angles : many.data();
  if (count < 2) return cap;
  std::sort(begin, begin + count);
  double gap = begin[0] + 2.0 * M_PI - begin[count - 1];
  for (std::size_t i = 1; i < count; ++i) gap = std::max(gap, begin[i] - begin[i - 1]);
  if (!(gap < M_PI - 1e-9)) return cap;  // the edges leave a half-plane free: no bound
  const double tan_theta = tan_beta / std::cos(0.5 * gap);
  cap.axis = axis;
  cap.sin_theta = tan_theta / std::sqrt(1.0 + tan_theta * tan_theta);
  cap.valid = std::isfinite(cap.sin_theta);
  return cap;
}

std::vector<MeshRegion> coplanar_regions(const TriangleMesh& mesh, const MeshTopology& topo,
                                         const RegionTolerance& tolerance,
                                         std::vector<std::uint32_t>& region_of) {
  constexpr std::uint32_t kNone = UINT32_MAX;
  const std::size_t nt = mesh.triangles.size();
  region_of.assign(nt, kNone);
  std::vector<MeshRegion> regions;
  std::vector<std::uint32_t> stack;
  const double cos_tol = std::cos(tolerance.angle);
  for (std::size_t seed = 0; seed < nt; ++seed) {
    if (region_of[seed] != kNone) continue;
    const std::uint32_t id = static_cast<std::uint32_t>(regions.size());
    MeshRegion region;
    const Vec3 n0 = topo.normals[seed];
    const double d0 = n0.dot(mesh.vertices[mesh.triangles[seed][0]]);
    auto joins = [&](std::uint32_t t) {
      if (topo.normals[t].dot(n0) < cos_tol) return false;
      for (const std::uint32_t w : mesh.triangles[t]) {
        if (std::abs(n0.dot(mesh.vertices[w]) - d0) > tolerance.offset) return false;
      }
      return true;
    };
    region_of[seed] = id;
    stack.assign(1, static_cast<std::uint32_t>(seed));
    Vec3 weighted = Vec3::Zero(), centroid = Vec3::Zero();
    while (!stack.empty()) {
      const std::uint32_t t = stack.back();
      stack.pop_back();
      region.triangles.push_back(t);
      const auto& tri = mesh.triangles[t];
      const Vec3 cross = (mesh.vertices[tri[1]] - mesh.vertices[tri[0]])
                             .cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
      weighted += cross;
      centroid += cross.norm() / 3.0 *
                  (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]);
      region.area += 0.5 * cross.norm();
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t e = topo.tri_edges[t][k];
        for (std::uint32_t i = topo.edge_start[e]; i < topo.edge_start[e + 1]; ++i) {
          const std::uint32_t other = topo.edge_tris[i];
          if (region_of[other] == kNone && joins(other)) {
            region_of[other] = id;
            stack.push_back(other);
          }
        }
      }
    }
    region.normal = weighted.normalized();
    region.offset = region.normal.dot(centroid / (2.0 * region.area));
    // Bounds in a provisional frame decide whether the region is worth its loops.
    region.u = region.normal.unitOrthogonal();
    region.v = region.normal.cross(region.u);
    Vec3 lo3 = Vec3::Constant(INFINITY), hi3 = -lo3;
    for (const std::uint32_t t : region.triangles) {
      for (const std::uint32_t w : mesh.triangles[t]) {
        lo3 = lo3.cwiseMin(mesh.vertices[w]);
        hi3 = hi3.cwiseMax(mesh.vertices[w]);
      }
    }
    const bool tiny = (hi3 - lo3).maxCoeff() < tolerance.min_extent;
    if (!tiny && !boundary_loops(mesh, topo, region_of, id, region)) region.loops.clear();
    // Frame: u along the longest boundary edge (the rectangle tiling needs edge-aligned axes).
    double longest = -1.0;
    for (const auto& loop : region.loops) {
      for (std::size_t i = 0; i < loop.size(); ++i) {
        const Vec3 d = mesh.vertices[loop[(i + 1) % loop.size()]] - mesh.vertices[loop[i]];
        const Vec3 flat = d - d.dot(region.normal) * region.normal;
        if (flat.norm() > longest) longest = flat.norm(), region.u = flat.normalized();
      }
    }
    region.v = region.normal.cross(region.u);
    region.lo = Eigen::Vector2d::Constant(INFINITY);
    region.hi = -region.lo;
    for (const std::uint32_t t : region.triangles) {
      for (const std::uint32_t w : mesh.triangles[t]) {
        const Vec2 c = region.coords(mesh.vertices[w]);
        region.lo = region.lo.cwiseMin(c);
        region.hi = region.hi.cwiseMax(c);
      }
    }
    if (!region.loops.empty()) rectangle_tiling(mesh, region);
    regions.push_back(std::move(region));
  }
  return regions;
}

bool region_contains(const TriangleMesh& mesh, const MeshRegion& region, const Vec2& p) {
  bool inside = false;
  for (const auto& loop : region.loops) {
    for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
      const Vec2 a = region.coords(mesh.vertices[loop[i]]);
      const Vec2 b = region.coords(mesh.vertices[loop[j]]);
      if ((a.y() > p.y()) != (b.y() > p.y()) &&
          p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
        inside = !inside;
      }
    }
  }
  return inside;
}

}  // namespace sphereguard::internal

#include "sphereguard/surface/virtual_surface.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

// Samples farther than R + 2 h from every centre keep this value: they are outside. No edge with
// a sign change reaches one, since f is 1-Lipschitz and the longest cell edge is sqrt(3) h < 2 h.
constexpr float kFar = std::numeric_limits<float>::infinity();
constexpr std::uint32_t kNoVertex = std::numeric_limits<std::uint32_t>::max();

// Cube corners are 3-bit codes: bit 0 = +x, bit 1 = +y, bit 2 = +z. The 6 tetrahedra share the
// main diagonal 0 -> 7; each walks from corner 0 to corner 7 along the axes in one order, so every
// tetrahedron edge joins a corner to a superset corner and the split matches across cube faces.
constexpr int kAxisOrders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                   {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

struct Tetrahedra {
  int corners[6][4];
};

constexpr Tetrahedra make_tetrahedra() {
  Tetrahedra t{};
  for (int n = 0; n < 6; ++n) {
    int code = 0;
    t.corners[n][0] = 0;
    for (int step = 0; step < 3; ++step) {
      code |= 1 << kAxisOrders[n][step];
      t.corners[n][step + 1] = code;
    }
  }
  return t;
}

constexpr Tetrahedra kTets = make_tetrahedra();

constexpr int bit(int code, int axis) {
  return (code >> axis) & 1;
}

// Sign of det(b - a, c - a, d - a) for cube corner codes (integer, exact): > 0 when (a, b, c, d)
// is positively oriented.
int orientation(int a, int b, int c, int d) {
  int m[3][3];
  for (int axis = 0; axis < 3; ++axis) {
    m[0][axis] = bit(b, axis) - bit(a, axis);
    m[1][axis] = bit(c, axis) - bit(a, axis);
    m[2][axis] = bit(d, axis) - bit(a, axis);
  }
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

// Marching tetrahedra over a grid streamed one z layer at a time. Only two layers of samples and
// the vertex ids of the edges that start on them are held.
class Extractor {
 public:
  Extractor(const SphereSet& spheres, const VirtualSurfaceGrid& grid,
            const VirtualSurfaceOptions& options)
      : spheres_(spheres),
        grid_(grid),
        options_(options),
        nx_(grid.samples[0]),
        ny_(grid.samples[1]),
        nz_(grid.samples[2]),
        layer_size_(static_cast<std::size_t>(nx_ * ny_)) {}

  TriangleMesh run() {
    bucket_spheres();
    std::vector<float> field[2] = {std::vector<float>(layer_size_),
                                   std::vector<float>(layer_size_)};
    // Vertex ids of the edges starting at a sample: in-plane ones (+x, +y, +x+y) per layer, and
    // the 4 edges with a +z step for the lower layer only.
    std::vector<std::uint32_t> planar[2] = {std::vector<std::uint32_t>(3 * layer_size_),
                                            std::vector<std::uint32_t>(3 * layer_size_)};
    vertical_.assign(4 * layer_size_, kNoVertex);
    std::fill(planar[0].begin(), planar[0].end(), kNoVertex);
    sample_layer(0, field[0]);
    const std::size_t cell_layers = static_cast<std::size_t>(nz_ - 1);
    for (std::int64_t k = 0; k + 1 < nz_; ++k) {
      const int lo = static_cast<int>(k & 1), hi = lo ^ 1;
      sample_layer(k + 1, field[hi]);
      std::fill(planar[hi].begin(), planar[hi].end(), kNoVertex);
      if (k > 0) std::fill(vertical_.begin(), vertical_.end(), kNoVertex);
      field_[0] = field[lo].data();
      field_[1] = field[hi].data();
      planar_[0] = planar[lo].data();
      planar_[1] = planar[hi].data();
      march_layer(k);
      if (options_.progress) options_.progress(static_cast<std::size_t>(k + 1), cell_layers);
    }
    return std::move(mesh_);
  }

 private:
  // Sorts the spheres by the first z layer they reach, so each layer sees only nearby spheres.
  void bucket_spheres() {
    const double reach = spheres_.radius() + 2.0 * grid_.resolution;
    const std::size_t n = spheres_.size();
    first_layer_.resize(n);
    last_layer_.resize(n);
    std::vector<std::size_t> count(static_cast<std::size_t>(nz_) + 1, 0);
    for (std::size_t s = 0; s < n; ++s) {
      const double z = (spheres_.center(s).z() - grid_.origin.z()) / grid_.resolution;
      const double r = reach / grid_.resolution;
      first_layer_[s] =
          std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(z - r)), 0, nz_ - 1);
      last_layer_[s] =
          std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(z + r)), 0, nz_ - 1);
      ++count[static_cast<std::size_t>(first_layer_[s]) + 1];
    }
    for (std::size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
    bucket_start_ = count;
    by_layer_.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
      by_layer_[count[static_cast<std::size_t>(first_layer_[s])]++] = static_cast<std::uint32_t>(s);
    }
  }

  // f at the samples of layer k: each sphere near the layer lowers the samples within R + 2 h.
  void sample_layer(std::int64_t k, std::vector<float>& f) {
    std::fill(f.begin(), f.end(), kFar);
    std::erase_if(active_, [&](std::uint32_t s) { return last_layer_[s] < k; });
    const std::size_t ku = static_cast<std::size_t>(k);
    for (std::size_t b = bucket_start_[ku]; b < bucket_start_[ku + 1]; ++b) {
      active_.push_back(by_layer_[b]);
    }
    const double h = grid_.resolution, R = spheres_.radius();
    const double reach2 = (R + 2.0 * h) * (R + 2.0 * h);
    const double z = grid_.origin.z() + static_cast<double>(k) * h;
    for (const std::uint32_t s : active_) {
      const Vec3 c_W = spheres_.center(s);
      const double cx = c_W.x(), cy = c_W.y(), cz = c_W.z();
      const double dz2 = (z - cz) * (z - cz);
      if (dz2 > reach2) continue;
      const double disk = std::sqrt(reach2 - dz2);
      const auto range = [&](double c, double o, std::int64_t n) {
        const auto a = static_cast<std::int64_t>(std::ceil((c - disk - o) / h));
        const auto b = static_cast<std::int64_t>(std::floor((c + disk - o) / h));
        return std::pair{std::max<std::int64_t>(a, 0), std::min<std::int64_t>(b, n - 1)};
      };
      const auto [i0, i1] = range(cx, grid_.origin.x(), nx_);
      const auto [j0, j1] = range(cy, grid_.origin.y(), ny_);
      for (std::int64_t j = j0; j <= j1; ++j) {
        const double dy = grid_.origin.y() + static_cast<double>(j) * h - cy;
        const double dyz2 = dy * dy + dz2;
        float* row = f.data() + j * nx_;
        for (std::int64_t i = i0; i <= i1; ++i) {
          const double dx = grid_.origin.x() + static_cast<double>(i) * h - cx;
          const double d2 = dx * dx + dyz2;
          if (d2 > reach2) continue;
          row[i] = std::min(row[i], static_cast<float>(std::sqrt(d2) - R));
        }
      }
    }
  }

  void march_layer(std::int64_t k) {
    for (std::int64_t j = 0; j + 1 < ny_; ++j) {
      for (std::int64_t i = 0; i + 1 < nx_; ++i) {
        float v[8];
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          v[c] = value(i, j, c);
          inside |= (v[c] < 0.0f ? 1 : 0) << c;
        }
        if (inside == 0 || inside == 0xff) continue;
        for (const auto& tet : kTets.corners) march_tetrahedron(i, j, k, tet, v, inside);
      }
    }
  }

  float value(std::int64_t i, std::int64_t j, int c) const {
    return field_[bit(c, 2)][(j + bit(c, 1)) * nx_ + i + bit(c, 0)];
  }

  void march_tetrahedron(std::int64_t i, std::int64_t j, std::int64_t k, const int (&tet)[4],
                         const float (&v)[8], int inside_mask) {
    int in[4], out[4], n_in = 0, n_out = 0;
    for (const int c : tet) {
      if ((inside_mask >> c) & 1) {
        in[n_in++] = c;
      } else {
        out[n_out++] = c;
      }
    }
    const auto edge = [&](int a, int b) { return edge_vertex(i, j, k, a, b, v); };
    if (n_in == 1 || n_in == 3) {
      // One corner apart from the other three: one triangle on its three edges. With
      // (a, b, c, d) positively oriented, (ab, ac, ad) faces away from a.
      const int a = n_in == 1 ? in[0] : out[0];
      const int* rest = n_in == 1 ? out : in;
      const int b = rest[0], c = rest[1], d = rest[2];
      const bool away = orientation(a, b, c, d) > 0;
      // Outward means away from a lone inside corner, towards a lone outside one.
      const bool keep = n_in == 1 ? away : !away;
      const std::uint32_t qb = edge(a, b), qc = edge(a, c), qd = edge(a, d);
      add_triangle(qb, keep ? qc : qd, keep ? qd : qc);
    } else if (n_in == 2) {
      // Two inside (a, b), two outside (c, d): a quad on edges ac, ad, bd, bc. That cycle faces
      // from {a, b} to {c, d} when (a, b, c, d) is positively oriented.
      const int a = in[0], b = in[1], c = out[0], d = out[1];
      std::uint32_t q[4] = {edge(a, c), edge(a, d), edge(b, d), edge(b, c)};
      if (orientation(a, b, c, d) < 0) std::swap(q[1], q[3]);
      // Split along the shorter diagonal.
      const auto& p = mesh_.vertices;
      if ((p[q[0]] - p[q[2]]).squaredNorm() <= (p[q[1]] - p[q[3]]).squaredNorm()) {
        add_triangle(q[0], q[1], q[2]);
        add_triangle(q[0], q[2], q[3]);
      } else {
        add_triangle(q[1], q[2], q[3]);
        add_triangle(q[1], q[3], q[0]);
      }
    }
  }

  // The vertex on the edge between cube corners a and b (one a subset of the other), created on
  // first use and shared by every tetrahedron of every cell that holds the edge.
  std::uint32_t edge_vertex(std::int64_t i, std::int64_t j, std::int64_t k, int a, int b,
                            const float (&v)[8]) {
    const int lo = std::min(a, b), hi = std::max(a, b);
    const int dir = lo ^ hi;  // 1..7, a step of +1 along each axis whose bit is set
    assert((lo & dir) == 0);
    const std::int64_t si = i + bit(lo, 0), sj = j + bit(lo, 1);
    const std::size_t sample = static_cast<std::size_t>(sj * nx_ + si);
    std::uint32_t* slot;
    if (bit(dir, 2)) {
      assert(!bit(lo, 2));
      slot = &vertical_[4 * sample + static_cast<std::size_t>(dir - 4)];
    } else {
      slot = &planar_[bit(lo, 2)][3 * sample + static_cast<std::size_t>(dir - 1)];
    }
    if (*slot != kNoVertex) return *slot;
    if (mesh_.vertices.size() >= kNoVertex) {
      throw InputError("virtual surface: more than 2^32 - 1 vertices; raise --resolution");
    }
    const double fa = v[lo], fb = v[hi];
    assert(std::isfinite(fa) && std::isfinite(fb) && (fa < 0.0) != (fb < 0.0));
    const double t = fa / (fa - fb);
    const double h = grid_.resolution;
    const Vec3 p_lo = grid_.origin + h * Vec3(static_cast<double>(si), static_cast<double>(sj),
                                              static_cast<double>(k + bit(lo, 2)));
    const Vec3 step(bit(dir, 0) * h, bit(dir, 1) * h, bit(dir, 2) * h);
    *slot = static_cast<std::uint32_t>(mesh_.vertices.size());
    mesh_.vertices.push_back(p_lo + t * step);
    return *slot;
  }

  void add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    mesh_.triangles.push_back({a, b, c});
  }

  const SphereSet& spheres_;
  const VirtualSurfaceGrid& grid_;
  const VirtualSurfaceOptions& options_;
  const std::int64_t nx_, ny_, nz_;
  const std::size_t layer_size_;

  std::vector<std::int64_t> first_layer_, last_layer_;
  std::vector<std::size_t> bucket_start_;
  std::vector<std::uint32_t> by_layer_, active_;

  const float* field_[2] = {nullptr, nullptr};
  std::uint32_t* planar_[2] = {nullptr, nullptr};
  std::vector<std::uint32_t> vertical_;
  TriangleMesh mesh_;
};

}  // namespace

VirtualSurfaceGrid virtual_surface_grid(const SphereSet& spheres,
                                        const VirtualSurfaceOptions& options) {
  require_positive(options.resolution, "virtual surface resolution (m)");
  VirtualSurfaceGrid grid;
  grid.resolution = options.resolution;
  if (spheres.empty()) return grid;
  const double h = options.resolution;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    const Vec3 c = spheres.center(s);
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  const double pad = spheres.radius() + 2.0 * h;
  lo.array() -= pad;
  hi.array() += pad;
  double count = 1.0;
  std::array<double, 3> n{};
  for (int a = 0; a < 3; ++a) {
    n[a] = std::ceil((hi[a] - lo[a]) / h) + 1.0;
    count *= n[a];
  }
  if (!(count <= static_cast<double>(options.max_samples))) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "virtual surface grid too large: %.0f x %.0f x %.0f = %.3g samples at resolution "
                  "%g m (limit %.3g); raise --resolution",
                  n[0], n[1], n[2], count, h, static_cast<double>(options.max_samples));
    throw InputError(text);
  }
  for (int a = 0; a < 3; ++a) {
    grid.samples[a] = static_cast<std::int64_t>(n[a]);
    // Centre the grid on the padded bounds.
    grid.origin[a] = 0.5 * (lo[a] + hi[a]) - 0.5 * (n[a] - 1.0) * h;
  }
  return grid;
}

TriangleMesh virtual_surface_mesh(const SphereSet& spheres, const VirtualSurfaceOptions& options) {
  const VirtualSurfaceGrid grid = virtual_surface_grid(spheres, options);
  if (spheres.empty()) return {};
  return Extractor(spheres, grid, options).run();
}

}  // namespace sphereguard

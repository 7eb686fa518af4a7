#include "report/mesh_decimate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <vector>

#include <Eigen/Dense>

namespace sphereguard::internal {

namespace {

// The plane quadric sum_k w_k (n_k . p + d_k)^2 as A (symmetric 3x3), b and c: p'Ap + 2b'p + c.
struct Quadric {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Vec3 b = Vec3::Zero();
  double c = 0.0;

  void add_plane(const Vec3& n, double d, double weight) {
    A += weight * n * n.transpose();
    b += weight * d * n;
    c += weight * d * d;
  }
  Quadric& operator+=(const Quadric& o) {
    A += o.A;
    b += o.b;
    c += o.c;
    return *this;
  }
  double error(const Vec3& p) const { return std::max(0.0, p.dot(A * p) + 2.0 * b.dot(p) + c); }
};

struct Candidate {
  double cost;
  std::uint32_t u, v;
  std::uint32_t version_u, version_v;
  bool operator>(const Candidate& o) const { return cost > o.cost; }
};

class Decimator {
 public:
  explicit Decimator(const TriangleMesh& mesh)
      : position_(mesh.vertices),
        triangles_(mesh.triangles),
        quadric_(mesh.vertices.size()),
        vertex_triangles_(mesh.vertices.size()),
        version_(mesh.vertices.size(), 0),
        vertex_alive_(mesh.vertices.size(), 1),
        triangle_alive_(mesh.triangles.size(), 1),
        live_triangles_(mesh.triangles.size()) {
    for (std::uint32_t t = 0; t < triangles_.size(); ++t) {
      const auto& tri = triangles_[t];
      const Vec3 cross = (position_[tri[1]] - position_[tri[0]])
                             .cross(position_[tri[2]] - position_[tri[0]]);
      const double norm = cross.norm();
      for (std::uint32_t k : tri) vertex_triangles_[k].push_back(t);
      if (norm <= 0.0) continue;
      const Vec3 n = cross / norm;
      const double d = -n.dot(position_[tri[0]]);
      for (std::uint32_t k : tri) quadric_[k].add_plane(n, d, 0.5 * norm);
    }
    for (const auto& tri : triangles_) {
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t a = tri[e], b = tri[(e + 1) % 3];
        if (a < b) push(a, b);  // a closed oriented mesh has each edge once as a < b
      }
    }
  }

  void run(std::size_t max_triangles) {
    while (live_triangles_ > max_triangles && !heap_.empty()) {
      const Candidate c = heap_.top();
      heap_.pop();
      if (!vertex_alive_[c.u] || !vertex_alive_[c.v] || version_[c.u] != c.version_u ||
          version_[c.v] != c.version_v) {
        continue;  // stale: an end moved or vanished since this entry was pushed
      }
      collapse(c.u, c.v);
    }
  }

  TriangleMesh result() const {
    TriangleMesh out;
    std::vector<std::uint32_t> remap(position_.size(), std::numeric_limits<std::uint32_t>::max());
    for (std::uint32_t t = 0; t < triangles_.size(); ++t) {
      if (!triangle_alive_[t]) continue;
      std::array<std::uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = triangles_[t][k];
        if (remap[v] == std::numeric_limits<std::uint32_t>::max()) {
          remap[v] = static_cast<std::uint32_t>(out.vertices.size());
          out.vertices.push_back(position_[v]);
        }
        tri[k] = remap[v];
      }
      out.triangles.push_back(tri);
    }
    return out;
  }

 private:
  // Best position for merging u and v, and its quadric error: the quadric's minimiser when it is
  // well defined and near the edge, else the better of the ends and the midpoint.
  std::pair<Vec3, double> best_position(std::uint32_t u, std::uint32_t v) const {
    Quadric q = quadric_[u];
    q += quadric_[v];
    const Vec3 &a = position_[u], &b = position_[v];
    const Vec3 mid = 0.5 * (a + b);
    Vec3 best = mid;
    double cost = q.error(mid);
    for (const Vec3& p : {a, b}) {
      const double e = q.error(p);
      if (e < cost) {
        cost = e;
        best = p;
      }
    }
    Eigen::Matrix3d inverse;
    bool invertible = false;
    const double scale = q.A.cwiseAbs().maxCoeff();
    q.A.computeInverseWithCheck(inverse, invertible, 1e-9 * scale * scale * scale);
    if (invertible) {
      const Vec3 p = -(inverse * q.b);
      const double e = q.error(p);
      if (p.allFinite() && (p - mid).norm() <= (b - a).norm() && e < cost) {
        cost = e;
        best = p;
      }
    }
    return {best, cost};
  }

  void push(std::uint32_t u, std::uint32_t v) {
    heap_.push({best_position(u, v).second, u, v, version_[u], version_[v]});
  }

  void neighbours(std::uint32_t u, std::vector<std::uint32_t>& out) const {
    out.clear();
    for (std::uint32_t t : vertex_triangles_[u]) {
      if (!triangle_alive_[t]) continue;
      for (std::uint32_t w : triangles_[t]) {
        if (w != u && std::find(out.begin(), out.end(), w) == out.end()) out.push_back(w);
      }
    }
  }

  static bool has(const std::array<std::uint32_t, 3>& tri, std::uint32_t v) {
    return tri[0] == v || tri[1] == v || tri[2] == v;
  }

  void collapse(std::uint32_t u, std::uint32_t v) {
    neighbours(u, nu_);
    neighbours(v, nv_);
    int shared = 0;
    for (std::uint32_t t : vertex_triangles_[u]) {
      if (triangle_alive_[t] && has(triangles_[t], v)) ++shared;
    }
    if (shared == 0) return;
    // Link condition: the common neighbours are exactly the apexes of the shared triangles, and
    // nothing is left with fewer than 3 neighbours (a tetrahedron stays a tetrahedron).
    int common = 0;
    for (std::uint32_t w : nu_) {
      if (std::find(nv_.begin(), nv_.end(), w) == nv_.end()) continue;
      ++common;
      neighbours(w, nw_);
      if (nw_.size() <= 3) return;
    }
    if (common != shared) return;
    if (nu_.size() + nv_.size() - 2 - static_cast<std::size_t>(common) < 3) return;

    const auto [p, cost] = best_position(u, v);
    (void)cost;
    // No surviving triangle around u or v may flip (or fold to nearly flat against itself).
    for (std::uint32_t end : {u, v}) {
      for (std::uint32_t t : vertex_triangles_[end]) {
        if (!triangle_alive_[t]) continue;
        const auto& tri = triangles_[t];
        if (has(tri, u) && has(tri, v)) continue;
        std::array<Vec3, 3> before{}, after{};
        for (int k = 0; k < 3; ++k) {
          before[k] = position_[tri[k]];
          after[k] = tri[k] == end ? p : before[k];
        }
        const Vec3 n0 = (before[1] - before[0]).cross(before[2] - before[0]);
        const Vec3 n1 = (after[1] - after[0]).cross(after[2] - after[0]);
        if (n1.dot(n0) <= 0.2 * n0.norm() * n1.norm()) return;
      }
    }

    position_[u] = p;
    quadric_[u] += quadric_[v];
    for (std::uint32_t t : vertex_triangles_[v]) {
      if (!triangle_alive_[t]) continue;
      auto& tri = triangles_[t];
      if (has(tri, u)) {
        triangle_alive_[t] = 0;
        --live_triangles_;
        continue;
      }
      for (auto& k : tri) {
        if (k == v) k = u;
      }
      vertex_triangles_[u].push_back(t);
    }
    vertex_alive_[v] = 0;
    vertex_triangles_[v].clear();
    vertex_triangles_[v].shrink_to_fit();
    auto& list = vertex_triangles_[u];
    list.erase(std::remove_if(list.begin(), list.end(),
                              [this](std::uint32_t t) { return !triangle_alive_[t]; }),
               list.end());
    ++version_[u];
    ++version_[v];
    neighbours(u, nu_);
    for (std::uint32_t w : nu_) push(std::min(u, w), std::max(u, w));
  }

  std::vector<Vec3> position_;
  std::vector<std::array<std::uint32_t, 3>> triangles_;
  std::vector<Quadric> quadric_;
  std::vector<std::vector<std::uint32_t>> vertex_triangles_;
  std::vector<std::uint32_t> version_;
  std::vector<char> vertex_alive_, triangle_alive_;
  std::size_t live_triangles_;
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<Candidate>> heap_;
  std::vector<std::uint32_t> nu_, nv_, nw_;
};

}  // namespace

TriangleMesh decimate_mesh(const TriangleMesh& mesh, std::size_t max_triangles) {
  if (mesh.triangles.size() <= max_triangles) return mesh;
  Decimator decimator(mesh);
  decimator.run(max_triangles);
  return decimator.result();
}

}  // namespace sphereguard::internal

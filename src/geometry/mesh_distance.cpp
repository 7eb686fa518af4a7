// Point-to-mesh distances through a median-split box tree; winding numbers by solid angles
// (Van Oosterom and Strackee's formula for a triangle's solid angle).
#include "sphereguard/geometry/mesh_distance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sphereguard {

namespace {

constexpr std::uint32_t kLeafTriangles = 8;

double box_distance2(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).squaredNorm();
}

}  // namespace

// Ericson's region-based closest point on a triangle (Real-Time Collision Detection, 5.1.5).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

MeshDistance::MeshDistance(TriangleMesh mesh, const std::string& where) : mesh_(std::move(mesh)) {
  validate_mesh(mesh_, where);
  std::tie(lower_, upper_) = mesh_bounds(mesh_);
  const std::size_t n = mesh_.triangles.size();
  order_.resize(n);
  std::vector<Vec3> centroids(n);
  area_prefix_.resize(n);
  double area = 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    order_[t] = static_cast<std::uint32_t>(t);
    const auto& tri = mesh_.triangles[t];
    const Vec3 &a = mesh_.vertices[tri[0]], &b = mesh_.vertices[tri[1]],
               &c = mesh_.vertices[tri[2]];
    centroids[t] = (a + b + c) / 3.0;
    area += 0.5 * (b - a).cross(c - a).norm();
    area_prefix_[t] = area;
  }
  nodes_.reserve(2 * (n / kLeafTriangles + 1));
  build(0, static_cast<std::uint32_t>(n), centroids);
}

std::uint32_t MeshDistance::build(std::uint32_t first, std::uint32_t count,
                                  std::vector<Vec3>& centroids) {
  const auto id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Vec3 clo = lo, chi = hi;
  for (std::uint32_t i = first; i < first + count; ++i) {
    for (const std::uint32_t v : mesh_.triangles[order_[i]]) {
      lo = lo.cwiseMin(mesh_.vertices[v]);
      hi = hi.cwiseMax(mesh_.vertices[v]);
    }
    clo = clo.cwiseMin(centroids[order_[i]]);
    chi = chi.cwiseMax(centroids[order_[i]]);
  }
  nodes_[id].lo = lo;
  nodes_[id].hi = hi;
  if (count <= kLeafTriangles) {
    nodes_[id].first = first;
    nodes_[id].count = count;
    return id;
  }
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const std::uint32_t half = count / 2;
  std::nth_element(
      order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
      [&](std::uint32_t x, std::uint32_t y) { return centroids[x][axis] < centroids[y][axis]; });
  const std::uint32_t left = build(first, half, centroids);
  const std::uint32_t right = build(first + half, count - half, centroids);
  nodes_[id].first = left;
  nodes_[id].right = right;
  return id;
}

double MeshDistance::distance(const Vec3& p, double upper) const {
  double best2 = upper * upper;
  std::uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (box_distance2(p, node.lo, node.hi) >= best2) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const auto& tri = mesh_.triangles[order_[i]];
        const Vec3 q = closest_point_on_triangle(p, mesh_.vertices[tri[0]], mesh_.vertices[tri[1]],
                                                 mesh_.vertices[tri[2]]);
        best2 = std::min(best2, (q - p).squaredNorm());
      }
      continue;
    }
    // Nearer child last, so it is searched first.
    const Node& l = nodes_[node.first];
    const Node& r = nodes_[node.right];
    const bool left_first = box_distance2(p, l.lo, l.hi) <= box_distance2(p, r.lo, r.hi);
    stack[top++] = left_first ? node.right : node.first;
    stack[top++] = left_first ? node.first : node.right;
  }
  return std::min(upper, std::sqrt(best2));
}

double MeshDistance::winding_number(const Vec3& p) const {
  double sum = 0.0;
  for (const auto& tri : mesh_.triangles) {
    const Vec3 a = mesh_.vertices[tri[0]] - p, b = mesh_.vertices[tri[1]] - p,
               c = mesh_.vertices[tri[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(numerator, denominator);
  }
  return sum / (4.0 * std::numbers::pi);
}

Vec3 MeshDistance::surface_point(double u1, double u2, double u3) const {
  const double target = u1 * area_prefix_.back();
  const auto it = std::upper_bound(area_prefix_.begin(), area_prefix_.end(), target);
  const std::size_t t = std::min<std::size_t>(static_cast<std::size_t>(it - area_prefix_.begin()),
                                              area_prefix_.size() - 1);
  const auto& tri = mesh_.triangles[t];
  double s = u2, w = u3;
  if (s + w > 1.0) {  // fold the parallelogram's far half back onto the triangle
    s = 1.0 - s;
    w = 1.0 - w;
  }
  const Vec3& a = mesh_.vertices[tri[0]];
  return a + s * (mesh_.vertices[tri[1]] - a) + w * (mesh_.vertices[tri[2]] - a);
}

}  // namespace sphereguard

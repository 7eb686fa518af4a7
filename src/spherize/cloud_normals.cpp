#include "sphereguard/spherize/cloud_normals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "sphereguard/core/error.hpp"
#include "spherize/point_grid.hpp"

namespace sphereguard {

namespace {

using internal::Cell;
using internal::CellTable;
using internal::GridFrame;
using internal::PointBuckets;

constexpr int kMaxRing = 64;

// The k nearest cloud points to p: {squared distance, index}, nearest first.
void nearest(const PointBuckets& b, std::span<const Eigen::Vector3f> points,
             const Eigen::Vector3f& p, std::size_t k,
             std::vector<std::pair<double, std::uint32_t>>& out) {
  out.clear();
  Cell c;
  const double h = b.frame.cell();
  if (!b.frame.try_cell_of(p, c)) c = {GridFrame::kReach + 2, 0, 0};  // no ring reaches it
  auto visit = [&](const Cell& cell) {
    const std::uint32_t id = b.table.find(GridFrame::key(cell));
    if (id == CellTable::kNone) return;
    for (std::uint32_t s = b.start[id]; s < b.start[id + 1]; ++s) {
      const std::uint32_t i = b.order[s];
      const double d2 = (points[i].cast<double>() - p.cast<double>()).squaredNorm();
      if (out.size() < k) {
        out.emplace_back(d2, i);
        std::push_heap(out.begin(), out.end());
      } else if (d2 < out.front().first) {
        std::pop_heap(out.begin(), out.end());
        out.back() = {d2, i};
        std::push_heap(out.begin(), out.end());
      }
    }
  };
  for (int ring = 0; ring <= kMaxRing; ++ring) {
    for (int dx = -ring; dx <= ring; ++dx)
      for (int dy = -ring; dy <= ring; ++dy)
        for (int dz = -ring; dz <= ring; ++dz) {
          if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != ring) continue;
          const Cell n{c.x + dx, c.y + dy, c.z + dz};
          if (std::abs(n.x) > GridFrame::kReach || std::abs(n.y) > GridFrame::kReach ||
              std::abs(n.z) > GridFrame::kReach)
            continue;
          visit(n);
        }
    // Cells beyond this ring are at least ring * h away from p.
    if (out.size() == k && out.front().first <= (ring * h) * (ring * h)) {
      std::sort_heap(out.begin(), out.end());
      return;
    }
  }
  // Far from the cloud (beyond the rings searched): every point, still exact.
  out.clear();
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    out.emplace_back((points[i].cast<double>() - p.cast<double>()).squaredNorm(), i);
  }
  std::partial_sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(k), out.end());
  out.resize(k);
}

}  // namespace

std::vector<NormalEstimate> estimate_normals(const PointCloudSolid& cloud,
                                             std::span<const Vec3> at_W, int neighbours) {
  if (neighbours < 3) throw InputError("normals: expected at least 3 neighbours");
  std::vector<NormalEstimate> result(at_W.size());
  const std::span<const Eigen::Vector3f> points(cloud.points);
  if (points.size() < 3 || at_W.empty()) return result;
  const bool file_normals = cloud.normals.size() == points.size();
  // Cells holding about k/2 points on a surface: side sqrt(k/2) times the mean spacing.
  Eigen::Vector3d lo = points[0].cast<double>(), hi = lo;
  for (const Eigen::Vector3f& p : points) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  const Eigen::Vector3d e = hi - lo;
  const double area = e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
  // The mean spacing on the bounding box's surface, or along its diagonal for a line of points.
  const double spacing = std::max(std::sqrt(area / static_cast<double>(points.size())),
                                  e.norm() / static_cast<double>(points.size()));
  const double cell = std::max({spacing * std::sqrt(0.5 * neighbours), e.norm() * 1e-6, 1e-9});
  const PointBuckets buckets = internal::bucket_points(points, cell, "cloud normals");
  std::vector<std::pair<double, std::uint32_t>> near;
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(neighbours), points.size());
  for (std::size_t q = 0; q < at_W.size(); ++q) {
    const Eigen::Vector3f at_C = (at_W[q] - cloud.origin_W).cast<float>();
    nearest(buckets, points, at_C, k, near);
    if (near.size() < 3) continue;
    result[q].radius = static_cast<float>(std::sqrt(near.back().first));
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& [d2, i] : near) mean += points[i].cast<double>();
    mean /= static_cast<double>(near.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& [d2, i] : near) {
      const Eigen::Vector3d d = points[i].cast<double>() - mean;
      cov += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d lambda = eig.eigenvalues();  // ascending
    const double trace = lambda.sum();
    // Collinear (or coincident) neighbours fix no plane.
    if (!(trace > 0.0) || lambda(1) <= 1e-12 * trace) continue;
    Eigen::Vector3d n = eig.eigenvectors().col(0).normalized();
    double side = 0.0;
    if (file_normals) {
      for (const auto& [d2, i] : near) side += n.dot(cloud.normals[i].cast<double>());
    }
    if (side == 0.0) side = n.dot(cloud.viewpoint_W - at_W[q]);
    if (side < 0.0) n = -n;
    result[q].normal = n.cast<float>();
    result[q].flatness = static_cast<float>(1.0 - 3.0 * lambda(0) / trace);
  }
  return result;
}

}  // namespace sphereguard

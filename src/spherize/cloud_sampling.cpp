// The sampling-gap estimate: nearest-neighbour distances of a strided sample of the points,
// exact against all points, found with a grid that grows until the 99th percentile is known.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sphereguard/spherize/cloud_spherize.hpp"
#include "spherize/point_grid.hpp"

namespace sphereguard {

namespace {
constexpr std::size_t kSamples = 4096;
constexpr double kQuantile = 0.99;
}  // namespace

double estimate_sampling_gap(std::span<const Eigen::Vector3f> points) {
  using internal::Cell;
  using internal::CellTable;
  using internal::GridFrame;
  const std::size_t n = points.size();
  if (n < 2) return std::numeric_limits<double>::infinity();
  const std::size_t q_count = std::min(n, kSamples);
  std::vector<std::uint32_t> query(q_count);
  for (std::size_t q = 0; q < q_count; ++q) {
    query[q] = static_cast<std::uint32_t>(q * n / q_count);
  }
  Eigen::Vector3d lo = points[0].cast<double>(), hi = lo;
  for (const Eigen::Vector3f& p : points) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  const Eigen::Vector3d extent = hi - lo;
  const double diagonal = extent.norm();
  if (!(diagonal > 0.0)) return std::numeric_limits<double>::infinity();  // all points equal
  // First guess: twice the spacing of n points spread over half the bounding box's surface.
  const double area = extent.x() * extent.y() + extent.y() * extent.z() + extent.z() * extent.x();
  double g = std::max({2.0 * std::sqrt(area / static_cast<double>(n)), 1e-6, diagonal * 1e-6});

  std::vector<double> best(q_count, std::numeric_limits<double>::infinity());  // squared
  std::vector<std::uint32_t> open(q_count);
  for (std::size_t q = 0; q < q_count; ++q) open[q] = static_cast<std::uint32_t>(q);
  const std::size_t rank = static_cast<std::size_t>(std::ceil(kQuantile * q_count)) - 1;
  std::vector<double> resolved;
  while (true) {
    // Each open query registers in the 27 cells around its own; a point within g of it lies there.
    const GridFrame frame(points[0], g);
    CellTable table(open.size() * 27);
    std::vector<std::vector<std::uint32_t>> lists;
    for (std::uint32_t q : open) {
      Cell c;
      if (!frame.try_cell_of(points[query[q]], c)) continue;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            bool inserted = false;
            const std::uint32_t id =
                table.find_or_insert(GridFrame::key({c.x + dx, c.y + dy, c.z + dz}),
                                     static_cast<std::uint32_t>(lists.size()), inserted);
            if (inserted) lists.emplace_back();
            lists[id].push_back(q);
          }
    }
    for (std::size_t i = 0; i < n; ++i) {
      Cell c;
      if (!frame.try_cell_of(points[i], c)) continue;
      const std::uint32_t id = table.find(GridFrame::key(c));
      if (id == CellTable::kNone) continue;
      for (std::uint32_t q : lists[id]) {
        const Eigen::Vector3d d = points[i].cast<double>() - points[query[q]].cast<double>();
        const double d2 = d.squaredNorm();
        if (d2 > 0.0 && d2 < best[q]) best[q] = d2;  // exact duplicates are not neighbours
      }
    }
    std::vector<std::uint32_t> still_open;
    for (std::uint32_t q : open) {
      if (best[q] <= g * g) {
        resolved.push_back(best[q]);
      } else {
        still_open.push_back(q);
      }
    }
    open.swap(still_open);
    // Every open query has its nearest neighbour farther than g, beyond every resolved one.
    if (resolved.size() > rank) {
      std::nth_element(resolved.begin(), resolved.begin() + rank, resolved.end());
      return std::sqrt(resolved[rank]);
    }
    if (g > 2.0 * diagonal) return std::numeric_limits<double>::infinity();  // no neighbours
    g *= 2.0;
  }
}

}  // namespace sphereguard

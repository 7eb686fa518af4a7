#include "spherize/point_grid.hpp"

namespace sphereguard::internal {

PointBuckets bucket_points(std::span<const Eigen::Vector3f> points, double cell, const char* what) {
  PointBuckets b;
  if (points.empty()) return b;
  b.frame = GridFrame(points[0], cell);
  b.table = CellTable(points.size() / 4 + 16);
  std::vector<std::uint32_t> id(points.size());
  std::vector<std::uint32_t> count;
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool inserted = false;
    const std::uint32_t next = static_cast<std::uint32_t>(count.size());
    const std::uint32_t c =
        b.table.find_or_insert(GridFrame::key(b.frame.cell_of(points[i], what)), next, inserted);
    if (inserted) count.push_back(0);
    ++count[c];
    id[i] = c;
  }
  b.start.assign(count.size() + 1, 0);
  for (std::size_t c = 0; c < count.size(); ++c) b.start[c + 1] = b.start[c] + count[c];
  b.order.resize(points.size());
  std::vector<std::uint32_t> fill(b.start.begin(), b.start.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i)
    b.order[fill[id[i]]++] = static_cast<std::uint32_t>(i);
  return b;
}

}  // namespace sphereguard::internal

#include "sphereguard/spherize/scan_regions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <unordered_map>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

// Union-find over point indices, with path halving.
struct Components {
  std::vector<std::uint32_t> parent;
  explicit Components(std::size_t n) : parent(n) {
    std::iota(parent.begin(), parent.end(), std::uint32_t{0});
  }
  std::uint32_t find(std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

// Cells of side >= link over the points (C frame), 21 bits an axis packed into one key.
struct CellGrid {
  Eigen::Vector3f lo;
  double inverse = 1.0;
  std::int64_t key(const Eigen::Vector3f& p, int dx = 0, int dy = 0, int dz = 0) const {
    const auto axis = [&](int k, int d) {
      const double offset = static_cast<double>(p[k]) - static_cast<double>(lo[k]);  // exact
      return static_cast<std::int64_t>(std::floor(offset * inverse)) + d + 1;
    };
    return (axis(0, dx) << 42) | (axis(1, dy) << 21) | axis(2, dz);
  }
};

// The connected components of one cloud's points at distance <= link: a root per point.
std::vector<std::uint32_t> components(const std::vector<Eigen::Vector3f>& points, double link) {
  CellGrid grid{points[0], 1.0};
  Eigen::Vector3f hi = points[0];
  for (const Eigen::Vector3f& p : points) {
    grid.lo = grid.lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = (hi - grid.lo).cast<double>().maxCoeff();
  // Cells a little wider than link (rounding never puts two linked points two cells apart), at
  // most 1e6 of them an axis (keys of 21 bits an axis).
  grid.inverse = 1.0 / (std::max(link, extent / 1e6) * (1.0 + 1e-6));
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells;
  for (std::uint32_t i = 0; i < points.size(); ++i) cells[grid.key(points[i])].push_back(i);
  Components sets(points.size());
  const double link2 = link * link;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    for (int d = 0; d < 27; ++d) {
      const auto found = cells.find(grid.key(points[i], d % 3 - 1, d / 3 % 3 - 1, d / 9 - 1));
      if (found == cells.end()) continue;
      for (const std::uint32_t j : found->second) {
        const double d2 = (points[i].cast<double>() - points[j].cast<double>()).squaredNorm();
        if (j < i && d2 <= link2) sets.join(i, j);
      }
    }
  }
  std::vector<std::uint32_t> root(points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i) root[i] = sets.find(i);
  return root;
}

// The regions of one cloud, largest first.
std::vector<ScanRegion> cloud_regions(const ScanAdditions& a, double link) {
  std::vector<ScanRegion> out;
  if (a.points_C.empty()) return out;
  const std::vector<std::uint32_t> root = components(a.points_C, link);
  std::unordered_map<std::uint32_t, std::size_t> region_of;
  for (std::size_t i = 0; i < root.size(); ++i) {
    const Vec3 p_W = a.origin_W + a.points_C[i].cast<double>();
    const double d = a.distance_to_cad[i];
    const auto [it, added] = region_of.try_emplace(root[i], out.size());
    if (added) out.push_back({a.cloud, 0, p_W, p_W, d, p_W});
    ScanRegion& r = out[it->second];
    ++r.points;
    r.lo_W = r.lo_W.cwiseMin(p_W);
    r.hi_W = r.hi_W.cwiseMax(p_W);
    if (d > r.max_deviation) {
      r.max_deviation = d;
      r.farthest_W = p_W;
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const ScanRegion& x, const ScanRegion& y) {
    return x.points != y.points ? x.points > y.points : x.max_deviation > y.max_deviation;
  });
  return out;
}

}  // namespace

std::vector<ScanRegion> scan_regions(const std::vector<ScanAdditions>& additions, double link) {
  if (!(link > 0.0) || !std::isfinite(link)) {
    throw InputError("scan regions: link distance must be a finite number > 0 (m)");
  }
  std::vector<ScanRegion> out;
  for (const ScanAdditions& a : additions) {
    if (a.distance_to_cad.size() != a.points_C.size()) {
      throw InputError("scan regions: cloud '" + a.cloud + "': one distance a point expected");
    }
    for (ScanRegion& r : cloud_regions(a, link)) out.push_back(std::move(r));
  }
  return out;
}

std::string scan_regions_summary(const std::vector<ScanRegion>& regions) {
  std::string out;
  char line[400];
  for (std::size_t k = 0; k < regions.size(); ++k) {
    const ScanRegion& r = regions[k];
    const Vec3 size = r.hi_W - r.lo_W;
    std::snprintf(line, sizeof line,
                  "scan region %zu (cloud '%s'): %zu points up to %.1f mm off the CAD, %.3f x "
                  "%.3f x %.3f m in x [%.3f, %.3f] y [%.3f, %.3f] z [%.3f, %.3f] m\n",
                  k + 1, r.cloud.c_str(), r.points, 1e3 * r.max_deviation, size.x(), size.y(),
                  size.z(), r.lo_W.x(), r.hi_W.x(), r.lo_W.y(), r.hi_W.y(), r.lo_W.z(), r.hi_W.z());
    out += line;
  }
  return out;
}

}  // namespace sphereguard

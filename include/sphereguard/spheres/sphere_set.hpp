#pragma once
// Equal-radius spheres in structure-of-arrays float storage: the environment model's raw data.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sphereguard/core/huge_page_allocator.hpp"
#include "sphereguard/core/types.hpp"

namespace sphereguard {

/// Spheres of one common radius, centres stored as float SoA in the world frame (m).
class SphereSet {
 public:
  SphereSet() = default;
  /// An empty set whose spheres all have `radius` (m, > 0, finite; else InputError).
  explicit SphereSet(double radius);

  void reserve(std::size_t n);
  /// Appends a sphere centred at p_W (m); InputError on a non-finite coordinate.
  void add(const Vec3& p_W);

  std::size_t size() const noexcept { return x_.size(); }
  bool empty() const noexcept { return x_.empty(); }
  double radius() const noexcept { return radius_; }
  Vec3 center(std::size_t i) const { return Vec3(x_[i], y_[i], z_[i]); }
  const float* x() const noexcept { return x_.data(); }
  const float* y() const noexcept { return y_.data(); }
  const float* z() const noexcept { return z_.data(); }

  /// Reorders the spheres so that new position i holds old sphere order[i].
  void permute(std::span<const std::uint32_t> order);
  /// Bytes held by the centre arrays (capacity, not size).
  std::size_t memory_bytes() const noexcept;

 private:
  using Floats = std::vector<float, HugePageAllocator<float>>;
  double radius_ = 0.0;
  Floats x_, y_, z_;
};

}  // namespace sphereguard

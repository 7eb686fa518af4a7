#pragma once
// Equal-radius spheres in structure-of-arrays float storage: the environment model's raw data.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sphereguard/core/huge_page_allocator.hpp"
#include "sphereguard/core/types.hpp"

namespace sphereguard {

/// Spheres of one common radius. Centres are stored as float SoA offsets p_I in the set's index
/// frame I, whose pose X_WI is the pure translation origin_W (double, m): the world centre is
/// origin_W + double(p_I), exact in double. With the origin near the set, float rounding of the
/// offsets stays at micrometres however far the set is from the world origin (UTM: 6e6 m).
class SphereSet {
 public:
  SphereSet() = default;
  /// An empty set whose spheres all have `radius` (m, > 0, finite; else InputError), with its index
  /// frame at origin_W (m, W; finite; else InputError). Choose an origin near the spheres.
  explicit SphereSet(double radius, const Vec3& origin_W = Vec3::Zero());

  void reserve(std::size_t n);
  /// Appends a sphere centred at p_W (m): stores float(p_W - origin_W), the difference taken in
  /// double. InputError on a non-finite coordinate.
  void add(const Vec3& p_W);
  /// Appends a sphere at the offset p_I (m, frame I), stored as given; InputError if not finite.
  void add_offset(const Eigen::Vector3f& p_I);

  std::size_t size() const noexcept { return x_.size(); }
  bool empty() const noexcept { return x_.empty(); }
  double radius() const noexcept { return radius_; }
  /// Translation of the index frame I in W (m): X_WI = [I | origin_W].
  const Vec3& origin() const noexcept { return origin_W_; }
  /// World centre of sphere i (m, W): origin + the stored float offset, exactly what the queries
  /// and the certificate use.
  Vec3 center(std::size_t i) const {
    return origin_W_ +
           Vec3(static_cast<double>(x_[i]), static_cast<double>(y_[i]), static_cast<double>(z_[i]));
  }
  /// Stored centre offsets p_I (m, index frame I; add origin() for W).
  const float* x() const noexcept { return x_.data(); }
  const float* y() const noexcept { return y_.data(); }
  const float* z() const noexcept { return z_.data(); }
  /// Largest |coordinate| of the stored offsets (m, frame I); 0 for an empty set.
  double max_local_coordinate() const noexcept;

  /// Moves every sphere by t_W (m): the origin moves, the stored offsets stay as they are.
  void translate(const Vec3& t_W) { origin_W_ += t_W; }
  /// Stored offset of a buried sphere (m, frame I, on every axis): far enough that every float
  /// squared distance to it overflows to +inf, so no search finds it.
  static constexpr float kBuried = 1e30f;
  /// Moves sphere i's stored offset to kBuried (a tombstone: LiveIndex removals).
  void bury(std::size_t i) noexcept { x_[i] = y_[i] = z_[i] = kBuried; }
  /// True when sphere i was buried.
  bool buried(std::size_t i) const noexcept { return x_[i] == kBuried; }
  /// Reorders the spheres so that new position i holds old sphere order[i].
  void permute(std::span<const std::uint32_t> order);
  /// Bytes held by the centre arrays (capacity, not size).
  std::size_t memory_bytes() const noexcept;

 private:
  using Floats = std::vector<float, HugePageAllocator<float>>;
  double radius_ = 0.0;
  Vec3 origin_W_ = Vec3::Zero();
  Floats x_, y_, z_;
};

}  // namespace sphereguard

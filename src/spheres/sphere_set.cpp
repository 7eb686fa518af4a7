#include "sphereguard/spheres/sphere_set.hpp"

#include <cassert>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

SphereSet::SphereSet(double radius) : radius_(radius) {
  require_positive(radius, "sphere set radius");
}

void SphereSet::reserve(std::size_t n) {
  x_.reserve(n);
  y_.reserve(n);
  z_.reserve(n);
}

void SphereSet::add(const Vec3& p_W) {
  if (!p_W.allFinite()) {
    for (int k = 0; k < 3; ++k) require_finite(p_W[k], "sphere centre");
  }
  x_.push_back(static_cast<float>(p_W.x()));
  y_.push_back(static_cast<float>(p_W.y()));
  z_.push_back(static_cast<float>(p_W.z()));
}

void SphereSet::permute(std::span<const std::uint32_t> order) {
  assert(order.size() == size());
  auto apply = [&](Floats& values) {
    Floats out(values.size());
    for (std::size_t i = 0; i < order.size(); ++i) out[i] = values[order[i]];
    values.swap(out);
  };
  apply(x_);
  apply(y_);
  apply(z_);
}

std::size_t SphereSet::memory_bytes() const noexcept {
  return (x_.capacity() + y_.capacity() + z_.capacity()) * sizeof(float);
}

}  // namespace sphereguard

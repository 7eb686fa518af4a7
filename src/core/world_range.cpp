#include "sphereguard/core/world_range.hpp"

#include <cmath>
#include <cstdio>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {
std::string format_g6(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}
}  // namespace

void require_world_coordinate(double value, const std::string& what) {
  require_finite(value, what);
  if (!(std::fabs(value) <= kMaxWorldCoordinate)) {
    throw InputError(what + ": " + format_g6(value) +
                     " m is outside the accepted range |x| <= 1e7 m (metres in the world frame; "
                     "a file in millimetres needs scale: 0.001)");
  }
}

void require_world_point(const Vec3& p_W, const std::string& what) {
  static constexpr const char* kAxis[3] = {" x", " y", " z"};
  for (int k = 0; k < 3; ++k) require_world_coordinate(p_W[k], what + kAxis[k]);
}

void require_extent(double size, const std::string& what) {
  require_finite(size, what);
  if (size < 0.0) throw InputError(what + ": expected a size >= 0 m, got " + format_g6(size));
  if (size > kMaxExtent) {
    throw InputError(what + ": " + format_g6(size) +
                     " m is larger than the accepted 10 km (1e4 m) for one item: in "
                     "millimetres? " +
                     format_g6(size) + " mm = " + format_g6(size * 1e-3) + " m (use scale: 0.001)");
  }
}

void require_world_bounds(const Vec3& lo, const Vec3& hi, const std::string& what) {
  require_world_point(lo, what + " lowest corner");
  require_world_point(hi, what + " highest corner");
  static constexpr const char* kAxis[3] = {" x", " y", " z"};
  for (int k = 0; k < 3; ++k) require_extent(hi[k] - lo[k], what + " extent along" + kAxis[k]);
}

void require_angle_deg(double angle_deg, const std::string& what) {
  require_finite(angle_deg, what);
  if (!(std::fabs(angle_deg) <= 360.0)) {
    throw InputError(what + ": " + format_g6(angle_deg) +
                     " deg is outside the accepted range [-360, 360] deg");
  }
}

Vec3 index_origin_of_bounds(const Vec3& lo, const Vec3& hi) {
  if (!(lo.array() <= hi.array()).all()) return Vec3::Zero();
  return (0.5 * (lo + hi)).array().round().matrix();
}

}  // namespace sphereguard

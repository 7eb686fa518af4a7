#include "sphereguard/control/intruder.hpp"

#include <cmath>

#include "sphereguard/core/error.hpp"
#include "sphereguard/core/world_range.hpp"

namespace sphereguard {

void validate_intruder(const Intruder& in) {
  const std::string what = "intruder '" + in.name + "': ";
  if (in.is_box ? !(in.half_extents.array() > 0.0).all() || !in.half_extents.allFinite()
                : !(in.radius > 0.0) || !std::isfinite(in.radius)) {
    throw InputError(
        what + (in.is_box ? "half_extents must be positive (m)" : "radius must be positive (m)"));
  }
  // As one structure item (an intruder that stands still joins the scene): at most 10 km across,
  // on the world's coordinates.
  const double size = in.is_box ? 2.0 * in.half_extents.maxCoeff() : 2.0 * in.radius;
  if (size > kMaxExtent) {
    throw InputError(what + (in.is_box ? "size (2 half_extents) " : "diameter (2 radius) ") +
                     std::to_string(size) + " m: expected at most 1e4 m (10 km)");
  }
  if (in.path.empty() || in.path.size() != in.t_s.size()) {
    throw InputError(what + "path needs at least one point, each with t_s and position");
  }
  for (std::size_t k = 0; k < in.path.size(); ++k) {
    require_world_point(in.path[k], what + "path point " + std::to_string(k + 1) + " position");
    if (!in.path[k].allFinite() || !std::isfinite(in.t_s[k]) ||
        (k > 0 && !(in.t_s[k] > in.t_s[k - 1]))) {
      throw InputError(what + "path point " + std::to_string(k + 1) +
                       ": finite position and t_s increasing along the path expected");
    }
  }
  if (!std::isfinite(in.appears_s)) throw InputError(what + "appears_s must be finite (s)");
}

std::pair<Vec3, Vec3> intruder_state(const Intruder& in, double t) {
  if (t <= in.t_s.front()) return {in.path.front(), Vec3::Zero()};
  for (std::size_t k = 1; k < in.t_s.size(); ++k) {
    if (t <= in.t_s[k]) {
      const Vec3 v = (in.path[k] - in.path[k - 1]) / (in.t_s[k] - in.t_s[k - 1]);
      return {in.path[k - 1] + (t - in.t_s[k - 1]) * v, v};
    }
  }
  return {in.path.back(), Vec3::Zero()};
}

}  // namespace sphereguard

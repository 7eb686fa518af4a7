#include "sphereguard/spherize/spacing.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "sphereguard/core/error.hpp"
#include "sphereguard/core/world_range.hpp"

namespace sphereguard {

Layout parse_layout(const char* text) {
  const std::string value = text;
  if (value == "hex") return Layout::kHex;
  if (value == "square") return Layout::kSquare;
  throw InputError("layout: expected 'hex' or 'square', got '" + value + "'");
}

const char* layout_name(Layout layout) {
  return layout == Layout::kHex ? "hex" : "square";
}

void require_sphere_size(double value, const std::string& what) {
  require_positive(value, what);
  if (value > kMaxExtent) {
    char text[160];
    std::snprintf(text, sizeof text, ": %g m is larger than the accepted 1e4 m (10 km)", value);
    throw InputError(what + text);
  }
}

SpacingRule spacing_rule(double env_radius, double robot_radius, double safety) {
  require_sphere_size(env_radius, "env radius R");
  require_sphere_size(robot_radius, "robot radius r");
  require_sphere_size(safety, "safety distance Ds");
  if (!(env_radius > safety)) {
    throw InputError("env radius R (" + std::to_string(env_radius) +
                     ") must be larger than the safety distance Ds (" + std::to_string(safety) +
                     "): no spacing can guarantee the clearance otherwise");
  }
  SpacingRule rule;
  rule.env_radius = env_radius;
  rule.robot_radius = robot_radius;
  rule.safety = safety;
  const double outer = env_radius + robot_radius;
  const double inner = robot_radius + safety;
  rule.s = std::sqrt(outer * outer - inner * inner);
  rule.line = 2.0 * rule.s;
  rule.square = std::sqrt(2.0) * rule.s;
  rule.hex = std::sqrt(3.0) * rule.s;
  return rule;
}

void require_plausible_radius(double value, const std::string& what,
                              const std::string& how_to_allow) {
  if (!(value > kMaxPlausibleRadius)) return;
  char text[160];
  std::snprintf(text, sizeof text,
                ": %g m is implausible (expected at most %g m): did you mean %.3f m (the value in "
                "millimetres)? ",
                value, kMaxPlausibleRadius, value * 1e-3);
  throw InputError(what + text + how_to_allow);
}

double layout_spacing(const SpacingRule& rule, Layout layout) {
  return layout == Layout::kHex ? rule.hex : rule.square;
}

double guaranteed_clearance(double env_radius, double robot_radius, double covering_radius) {
  const double outer = env_radius + robot_radius;
  const double h2 = outer * outer - covering_radius * covering_radius;
  if (h2 <= 0.0) return -robot_radius;  // the sphere centre can reach the plane itself
  return std::sqrt(h2) - robot_radius;
}

}  // namespace sphereguard

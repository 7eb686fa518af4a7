#pragma once
// JSON and CSV forms of the resolved scene and the environment spheres, for viewers and re-checks.
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "sphereguard/geometry/structure.hpp"
#include "sphereguard/spheres/sphere_set.hpp"
#include "sphereguard/spherize/certificate.hpp"

namespace sphereguard {

/// {"boxes": [{"name", "center", "half_extents", "rotation"}]}; rotation rows map box axes to W.
nlohmann::json structure_to_json(const Structure& structure);

/// {"structure": ..., "env_spheres": {"radius", "safety_distance", "robot_radius", "count"}} (m).
nlohmann::json scene_to_json(const Structure& structure, const SphereSet& spheres,
                             const SafetyCertificate& certificate);

/// CSV with header "x,y,z,r", one sphere a row (m, world frame).
std::string spheres_to_csv(const SphereSet& spheres);

}  // namespace sphereguard

#include "sphereguard/live/live_environment.hpp"

#include <algorithm>
#include <cmath>

#include "sphereguard/core/error.hpp"
#include "spherize/cloud_merge.hpp"

namespace sphereguard {

LiveEnvironment::LiveEnvironment(const SpherizeOptions& options, const Vec3& origin_W,
                                 const LiveIndexOptions& index_options)
    : options_(options), index_(options.env_radius, origin_W, index_options) {
  (void)spacing_rule(options.env_radius, options.robot_radius, options.safety);  // checks them
}

PartId LiveEnvironment::add_structure(const std::string& name, const Structure& structure) {
  if (!structure.clouds.empty())
    throw InputError("live part " + name + ": clouds are merged offline (spherize), not live");
  check_structure_size(structure, options_);
  const SpherizeResult result = internal::spherize_cad(structure, options_, index_.origin());
  return add_certified(name, result.spheres, result.certificate);
}

PartId LiveEnvironment::add_certified(const std::string& name, const SphereSet& spheres,
                                      const SafetyCertificate& certificate) {
  if (certificate.env_radius != options_.env_radius ||
      certificate.robot_radius != options_.robot_radius || certificate.safety != options_.safety ||
      certificate.sphere_count != spheres.size() || spheres.radius() != options_.env_radius) {
    throw InputError("live part " + name +
                     ": its certificate's R, r, Ds or sphere count differ from the environment's");
  }
  const PartId id = index_.add(spheres);
  parts_[id] = LivePart{name, certificate};
  return id;
}

void LiveEnvironment::remove(PartId id) {
  index_.remove(id);
  parts_.erase(id);
}

const LivePart& LiveEnvironment::part(PartId id) const {
  const auto it = parts_.find(id);
  if (it == parts_.end()) throw InputError("live environment: no live part " + std::to_string(id));
  return it->second;
}

double LiveEnvironment::guaranteed_clearance() const noexcept {
  double clearance = options_.env_radius;
  for (const auto& entry : parts_)
    clearance = std::min(clearance, entry.second.certificate.guaranteed_clearance);
  return clearance;
}

bool LiveEnvironment::safe() const noexcept {
  return !parts_.empty() && std::all_of(parts_.begin(), parts_.end(), [](const auto& entry) {
    return entry.second.certificate.safe;
  });
}

}  // namespace sphereguard

#pragma once
// LiveEnvironment: a LiveIndex whose parts each carry the safety certificate of their own spheres
// (docs/safety.md section 9): adding a part certifies only that part.
#include <map>
#include <string>

#include "sphereguard/geometry/structure.hpp"
#include "sphereguard/live/live_index.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard {

/// A part of a LiveEnvironment: its name and the certificate measured on its spheres.
struct LivePart {
  std::string name;
  SafetyCertificate certificate;
};

/// Environment parts (the CAD structure, each scan patch or added object) with one R, r and Ds.
/// A robot sphere of radius >= r outside every part's solid that touches no live sphere is at
/// least guaranteed_clearance() from every live part's surface. Removing a part means its object
/// is gone: removing the spheres of a surface that still exists voids that promise.
class LiveEnvironment {
 public:
  /// Parts are spherized with `options` (R, r, Ds, layout) in the index frame I at origin_W (m).
  LiveEnvironment(const SpherizeOptions& options, const Vec3& origin_W,
                  const LiveIndexOptions& index_options = {});

  /// Spherizes `structure` (boxes and meshes; a structure with clouds is an InputError) in frame I,
  /// certifies its spheres alone and adds them. The part may be unsafe: see safe().
  PartId add_structure(const std::string& name, const Structure& structure);
  /// Adds spheres certified elsewhere: InputError unless the certificate's R, r and Ds are the
  /// options' and it counts the set's spheres.
  PartId add_certified(const std::string& name, const SphereSet& spheres,
                       const SafetyCertificate& certificate);
  /// Removes part `id` (its object is gone); InputError when it is not live.
  void remove(PartId id);

  const LiveIndex& index() const noexcept { return index_; }
  /// Part `id` (InputError when not live).
  const LivePart& part(PartId id) const;
  /// The smallest guaranteed clearance (m) over the live parts; R when there are none.
  double guaranteed_clearance() const noexcept;
  /// True when there is a live part and every live part's certificate is safe.
  bool safe() const noexcept;
  const SpherizeOptions& options() const noexcept { return options_; }

 private:
  SpherizeOptions options_;
  LiveIndex index_;
  std::map<PartId, LivePart> parts_;
};

}  // namespace sphereguard

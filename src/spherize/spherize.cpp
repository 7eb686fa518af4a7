#include "sphereguard/spherize/spherize.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "sphereguard/core/error.hpp"
#include "sphereguard/spherize/coverage.hpp"
#include "sphereguard/spherize/exposed_faces.hpp"
#include "sphereguard/spherize/face_lattice.hpp"

namespace sphereguard {

namespace {

// Centres closer than this are the same centre (shared corners and edges of neighbouring faces).
constexpr double kMergeQuantum = 1e-7;  // m

struct KeyHash {
  std::size_t operator()(const std::array<long long, 3>& k) const noexcept {
    std::size_t h = static_cast<std::size_t>(k[0]) * 73856093u;
    h ^= static_cast<std::size_t>(k[1]) * 19349663u;
    h ^= static_cast<std::size_t>(k[2]) * 83492791u;
    return h;
  }
};

class CentreMerger {
 public:
  explicit CentreMerger(SphereSet& set) : set_(set) {}
  // Adds p (or finds a boundary centre already added at p) and returns its index.
  std::uint32_t add(const Vec3& p, bool shared) {
    if (!shared) return append(p);
    const std::array<long long, 3> key = {std::llround(p.x() / kMergeQuantum),
                                          std::llround(p.y() / kMergeQuantum),
                                          std::llround(p.z() / kMergeQuantum)};
    const auto [it, inserted] = index_.try_emplace(key, 0u);
    if (inserted) it->second = append(p);
    return it->second;
  }

 private:
  std::uint32_t append(const Vec3& p) {
    set_.add(p);
    return static_cast<std::uint32_t>(set_.size() - 1);
  }
  SphereSet& set_;
  std::unordered_map<std::array<long long, 3>, std::uint32_t, KeyHash> index_;
};

}  // namespace

SpherizeResult spherize(const Structure& structure, const SpherizeOptions& options) {
  const SpacingRule rule = spacing_rule(options.env_radius, options.robot_radius, options.safety);
  if (!(options.margin >= 0.0 && options.margin < 0.5)) {
    throw InputError("spherize margin: expected a number in [0, 0.5), got " +
                     std::to_string(options.margin));
  }
  require_finite(options.spacing, "spacing");
  if (options.spacing < 0.0) throw InputError("spacing: expected 0 (automatic) or a positive value");
  const double spacing = options.spacing > 0.0
                             ? options.spacing
                             : layout_spacing(rule, options.layout) * (1.0 - options.margin);
  // Automatic layouts are fitted per face to a covering radius just below s.
  const double covering_target = rule.s * (1.0 - options.margin);
  for (const Box& box : structure.boxes) validate_box(box);

  SpherizeResult result{SphereSet(options.env_radius), {}};
  SafetyCertificate& cert = result.certificate;
  cert.env_radius = options.env_radius;
  cert.robot_radius = options.robot_radius;
  cert.safety = options.safety;
  cert.layout = options.layout;
  cert.spacing = spacing;
  cert.bound_s = rule.s;

  const std::vector<ExposedRect> rects = exposed_rectangles(structure);
  CentreMerger merger(result.spheres);
  std::vector<std::uint32_t> ids;
  for (std::size_t n = 0; n < rects.size(); ++n) {
    const ExposedRect& rect = rects[n];
    const FaceLattice lattice =
        options.spacing > 0.0
            ? make_face_lattice(rect.length_u, rect.length_v, options.layout, spacing)
            : fit_face_lattice(rect.length_u, rect.length_v, options.layout, covering_target);
    ids.resize(lattice.points.size());
    for (std::size_t i = 0; i < lattice.points.size(); ++i) {
      const Eigen::Vector2d& ab = lattice.points[i];
      const bool boundary = ab.x() == 0.0 || ab.x() == rect.length_u || ab.y() == 0.0 ||
                            ab.y() == rect.length_v;
      ids[i] = merger.add(rect.origin + ab.x() * rect.u + ab.y() * rect.v, boundary);
    }
    const std::string label = face_label(structure, rect) + " #" + std::to_string(n);
    measure_rectangle(result.spheres, rect, lattice, ids, label, cert);
  }
  cert.sphere_count = result.spheres.size();
  finalize_certificate(cert);
  return result;
}

}  // namespace sphereguard

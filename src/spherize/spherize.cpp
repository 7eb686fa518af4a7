#include "sphereguard/spherize/spherize.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sphereguard/core/error.hpp"
#include "sphereguard/spherize/coverage.hpp"
#include "sphereguard/spherize/exposed_faces.hpp"
#include "sphereguard/spherize/face_lattice.hpp"
#include "spherize/cloud_merge.hpp"

namespace sphereguard {

namespace {

// Centres closer than this are the same centre (shared corners and edges of neighbouring faces).
constexpr double kMergeQuantum = 1e-7;  // m

// splitmix64's finaliser: quantised lattice coordinates are highly regular, so mix them well.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Merges boundary centres shared by neighbouring faces: an open-addressing table keyed by the
// centre quantised to kMergeQuantum, sized once for the expected number of boundary centres.
class CentreMerger {
 public:
  CentreMerger(SphereSet& set, std::size_t expected_shared) : set_(set) {
    std::size_t capacity = 64;
    while (capacity < 2 * expected_shared) capacity *= 2;
    slots_.assign(capacity, Slot{});
  }
  // Adds p (or finds a boundary centre already added at p) and returns its index.
  std::uint32_t add(const Vec3& p, bool shared) {
    if (!shared) return append(p);
    const Key key = {std::llround(p.x() / kMergeQuantum), std::llround(p.y() / kMergeQuantum),
                     std::llround(p.z() / kMergeQuantum)};
    if (2 * (used_ + 1) > slots_.size()) grow();
    Slot& slot = find(key);
    if (slot.index == kEmpty) {
      slot = {key, append(p)};
      ++used_;
    }
    return slot.index;
  }

 private:
  using Key = std::array<long long, 3>;
  static constexpr std::uint32_t kEmpty = UINT32_MAX;
  struct Slot {
    Key key{};
    std::uint32_t index = kEmpty;
  };

  Slot& find(const Key& key) {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i =
        mix(static_cast<std::uint64_t>(key[0]) ^
            mix(static_cast<std::uint64_t>(key[1]) ^ mix(static_cast<std::uint64_t>(key[2])))) &
        mask;
    while (slots_[i].index != kEmpty && slots_[i].key != key) i = (i + 1) & mask;
    return slots_[i];
  }
  void grow() {
    std::vector<Slot> old(2 * slots_.size());
    old.swap(slots_);
    for (const Slot& slot : old) {
      if (slot.index != kEmpty) find(slot.key) = slot;
    }
  }
  std::uint32_t append(const Vec3& p) {
    set_.add(p);
    return static_cast<std::uint32_t>(set_.size() - 1);
  }
  SphereSet& set_;
  std::vector<Slot> slots_;
  std::size_t used_ = 0;
};

}  // namespace

SpherizeResult spherize(const Structure& structure, const SpherizeOptions& options) {
  if (!structure.clouds.empty()) return internal::spherize_with_clouds(structure, options);
  const SpacingRule rule = spacing_rule(options.env_radius, options.robot_radius, options.safety);
  if (!(options.margin >= 0.0 && options.margin < 0.5)) {
    throw InputError("spherize margin: expected a number in [0, 0.5), got " +
                     std::to_string(options.margin));
  }
  require_finite(options.spacing, "spacing");
  if (options.spacing < 0.0)
    throw InputError("spacing: expected 0 (automatic) or a positive value");
  const double spacing = options.spacing > 0.0
                             ? options.spacing
                             : layout_spacing(rule, options.layout) * (1.0 - options.margin);
  // Automatic layouts are fitted per face to a covering radius just below s.
  const double covering_target = rule.s * (1.0 - options.margin);
  for (const Box& box : structure.boxes) validate_box(box);

  SpherizeResult result{SphereSet(options.env_radius), {}, {}};
  SafetyCertificate& cert = result.certificate;
  cert.env_radius = options.env_radius;
  cert.robot_radius = options.robot_radius;
  cert.safety = options.safety;
  cert.layout = options.layout;
  cert.spacing = spacing;
  cert.bound_s = rule.s;

  const std::vector<ExposedRect> rects = exposed_rectangles(structure);
  // Reserve for the expected count (a lattice cell is about 0.8 spacing^2 for either layout).
  double expected = 0.0, expected_shared = 0.0;
  for (const ExposedRect& rect : rects) {
    const double columns = rect.length_u / spacing + 2.0,
                 rows = rect.length_v / (0.8 * spacing) + 2.0;
    expected += columns * rows;
    expected_shared += 2.0 * (columns + rows);
  }
  result.spheres.reserve(static_cast<std::size_t>(expected));
  CentreMerger merger(result.spheres, static_cast<std::size_t>(expected_shared));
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
      const bool boundary =
          ab.x() == 0.0 || ab.x() == rect.length_u || ab.y() == 0.0 || ab.y() == rect.length_v;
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

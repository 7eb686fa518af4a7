#include "sphereguard/spherize/spherize.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sphereguard/core/error.hpp"
#include "sphereguard/spherize/coverage.hpp"
#include "sphereguard/spherize/exposed_faces.hpp"
#include "sphereguard/spherize/face_lattice.hpp"
#include "spherize/centre_merger.hpp"
#include "spherize/cloud_merge.hpp"
#include "spherize/lattice_placement.hpp"
#include "spherize/mesh_spherize.hpp"
#include "spherize/size_estimate.hpp"

namespace sphereguard {

namespace {

// The nominal face spacing of the options (m): the given one, or the layout's largest safe spacing
// less the margin; InputError for a bad margin or spacing.
double nominal_spacing(const SpacingRule& rule, const SpherizeOptions& options) {
  if (!(options.margin >= 0.0 && options.margin < 0.5)) {
    throw InputError("spherize margin: expected a number in [0, 0.5), got " +
                     std::to_string(options.margin));
  }
  require_finite(options.spacing, "spacing");
  if (options.spacing < 0.0)
    throw InputError("spacing: expected 0 (automatic) or a positive value");
  return options.spacing > 0.0 ? options.spacing
                               : layout_spacing(rule, options.layout) * (1.0 - options.margin);
}

}  // namespace

void check_structure_size(const Structure& structure, const SpherizeOptions& options) {
  const SpacingRule rule = spacing_rule(options.env_radius, options.robot_radius, options.safety);
  internal::check_structure_size(structure, nominal_spacing(rule, options), options.max_spheres);
}

SpherizeResult spherize(const Structure& structure, const SpherizeOptions& options) {
  // Coordinates and the size of the work before any geometry.
  check_structure_size(structure, options);
  if (!structure.clouds.empty()) return internal::spherize_with_clouds(structure, options);
  return internal::spherize_cad(structure, options, index_origin(structure));
}

namespace internal {

SpherizeResult spherize_cad(const Structure& world, const SpherizeOptions& options,
                            const Vec3& origin_W) {
  // Everything is laid out and measured in the set's index frame I (the structure moved by
  // -origin_W), so the double arithmetic of the lattices works on small numbers and a translated
  // structure gives the same offsets; the set is moved to origin_W at the end (exactly: only its
  // origin changes).
  Structure structure = world;
  structure.clouds.clear();
  for (int k = 0; k < 3; ++k) require_finite(origin_W[k], "sphere set origin");
  for (Box& box : structure.boxes) box.center -= origin_W;
  for (MeshSolid& mesh : structure.meshes)
    transform_mesh(mesh.mesh, Mat3::Identity(), -origin_W, 1.0);
  const SpacingRule rule = spacing_rule(options.env_radius, options.robot_radius, options.safety);
  const double spacing = nominal_spacing(rule, options);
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
  internal::CentreMerger merger(result.spheres, static_cast<std::size_t>(expected_shared));
  std::vector<std::uint32_t> ids;
  const internal::LatticeChoice choice{options.layout, options.spacing, covering_target};
  for (std::size_t n = 0; n < rects.size(); ++n) {
    const ExposedRect& rect = rects[n];
    const FaceLattice lattice = internal::place_lattice(merger, rect.origin, rect.u, rect.v,
                                                        rect.length_u, rect.length_v, choice, ids);
    const std::string label = face_label(structure, rect) + " #" + std::to_string(n);
    measure_rectangle(result.spheres, rect, lattice, ids, label, cert);
  }
  if (!structure.meshes.empty()) {
    // The certificate lowers each mesh's clearances by its file rounding (the reader's float
    // coordinates), and the float centres' own rounding (up to sqrt(3) 2^-24 of the largest
    // offset in the set's frame: tens of micrometres on a 1 km beam) lowers what a lattice gives,
    // so an automatic layout is fitted for Ds plus both, where the spheres can still reach it
    // (below R / 2); a given --spacing is kept as it is. Refinement aims at what the lattice
    // gives, less the centres' rounding: the lattice itself passes without added centres.
    double rounding = 0.0, extent = 0.0;
    for (const MeshSolid& solid : structure.meshes) {
      rounding = std::max(rounding, solid.mesh.file_rounding);
      for (const Vec3& v : solid.mesh.vertices) extent = std::max(extent, v.cwiseAbs().maxCoeff());
    }
    const double centre_rounding = std::sqrt(3.0) * 0x1p-24 * extent;
    const double aim = options.safety + rounding + centre_rounding;
    const bool raise =
        options.spacing == 0.0 && aim > options.safety && aim < 0.5 * options.env_radius;
    const SpacingRule mesh_rule =
        raise ? spacing_rule(options.env_radius, options.robot_radius, aim) : rule;
    const double mesh_covering_target = mesh_rule.s * (1.0 - options.margin);
    // Mesh features must reach the clearance that the faces' covering radius gives.
    const double face_covering =
        options.spacing > 0.0
            ? options.spacing / (options.layout == Layout::kHex ? std::sqrt(3.0) : std::sqrt(2.0))
            : mesh_covering_target;
    internal::MeshSpherizeParams params;
    params.lattice = {options.layout, options.spacing, mesh_covering_target};
    params.face_spacing =
        raise ? layout_spacing(mesh_rule, options.layout) * (1.0 - options.margin) : spacing;
    params.face_covering = face_covering;
    params.target_clearance =
        guaranteed_clearance(options.env_radius, options.robot_radius, face_covering) -
        centre_rounding;
    params.progress = options.progress;
    internal::spherize_meshes(structure.meshes, params, merger, result.spheres, cert);
  }
  cert.sphere_count = result.spheres.size();
  finalize_certificate(cert);
  result.spheres.translate(origin_W);
  return result;
}

}  // namespace internal

}  // namespace sphereguard

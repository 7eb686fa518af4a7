#pragma once
// Measures how well a sphere set covers one exposed rectangle, its four edges and its corners.
#include <cstdint>
#include <span>
#include <string>

#include "sphereguard/spheres/sphere_set.hpp"
#include "sphereguard/spherize/certificate.hpp"
#include "sphereguard/spherize/exposed_faces.hpp"
#include "sphereguard/spherize/face_lattice.hpp"

namespace sphereguard {

/// Appends to `cert` the face, edge and vertex coverage of `rect`, measured on the stored (float)
/// centres `ids[i]` of the lattice points. The lattice triangles must tile the rectangle; the
/// measured covering radius is exact for the stored centres (std::logic_error if they do not tile).
void measure_rectangle(const SphereSet& spheres, const ExposedRect& rect,
                       const FaceLattice& lattice, std::span<const std::uint32_t> ids,
                       const std::string& label, SafetyCertificate& cert);

}  // namespace sphereguard

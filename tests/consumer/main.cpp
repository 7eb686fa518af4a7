// Spherizes the default bridge and runs one query: proves the installed library links and works.
#include <cstdio>

#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/spherize/spherize.hpp"

int main() {
  namespace sg = sphereguard;
  const sg::SpherizeResult result = sg::spherize(sg::default_bridge_structure(), {});
  const sg::SphereIndex index(result.spheres);
  const sg::QuerySphere body[1] = {{sg::Vec3(0.0, 0.0, 0.3), 0.1}};
  const double clearance = sg::distance(index, body).min_clearance;
  std::printf("spheres %zu safe %d clearance %.4f\n", index.spheres().size(),
              result.certificate.safe ? 1 : 0, clearance);
  return result.certificate.safe && clearance > 0.0 ? 0 : 1;
}

#pragma once
// The default bridge section of docs/design.md section 7: two I-beams under a deck slab.
#include "sphereguard/geometry/structure.hpp"

namespace sphereguard {

/// Two 2.0 m I-beams (webs at y = +-0.70, bottom at z = 0.50) and the deck z in [1.10, 1.30] (m).
Structure default_bridge_structure();

}  // namespace sphereguard

#include "sphereguard/geometry/bridge.hpp"

namespace sphereguard {

Structure default_bridge_structure() {
  Structure structure;
  for (const double y_web : {-0.70, 0.70}) {
    IBeamSpec beam;
    beam.name = y_web < 0.0 ? "beam_left" : "beam_right";
    beam.bottom_center = Vec3(0.0, y_web, 0.50);
    add_ibeam(structure, beam);  // defaults: 2.0 m long, 0.60 deep, 0.30 wide, tf 0.02, tw 0.012
  }
  PlateSpec deck;
  deck.name = "deck";
  deck.center = Vec3(0.0, 0.0, 1.20);
  deck.size_x = 2.0;
  deck.size_y = 2.4;
  deck.thickness = 0.20;
  add_plate(structure, deck);
  return structure;
}

}  // namespace sphereguard

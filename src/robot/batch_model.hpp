#pragma once
// Engine code: what BatchRobot holds. The block kinematics compute the robot's sphere centres
// (slots 0..k-1) and, for each group of up to kGroupSize consecutive spheres of one link, the
// centre of a bounding sphere that holds them all (slots k..): collide_configurations tests a
// group's bounding sphere first and its members only when it is within reach.
#include <cstdint>
#include <vector>

#include "kinematics/block_kinematics.hpp"

namespace sphereguard::internal {

struct BatchModel {
  static constexpr std::size_t kGroupSize = 8;
  BlockChain chain;
  /// Groups of spheres: group g's bounding centre is slot group_slot[g], its radius (m) holds
  /// every member sphere, members group_member[group_first[g] .. group_first[g + 1]).
  std::vector<std::uint32_t> group_slot, group_first, group_member;
  std::vector<double> group_radius;
  std::vector<int> group_link;  ///< per group: its members' link
};

}  // namespace sphereguard::internal

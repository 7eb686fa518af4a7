#pragma once
// Names of a kinematic chain's link frames, and the named links rigidly fixed to them (URDF links
// hanging off a chain link through fixed joints), so that sphere sources can name links.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace sphereguard {

/// Where a named link sits: rigidly on chain link `link` (0 = base, k = frame after joint k), with
/// its frame A at X_LA in that chain link frame L (m).
struct LinkAttachment {
  int link = 0;
  Eigen::Isometry3d X_LA = Eigen::Isometry3d::Identity();
};

/// The link names of a chain of n joints.
struct LinkFrames {
  std::vector<std::string> chain;  ///< chain[k] names link frame k (k = 0..n)
  /// Every named link rigidly fixed to a chain link, the chain links themselves included (X_LA =
  /// I).
  std::map<std::string, LinkAttachment> attached;

  /// The attachment of the link called `name`, or nullptr if no such link is on the chain.
  const LinkAttachment* find(const std::string& name) const;
  /// "a, b, c": the names a message can offer as the expected ones.
  std::string list() const;
};

/// Names for a chain without its own (a DH table): "base", "link1", ..., "link<n>".
LinkFrames numbered_link_frames(int joints);

}  // namespace sphereguard

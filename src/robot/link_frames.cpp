#include "sphereguard/robot/link_frames.hpp"

namespace sphereguard {

const LinkAttachment* LinkFrames::find(const std::string& name) const {
  const auto it = attached.find(name);
  return it == attached.end() ? nullptr : &it->second;
}

std::string LinkFrames::list() const {
  std::string out;
  for (const auto& [name, attachment] : attached) out += (out.empty() ? "" : ", ") + name;
  return out;
}

LinkFrames numbered_link_frames(int joints) {
  LinkFrames frames;
  for (int k = 0; k <= joints; ++k) {
    const std::string name = k == 0 ? "base" : "link" + std::to_string(k);
    frames.chain.push_back(name);
    frames.attached[name] = {k, Eigen::Isometry3d::Identity()};
  }
  return frames;
}

}  // namespace sphereguard

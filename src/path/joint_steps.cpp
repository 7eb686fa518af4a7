#include "sphereguard/path/joint_steps.hpp"

#include <algorithm>
#include <cstdio>

namespace sphereguard {

Eigen::VectorXd nearest_turns(const RobotModel& model, const Eigen::VectorXd& reference,
                              const Eigen::VectorXd& q) {
  constexpr double kTurn = 2.0 * M_PI;
  Eigen::VectorXd out = q;
  for (int j = 0; j < q.size() && j < model.num_joints(); ++j) {
    const Joint& joint = model.joints[static_cast<std::size_t>(j)];
    if (q[j] < joint.min || q[j] > joint.max || !std::isfinite(reference[j])) continue;
    // |q + 2 pi k - reference| is convex in k: the rounded optimum, clamped to the turns that stay
    // inside the limits, is the nearest one.
    const double k_low = std::ceil((joint.min - q[j]) / kTurn);
    const double k_high = std::floor((joint.max - q[j]) / kTurn);
    const double k = std::clamp(std::round((reference[j] - q[j]) / kTurn), k_low, k_high);
    const double moved = q[j] + kTurn * k;
    if (moved >= joint.min && moved <= joint.max) out[j] = moved;  // rounding at a limit: keep q
  }
  return out;
}

std::vector<JointStepWarning> large_joint_steps(
    const RobotModel& model, const std::vector<std::optional<Eigen::VectorXd>>& configurations,
    double bound, const std::string& noun) {
  std::vector<JointStepWarning> out;
  for (std::size_t s = 0; s + 1 < configurations.size(); ++s) {
    const auto& a = configurations[s];
    const auto& b = configurations[s + 1];
    if (!a || !b) continue;
    for (Eigen::Index j = 0; j < std::min(a->size(), b->size()); ++j) {
      const double step = std::abs((*b)[j] - (*a)[j]);
      if (!(step > bound)) continue;
      JointStepWarning w;
      w.from = static_cast<int>(s);
      w.joint = static_cast<int>(j);
      w.step = step;
      char text[200];
      std::snprintf(text, sizeof text, "%s moves %.1f deg between %s %zu and %zu (bound %.1f deg)",
                    joint_label(model, static_cast<std::size_t>(j)).c_str(), step * 180 / M_PI,
                    noun.c_str(), s + 1, s + 2, bound * 180 / M_PI);
      w.message = text;
      out.push_back(std::move(w));
    }
  }
  return out;
}

}  // namespace sphereguard

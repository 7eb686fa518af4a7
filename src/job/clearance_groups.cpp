#include "sphereguard/job/clearance_groups.hpp"

#include <cmath>
#include <limits>
#include <map>

namespace sphereguard {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string link_name(const BridgeRun& run, int link) {
  const std::vector<std::string>& chain = run.scene.robot.frames.chain;
  if (link >= 0 && static_cast<std::size_t>(link) < chain.size() && !chain[link].empty()) {
    return chain[link];
  }
  return link == 0 ? "base" : "link" + std::to_string(link);
}

// Link k moves when some joint 1..k has a range (min < max).
bool link_moves(const RobotModel& model, int link) {
  for (int j = 0; j < link && j < model.num_joints(); ++j) {
    if (model.joints[j].max > model.joints[j].min) return true;
  }
  return false;
}

}  // namespace

std::vector<SphereLink> sphere_links(const BridgeRun& run) {
  std::map<int, SphereLink> links;
  const std::vector<RobotSphere>& spheres = run.spheres.spheres;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    SphereLink& entry = links[spheres[i].link];
    entry.spheres.push_back(i);
  }
  std::vector<SphereLink> out;
  for (auto& [link, entry] : links) {
    entry.link = link;
    entry.name = link_name(run, link);
    entry.moves = link_moves(run.scene.robot.model, link);
    out.push_back(std::move(entry));
  }
  return out;
}

bool paper_distance_view(const BridgeRun& run) {
  return run.sphere_model == SphereModel::kPaper;
}

std::string distance_column_name(const BridgeRun& run, std::size_t k) {
  const std::size_t n = run.spheres.spheres.size();
  if (k < n) return run.spheres.spheres[k].name;
  return k == n ? "flange" : "nozzle tip";
}

std::vector<ClearanceGroup> clearance_groups(const BridgeRun& run) {
  const std::size_t n = run.spheres.spheres.size();
  std::vector<ClearanceGroup> groups;
  if (paper_distance_view(run)) {
    for (std::size_t k = 0; k < n + 2; ++k) {
      const std::string d = "d" + std::to_string(k + 1);
      groups.push_back({d, d + " " + distance_column_name(run, k), -1, {k}});
    }
    return groups;
  }
  for (const SphereLink& link : sphere_links(run)) {
    if (!link.moves) continue;
    groups.push_back({link.name, link.name + " (" + std::to_string(link.spheres.size()) + ")",
                      link.link, link.spheres});
  }
  groups.push_back({"flange_point", "flange point", -1, {n}});
  groups.push_back({"tip", "nozzle tip", -1, {n + 1}});
  return groups;
}

double group_clearance(const WaypointResult& waypoint, const ClearanceGroup& group,
                       std::size_t* closest) {
  if (!waypoint.solved) return kNaN;
  double best = kNaN;
  for (std::size_t k : group.columns) {
    if (k >= waypoint.distances.size()) continue;
    const double d = waypoint.distances[k];
    if (std::isnan(best) || d < best) {
      best = d;
      if (closest != nullptr) *closest = k;
    }
  }
  return best;
}

double group_min_clearance(const BridgeRun& run, const ClearanceGroup& group,
                           std::size_t* closest) {
  double best = std::numeric_limits<double>::infinity();
  for (const WaypointResult& w : run.track.waypoints) {
    std::size_t column = 0;
    const double d = group_clearance(w, group, &column);
    if (!std::isnan(d) && d < best) {
      best = d;
      if (closest != nullptr) *closest = column;
    }
  }
  return best;
}

}  // namespace sphereguard

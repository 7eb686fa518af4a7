#include "sphereguard/path/swept_index.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "sphereguard/core/error.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard {

namespace {

// Cell coordinate of x (m) for cells of size `cell`.
int cell_of(double x, double cell) {
  return static_cast<int>(std::floor(x / cell));
}

}  // namespace

std::int64_t SweptIndex::key(int x, int y, int z) const {
  // 21 bits a coordinate: +-1e6 cells (+-100 km at 0.1 m), the coordinate rule's range of the
  // robot's reach around the index.
  const auto part = [](int v) { return static_cast<std::int64_t>(v & 0x1FFFFF); };
  return (part(x) << 42) | (part(y) << 21) | part(z);
}

void SweptIndex::insert(const Ball& ball) {
  const auto id = static_cast<std::uint32_t>(balls_.size());
  balls_.push_back(ball);
  const Vec3 lo = ball.center.array() - ball.radius, hi = ball.center.array() + ball.radius;
  for (int x = cell_of(lo.x(), cell_); x <= cell_of(hi.x(), cell_); ++x) {
    for (int y = cell_of(lo.y(), cell_); y <= cell_of(hi.y(), cell_); ++y) {
      for (int z = cell_of(lo.z(), cell_); z <= cell_of(hi.z(), cell_); ++z) {
        cells_[key(x, y, z)].push_back(id);
      }
    }
  }
}

SweptIndex::SweptIndex(const RobotModel& model, const RobotSpheres& spheres,
                       const std::vector<Eigen::VectorXd>& configurations, double piece_length) {
  if (!(piece_length > 0.0) || !std::isfinite(piece_length)) {
    throw InputError("SweptIndex: piece_length must be a positive length (m)");
  }
  const Eigen::MatrixXd lever = sphere_lever_arms(model, spheres);
  KinematicsData data = make_kinematics_data(model);
  std::vector<Vec3> c;
  const auto add_balls = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& reach,
                             int configuration, int segment) {
    forward_kinematics(model, q, data);
    sphere_centres(spheres, data, c);
    for (std::size_t i = 0; i < c.size(); ++i) {
      insert({c[i], spheres.spheres[i].radius + reach[static_cast<Eigen::Index>(i)], configuration,
              segment});
    }
  };
  const Eigen::VectorXd none =
      Eigen::VectorXd::Zero(static_cast<Eigen::Index>(spheres.spheres.size()));
  configurations_ = configurations.size();
  segments_ = configurations.empty() ? 0 : configurations.size() - 1;
  for (std::size_t k = 0; k < configurations.size(); ++k) {
    add_balls(configurations[k], none, static_cast<int>(k), -1);
    if (k + 1 == configurations.size()) break;
    const Eigen::VectorXd dq = (configurations[k + 1] - configurations[k]).cwiseAbs();
    const Eigen::VectorXd reach = lever * dq;  // L_i over the whole segment (m)
    const int pieces = std::max(1, static_cast<int>(std::ceil(reach.maxCoeff() / piece_length)));
    for (int p = 0; p < pieces; ++p) {
      // Over the piece [p, p + 1] / pieces the centre stays within L_i / (2 pieces) of its
      // position at the piece's middle.
      const double t = (p + 0.5) / pieces;
      add_balls(configurations[k] + t * (configurations[k + 1] - configurations[k]),
                reach / (2.0 * pieces), -1, static_cast<int>(k));
    }
  }
}

SweptCandidates SweptIndex::candidates(const std::vector<Vec3>& centres, double radius) const {
  // The added spheres grouped by the cells their boxes overlap: a ball needs testing only against
  // the spheres of the cells it shares with them (both are in every cell they overlap), and a
  // patch's spheres share cells, so each cell's balls are visited once per query.
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> groups;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const Vec3& e = centres[i];
    for (int x = cell_of(e.x() - radius, cell_); x <= cell_of(e.x() + radius, cell_); ++x) {
      for (int y = cell_of(e.y() - radius, cell_); y <= cell_of(e.y() + radius, cell_); ++y) {
        for (int z = cell_of(e.z() - radius, cell_); z <= cell_of(e.z() + radius, cell_); ++z) {
          groups[key(x, y, z)].push_back(static_cast<std::uint32_t>(i));
        }
      }
    }
  }
  std::vector<char> hit_configuration(configurations_, 0), hit_segment(segments_, 0);
  for (const auto& [cell, group] : groups) {
    const auto it = cells_.find(cell);
    if (it == cells_.end()) continue;
    Eigen::AlignedBox3d box;  // the group's spheres, grown by their radius
    for (const std::uint32_t i : group) box.extend(centres[i]);
    for (const std::uint32_t id : it->second) {
      const Ball& b = balls_[id];
      char& hit = b.configuration >= 0
                      ? hit_configuration[static_cast<std::size_t>(b.configuration)]
                      : hit_segment[static_cast<std::size_t>(b.segment)];
      if (hit || box.exteriorDistance(b.center) > b.radius + radius) continue;
      for (const std::uint32_t i : group) {
        if ((b.center - centres[i]).norm() <= b.radius + radius) {
          hit = 1;
          break;
        }
      }
    }
  }
  SweptCandidates out;
  for (std::size_t k = 0; k < hit_configuration.size(); ++k) {
    if (hit_configuration[k]) out.configurations.push_back(static_cast<int>(k));
  }
  for (std::size_t k = 0; k < hit_segment.size(); ++k) {
    if (hit_segment[k]) out.segments.push_back(static_cast<int>(k));
  }
  return out;
}

BrokenMotions recheck_candidates(const PoseProblem& problem,
                                 const std::vector<Eigen::VectorXd>& configurations,
                                 const SweptCandidates& candidates) {
  BrokenMotions out;
  PoseWorkspace ws = make_pose_workspace(problem);
  SegmentWorkspace buffers;
  const Eigen::MatrixXd lever = sphere_lever_arms(problem.model, problem.spheres);
  for (const int k : candidates.configurations) {
    forward_kinematics(problem.model, configurations.at(static_cast<std::size_t>(k)),
                       ws.kinematics);
    set_robot_bodies(problem, ws);
    if (collide(problem.environment, ws.bodies)) out.configurations.push_back(k);
  }
  for (const int k : candidates.segments) {
    const auto a = static_cast<std::size_t>(k);
    if (!certify_segment(problem, lever, configurations.at(a), configurations.at(a + 1), {}, ws,
                         buffers)
             .certified) {
      out.segments.push_back(k);
    }
  }
  return out;
}

}  // namespace sphereguard

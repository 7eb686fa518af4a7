#include "sphereguard/robot/configuration_queries.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "kinematics/block_kinematics.hpp"
#include "query/unchecked_queries.hpp"
#include "robot/batch_model.hpp"
#include "robot/configuration_collider.hpp"
#include "simd/kernels.hpp"
#include "sphereguard/core/error.hpp"

namespace sphereguard {

using internal::BlockScratch;
using internal::kBlockLanes;
static_assert(kBlockLanes == internal::kBlockWidth);

BatchRobot::BatchRobot(const RobotModel& model, const RobotSpheres& spheres) {
  validate_robot_model(model);
  validate_robot_spheres(spheres, model);
  std::vector<int> links;
  std::vector<Vec3> points;
  for (const RobotSphere& s : spheres.spheres) {
    links.push_back(s.link);
    points.push_back(s.center_L);
    radii_.push_back(s.radius);
  }
  model_ = std::make_unique<internal::BatchModel>();
  internal::BatchModel& m = *model_;
  // Groups: runs of up to kGroupSize spheres of one link, in sphere order; a run of one stays
  // ungrouped. The bounding centre is the middle of the members' box, its radius the farthest
  // member surface (rounded up by 1e-9 m).
  m.group_first.push_back(0);
  std::vector<std::uint32_t> ungrouped;
  for (std::size_t i = 0; i < spheres.spheres.size();) {
    std::size_t end = i + 1;
    while (end < spheres.spheres.size() && end - i < internal::BatchModel::kGroupSize &&
           spheres.spheres[end].link == spheres.spheres[i].link)
      ++end;
    if (end - i == 1) {
      ungrouped.push_back(static_cast<std::uint32_t>(i));
    } else {
      Vec3 lo = points[i], hi = points[i];
      for (std::size_t j = i; j < end; ++j) {
        lo = lo.cwiseMin(points[j]);
        hi = hi.cwiseMax(points[j]);
      }
      const Vec3 centre = 0.5 * (lo + hi);
      double radius = 0.0;
      for (std::size_t j = i; j < end; ++j) {
        radius = std::max(radius, (points[j] - centre).norm() + radii_[j]);
        m.group_member.push_back(static_cast<std::uint32_t>(j));
      }
      m.group_slot.push_back(static_cast<std::uint32_t>(links.size()));
      m.group_radius.push_back(radius + 1e-9);
      m.group_link.push_back(spheres.spheres[i].link);
      m.group_first.push_back(static_cast<std::uint32_t>(m.group_member.size()));
      links.push_back(spheres.spheres[i].link);
      points.push_back(centre);
    }
    i = end;
  }
  // The ungrouped spheres as groups of themselves, tested without a bound (group_slot = member).
  for (std::uint32_t i : ungrouped) {
    m.group_slot.push_back(i);
    m.group_radius.push_back(radii_[i]);
    m.group_link.push_back(spheres.spheres[i].link);
    m.group_member.push_back(i);
    m.group_first.push_back(static_cast<std::uint32_t>(m.group_member.size()));
  }
  m.chain = internal::make_block_chain(model, links, points);
}

BatchRobot::~BatchRobot() = default;
BatchRobot::BatchRobot(BatchRobot&&) noexcept = default;
BatchRobot& BatchRobot::operator=(BatchRobot&&) noexcept = default;

int BatchRobot::num_joints() const noexcept {
  return model_->chain.joints;
}

const internal::BlockChain& BatchRobot::chain() const noexcept {
  return model_->chain;
}

double batch_error_bound(const BatchRobot& robot, const Vec3& origin_W) {
  const internal::PlacedChain placed = internal::place_chain(robot.chain(), origin_W);
  double bound = 0.0;
  for (std::size_t i = 0; i < robot.num_spheres(); ++i)
    bound = std::max(bound, placed.error_bound[i]);
  return bound;
}

namespace {

constexpr double kMaxAngle = 1e6;  // rad: the angle reduction stays exact to ~1e-10 rad below it

// The number of configurations in q; InputError unless q is whole configurations of finite angles
// within kMaxAngle (one pass, the detailed message only on failure).
std::size_t validate_configurations(const BatchRobot& robot, std::span<const double> q) {
  const auto n = static_cast<std::size_t>(robot.num_joints());
  if (q.size() % n != 0) {
    throw InputError("configurations: " + std::to_string(q.size()) +
                     " joint values is not a whole number of configurations of " +
                     std::to_string(n) + " joints");
  }
  bool ok = true;
  for (double v : q) ok &= std::abs(v) <= kMaxAngle;  // false for NaN too
  if (!ok) {
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (std::abs(q[i]) <= kMaxAngle) continue;
      const std::string what =
          "configuration " + std::to_string(i / n) + " joint " + std::to_string(i % n + 1);
      require_finite(q[i], what);
      throw InputError(what + ": expected |q| <= 1e6 rad, got " + std::to_string(q[i]));
    }
  }
  return q.size() / n;
}

BlockScratch make_block_scratch(const BatchRobot& robot) {
  BlockScratch scratch;
  scratch.points.resize(robot.chain().slots * 3 * kBlockLanes);
  scratch.r.resize(static_cast<std::size_t>(robot.num_joints()) * kBlockLanes);
  scratch.a.resize(scratch.r.size());
  scratch.b.resize(scratch.r.size());
  scratch.best2.resize(robot.num_spheres());
  scratch.witness.resize(robot.num_spheres());
  return scratch;
}

// Runs fn(first, count, scratch) over the blocks of 8 configurations, on options.threads threads
// (1: the calling thread only).

template <typename Fn>
void for_blocks(const BatchRobot& robot, std::size_t configs, const BatchOptions& options,
                Fn&& fn) {
  const std::size_t blocks = (configs + kBlockLanes - 1) / kBlockLanes;
  auto run = [&](std::size_t begin, std::size_t end) {
    BlockScratch scratch = make_block_scratch(robot);
    for (std::size_t block = begin; block < end; ++block) {
      const std::size_t first = block * kBlockLanes;
      fn(first, std::min<std::size_t>(kBlockLanes, configs - first), scratch);
    }
  };
  if (options.threads == 1 || blocks <= 1) {
    run(0, blocks);
    return;
  }
  const int threads =
      options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  // About four ranges a thread: each makes its scratch once.
  const std::size_t grain =
      std::max<std::size_t>(16, blocks / (4 * static_cast<std::size_t>(threads)));
  auto split = [&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, blocks, grain),
        [&](const tbb::blocked_range<std::size_t>& range) { run(range.begin(), range.end()); });
  };
  // The calling arena when it has the threads asked for (its workers are already running); a new
  // arena of that many threads otherwise.
  if (threads == tbb::this_task_arena::max_concurrency()) {
    split();
  } else {
    tbb::task_arena(threads).execute(split);
  }
}

// The points of configurations first .. first + count - 1 of q into scratch.points.
void compute_block(const BatchRobot& robot, const internal::PlacedChain& placed,
                   std::span<const double> q, std::size_t first, std::size_t count,
                   BlockScratch& scratch) {
  internal::compute_block(robot, placed,
                          q.data() + first * static_cast<std::size_t>(robot.num_joints()), count,
                          scratch);
}

// Point i of lane l in scratch.points.
void lane_point(const BlockScratch& scratch, std::size_t i, std::size_t lane, float* p) {
  for (std::size_t k = 0; k < 3; ++k) p[k] = scratch.points[(i * 3 + k) * kBlockLanes + lane];
}

}  // namespace

std::vector<Vec3> batch_sphere_centres(const BatchRobot& robot, std::span<const double> q,
                                       const BatchOptions& options) {
  const std::size_t configs = validate_configurations(robot, q);
  const internal::BlockChain& chain = robot.chain();
  // Points relative to joint 1's frame: small coordinates, so floats keep them exact to the bound.
  const internal::PlacedChain placed = internal::place_chain(chain, chain.X_WJ0.translation());
  const std::size_t k = robot.num_spheres();
  std::vector<Vec3> out(configs * k);
  for_blocks(robot, configs, options, [&](std::size_t first, std::size_t count, BlockScratch& s) {
    compute_block(robot, placed, q, first, count, s);
    for (std::size_t lane = 0; lane < count; ++lane) {
      for (std::size_t i = 0; i < k; ++i) {
        float p[3];
        lane_point(s, i, lane, p);
        out[(first + lane) * k + i] = placed.origin_W + Vec3(p[0], p[1], p[2]);
      }
    }
  });
  return out;
}

std::vector<std::uint8_t> collide_configurations(const SphereIndex& index, const BatchRobot& robot,
                                                 std::span<const double> q,
                                                 const CollideRequest& request,
                                                 const BatchOptions& options) {
  const std::size_t configs = validate_configurations(robot, q);
  internal::validate_collide_request(request);
  std::vector<std::uint8_t> out(configs, 0);
  if (index.empty() || robot.num_spheres() == 0) return out;
  const internal::ConfigurationCollider collider(index, robot, request);
  for_blocks(robot, configs, options, [&](std::size_t first, std::size_t count, BlockScratch& s) {
    collider.collide_block(q.data() + first * static_cast<std::size_t>(robot.num_joints()), count,
                           s, out.data() + first);
  });
  return out;
}

namespace internal {

void compute_block(const BatchRobot& robot, const PlacedChain& placed, const double* rows,
                   std::size_t count, BlockScratch& scratch) {
  const BlockChain& chain = robot.chain();
  kernels().block_angles(chain, rows, count, scratch.r.data(), scratch.a.data(), scratch.b.data());
  kernels().block_points(chain, placed, scratch.r.data(), scratch.a.data(), scratch.b.data(),
                         scratch.points.data());
}

// Points computed in the index frame I directly; each point's reach widened by the index's float
// rounding allowance and by the kinematics' error bound of that point.
ConfigurationCollider::ConfigurationCollider(const SphereIndex& index, const BatchRobot& robot,
                                             const CollideRequest& request)
    : index_(index), robot_(robot), placed_(place_chain(robot.chain(), index.spheres().origin())) {
  const BatchModel& m = robot.model();
  const double extra = index.radius() + request.padding + request.contact_tolerance;
  reach_.resize(robot.chain().slots);
  reach2_.resize(reach_.size());
  active_.assign(reach_.size(), 1);
  min_steps_.resize(reach_.size());
  auto set_reach = [&](std::size_t slot, double radius) {
    double limit = radius + extra;
    active_[slot] = limit > 0.0 && !index.empty();
    limit = widened_reach(index, limit, placed_.error_bound[slot]);
    reach_[slot] = static_cast<float>(limit);
    reach2_[slot] = static_cast<float>(limit * limit);
    min_steps_[slot] = index.grid().floor_steps_reaching(reach_[slot]);
  };
  for (std::size_t i = 0; i < robot.num_spheres(); ++i) set_reach(i, robot.radii()[i]);
  for (std::size_t g = 0; g < m.group_radius.size(); ++g)
    set_reach(m.group_slot[g], m.group_radius[g]);
  // The groups in test order: the links farthest along the chain first (they sweep the most
  // volume, so a colliding configuration's first contact, which ends its lane, tends to be there),
  // in model order within a link, each group's members last first (a covering capsule's run from
  // its end b towards a: measured faster, docs/benchmarks.md). Any order gives the same answers.
  std::vector<std::size_t> order(m.group_radius.size());
  for (std::size_t g = 0; g < order.size(); ++g) order[g] = g;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return m.group_link[a] > m.group_link[b]; });
  first_.push_back(0);
  for (std::size_t g : order) {
    slot_.push_back(m.group_slot[g]);
    member_.insert(member_.end(), m.group_member.begin() + m.group_first[g],
                   m.group_member.begin() + m.group_first[g + 1]);
    std::reverse(member_.end() - (m.group_first[g + 1] - m.group_first[g]), member_.end());
    first_.push_back(static_cast<std::uint32_t>(member_.size()));
  }
}

BlockScratch ConfigurationCollider::make_scratch() const {
  return make_block_scratch(robot_);
}

void ConfigurationCollider::collide_block(const double* rows, std::size_t count, BlockScratch& s,
                                          std::uint8_t* out) const {
  compute_block(robot_, placed_, rows, count, s);
  LaneGroups groups;
  groups.slot = slot_.data();
  groups.first = first_.data();
  groups.member = member_.data();
  groups.count = slot_.size();
  groups.reach = reach_.data();
  groups.reach2 = reach2_.data();
  groups.active = active_.data();
  groups.min_steps = min_steps_.data();
  kernels().collide_lanes(index_, groups, s.points.data(), count, out);
}

}  // namespace internal

std::vector<ConfigurationDistance> distance_configurations(const SphereIndex& index,
                                                           const BatchRobot& robot,
                                                           std::span<const double> q,
                                                           const DistanceRequest& request,
                                                           const BatchOptions& options) {
  const std::size_t configs = validate_configurations(robot, q);
  internal::validate_distance_request(request);
  const std::size_t k = robot.num_spheres();
  std::vector<ConfigurationDistance> out(configs);
  for (ConfigurationDistance& d : out) {
    d.min_clearance = request.cutoff;
    d.min_body = k > 0 ? 0 : -1;
  }
  if (index.empty() || k == 0) return out;
  const Vec3 origin = index.spheres().origin();
  const internal::PlacedChain placed = internal::place_chain(robot.chain(), origin);
  const double R = index.radius();
  std::vector<float> start2(k);  // per sphere: the squared centre distance of the cutoff
  for (std::size_t i = 0; i < k; ++i) {
    const double limit = robot.radii()[i] + R + request.cutoff;
    start2[i] = static_cast<float>(limit * limit);
  }
  for_blocks(robot, configs, options, [&](std::size_t first, std::size_t count, BlockScratch& s) {
    compute_block(robot, placed, q, first, count, s);
    for (std::size_t lane = 0; lane < count; ++lane) {
      ConfigurationDistance& d = out[first + lane];
      std::copy(start2.begin(), start2.end(), s.best2.begin());
      std::fill(s.witness.begin(), s.witness.end(), -1);
      // The lane's k points (slot i at points[(i * 3 + axis) * 8 + lane]), each seeded by the
      // last witness found.
      internal::kernels().nearest_points(index, s.points.data() + lane, 3 * kBlockLanes,
                                         kBlockLanes, k, s.best2.data(), s.witness.data());
      for (std::size_t i = 0; i < k; ++i) {
        const std::int32_t witness = s.witness[i];
        if (witness < 0) continue;
        float p[3];
        lane_point(s, i, lane, p);
        // In double from the float centre, so the value is not limited by float squares.
        const Vec3 c = origin + Vec3(p[0], p[1], p[2]);
        const double clearance =
            (c - index.spheres().center(static_cast<std::size_t>(witness))).norm() -
            robot.radii()[i] - R;
        if (d.beyond_cutoff || clearance < d.min_clearance) {
          d.min_clearance = clearance;
          d.min_body = static_cast<int>(i);
          d.witness = witness;
          d.beyond_cutoff = false;
        }
      }
    }
  });
  return out;
}

}  // namespace sphereguard

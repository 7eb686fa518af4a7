// The fast certified segment check: pieces of the segment tested at their midpoints with robot
// spheres inflated by the piece's motion bound, 8 midpoints per block of the float kinematics,
// coarse to fine (docs/planning.md, "The segment check").
#include "sphereguard/path/segment_certifier.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <vector>

#include "path/segment_certifier_bound.hpp"
#include "robot/batch_model.hpp"
#include "robot/configuration_collider.hpp"
#include "simd/kernels.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/robot/configuration_queries.hpp"

namespace sphereguard {

namespace {

using internal::kBlockLanes;

constexpr int kCertifierMaxDepth = 30;
constexpr double kCertifierMaxAngle = 1e6;  // rad: block_angles' domain
// Sphere groups tracked one bit each in a piece's mask; groups past the last bit share it.
constexpr int kCertifierMaskBits = 64;

// Relative and absolute slack (m) for the double rounding of a distance to a joint axis.
constexpr double kCertifierAxisSlack = 1e-12;
constexpr double kCertifierFloatEpsilon = 0x1p-24;  // float unit roundoff

// 2^-(depth + 1): half the length of a piece of `depth` (0..kCertifierMaxDepth), exact.
double certifier_half_of(int depth) {
  return static_cast<double>(1u << (kCertifierMaxDepth - depth)) * 0x1p-31;
}

std::uint64_t certifier_group_bit(std::size_t g) {
  return std::uint64_t{1} << std::min<std::size_t>(g, kCertifierMaskBits - 1);
}

void require_certifier_joints(const Eigen::VectorXd& q, int n, const char* what) {
  if (q.size() != n) {
    throw InputError(std::string("certify: ") + what + ": expected " + std::to_string(n) +
                     " joint values (rad), got " + std::to_string(q.size()));
  }
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    if (!(std::abs(q[j]) <= kCertifierMaxAngle)) {
      const std::string field = std::string("certify: ") + what + " joint " + std::to_string(j + 1);
      require_finite(q[j], field);
      throw InputError(field + ": expected |q| <= 1e6 rad, got " + std::to_string(q[j]));
    }
  }
}

// A chain of two points per joint on the link before it: the joint frame's origin and the point
// one metre along its axis (z), so that the block kinematics give each lane's joint axes.
internal::BlockChain certifier_axis_chain(const RobotModel& model) {
  std::vector<int> links;
  std::vector<Vec3> points;
  for (int j = 0; j < model.num_joints(); ++j) {
    const Eigen::Isometry3d& X_PJ = model.joints[static_cast<std::size_t>(j)].X_PJ;
    links.insert(links.end(), {j, j});
    points.push_back(X_PJ.translation());
    points.push_back(X_PJ * Vec3::UnitZ());
  }
  return internal::make_block_chain(model, links, points);
}

}  // namespace

struct SegmentCertifier::Impl {
  // A piece [t, t + 2^-depth] of the segment (t in [0, 1), dyadic) and its groups still to certify.
  struct Piece {
    double t = 0.0;
    int depth = 0;
    std::uint64_t pending = 0;
  };

  // A piece in a block: from the queue (parent -1), or a child of an earlier lane tested only when
  // that lane fails (speculative: its kinematics are free in the block, its queries are not run
  // unless needed).
  struct Lane {
    Piece piece;
    int parent = -1;
    int child[2] = {-1, -1};
    enum State : std::uint8_t { kSkipped, kPassed, kFailed } state = kSkipped;
    std::uint64_t failed = 0;  // groups whose inflated test failed
  };

  Impl(const PoseProblem& p, const SegmentCheckOptions& o, double clearance)
      : problem(p),
        robot(p.model, p.spheres),
        lever(sphere_lever_arms(p.model, p.spheres)),
        placed(internal::place_chain(robot.chain(), p.environment.spheres().origin())),
        axis_chain(certifier_axis_chain(p.model)),
        axis_placed(internal::place_chain(axis_chain, p.environment.spheres().origin())),
        refusal(uncertified_robot_sphere(p.spheres, p.certified_robot_radius)) {
    const std::size_t slots = robot.chain().slots;
    prepare_slots();
    base.assign(slots, 0.0);
    plain_reach.resize(slots);
    plain_reach2.resize(slots);
    reach.assign(slots, 0.0);
    rows.resize(static_cast<std::size_t>(kBlockLanes * robot.num_joints()));
    const internal::BatchModel& m = robot.model();
    for (std::size_t g = 0; g < m.group_radius.size(); ++g) all |= certifier_group_bit(g);
    configure(o, clearance);
    scratch = plain->make_scratch();
  }

  // Per slot its link, its lever arms (a group: the largest of its members' per joint) and how far
  // a member centre may lie from it (m); per joint the axis points' error bounds.
  void prepare_slots() {
    const internal::BatchModel& m = robot.model();
    const auto n = static_cast<std::size_t>(robot.num_joints());
    const std::size_t slots = robot.chain().slots;
    slot_link.assign(slots, 0);
    slot_rho.assign(slots * n, 0.0);
    slot_offset.assign(slots, 0.0);
    for (std::size_t i = 0; i < robot.num_spheres(); ++i) {
      slot_link[i] = problem.spheres.spheres[i].link;
      for (std::size_t j = 0; j < n; ++j)
        slot_rho[i * n + j] = lever(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    }
    for (std::size_t g = 0; g < m.group_radius.size(); ++g) {
      const std::uint32_t begin = m.group_first[g], end = m.group_first[g + 1];
      if (end - begin == 1) continue;
      const std::size_t s = m.group_slot[g];
      slot_link[s] = m.group_link[g];
      for (std::uint32_t e = begin; e < end; ++e) {
        const std::uint32_t i = m.group_member[e];
        for (std::size_t j = 0; j < n; ++j)
          slot_rho[s * n + j] = std::max(slot_rho[s * n + j], slot_rho[i * n + j]);
        // |c_e - c_g| + r_e <= group radius (BatchRobot's grouping).
        slot_offset[s] = std::max(slot_offset[s], m.group_radius[g] - robot.radii()[i]);
      }
    }
    axis_points.resize(axis_chain.slots * 3 * kBlockLanes);
    // The error bound of D'_sj (axis_distances, float) against the exact distance D_sj of slot s
    // from joint j's axis at the same angles, |a_j| = 1: with e_a (the two axis points' error
    // bounds) for |d - a|, d = u' - o', e_r (the slot's and o_j's) for |r' - r|, r = p - o_j, and
    // |r| <= R = rho_sj + offset_s (the lever arm bounds the distance to the joint's origin),
    // |D'_sj - D_sj| <= (1 + e_a) e_r + e_a R + 12 u (1 + e_a)(R + e_r) (float evaluation) and
    // double rounding. A group's slot adds offset_s: its members lie that close to its centre.
    slot_error.assign(slots * n, 0.0);
    for (std::size_t s = 0; s < slots; ++s) {
      for (std::size_t j = 0; j < n; ++j) {
        const double e_r = placed.error_bound[s] + axis_placed.error_bound[2 * j];
        const double e_a = axis_placed.error_bound[2 * j] + axis_placed.error_bound[2 * j + 1];
        const double R = slot_rho[s * n + j] + slot_offset[s];
        slot_error[s * n + j] = (1.0 + e_a) * e_r + e_a * R +
                                12.0 * kCertifierFloatEpsilon * (1.0 + e_a) * (R + e_r) +
                                kCertifierAxisSlack * (1.0 + R) + slot_offset[s];
      }
    }
    weight.resize(n);
    slot_distance.assign(slots * n * kBlockLanes, 0.0f);
    slot_block.assign(slots, 0);
  }

  // The axis chain's points at the block's angles (scratch.r, a, b of compute_block): each lane's
  // joint origins and axis points. The slots' distances of the previous block are stale from here.
  void compute_axes() {
    internal::kernels().block_points(axis_chain, axis_placed, scratch.r.data(), scratch.a.data(),
                                     scratch.b.data(), axis_points.data());
    ++block;
  }

  // D'_sj for `slot` in every lane of the block ([joint][lane], m, joints before the slot's link),
  // computed once per block.
  const float* slot_distances(std::size_t slot) {
    const auto n = static_cast<std::size_t>(robot.num_joints());
    float* out = &slot_distance[slot * n * kBlockLanes];
    if (slot_block[slot] != block) {
      slot_block[slot] = block;
      const std::size_t link = std::min<std::size_t>(static_cast<std::size_t>(slot_link[slot]), n);
      internal::kernels().axis_distances(&scratch.points[slot * 3 * kBlockLanes],
                                         axis_points.data(), link, out);
    }
    return out;
  }

  // The motion bound (m) of `slot` over the piece of `lane` whose half joint moves are
  // h_j = |dq_j| scale: sum_j h_j min(rho_sj, D'_sj + slot_error_sj) (docs/design.md section 6),
  // no more than the lever arms' bound.
  double motion_bound(std::size_t slot, std::size_t lane, double scale) {
    const double lever_bound = reach[slot] * scale;
    if (bound == internal::MotionBound::kLeverArms) return lever_bound;
    const auto n = static_cast<std::size_t>(robot.num_joints());
    const std::size_t link = std::min<std::size_t>(static_cast<std::size_t>(slot_link[slot]), n);
    const float* distance = slot_distances(slot);
    const double* rho = &slot_rho[slot * n];
    const double* error = &slot_error[slot * n];
    double sum = 0.0;
    for (std::size_t j = 0; j < link; ++j)
      sum += weight[j] * std::min(rho[j], distance[j * kBlockLanes + lane] + error[j]);
    double axis_bound = sum * scale;
    if (bound == internal::MotionBound::kHalvedAxisDistance) axis_bound *= 0.5;  // NOT a bound
    return std::min(lever_bound, axis_bound);
  }

  // The reaches of options `o` and clearance (m): the plain collider is rebuilt only when the
  // clearance changes.
  void configure(const SegmentCheckOptions& o, double clearance) {
    if (!plain || clearance != padding) {
      plain.emplace(problem.environment, robot, CollideRequest{clearance});
      padding = clearance;
    }
    options = o;
    const internal::BatchModel& m = robot.model();
    // Per slot: radius + R + clearance + margin + contact tolerance (m), as collide pads a body.
    const double extra =
        problem.environment.radius() + clearance + o.margin + CollideRequest{}.contact_tolerance;
    for (std::size_t i = 0; i < robot.num_spheres(); ++i) base[i] = robot.radii()[i] + extra;
    for (std::size_t g = 0; g < m.group_radius.size(); ++g)
      base[m.group_slot[g]] = m.group_radius[g] + extra;
    for (std::size_t s = 0; s < base.size(); ++s) {
      const double limit =
          internal::widened_reach(problem.environment, base[s], placed.error_bound[s]);
      plain_reach[s] = static_cast<float>(limit);
      plain_reach2[s] = static_cast<float>(limit * limit);
    }
  }

  // Whether the point of `slot` in `lane` lies within `limit` (widened, m) of an env centre.
  bool within(std::size_t slot, std::size_t lane, float limit, float limit2) const {
    if (problem.environment.empty()) return false;
    float p[3];
    for (std::size_t a = 0; a < 3; ++a) p[a] = scratch.points[(slot * 3 + a) * kBlockLanes + lane];
    return internal::kernels().point_collides(problem.environment, p, limit, limit2);
  }

  // Whether `slot` in `lane`, inflated by its motion bound over the piece (m), may touch the
  // environment.
  bool inflated(std::size_t slot, std::size_t lane, double scale) {
    const double limit =
        internal::widened_reach(problem.environment, base[slot] + motion_bound(slot, lane, scale),
                                placed.error_bound[slot]);
    return within(slot, lane, static_cast<float>(limit), static_cast<float>(limit * limit));
  }

  // The groups of `pending` whose inflated test fails at `lane` (inflation scale = 2^-(depth+1)
  // of the segment's reach); `touching` gets the first sphere that fails without inflation (the
  // check then ends), else stays -1.
  std::uint64_t test_lane(std::size_t lane, std::uint64_t pending, double scale, int& touching) {
    const internal::BatchModel& m = robot.model();
    std::uint64_t failed = 0;
    for (std::size_t g = 0; g < m.group_radius.size(); ++g) {
      if ((pending & certifier_group_bit(g)) == 0) continue;
      const std::uint32_t slot = m.group_slot[g];
      const std::uint32_t begin = m.group_first[g], end = m.group_first[g + 1];
      // A group's bounding sphere clear with the largest inflation of its members: all are.
      if (!inflated(slot, lane, scale)) continue;
      for (std::uint32_t e = begin; e < end; ++e) {
        const std::uint32_t i = m.group_member[e];
        if (end - begin > 1 && !inflated(i, lane, scale)) continue;  // (ungrouped: tested above)
        failed |= certifier_group_bit(g);
        if (within(i, lane, plain_reach[i], plain_reach2[i])) {
          touching = static_cast<int>(i);
          return failed;
        }
      }
    }
    return failed;
  }

  SegmentCheck certify(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    SegmentCheck check;
    check.min_clearance = std::numeric_limits<double>::quiet_NaN();
    const int n = robot.num_joints();
    require_certifier_joints(a, n, "q_a");
    require_certifier_joints(b, n, "q_b");
    if (!refusal.empty()) {
      check.failure = refusal;
      return check;
    }
    // The segment's reach per slot (m): L_i = sum_j |b_j - a_j| rho_ij for a sphere, the largest
    // of its members' for a group's bounding sphere.
    const internal::BatchModel& m = robot.model();
    const Eigen::Index k = lever.rows();
    for (Eigen::Index i = 0; i < k; ++i) {
      double L = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) L += lever(i, j) * std::abs(b[j] - a[j]);
      reach[static_cast<std::size_t>(i)] = L;
    }
    for (std::size_t g = 0; g < m.group_radius.size(); ++g) {
      const std::uint32_t begin = m.group_first[g], end = m.group_first[g + 1];
      if (end - begin == 1) continue;
      double L = 0.0;
      for (std::uint32_t e = begin; e < end; ++e) L = std::max(L, reach[m.group_member[e]]);
      reach[m.group_slot[g]] = L;
    }
    // The axis bound's joint moves |b_j - a_j| (rad).
    for (Eigen::Index j = 0; j < n; ++j)
      weight[static_cast<std::size_t>(j)] = std::abs(b[j] - a[j]);
    queue.clear();
    queue.push_back({0.0, 0, all});
    std::size_t head = 0;
    Lane lanes[kBlockLanes];
    while (head < queue.size()) {
      // The block: queued pieces first, then children of its lanes, breadth first.
      int used = 0;
      while (used < kBlockLanes && head < queue.size()) lanes[used++] = Lane{queue[head++]};
      for (int p = 0; p < used && used < kBlockLanes; ++p) {
        const Piece& parent = lanes[p].piece;
        if (parent.depth >= options.max_depth) continue;
        const double half = certifier_half_of(parent.depth);
        for (int c = 0; c < 2 && used < kBlockLanes; ++c) {
          lanes[p].child[c] = used;
          lanes[used++] = Lane{{parent.t + c * half, parent.depth + 1, 0}, p};
        }
      }
      if (head == queue.size()) {
        queue.clear();
        head = 0;
      }
      for (int l = 0; l < used; ++l) {
        const Piece& piece = lanes[l].piece;
        const double t = piece.t + certifier_half_of(piece.depth);
        double* row = rows.data() + static_cast<std::size_t>(l * n);
        for (int j = 0; j < n; ++j) row[j] = (1.0 - t) * a[j] + t * b[j];
      }
      internal::compute_block(robot, placed, rows.data(), static_cast<std::size_t>(used), scratch);
      if (bound != internal::MotionBound::kLeverArms) compute_axes();
      for (int l = 0; l < used; ++l) {
        Lane& lane = lanes[l];
        std::uint64_t pending = lane.piece.pending;
        if (lane.parent >= 0) {
          const Lane& parent = lanes[lane.parent];
          if (parent.state != Lane::kFailed) continue;  // not needed: stays kSkipped
          pending = parent.failed;
        }
        const int depth = lane.piece.depth;
        int touching = -1;
        lane.failed =
            test_lane(static_cast<std::size_t>(l), pending, certifier_half_of(depth), touching);
        ++check.evaluations;
        check.depth = std::max(check.depth, depth);
        if (touching >= 0) {
          fail(check,
               "robot sphere %d is within the clearance of the environment at t = %.6f of "
               "the motion",
               touching, lane.piece.t + certifier_half_of(depth));
          return check;
        }
        if (lane.failed == 0) {
          lane.state = Lane::kPassed;
          ++check.sub_segments;
          continue;
        }
        lane.state = Lane::kFailed;
        if (depth >= options.max_depth) {
          fail(check, "the motion bound does not hold after %d bisections (near t = %.6f)",
               options.max_depth, lane.piece.t);
          return check;
        }
        const double half = certifier_half_of(depth);
        for (int c = 0; c < 2; ++c) {
          if (lane.child[c] < 0) queue.push_back({lane.piece.t + c * half, depth + 1, lane.failed});
        }
      }
    }
    check.certified = true;
    return check;
  }

  template <typename... Args>
  void fail(SegmentCheck& check, const char* format, Args... args) const {
    if (!explain) return;
    char text[200];
    std::snprintf(text, sizeof text, format, args...);
    check.failure = text;
  }

  int first_invalid(const double* q, int count) {
    const auto n = static_cast<std::size_t>(robot.num_joints());
    std::uint8_t out[kBlockLanes];
    for (int first = 0; first < count; first += kBlockLanes) {
      const int block = std::min(kBlockLanes, count - first);
      plain->collide_block(q + static_cast<std::size_t>(first) * n, static_cast<std::size_t>(block),
                           scratch, out);
      for (int l = 0; l < block; ++l) {
        if (out[l]) return first + l;
      }
    }
    return -1;
  }

  const PoseProblem& problem;
  BatchRobot robot;
  Eigen::MatrixXd lever;
  SegmentCheckOptions options;
  internal::PlacedChain placed;
  internal::BlockChain axis_chain;    // joint origins and axis points (certifier_axis_chain)
  internal::PlacedChain axis_placed;  // in the index frame, as `placed`
  std::optional<internal::ConfigurationCollider> plain;  // uninflated, padded by the clearance
  double padding = 0.0;                                  // plain's clearance (m)
  internal::BlockScratch scratch;
  std::string refusal;
  std::vector<double> base;  // per slot: radius + R + clearance + margin + tolerance (m)
  std::vector<float> plain_reach, plain_reach2;  // base, widened (m, m^2)
  std::vector<double> reach;                     // per slot: the segment's motion bound L (m)
  std::vector<double> rows;                      // a block's configurations (rad)
  std::vector<Piece> queue;
  internal::MotionBound bound = internal::MotionBound::kAxisDistance;
  std::vector<int> slot_link;             // per slot: the link it is fixed to
  std::vector<double> slot_rho;           // slots x joints: lever arms (m), a group's the largest
  std::vector<double> slot_offset;        // per slot: farthest member centre (m), 0 for a sphere
  std::vector<double> weight;             // per joint: the segment's |dq_j| (rad)
  std::vector<double> slot_error;         // slots x joints: error bound of D' (m), plus slot_offset
  std::vector<float> slot_distance;       // slots x joints x lanes: D' of the current block (m)
  std::vector<std::uint64_t> slot_block;  // per slot: the block slot_distance holds, 0 none
  std::uint64_t block = 0;                // blocks whose axes were computed
  std::vector<float> axis_points;         // the axis chain's block output
  std::uint64_t all = 0;
  bool explain = true;  // whether a refusal formats SegmentCheck::failure
};

namespace {

void validate_certifier_options(const SegmentCheckOptions& options, double clearance) {
  require_finite(clearance, "SegmentCertifier: clearance");
  require_finite(options.margin, "SegmentCertifier: options.margin");
  if (clearance < 0.0 || options.margin < 0.0) {
    throw InputError("SegmentCertifier: clearance and options.margin: expected values >= 0");
  }
  if (options.max_depth < 0 || options.max_depth > kCertifierMaxDepth) {
    throw InputError("SegmentCertifier: options.max_depth: expected 0.." +
                     std::to_string(kCertifierMaxDepth) + ", got " +
                     std::to_string(options.max_depth));
  }
}

}  // namespace

SegmentCertifier::SegmentCertifier(const PoseProblem& problem, const SegmentCheckOptions& options,
                                   double clearance) {
  const int n = problem.model.num_joints();
  if (n < 1 || n > kMaxPoseJoints) {
    throw InputError("SegmentCertifier: expected a robot of 1.." + std::to_string(kMaxPoseJoints) +
                     " joints, got " + std::to_string(n));
  }
  validate_certifier_options(options, clearance);
  impl_ = std::make_unique<Impl>(problem, options, clearance);
}

void SegmentCertifier::set_options(const SegmentCheckOptions& options, double clearance) {
  validate_certifier_options(options, clearance);
  impl_->configure(options, clearance);
}

void SegmentCertifier::set_explain_failures(bool explain) {
  impl_->explain = explain;
}

SegmentCertifier::~SegmentCertifier() = default;
SegmentCertifier::SegmentCertifier(SegmentCertifier&&) noexcept = default;
SegmentCertifier& SegmentCertifier::operator=(SegmentCertifier&&) noexcept = default;

SegmentCheck SegmentCertifier::certify(const Eigen::VectorXd& q_a, const Eigen::VectorXd& q_b) {
  return impl_->certify(q_a, q_b);
}

bool SegmentCertifier::state_valid(const Eigen::VectorXd& q) {
  require_certifier_joints(q, impl_->robot.num_joints(), "q");
  return impl_->first_invalid(q.data(), 1) < 0;
}

int SegmentCertifier::first_invalid(const double* rows, int count) {
  return impl_->first_invalid(rows, count);
}

const Eigen::MatrixXd& SegmentCertifier::lever_arms() const {
  return impl_->lever;
}

void internal::set_motion_bound(SegmentCertifier& certifier, MotionBound bound) {
  certifier.impl_->bound = bound;
}

}  // namespace sphereguard

#include "peer/ompl_peer.hpp"

#include <chrono>
#include <cmath>
#include <mutex>
#include <string>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/config.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/path/segment_certifier.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard::peer {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

std::once_flag g_seeded;

// OMPL's progress lines ("Info: RRTConnect: ...") for every request would drown the report.
void quiet_ompl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });
}

}  // namespace

std::string ompl_version() {
  // Debian's ompl/config.h leaves OMPL_VERSION empty; the numeric parts are set.
  return std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
         std::to_string(OMPL_PATCH_VERSION);
}

std::uint64_t seed_ompl(std::uint64_t seed) {
  std::call_once(g_seeded, [seed] {
    quiet_ompl();
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
  });
  return ompl::RNG::getSeed();
}

namespace {

// The checks OMPL calls back, on one problem, and their counters: the same as plan_motion's (one
// SegmentCertifier: collide on the float block kinematics for states, the inflated test for
// motions).
struct OmplChecks {
  OmplChecks(const PoseProblem& p, const OmplOptions& o)
      : certifier(p, o.segment, o.clearance),
        q_a(p.model.num_joints()),
        q_b(p.model.num_joints()) {}

  static void to_vector(const ob::State* state, Eigen::VectorXd& q) {
    const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    for (Eigen::Index j = 0; j < q.size(); ++j) q[j] = s->values[j];
  }

  // collide padded by the clearance at the state: what plan_motion's state check does.
  bool valid(const ob::State* state) {
    ++states;
    to_vector(state, q_a);
    return certifier.state_valid(q_a);
  }

  bool certified(const ob::State* a, const ob::State* b) {
    to_vector(a, q_a);
    to_vector(b, q_b);
    return certifier.certify(q_a, q_b).certified;
  }

  SegmentCertifier certifier;
  Eigen::VectorXd q_a, q_b;
  std::int64_t states = 0;
};

class CollideChecker : public ob::StateValidityChecker {
 public:
  CollideChecker(const ob::SpaceInformationPtr& si, OmplChecks& checks)
      : ob::StateValidityChecker(si), checks_(checks) {}
  bool isValid(const ob::State* state) const override { return checks_.valid(state); }

 private:
  OmplChecks& checks_;
};

// (b): a motion is valid when plan_motion's SegmentCertifier certifies it (its ends included: an
// end that touches fails the check). The last valid state of a rejected motion is its start (t =
// 0), the only point the check vouches for.
class CertifiedMotionValidator : public ob::MotionValidator {
 public:
  CertifiedMotionValidator(const ob::SpaceInformationPtr& si, OmplChecks& checks)
      : ob::MotionValidator(si), checks_(checks) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = checks_.certified(s1, s2);
    ++(ok ? valid_ : invalid_);
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    if (last_valid.first != nullptr) si_->copyState(last_valid.first, s1);
    last_valid.second = 0.0;
    return false;
  }

 private:
  OmplChecks& checks_;
};

// (c): every state and every motion valid, so that a request times OMPL's own work alone.
class AllValidMotionValidator : public ob::MotionValidator {
 public:
  explicit AllValidMotionValidator(const ob::SpaceInformationPtr& si) : ob::MotionValidator(si) {}
  bool checkMotion(const ob::State*, const ob::State*) const override {
    ++valid_;
    return true;
  }
  bool checkMotion(const ob::State*, const ob::State*,
                   std::pair<ob::State*, double>&) const override {
    ++valid_;
    return true;
  }
};

}  // namespace

struct OmplPlanner::Impl {
  Impl(const PoseProblem& p, const OmplOptions& o) : checks(p, o), options(o) {}
  OmplChecks checks;
  OmplOptions options;
  std::shared_ptr<ob::RealVectorStateSpace> space;
  std::shared_ptr<og::SimpleSetup> setup;
  std::shared_ptr<og::RRTConnect> planner;
};

OmplPlanner::OmplPlanner(const PoseProblem& problem, const OmplOptions& options) {
  const int n = problem.model.num_joints();
  if (!(options.clearance >= 0.0) || !std::isfinite(options.clearance)) {
    throw InputError("OMPL peer: clearance: expected a finite value >= 0");
  }
  if (!(options.range >= 0.0) || !std::isfinite(options.range)) {
    throw InputError("OMPL peer: range: expected a finite value >= 0 (0 = OMPL's default)");
  }
  if (!(options.longest_valid_segment_fraction >= 0.0 &&
        options.longest_valid_segment_fraction <= 1.0)) {
    throw InputError(
        "OMPL peer: longest_valid_segment_fraction: expected 0..1 (0 = OMPL's default)");
  }
  seed_ompl(1);                                      // a no-op when the caller seeded first
  impl_ = std::make_unique<Impl>(problem, options);  // InputError for a bad joint count
  impl_->space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(n));
  ob::RealVectorBounds bounds(static_cast<unsigned>(n));
  for (int j = 0; j < n; ++j) {
    const Joint& joint = problem.model.joints[static_cast<std::size_t>(j)];
    bounds.setLow(static_cast<unsigned>(j), joint.min);
    bounds.setHigh(static_cast<unsigned>(j), joint.max);
  }
  impl_->space->setBounds(bounds);
  if (options.longest_valid_segment_fraction > 0.0) {
    impl_->space->setLongestValidSegmentFraction(options.longest_valid_segment_fraction);
  }
  impl_->setup = std::make_shared<og::SimpleSetup>(impl_->space);
  const ob::SpaceInformationPtr& si = impl_->setup->getSpaceInformation();
  if (options.motion == OmplMotionCheck::kNone) {
    si->setStateValidityChecker(std::make_shared<ob::AllValidStateValidityChecker>(si));
    si->setMotionValidator(std::make_shared<AllValidMotionValidator>(si));
  } else {
    si->setStateValidityChecker(std::make_shared<CollideChecker>(si, impl_->checks));
  }
  if (options.motion == OmplMotionCheck::kCertified) {
    si->setMotionValidator(std::make_shared<CertifiedMotionValidator>(si, impl_->checks));
  }
  impl_->planner = std::make_shared<og::RRTConnect>(si);
  if (options.range > 0.0) impl_->planner->setRange(options.range);
  impl_->setup->setPlanner(impl_->planner);
  impl_->setup->setup();
}

OmplPlanner::~OmplPlanner() = default;

double OmplPlanner::longest_valid_segment() const {
  return impl_->space->getLongestValidSegmentLength();
}

double OmplPlanner::range() const {
  return impl_->planner->getRange();
}

OmplPlan OmplPlanner::plan(const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                           double time_limit_ms) {
  const auto n = static_cast<int>(impl_->checks.q_a.size());
  if (q_start.size() != n || q_goal.size() != n) {
    throw InputError("OMPL peer: expected start and goal with " + std::to_string(n) +
                     " joint values");
  }
  if (!(time_limit_ms > 0.0) || !std::isfinite(time_limit_ms)) {
    throw InputError("OMPL peer: time limit: expected a finite value > 0 (ms)");
  }
  og::SimpleSetup& setup = *impl_->setup;
  setup.clear();
  ob::ScopedState<> start(impl_->space), goal(impl_->space);
  for (int j = 0; j < n; ++j) {
    start[static_cast<unsigned>(j)] = q_start[j];
    goal[static_cast<unsigned>(j)] = q_goal[j];
  }
  setup.setStartAndGoalStates(start, goal);
  const ob::MotionValidatorPtr& motions = setup.getSpaceInformation()->getMotionValidator();
  motions->resetMotionCounter();
  impl_->checks.states = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status =
      setup.solve(ob::timedPlannerTerminationCondition(time_limit_ms / 1000.0));
  OmplPlan out;
  out.plan_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out.states_checked = impl_->checks.states;
  out.motions_checked = motions->getCheckedMotionCount();
  out.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (out.solved) {
    const og::PathGeometric& path = setup.getSolutionPath();
    Eigen::VectorXd q(n);
    for (std::size_t k = 0; k < path.getStateCount(); ++k) {
      OmplChecks::to_vector(path.getState(static_cast<unsigned>(k)), q);
      out.waypoints.push_back(q);
    }
  }
  return out;
}

}  // namespace sphereguard::peer

// The bridge run executed under the reactive controller with intruders (issue 16 point 5): one the
// arm avoids while continuing, one it can only avoid by stopping, a box found late that appears on
// its way; the exact clearance to every intruder is checked at every control step. Negative
// control: the controller not told about the intruder, the same run comes closer than Ds.
#include <gtest/gtest.h>

#include <iostream>
#include <limits>
#include <string>

#include "sphereguard/core/error.hpp"
#include "sphereguard/job/simulate_job.hpp"

namespace sphereguard {
namespace {

const BridgeRun& run() {
  static const BridgeRun r = run_bridge_job(default_scene(), {});
  return r;
}

// A sphere crossing the wrist's way along -x from t = 3 s to 7 s at 0.25 m/s: without a dodge it
// would overlap the wrist sphere by 2 cm.
Intruder crossing() {
  Intruder in;
  in.name = "hose";
  in.radius = 0.04;
  in.t_s = {3.0, 7.0};
  in.path = {Vec3(0.5, 0.26, 0.86), Vec3(-0.5, 0.26, 0.86)};
  return in;
}

void print(const char* what, const SimulationResult& r) {
  std::cout << "[simulate] " << what << ": " << r.verdict << "; max tip deviation "
            << 1e3 * r.max_tip_deviation << " mm, " << r.samples.size() << " steps\n";
}

TEST(Simulate, AvoidsACrossingIntruderAndCompletesThePlan) {
  SimulateOptions o;
  o.end_s = 9.0;
  const SimulationResult r = simulate_bridge_run(run(), {crossing()}, o);
  print("crossing", r);
  EXPECT_TRUE(r.completed) << r.verdict;
  EXPECT_FALSE(r.stopped);
  EXPECT_GE(r.min_intruder_clearance, run().certificate.safety);
  EXPECT_GE(r.min_env_clearance, 0.0);
  ASSERT_FALSE(r.deviations.empty());                // it deviated ...
  EXPECT_LT(r.samples.back().tip_deviation, 0.002);  // ... and returned
  EXPECT_EQ(r.verdict.rfind("SAFE", 0), 0u);
}

TEST(Simulate, NotToldOfTheIntruderTheArmIsHit) {
  SimulateOptions o;
  o.end_s = 9.0;
  o.avoid = false;
  const SimulationResult r = simulate_bridge_run(run(), {crossing()}, o);
  print("crossing, not avoided", r);
  EXPECT_LT(r.min_intruder_clearance, run().certificate.safety);
  EXPECT_EQ(r.verdict.rfind("UNSAFE", 0), 0u);
}

TEST(Simulate, StopsBeforeAStaticIntruderOnItsWay) {
  Intruder block;
  block.name = "ladder";
  block.radius = 0.03;
  block.t_s = {0.0};
  block.path = {Vec3(-0.02, 0.556, 0.75)};  // where the nozzle sphere passes at t = 10 s
  SimulateOptions o;
  o.end_s = 16.0;
  const SimulationResult r = simulate_bridge_run(run(), {block}, o);
  print("blocking", r);
  EXPECT_TRUE(r.stopped) << r.verdict;
  EXPECT_FALSE(r.completed);
  EXPECT_GE(r.min_intruder_clearance, run().certificate.safety);
  EXPECT_EQ(r.verdict.rfind("STOPPED", 0), 0u);
  EXPECT_EQ(std::string(r.samples.back().state), "stopped");
}

// A box named "bracket" (half sides m) that appears at `appears_s` and stays at `centre` (W, m).
Intruder late_box(const Vec3& half_extents, double appears_s, const Vec3& centre) {
  Intruder box;
  box.name = "bracket";
  box.is_box = true;
  box.half_extents = half_extents;
  box.appears_s = appears_s;
  box.t_s = {0.0};
  box.path = {centre};
  return box;
}

// A 6 cm box that appears at 8 s on the nozzle's way, over targets of the path.
Intruder box_over_targets() {
  return late_box(Vec3(0.03, 0.03, 0.03), 8.0, Vec3(-0.022, 0.56, 0.68));
}

TEST(Simulate, ABoxFoundLateStopsTheArm) {
  SimulateOptions o;
  o.end_s = 16.0;
  const SimulationResult r = simulate_bridge_run(run(), {box_over_targets()}, o);
  print("box found late", r);
  EXPECT_TRUE(r.stopped) << r.verdict;
  EXPECT_GT(r.stopped_at_s, 8.0);
  EXPECT_GE(r.min_intruder_clearance, run().certificate.safety);
  for (const SimulationSample& s : r.samples) {
    if (s.t_s < 8.0) {
      EXPECT_TRUE(std::isinf(s.intruder_clearance));  // absent before it appears
    }
  }
}

// A bracket found late in the wrist's way (not over a target): the arm stops before it, then
// replan takes over and the run is completed on the replanned trajectory.
Intruder bracket_found_late() {
  return late_box(Vec3(0.06, 0.09, 0.06), 5.0, Vec3(0.10, 0.60, 0.80));
}

TEST(Simulate, ReplanTakesOverAfterAStopBeforeABracket) {
  const SimulationResult stopped = simulate_bridge_run(run(), {bracket_found_late()}, {});
  ASSERT_TRUE(stopped.stopped) << stopped.verdict;  // the controller alone cannot pass it
  const SimulationResult r = simulate_with_replan(run(), {bracket_found_late()}, {});
  print("bracket found late, replanned", r);
  ASSERT_TRUE(r.handover.has_value());
  EXPECT_TRUE(r.handover->succeeded) << r.handover->message;
  EXPECT_EQ(r.handover->added, std::vector<std::string>{"bracket"});
  EXPECT_FALSE(r.handover->resolved_waypoints.empty());
  EXPECT_GT(r.handover->rejoin_waypoint, 0);
  EXPECT_TRUE(r.completed) << r.verdict;
  EXPECT_FALSE(r.stopped);
  EXPECT_GE(r.min_intruder_clearance, run().certificate.safety);
  EXPECT_GE(r.min_env_clearance, 0.0);
  EXPECT_EQ(r.verdict.rfind("SAFE", 0), 0u) << r.verdict;
  EXPECT_NE(r.verdict.find("replan took over"), std::string::npos);
  // The log goes on from the stop, in time order, past where the stopped run ended.
  EXPECT_GT(r.samples.back().t_s, stopped.samples.back().t_s);
  for (std::size_t k = 1; k < r.samples.size(); ++k) {
    ASSERT_GT(r.samples[k].t_s, r.samples[k - 1].t_s) << k;
  }
}

TEST(Simulate, ReplanNeverPretendsWhenATargetIsCovered) {
  // No SAFE replan exists around a box over targets: the run stays stopped and says why.
  SimulateOptions o;
  o.end_s = 16.0;
  const SimulationResult r = simulate_with_replan(run(), {box_over_targets()}, o);
  ASSERT_TRUE(r.handover.has_value());
  EXPECT_FALSE(r.handover->succeeded);
  EXPECT_NE(r.handover->message.find("no SAFE run"), std::string::npos) << r.handover->message;
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(r.verdict.rfind("STOPPED", 0), 0u) << r.verdict;
}

TEST(Simulate, RefusesBadIntrudersAndOptions) {
  Intruder bad = crossing();
  bad.t_s = {3.0, 3.0};
  EXPECT_THROW(simulate_bridge_run(run(), {bad}, {}), InputError);
  bad = crossing();
  bad.radius = 0.0;
  EXPECT_THROW(simulate_bridge_run(run(), {bad}, {}), InputError);
  SimulateOptions o;
  o.resume_rad = o.pause_rad;
  EXPECT_THROW(simulate_bridge_run(run(), {}, o), InputError);
}

// Options that would hang the loop (a NaN end, a rate of 1e12), skip every check (a rate of 1e-9:
// 2 steps) or simulate nothing (a start past the end, a reversed range) are refused, naming the
// field and its option; the defaults and the tests' ranges pass.
TEST(Simulate, RefusesOptionsThatCannotBeSimulated) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    void (*change)(SimulateOptions&, double);
    double value;
    const char* names;
  };
  const Case cases[] = {
      {[](SimulateOptions& o, double v) { o.rate_hz = v; }, 1e12, "rate_hz (--rate-hz)"},
      {[](SimulateOptions& o, double v) { o.rate_hz = v; }, 1e-9, "rate_hz (--rate-hz)"},
      {[](SimulateOptions& o, double v) { o.rate_hz = v; }, nan, "rate_hz (--rate-hz)"},
      {[](SimulateOptions& o, double v) { o.end_s = v; }, nan, "end_s (--to-s)"},
      {[](SimulateOptions& o, double v) { o.end_s = v; }, inf, "end_s (--to-s)"},
      {[](SimulateOptions& o, double v) { o.start_s = 5.0, o.end_s = v; }, 2.0, "end_s (--to-s)"},
      {[](SimulateOptions& o, double v) { o.start_s = v; }, -1.0, "start_s (--from-s)"},
      {[](SimulateOptions& o, double v) { o.start_s = v; }, nan, "start_s (--from-s)"},
      {[](SimulateOptions& o, double v) { o.pause_rad = v; }, inf, "pause_rad (--pause-rad)"},
      {[](SimulateOptions& o, double v) { o.stop_after_s = v; }, 0.0, "stop_after_s"},
      {[](SimulateOptions& o, double v) { o.settle_s = v; }, nan, "settle_s"},
      {[](SimulateOptions& o, double v) { o.resume_rad = v; }, 0.0, "resume_rad"},
  };
  for (const Case& c : cases) {
    SimulateOptions o;
    c.change(o, c.value);
    try {
      validate_simulate_options(o);
      ADD_FAILURE() << c.names << " = " << c.value << " passed";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.names), std::string::npos) << e.what();
    }
  }
  SimulateOptions fine;
  EXPECT_NO_THROW(validate_simulate_options(fine));
  fine.rate_hz = kMaxSimulateRateHz;
  fine.start_s = 3.0;
  fine.end_s = 9.0;
  EXPECT_NO_THROW(validate_simulate_options(fine));
  // A start past the trajectory's end is known only with the trajectory.
  SimulateOptions late;
  late.start_s = 1e9;
  try {
    simulate_bridge_run(run(), {}, late);
    ADD_FAILURE() << "a start past the end was simulated";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("past the end"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sphereguard

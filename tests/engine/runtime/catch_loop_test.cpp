// Closed-loop catch tests in deterministic lockstep (issue 6): the whole system of thesis
// Fig. 1.2 on the simulated robot — a throw end to end, determinism, the operator's commands,
// and every watchdog's reaction injected into the simulator (each must end in a controlled stop
// that never leaves a cable slack).

#include "runtime/catch_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "motion/trajectory_generator.hpp"
#include "runtime/monte_carlo.hpp"
#include "runtime/replay/tracking_replay.hpp"
#include "sim/thrower_params.hpp"
#include "sim/world.hpp"
#include "support/alloc_counter.hpp"
#include "support/recorded_throw.hpp"
#include "support/test_config.hpp"

namespace dartcatch::runtime {
namespace {

const model::TargetArea kT20{model::Ring::kTriple, 20};

double cfg_sample_time() { return test::shipped_config().controller.sample_time; }

// The log's otg_status is the generator's real status (it was once always written 0): a caught
// throw's log is finished at rest before the catch, working while the board moves there, and
// finished again once the generator has reached the set-point — and working exactly in the rows
// where the generator's output moves.
TEST(CatchLoop, LogHasTheGeneratorsStatusPerCycle) {
  const io::ThrowLog log = test::record_catch_loop_throw(kT20, 3);
  ASSERT_FALSE(log.cycles.empty());
  const auto working = static_cast<std::uint8_t>(motion::OtgStatus::kWorking);
  const auto finished = static_cast<std::uint8_t>(motion::OtgStatus::kFinished);
  std::size_t n_working = 0, n_finished = 0, changes = 0, moving_while_finished = 0;
  for (std::size_t k = 0; k < log.cycles.size(); ++k) {
    const io::CycleSample& c = log.cycles[k];
    ASSERT_TRUE(c.otg_status == working || c.otg_status == finished)
        << "row " << k << ": otg_status " << int{c.otg_status};
    n_working += c.otg_status == working;
    n_finished += c.otg_status == finished;
    if (k > 0) changes += c.otg_status != log.cycles[k - 1].otg_status;
    const double speed = std::abs(c.otg_vel[0]) + std::abs(c.otg_vel[1]) + std::abs(c.otg_vel[2]);
    if (c.otg_status == finished && speed != 0.0) ++moving_while_finished;
  }
  EXPECT_EQ(log.cycles.front().otg_status, finished) << "armed at rest";
  EXPECT_GT(n_working, 400u) << "a catch move lasts ≥ 50 ms at 8 kHz";
  EXPECT_GT(n_finished, 0u);
  EXPECT_GE(changes, 2u) << "rest → move → rest";
  EXPECT_EQ(moving_while_finished, 0u) << "finished means the output is (x_set, 0, 0)";
}

/// Runs `seconds` of cycles; returns the smallest plant cable force seen [N] and counts the
/// cycles with a slack cable in `slack` (if given).
double run_for(CatchLoop& loop, double seconds, int* slack = nullptr) {
  double min_force = 1e9;
  const double end = loop.time() + seconds;
  while (loop.time() < end) {
    (void)loop.step();
    const double f = loop.world().plant().cable_force().minCoeff();
    min_force = std::min(min_force, f);
    if (slack != nullptr && f <= 0.0) ++*slack;
  }
  return min_force;
}

TEST(CatchLoop, AThrowAtTriple20EndsInAHit) {
  CatchLoop loop(test::shipped_config(), {});
  const ThrowReport r = loop.run_throw(kT20, 7);
  EXPECT_TRUE(r.impacted);
  EXPECT_TRUE(r.hit) << "hit " << model::to_string(r.outcome.area) << " miss "
                     << r.miss_distance * 1e3 << " mm";
  EXPECT_LT(r.miss_distance, 0.004);  // the triple ring is 8 mm wide
  EXPECT_EQ(r.fault, FaultReason::kNone) << r.fault_text;
  // Issue 16 (docs/control.md "Slack cables"): no cable slack, planned forces above τ_min.
  EXPECT_EQ(r.slack_cycles, 0);
  EXPECT_GT(r.min_plant_force, 0.0);
  EXPECT_GE(r.min_planned_force, test::shipped_config().controller.forces.tau_min - 1e-9);
  // The time line of Sect. 7.4: detection, then a valid prediction, then the board at rest,
  // then the impact ≈ 0.4 s after the release.
  EXPECT_GT(r.detection, 0.0);
  EXPECT_GT(r.first_prediction, r.detection);
  EXPECT_LT(r.settled, r.impact);
  EXPECT_GT(r.impact, 0.3);
  EXPECT_LT(r.impact, 0.5);
  EXPECT_FALSE(r.latency.empty());
  EXPECT_EQ(r.final_state, CatchState::kReturning);
}

TEST(CatchLoop, TheStuckDartIsSeenWhereItHitTheBoard) {
  // Issue 17 item 3: after the impact the cameras see the dart in the board; its tip, in the
  // seen board's coordinates, is where it hit (the truth), and seen − predicted is the miss's
  // prediction part. In typical_lab the board's mounting and the cameras' frame are off: the
  // seen impact still holds, because the board's markers sit on the true board.
  for (const char* name : {"nominal", "typical_lab"}) {
    CatchLoopOptions o;
    o.world = sim::load_world(name);
    CatchLoop loop(test::shipped_config(), o);
    for (std::uint64_t seed : {7u, 8u, 9u}) {
      const ThrowReport r = loop.run_throw(kT20, seed);
      ASSERT_TRUE(r.impacted) << name << " seed " << seed;
      EXPECT_GT(r.seen_frames, 50) << name << " seed " << seed << ": the 0.3 s hold at 360 Hz";
      EXPECT_LT(r.seen_impact_error, 0.0015) << name << " seed " << seed;
      ASSERT_TRUE(r.seen_minus_predicted.allFinite()) << name << " seed " << seed;
      EXPECT_LT(r.seen_minus_predicted.norm(), 0.003) << name << " seed " << seed;
    }
  }
}

TEST(CatchLoop, FastAndProThrowsAreCaughtWithoutSlackCables) {
  // Issue 16: flights of 0.22–0.30 s. The shaped move would end too late (≈ 85 ms of ZV), so the
  // deadline (shaper.yaml deadline_margin) runs these catches unshaped; the cable bounds
  // (controller.yaml cable_forces) keep every cable tensioned and the motors within their peak.
  const config::Config& c = test::shipped_config();
  for (const char* profile : {"fast", "pro"}) {
    CatchLoopOptions o;
    o.profile = profile;
    CatchLoop loop(c, o);
    for (std::uint64_t seed : {3u, 4u, 5u}) {
      const ThrowReport r = loop.run_throw(kT20, seed);
      SCOPED_TRACE(std::string(profile) + " seed " + std::to_string(seed));
      EXPECT_EQ(r.fault, FaultReason::kNone) << r.fault_text;
      EXPECT_TRUE(r.hit) << model::to_string(r.outcome.area) << " " << r.miss_distance * 1e3
                         << " mm";
      EXPECT_LT(r.impact, 0.31);
      EXPECT_LT(r.settled, r.impact);
      EXPECT_EQ(r.slack_cycles, 0);
      EXPECT_GT(r.min_plant_force, 0.0);
      EXPECT_GE(r.min_planned_force, c.controller.forces.tau_min - 1e-9);
    }
  }
}

// shaper.yaml correction_lead: from the lead plus the shaper's duration before the predicted
// impact, once the catch's move has arrived (the generator within the settle tolerances of the
// target), the shaped move is frozen and its later corrections go unshaped
// (MotionChain::freeze_shaped_move); the hold brings the chain to rest and shaping back before
// the return. −1: never frozen, as before.
TEST(CatchLoop, ACatchsLastCorrectionsBypassTheShaper) {
  for (const double lead : {0.06, -1.0}) {
    SCOPED_TRACE("correction_lead " + std::to_string(lead));
    config::Config c = test::shipped_config();
    c.shaper.correction_lead = lead;
    CatchLoop loop(c, {});
    loop.reset_ready(1);
    ASSERT_TRUE(loop.command(OperatorCommand::kArm, kT20).ok());
    const double start = loop.time() + 0.02;
    loop.world().start_throw(7, start, kT20);
    double frozen_at = std::nan(""), predicted = std::nan("");
    Pose gap = Pose::Zero();
    bool returned_shaped = false;
    Pose planned = loop.record().otg.position;  // the generator's output of the cycle before
    while (loop.time() < start + 4.0) {
      const ControlRecord& r = loop.step();
      if (r.corrections_unshaped && std::isnan(frozen_at)) {
        frozen_at = r.time;
        predicted = loop.tracking().message().predicted_impact_time;
        gap = r.target - planned;
        EXPECT_EQ(r.state, CatchState::kCatching);
      }
      planned = r.otg.position;
      if (r.state == CatchState::kReturning) {
        returned_shaped = !r.corrections_unshaped;
        break;
      }
    }
    EXPECT_TRUE(returned_shaped);
    if (lead < 0.0) {
      EXPECT_TRUE(std::isnan(frozen_at));
      continue;
    }
    ASSERT_FALSE(std::isnan(frozen_at));
    EXPECT_LE(predicted - frozen_at, loop.control().shaper().duration() + lead);
    EXPECT_LE(gap.head<2>().norm(), c.runtime.settle_tolerance);
    EXPECT_LE(std::abs(gap.z()), c.runtime.settle_angle_tolerance);
  }
}

// The miss of a throw too fast for the robot, in its parts at the impact (ThrowReport): the
// set-point's lag behind x_set and the board's distance from the set-point add up (in the board
// plane) to the positioning error, and where the move could not end in time (pro at a 0.17 s
// flight to D20, the envelope's shortest point: ≈ half of them missed) the lag is the miss.
TEST(CatchLoop, AMissIsSplitIntoTheSetPointsLagAndTheBoardsError) {
  config::Config c = test::shipped_config();
  const sim::ThrowerProfile fast = sim::with_flight_time(*c.thrower_sim.find("pro"), 0.17);
  c.thrower_sim.profiles.push_back(fast);
  CatchLoopOptions o;
  o.profile = fast.name;
  CatchLoop loop(c, o);
  const model::TargetArea d20{model::Ring::kDouble, 20};
  int misses = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const ThrowReport r = loop.run_throw(d20, seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    ASSERT_TRUE(r.impacted);
    EXPECT_LE(r.positioning_error, r.setpoint_lag + r.tracking_error + 1e-12);
    EXPECT_GE(r.positioning_error, std::abs(r.setpoint_lag - r.tracking_error) - 1e-12);
    if (r.hit) continue;
    ++misses;
    EXPECT_GT(r.setpoint_lag, r.tracking_error)
        << "lag " << r.setpoint_lag * 1e3 << " mm, board " << r.tracking_error * 1e3 << " mm";
  }
  EXPECT_GT(misses, 0);  // the point of the test: this flight is too short for the robot
}

TEST(CatchLoop, IsDeterministicForASeed) {
  // On a fresh loop. (A reused loop repeats a throw only to ≈ 5 µm: warm-started solvers keep
  // their last state across episodes; run_monte_carlo builds a fresh loop per throw.)
  CatchLoop a(test::shipped_config(), {});
  CatchLoop b(test::shipped_config(), {});
  const ThrowReport ra = a.run_throw(kT20, 11);
  const ThrowReport rb = b.run_throw(kT20, 11);
  EXPECT_EQ(ra.outcome.impact_board, rb.outcome.impact_board);
  EXPECT_EQ(ra.outcome.impact_time, rb.outcome.impact_time);
  EXPECT_EQ(ra.prediction_error_final, rb.prediction_error_final);
}

TEST(CatchLoop, MonteCarloDoesNotDependOnTheThreadCount) {
  MonteCarloOptions o;
  o.throws = 4;
  o.seed = 3;
  o.threads = 1;
  const std::vector<ThrowReport> one = run_monte_carlo(test::shipped_config(), o);
  o.threads = 2;
  const std::vector<ThrowReport> two = run_monte_carlo(test::shipped_config(), o);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].seed, throw_seed(3, static_cast<int>(i)));
    EXPECT_EQ(one[i].outcome.impact_board, two[i].outcome.impact_board) << "throw " << i;
  }
}

TEST(CatchLoop, BadMonteCarloOptionsAreRefused) {
  MonteCarloOptions o;
  o.throws = 0;
  EXPECT_THROW((void)run_monte_carlo(test::shipped_config(), o), std::invalid_argument);
  o.throws = 1;
  o.profile = "nobody";
  EXPECT_THROW((void)run_monte_carlo(test::shipped_config(), o), std::invalid_argument);
}

TEST(CatchLoop, CommandsFollowTheStateMachine) {
  CatchLoop loop(test::shipped_config(), {});
  EXPECT_EQ(loop.control().supervisor().state(), CatchState::kDisabled);
  CommandResult r = loop.command(OperatorCommand::kArm, kT20);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("ready"), std::string::npos) << r.message;
  EXPECT_FALSE(loop.command(OperatorCommand::kResetFault).ok());
  loop.reset_ready(1);
  EXPECT_FALSE(loop.command(OperatorCommand::kEnable).ok());
  EXPECT_FALSE(loop.command(OperatorCommand::kArm, model::TargetArea{model::Ring::kMiss, 0}).ok());
  EXPECT_TRUE(loop.command(OperatorCommand::kArm, kT20).ok());
  EXPECT_EQ(loop.control().supervisor().state(), CatchState::kArmed);
  EXPECT_FALSE(loop.command(OperatorCommand::kDisable).ok());  // not while armed
  EXPECT_TRUE(loop.command(OperatorCommand::kDisarm).ok());
  EXPECT_EQ(loop.control().supervisor().state(), CatchState::kReady);
  EXPECT_TRUE(loop.command(OperatorCommand::kDisable).ok());
  (void)run_for(loop, 0.05);
  EXPECT_EQ(loop.world().plant().brakes(), 0x3F);  // disabled: every winch on its brake
}

/// Arms T20, lets the player throw and runs until the board has been catching for `moving` s.
void start_catch(CatchLoop& loop, std::uint64_t seed, double moving = 0.06) {
  loop.reset_ready(seed);
  ASSERT_TRUE(loop.command(OperatorCommand::kArm, kT20).ok());
  loop.world().start_throw(seed, loop.time() + 0.02, kT20);
  while (loop.control().supervisor().state() != CatchState::kCatching && loop.time() < 4.0) {
    (void)loop.step();
  }
  ASSERT_EQ(loop.control().supervisor().state(), CatchState::kCatching);
  (void)run_for(loop, moving);  // the board is on its way
}

/// What a category-1 stop did, from its start until the drives were off.
struct StopTrace {
  double drives_off_after = -1.0;  ///< [s]; < 0: still on at the end
  double distance = 0.0;           ///< the board's true travel during the stop [m]
  double rotation = 0.0;           ///< … and its turn [rad]
  double min_force = 1e9;          ///< smallest cable force in the plant while stopping [N]
  double max_force = 0.0;          ///< largest [N]
  int slack_cycles = 0;
  bool ever_enabled_after_off = false;
};

/// Runs up to `seconds` after a stop began; records the stop (catch_supervisor.hpp).
StopTrace trace_stop(CatchLoop& loop, double seconds) {
  StopTrace tr;
  const double t0 = loop.time();
  const Pose start = loop.world().plant().pose();
  Pose last = start;
  while (loop.time() < t0 + seconds) {
    const ControlRecord& rec = loop.step();
    const CableVector f = loop.world().plant().cable_force();
    const bool off = loop.control().supervisor().stop_phase() == StopPhase::kDrivesOff ||
                     rec.state == CatchState::kDisabled;
    if (tr.drives_off_after < 0.0) {
      tr.min_force = std::min(tr.min_force, f.minCoeff());
      tr.max_force = std::max(tr.max_force, f.maxCoeff());
      if (f.minCoeff() <= 0.0) ++tr.slack_cycles;
      if (off) tr.drives_off_after = loop.time() - t0;
    } else {
      for (const cia402::RxPdo& rx : rec.rx) {
        if ((rx.controlword & cia402::kCwEnableOperation) != 0u) tr.ever_enabled_after_off = true;
      }
    }
    last = loop.world().plant().pose();
  }
  tr.distance = (last.head<2>() - start.head<2>()).norm();
  tr.rotation = std::abs(last.z() - start.z());
  return tr;
}

TEST(CatchLoop, EmergencyStopWhileCatchingIsACategoryOneStop) {
  const config::Config& cfg = test::shipped_config();
  CatchLoop loop(cfg, {});
  start_catch(loop, 2);
  EXPECT_TRUE(loop.command(OperatorCommand::kEmergencyStop).ok());
  const StopTrace tr = trace_stop(loop, 1.5);
  EXPECT_EQ(loop.control().supervisor().state(), CatchState::kFault);
  EXPECT_EQ(loop.control().supervisor().fault(), FaultReason::kEmergencyStop);
  EXPECT_EQ(loop.control().controller().mode(), control::ControlMode::kStopped);
  // Decelerated with the cables tensioned, then the drives off and every winch on its brake.
  EXPECT_GT(tr.drives_off_after, 0.0);
  EXPECT_LE(tr.drives_off_after, cfg.runtime.stop.max_time + 1e-3);
  EXPECT_GE(tr.min_force, cfg.controller.forces.tau_min * 0.5) << "slack " << tr.slack_cycles;
  EXPECT_LE(tr.max_force, cfg.controller.forces.tau_max);
  EXPECT_FALSE(tr.ever_enabled_after_off);
  EXPECT_EQ(loop.world().plant().brakes(), 0x3F);
  for (int i = 0; i < cia402::kAxes; ++i) {
    EXPECT_EQ(loop.control().drives().state(i), cia402::State::kSwitchOnDisabled) << "axis " << i;
  }
  std::printf(
      "e-stop while catching: drives off after %.1f ms, travel %.1f mm / %.1f mrad, "
      "cables %.1f…%.1f N\n",
      tr.drives_off_after * 1e3, tr.distance * 1e3, tr.rotation * 1e3, tr.min_force, tr.max_force);
  // Reset acknowledges the stop: disabled; the operator enables again, the board goes home.
  EXPECT_EQ(loop.command(OperatorCommand::kResetFault).kind, CommandResult::Kind::kQueued);
  (void)run_for(loop, 0.01);
  EXPECT_EQ(loop.control().supervisor().state(), CatchState::kDisabled);
  EXPECT_EQ(loop.world().plant().brakes(), 0x3F);
  EXPECT_TRUE(loop.command(OperatorCommand::kEnable).ok());
  (void)run_for(loop, 1.5);
  EXPECT_EQ(loop.control().supervisor().state(), CatchState::kReady);
  EXPECT_LT((loop.record().control.pose.head<2>() - loop.control().home().head<2>()).norm(), 0.002);
}

TEST(CatchLoop, AnEmergencyStopDuringTheLateCorrectionsIsACategoryOneStop) {
  // The stop while the catch's shaped move is frozen and its corrections go unshaped
  // (shaper.yaml correction_lead): the same category-1 stop as from any catch (the stopping
  // controller follows its own ramp, not the chain's set-points), no drive is enabled again,
  // and the freeze ends as after a catch: in the fault the chain plans on, comes to rest and is
  // plain again (MotionChain::plan_frozen; its rest_at comes only with the reset).
  const config::Config& cfg = test::shipped_config();
  ASSERT_GE(cfg.shaper.correction_lead, 0.0);
  CatchLoop loop(cfg, {});
  loop.reset_ready(1);
  ASSERT_TRUE(loop.command(OperatorCommand::kArm, kT20).ok());
  const double start = loop.time() + 0.02;
  loop.world().start_throw(7, start, kT20);
  while (!loop.record().corrections_unshaped && loop.time() < start + 2.0) (void)loop.step();
  ASSERT_TRUE(loop.record().corrections_unshaped);
  ASSERT_EQ(loop.record().state, CatchState::kCatching);
  EXPECT_TRUE(loop.command(OperatorCommand::kEmergencyStop).ok());
  const StopTrace tr = trace_stop(loop, 1.5);
  EXPECT_EQ(loop.control().supervisor().fault(), FaultReason::kEmergencyStop);
  EXPECT_EQ(loop.control().controller().mode(), control::ControlMode::kStopped);
  EXPECT_FALSE(loop.record().corrections_unshaped);
  EXPECT_GT(tr.drives_off_after, 0.0);
  EXPECT_LE(tr.drives_off_after, cfg.runtime.stop.max_time + 1e-3);
  EXPECT_EQ(tr.slack_cycles, 0);
  EXPECT_FALSE(tr.ever_enabled_after_off);
  EXPECT_EQ(loop.world().plant().brakes(), 0x3F);
}

TEST(CatchLoop, AnEmergencyStopWhileDisabledEnergisesNothing) {
  CatchLoop loop(test::shipped_config(), {});
  (void)run_for(loop, 0.05);
  ASSERT_EQ(loop.control().supervisor().state(), CatchState::kDisabled);
  EXPECT_TRUE(loop.command(OperatorCommand::kEmergencyStop).ok());
  const StopTrace tr = trace_stop(loop, 0.5);
  EXPECT_GE(tr.drives_off_after, 0.0);
  EXPECT_LE(tr.drives_off_after, 2 * cfg_sample_time());  // off from the first cycle
  EXPECT_FALSE(tr.ever_enabled_after_off);
  EXPECT_EQ(loop.world().plant().brakes(), 0x3F);
  for (int i = 0; i < cia402::kAxes; ++i) {
    EXPECT_NE(loop.control().drives().state(i), cia402::State::kOperationEnabled) << i;
  }
}

/// The stop times and distances of docs/runtime.md's table: an emergency stop from each state.
TEST(CatchLoop, EmergencyStopFromEachStateDisablesTheDrivesInBoundedTime) {
  const config::Config& cfg = test::shipped_config();
  struct Case {
    const char* state;
    CatchState wait_for;
    double after;  ///< [s] in that state
  };
  for (const Case& c :
       {Case{"ready", CatchState::kReady, 0.05}, Case{"armed", CatchState::kArmed, 0.05},
        Case{"catching", CatchState::kCatching, 0.06}, Case{"hold", CatchState::kHold, 0.05},
        Case{"returning", CatchState::kReturning, 0.08}}) {
    SCOPED_TRACE(c.state);
    CatchLoop loop(cfg, {});
    loop.reset_ready(21);
    if (c.wait_for != CatchState::kReady) {
      ASSERT_TRUE(loop.command(OperatorCommand::kArm, kT20).ok());
      if (c.wait_for != CatchState::kArmed) loop.world().start_throw(21, loop.time() + 0.02, kT20);
    }
    while (loop.control().supervisor().state() != c.wait_for && loop.time() < 6.0) {
      (void)loop.step();
    }
    ASSERT_EQ(loop.control().supervisor().state(), c.wait_for);
    (void)run_for(loop, c.after);
    const Vec2 v = loop.record().control.velocity.head<2>();
    ASSERT_TRUE(loop.command(OperatorCommand::kEmergencyStop).ok());
    const StopTrace tr = trace_stop(loop, 1.5);
    EXPECT_GT(tr.drives_off_after, 0.0);
    EXPECT_LE(tr.drives_off_after, cfg.runtime.stop.max_time + 1e-3);
    EXPECT_EQ(tr.slack_cycles, 0);
    EXPECT_FALSE(tr.ever_enabled_after_off);
    EXPECT_EQ(loop.world().plant().brakes(), 0x3F);
    std::printf("| %s | %.2f m/s | %.1f ms | %.1f mm | %.1f mrad | %.1f–%.1f N |\n", c.state,
                v.norm(), tr.drives_off_after * 1e3, tr.distance * 1e3, tr.rotation * 1e3,
                tr.min_force, tr.max_force);
  }
}

/// Faults in flight (issue 14 item 9): each while catching, each a category-1 stop.
struct InFlightFault {
  const char* name;
  FaultReason reason;
  void (*inject)(CatchLoop&);
  /// Slack cycles tolerated: a drive fault cuts that winch's torque at once (CiA 402 fault
  /// reaction) before any engine reaction — its cable may drop for a cycle until the brake holds.
  int max_slack_cycles = 0;
};

class FaultWhileCatching : public ::testing::TestWithParam<InFlightFault> {};

TEST_P(FaultWhileCatching, StopsTheBoardWithTensionedCablesAndDisablesTheDrives) {
  const config::Config& cfg = test::shipped_config();
  const InFlightFault& f = GetParam();
  CatchLoop loop(cfg, {});
  start_catch(loop, 12);
  f.inject(loop);
  const double t0 = loop.time();
  while (loop.control().supervisor().state() != CatchState::kFault && loop.time() < t0 + 0.5) {
    (void)loop.step();
  }
  const double reaction = loop.time() - t0;
  EXPECT_EQ(loop.control().supervisor().state(), CatchState::kFault);
  EXPECT_EQ(loop.control().supervisor().fault(), f.reason) << loop.control().supervisor().reason();
  const StopTrace tr = trace_stop(loop, 1.5);
  EXPECT_GT(tr.drives_off_after, -0.5);  // the drives went off (at once for a lost bus)
  EXPECT_LE(tr.drives_off_after, cfg.runtime.stop.max_time + 1e-3);
  EXPECT_LE(tr.slack_cycles, f.max_slack_cycles);
  if (f.max_slack_cycles == 0) EXPECT_GE(tr.min_force, cfg.controller.forces.tau_min * 0.5);
  EXPECT_FALSE(tr.ever_enabled_after_off);
  EXPECT_EQ(loop.world().plant().brakes(), 0x3F);
  std::printf(
      "%s while catching: fault after %.1f ms, drives off %.1f ms later, travel %.1f mm"
      " / %.1f mrad, cables %.1f…%.1f N, %d slack cycles\n",
      f.name, reaction * 1e3, tr.drives_off_after * 1e3, tr.distance * 1e3, tr.rotation * 1e3,
      tr.min_force, tr.max_force, tr.slack_cycles);
}

INSTANTIATE_TEST_SUITE_P(
    CatchLoop, FaultWhileCatching,
    ::testing::Values(InFlightFault{"cameras silent", FaultReason::kCameraSilent,
                                    [](CatchLoop& l) { l.world().set_cameras_silent(true); }},
                      InFlightFault{"drive fault", FaultReason::kDriveFault,
                                    [](CatchLoop& l) {
                                      l.world().inject(
                                          sim::parse_fault_command("axis 3 overtorque"));
                                    },
                                    1},
                      InFlightFault{"drive bus lost", FaultReason::kDriveCommLost,
                                    [](CatchLoop& l) { l.set_drive_link_lost(true); }}),
    [](const ::testing::TestParamInfo<InFlightFault>& i) {
      std::string n = i.param.name;
      for (char& c : n) c = c == ' ' ? '_' : c;
      return n;
    });

TEST(CatchLoop, SilentCamerasWhileArmedRaiseAFault) {
  const config::Config& cfg = test::shipped_config();
  CatchLoop loop(cfg, {});
  loop.reset_ready(4);
  ASSERT_TRUE(loop.command(OperatorCommand::kArm, kT20).ok());
  (void)run_for(loop, 0.05);
  loop.world().set_cameras_silent(true);
  const double t0 = loop.time();
  while (loop.control().supervisor().state() != CatchState::kFault && loop.time() < t0 + 1.0) {
    (void)loop.step();
  }
  EXPECT_EQ(loop.control().supervisor().fault(), FaultReason::kCameraSilent);
  EXPECT_LE(loop.time() - t0, cfg.runtime.watchdog.camera_timeout + 0.01);
  EXPECT_GT(run_for(loop, 0.5), 1.0);
}

/// Steps `loop` until `done()` or `seconds` of simulated time have passed; true if done.
template <class Done>
bool step_until(CatchLoop& loop, double seconds, Done done) {
  const double limit = loop.time() + seconds;
  while (!done() && loop.time() < limit) (void)loop.step();
  return done();
}

// The armed engine that loses the dart it tracked (the player put it down, out of view, for
// longer than runtime.yaml lost_dart_timeout) resets its tracker inside the episode. The throw
// after that is still the episode's: its frames are in the file — they were once dropped, the
// throw missing from its log — the frame after the reset carries kEventTrackerReset, and the
// file replays bit for bit.
TEST(CatchLoop, AThrowAfterTheTrackerLostTheDartIsInTheEpisodesLog) {
  const double lost = test::shipped_config().runtime.lost_dart_timeout;
  auto state = [](CatchLoop& l) { return l.control().supervisor().state(); };
  const std::vector<io::ThrowLog> logs = test::record_catch_loop(1, {}, [&](CatchLoop& loop) {
    loop.reset_ready(7);
    ASSERT_TRUE(loop.command(OperatorCommand::kArm, kT20).ok());
    loop.world().start_throw(71, loop.time() + 0.02, kT20);  // the player picks a dart up …
    ASSERT_TRUE(step_until(loop, 0.3, [&] { return state(loop) == CatchState::kTracking; }));
    loop.world().remove_dart();  // … puts it down out of view …
    ASSERT_TRUE(step_until(loop, lost + 0.5, [&] { return state(loop) == CatchState::kArmed; }));
    loop.world().start_throw(72, loop.time() + 0.02, kT20);  // … and throws another
    ASSERT_TRUE(step_until(loop, 5.0, [&] { return state(loop) == CatchState::kReturning; }));
    ASSERT_TRUE(loop.world().thrower().outcome().impacted);
  });
  ASSERT_EQ(logs.size(), 1u);
  const io::ThrowLog& log = logs.front();
  int resets = 0;
  bool detected = false;
  for (const io::FrameSample& f : log.frames) {
    if ((f.events & tracking::kEventTrackerReset) != 0u) ++resets;
    if ((f.events & tracking::kEventThrowDetected) != 0u) detected = true;
  }
  EXPECT_EQ(resets, 2) << "the arm's reset and the lost dart's";
  EXPECT_TRUE(detected) << "the throw's frames are in the log";
  ASSERT_TRUE(log.has_outcome);
  EXPECT_EQ(log.outcome.truth, 1);
  EXPECT_EQ(log.outcome.has_impact, 1);
  const config::Config c = config::load_config_from_texts(log.config);
  const replay::ReplayResult r = replay::replay_tracking(log, c, c.recorder.replay_lead_time);
  EXPECT_TRUE(r.identical) << r.first_difference;
  EXPECT_TRUE(r.replayed.detected);
  EXPECT_EQ(r.max_set_point_difference, 0.0);
}

TEST(CatchLoop, AFaultedDriveIsHeldByItsBrakeAndStopsTheRobot) {
  CatchLoop loop(test::shipped_config(), {});
  loop.reset_ready(5);
  const Pose before = loop.world().plant().pose();
  loop.world().inject(sim::parse_fault_command("axis 3 overtorque"));
  const double min_force = run_for(loop, 0.5);
  EXPECT_EQ(loop.control().supervisor().state(), CatchState::kFault);
  EXPECT_EQ(loop.control().supervisor().fault(), FaultReason::kDriveFault);
  EXPECT_NE(std::string(loop.control().supervisor().reason()).find("axis 3"), std::string::npos)
      << loop.control().supervisor().reason();
  EXPECT_TRUE(loop.world().plant().brakes() & (1u << 2));
  EXPECT_GT(min_force, 1.0);
  EXPECT_LT((loop.world().plant().pose() - before).head<2>().norm(), 0.003);
}

TEST(CatchLoop, ALostDriveBusRaisesAFaultAndTheDrivesBrake) {
  const config::Config& cfg = test::shipped_config();
  CatchLoop loop(cfg, {});
  loop.reset_ready(6);
  loop.set_drive_link_lost(true);
  int cycles = 0;
  while (loop.control().supervisor().state() != CatchState::kFault && cycles < 1000) {
    (void)loop.step();
    ++cycles;
  }
  EXPECT_EQ(loop.control().supervisor().fault(), FaultReason::kDriveCommLost);
  EXPECT_EQ(cycles, cfg.runtime.watchdog.drive_timeout_cycles);
  // The drives' own watchdog trips too: they fault and hold their winches.
  EXPECT_GT(run_for(loop, 0.3), 1.0);
  EXPECT_EQ(loop.world().plant().brakes(), 0x3F);
}

TEST(CatchLoop, StepDoesNotAllocateDuringAThrow) {
  CatchLoop loop(test::shipped_config(), {});
  (void)loop.run_throw(kT20, 8);  // warm every lazily initialised piece
  loop.reset_ready(9);
  ASSERT_TRUE(loop.command(OperatorCommand::kArm, kT20).ok());
  loop.world().start_throw(9, loop.time() + 0.02, kT20);
  test::AllocationScope scope;
  for (int k = 0; k < 8000 * 2; ++k) (void)loop.step();
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_NE(loop.control().supervisor().state(), CatchState::kArmed);  // the throw happened
}

}  // namespace
}  // namespace dartcatch::runtime

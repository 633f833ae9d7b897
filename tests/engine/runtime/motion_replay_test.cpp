// Motion re-run of throw logs (issue 8, Re-run "overlays the new prediction and board motion"):
// a throw of the lockstep catch loop recorded by the flight recorder, re-simulated by
// replay::rerun_motion. With the log's own configuration the re-simulation reproduces the
// recorded board motion and area; a lower v_max moves the board later; a log without a valid
// prediction gives a plain result.

#include "runtime/replay/motion_replay.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "io/log/throw_log.hpp"
#include "runtime/catch_loop.hpp"
#include "runtime/replay/tracking_replay.hpp"
#include "support/recorded_throw.hpp"

namespace dartcatch::runtime {
namespace {

using replay::ImpactSource;
using replay::MotionReplayOptions;
using replay::MotionReplayResult;
using replay::MotionSample;
using replay::rerun_motion;

const model::TargetArea kT20{model::Ring::kTriple, 20};

const io::ThrowLog& t20_log() {
  static const io::ThrowLog log = test::record_catch_loop_throw(kT20, 7);
  return log;
}

config::Config config_with(const io::ThrowLog& log, const char* assignment) {
  io::ConfigTexts texts = log.config;
  if (assignment != nullptr) config::apply_override(texts, assignment);
  return config::load_config_from_texts(texts);
}

double lead(const config::Config& c) { return c.recorder.replay_lead_time; }

TEST(TrackingReplay, ALogOfARegisteredCameraReplaysBitExact) {
  // camera.yaml's extrinsic and clock offset: the log keeps the frames as the cameras reported
  // them, and the replay takes them into the robot frame as the tracking stage did.
  const io::ThrowLog log = test::record_catch_loop_throw(
      kT20, 7,
      {"camera.extrinsic.translation=[0.001, -0.002, 0.0005]",
       "camera.extrinsic.rotation=[0.001, 0.0, -0.002]", "camera.clock_offset=0.001"});
  const config::Config config = config_with(log, nullptr);
  ASSERT_FALSE(config.camera.registration.identity());
  const replay::ReplayResult replay = replay::replay_tracking(log, config, lead(config));
  EXPECT_TRUE(replay.identical) << replay.first_difference;
}

TEST(MotionReplay, WithTheLogsConfigurationReproducesTheRecordedMotion) {
  const io::ThrowLog& log = t20_log();
  ASSERT_TRUE(log.has_outcome && log.outcome.has_impact && log.outcome.truth);
  const config::Config config = config_with(log, nullptr);
  const replay::ReplayResult replay = replay::replay_tracking(log, config, lead(config));
  ASSERT_TRUE(replay.identical) << replay.first_difference;
  const MotionReplayResult r = rerun_motion(log, config, replay);
  std::printf("original run vs log: max %.3g m, %.3g rad; re-run vs original: %.3g m\n",
              r.original_max_position_error, r.original_max_angle_error,
              r.rerun_max_position_change);
  EXPECT_EQ(r.impact_source, ImpactSource::kSimulationTruth);
  EXPECT_TRUE(r.recorded_truth);
  // The same world and control stage fed the same messages at the same cycles; but the re-run's
  // cameras see the board with their own noise, so the outer loop's Δ differs by micrometres
  // (with runtime.yaml outer_loop.enabled false the difference is 0). Measured 9.3 µm / 19 µrad;
  // 4.5 µm / 15 µrad without controller.yaml's friction compensation, which holds the stuck
  // surface nearer its break-away, where such a difference decides whether it slips (20 µm with
  // the compensation's width at 0.1 mm instead of 0.3). Tolerance 50 µm / 0.1 mrad.
  EXPECT_LT(r.original_max_position_error, 5e-5);
  EXPECT_LT(r.original_max_angle_error, 1e-4);
  // The re-run with the same configuration is the original run.
  EXPECT_EQ(r.rerun_max_position_change, 0.0);
  EXPECT_EQ(r.settle_delay, 0.0);
  ASSERT_TRUE(r.recorded.valid && r.original.impact.valid && r.rerun.impact.valid);
  EXPECT_EQ(r.recorded.area, log.outcome.area);
  EXPECT_EQ(r.original.impact.area, log.outcome.area) << model::to_string(r.original.impact.area);
  EXPECT_EQ(r.rerun.impact.area, log.outcome.area);
  EXPECT_NEAR(r.rerun.impact.miss_distance, log.outcome.miss_distance, 1e-4);
  EXPECT_TRUE(r.rerun.impact.hit);
  EXPECT_TRUE(r.original.had_set_point);
  EXPECT_FALSE(r.original.faulted) << r.original.fault;
  // The settle time of the re-simulation is the one the catch loop logged.
  EXPECT_NEAR(r.original.settled_time, r.recorded_settled_time, 1e-9);
  EXPECT_TRUE(r.note.empty()) << r.note;
  // ≤ 2 kHz samples over the whole log.
  ASSERT_GE(r.rerun.samples.size(), 2u);
  const double span = log.cycles.back().time - log.cycles.front().time;
  EXPECT_NEAR(r.rerun.samples.back().time, log.cycles.back().time, 1e-9);
  EXPECT_LE(static_cast<double>(r.rerun.samples.size()), span * 2000.0 + 2.0);
  EXPECT_GE(static_cast<double>(r.rerun.samples.size()), span * 2000.0 - 2.0);
}

/// The re-run of the T20 log with v_max = `fraction` × the speed the logged catch move reached.
MotionReplayResult rerun_with_slower_move(double fraction) {
  const io::ThrowLog& log = t20_log();
  // The catch move of this throw peaks at 1.1 m/s, below motion.yaml's v_max = 2.5 m/s (which
  // halved changes nothing): scale the speed the move reached instead.
  double v_peak = 0.0;
  for (const io::CycleSample& c : log.cycles) {
    v_peak = std::max(v_peak, std::hypot(c.otg_vel[0], c.otg_vel[1]));
  }
  EXPECT_GT(v_peak, 0.2);
  const std::string assignment = "motion.limits.v_max=" + std::to_string(fraction * v_peak);
  io::ConfigTexts texts = log.config;
  config::apply_override(texts, assignment);
  // The slower move alone: the deadline rule (shaper.yaml deadline_margin, issue 16) would run
  // the now late catch unshaped — and so settle it earlier, not later.
  config::apply_override(texts, "shaper.deadline_margin=-1");
  const config::Config slow = config::load_config_from_texts(texts);
  EXPECT_NEAR(slow.motion.limits.v_max, fraction * v_peak, 1e-6);
  const replay::ReplayResult replay = replay::replay_tracking(log, slow, lead(slow));
  EXPECT_TRUE(replay.identical);  // tracking does not depend on the motion limits
  MotionReplayResult r = rerun_motion(log, slow, replay);
  std::printf(
      "v_max %.3f m/s (%.2f × peak): settled %+.1f ms, max pose change %.2f mm, miss "
      "%.2f → %.2f mm (%s → %s)\n",
      fraction * v_peak, fraction, r.settle_delay * 1e3, r.rerun_max_position_change * 1e3,
      r.original.impact.miss_distance * 1e3, r.rerun.impact.miss_distance * 1e3,
      model::to_string(r.original.impact.area).c_str(),
      model::to_string(r.rerun.impact.area).c_str());
  EXPECT_LT(r.original_max_position_error, 1e-5);  // the original run keeps the log's config
  EXPECT_TRUE(r.rerun.had_set_point);
  EXPECT_TRUE(r.rerun.impact.valid);
  return r;
}

/// Debug / sanitizer builds: a 2 s throw re-simulated costs ~10–30 s there; fewer runs.
constexpr bool kOptimised =
#ifdef NDEBUG
    true;
#else
    false;
#endif

// A log's clock is the engine's: an episode of the window's engine begins seconds or minutes after
// its start. The re-run enables its drives on that clock (it once timed the enable from 0 and
// refused every log whose episode began more than the enable timeout, 0.5 s, after it).
TEST(MotionReplay, ALogThatBeganLateReproducesItsMotion) {
  const std::vector<io::ThrowLog> logs = test::record_catch_loop(1, {}, [](CatchLoop& loop) {
    loop.reset_ready(7);
    const double idle = loop.time() + 3.0;
    while (loop.time() < idle) (void)loop.step();  // ready, 3 s before the operator arms
    ASSERT_TRUE(loop.command(OperatorCommand::kArm, kT20).ok());
    loop.world().start_throw(7, loop.time() + 0.02, kT20);
    const double limit = loop.time() + 5.0;
    while (loop.control().supervisor().state() != CatchState::kReturning && loop.time() < limit) {
      (void)loop.step();
    }
  });
  const io::ThrowLog& log = logs.front();
  ASSERT_FALSE(log.cycles.empty());
  ASSERT_GT(log.cycles.front().time, 3.0);
  const config::Config config = config_with(log, nullptr);
  const replay::ReplayResult replay = replay::replay_tracking(log, config, lead(config));
  ASSERT_TRUE(replay.identical) << replay.first_difference;
  const MotionReplayResult r = rerun_motion(log, config, replay);
  std::printf("original run vs log: max %.3g m, %.3g rad\n", r.original_max_position_error,
              r.original_max_angle_error);
  // Measured 0.21 mm / 0.22 mrad (0.28 / 0.25 before controller.yaml's friction compensation):
  // the re-run's board is enabled just before the arm, the
  // original's had stood 3 s under control (its standstill differs by the friction's share).
  EXPECT_LT(r.original_max_position_error, 1e-3);
  EXPECT_LT(r.original_max_angle_error, 1e-3);
  EXPECT_EQ(r.rerun_max_position_change, 0.0);
  ASSERT_TRUE(r.original.impact.valid);
  EXPECT_EQ(r.original.impact.area, log.outcome.area);
}

TEST(MotionReplay, ASlowerMoveChangesTheMotionAndSettlesLater) {
  // 0.3 × : the 46 mm move takes ~140 ms instead of ~90 ms — the board settles later
  // (measured +33.4 ms, the pose up to 12.6 mm off the recorded run's).
  const MotionReplayResult slow = rerun_with_slower_move(0.3);
  EXPECT_GT(slow.settle_delay, 0.005);
  EXPECT_GT(slow.rerun_max_position_change, 0.008);
  EXPECT_NE(slow.rerun.impact.board, slow.original.impact.board);
  if (!kOptimised) return;
  // Halved: the board lags up to ~7 mm behind on the way; it still arrives with the late
  // set-point corrections that decide the settle time (measured: +0.0 ms).
  const MotionReplayResult half = rerun_with_slower_move(0.5);
  EXPECT_GT(half.rerun_max_position_change, 0.004);
  EXPECT_LT(half.rerun_max_position_change, slow.rerun_max_position_change);
  EXPECT_GE(half.settle_delay, 0.0);
  EXPECT_NE(half.rerun.impact.board, half.original.impact.board);
}

TEST(MotionReplay, ALogWithoutAValidPredictionGivesAPlainResult) {
  // The log's frames with every tracker output stripped of its prediction and set-point, and no
  // outcome: neither run leaves home, and no impact is known. (Debug builds: its first 0.3 s.)
  io::ThrowLog log = t20_log();
  log.has_outcome = false;
  if (!kOptimised) {
    const double t_end = log.cycles.front().time + 0.3;
    std::erase_if(log.cycles, [&](const io::CycleSample& c) { return c.time > t_end; });
    std::erase_if(log.frames, [&](const io::FrameSample& f) { return f.time > t_end; });
  }
  const config::Config config = config_with(log, nullptr);
  replay::ReplayResult replay = replay::replay_tracking(log, config, lead(config));
  for (replay::ReplayFrame& f : replay.frames) {
    for (replay::ReplayFrameRun* run : {&f.original, &f.replayed}) {
      run->impact_valid = run->set_point_valid = false;
    }
  }
  // The control stage is fed from the rows (TrackingMessage::take): the logged and the re-run's.
  for (std::vector<io::FrameSample>* rows : {&log.frames, &replay.replayed_rows}) {
    for (io::FrameSample& row : *rows) row.impact_valid = row.set_point_valid = 0;
  }
  replay.original.has_final_prediction = replay.replayed.has_final_prediction = false;
  replay.original.impact_event = false;
  const MotionReplayResult r = rerun_motion(log, config, replay);
  EXPECT_FALSE(r.original.had_set_point);
  EXPECT_FALSE(r.rerun.had_set_point);
  EXPECT_EQ(r.impact_source, ImpactSource::kNone);
  EXPECT_FALSE(r.rerun.impact.valid);
  EXPECT_EQ(r.rerun_max_position_change, 0.0);
  EXPECT_NE(r.note.find("no valid set-point"), std::string::npos) << r.note;
  EXPECT_FALSE(r.rerun.faulted) << r.rerun.fault;
  const Pose home = config.runtime.home;
  double farthest = 0.0;
  for (const MotionSample& s : r.rerun.samples) {
    ASSERT_LT((s.target - home).norm(), 1e-12) << "t = " << s.time;
    farthest = std::max(farthest, (s.pose - home).head<2>().norm());
  }
  std::printf("board from home at most %.3f mm\n", farthest * 1e3);
  EXPECT_LT(farthest, 2e-3);
}

TEST(MotionReplay, ReplayOfAnotherLogIsRefused) {
  const io::ThrowLog& log = t20_log();
  const config::Config config = config_with(log, nullptr);
  replay::ReplayResult replay = replay::replay_tracking(log, config, lead(config));
  replay.frames.pop_back();
  EXPECT_THROW((void)rerun_motion(log, config, replay), std::invalid_argument);
}

}  // namespace
}  // namespace dartcatch::runtime

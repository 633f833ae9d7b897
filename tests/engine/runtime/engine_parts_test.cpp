// The paced engine's parts that carry data between threads (command_channel.hpp,
// tuning_handover.hpp) and the session score (throw_score.hpp). Threaded tests check orders
// and results, not timing (shared 2-core VM).

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "config/config.hpp"
#include "runtime/command_channel.hpp"
#include "runtime/throw_score.hpp"
#include "runtime/tuning_handover.hpp"
#include "support/alloc_counter.hpp"

namespace dartcatch::runtime {
namespace {

TEST(CommandChannel, TheSubmitterSleepsUntilTheControlThreadAnswers) {
  CommandChannel ch;
  std::atomic<bool> stop{false};
  std::atomic<int> answered{0};
  std::thread control([&] {  // a consumer that answers each command with its own kind
    while (!stop.load()) {
      EngineCommand c;
      if (!ch.pop(c)) {
        std::this_thread::yield();
        continue;
      }
      const bool arm = c.op == OperatorCommand::kArm;
      ch.answer(c.id, arm ? CommandResult::Kind::kAccepted : CommandResult::Kind::kRefused,
                arm ? "" : "not now");
      answered.fetch_add(1);
    }
  });
  for (int i = 0; i < 200; ++i) {  // each answer reaches the submit that asked
    const bool arm = i % 2 == 0;
    const CommandResult r = ch.submit(
        {.op = arm ? OperatorCommand::kArm : OperatorCommand::kDisarm}, /*consumer_running=*/true);
    ASSERT_EQ(r.kind, arm ? CommandResult::Kind::kAccepted : CommandResult::Kind::kRefused) << i;
    ASSERT_EQ(r.message, arm ? "" : "not now") << i;
  }
  stop = true;
  control.join();
  EXPECT_EQ(answered.load(), 200);
}

TEST(CommandChannel, QueuesWhenNobodyAnswersAndRefusesWhenFull) {
  CommandChannel ch;
  const CommandResult idle = ch.submit({}, /*consumer_running=*/false);
  EXPECT_EQ(idle.kind, CommandResult::Kind::kQueued);
  EXPECT_NE(idle.message.find("not running"), std::string::npos);
  // A running consumer that does not answer: the submitter gives up after the timeout.
  const CommandResult late = ch.submit({}, /*consumer_running=*/true);
  EXPECT_EQ(late.kind, CommandResult::Kind::kQueued);
  EXPECT_NE(late.message.find("no answer"), std::string::npos);
  for (int i = 2; i < 64; ++i) (void)ch.submit({}, false);
  EXPECT_EQ(ch.submit({}, false).kind, CommandResult::Kind::kRefused);  // the ring holds 64
  EngineCommand c;
  std::uint64_t last = 0;
  while (ch.pop(c)) {  // in order, numbered
    EXPECT_EQ(c.id, last + 1);
    last = c.id;
  }
  EXPECT_EQ(last, 64u);
}

TEST(CommandChannel, TheControlThreadsSideAllocatesNothing) {
  CommandChannel ch;
  (void)ch.submit({.op = OperatorCommand::kEnable}, false);
  test::AllocationScope scope;
  EngineCommand c;
  ASSERT_TRUE(ch.pop(c));
  ch.answer(c.id, CommandResult::Kind::kAccepted, "");
  EXPECT_EQ(scope.count(), 0u);
}

std::unique_ptr<PreparedTuning> tuning_with_a_max(const config::Config& in_force, double a_max) {
  config::Config tuned = in_force;
  tuned.motion.limits.a_max = a_max;
  return prepare_tuning(in_force, tuned);
}

TEST(TuningHandover, TravelsControlThenTrackerThenServiceAndTheNewestOfferWins) {
  const config::Config base = config::load_config();
  TuningHandover h(base, {{"motion.yaml", "old"}});
  EXPECT_FALSE(h.pending());
  h.offer(tuning_with_a_max(base, 0.9 * base.motion.limits.a_max), {{"motion.yaml", "first"}});
  h.offer(tuning_with_a_max(base, 0.8 * base.motion.limits.a_max), {{"motion.yaml", "second"}});
  EXPECT_TRUE(h.pending());
  EXPECT_EQ(h.take(/*allowed=*/false), nullptr);  // not in a safe state: it waits
  PreparedTuning* p = h.take(true);
  ASSERT_NE(p, nullptr);
  EXPECT_DOUBLE_EQ(p->config.motion.limits.a_max,
                   0.8 * base.motion.limits.a_max);  // the first was freed
  h.to_tracker(p);
  EXPECT_TRUE(h.in_flight());
  EXPECT_FALSE(h.collect());  // the tracker has not taken it yet
  EXPECT_DOUBLE_EQ(h.config().motion.limits.a_max, base.motion.limits.a_max);
  h.offer(tuning_with_a_max(base, 0.7 * base.motion.limits.a_max), {{"motion.yaml", "third"}});
  EXPECT_EQ(h.take(true), nullptr);  // one set travels at a time
  PreparedTuning* q = h.for_tracker();
  ASSERT_EQ(q, p);
  EXPECT_EQ(h.for_tracker(), nullptr);
  h.applied(q);
  EXPECT_TRUE(h.collect());
  EXPECT_FALSE(h.in_flight());
  EXPECT_DOUBLE_EQ(h.config().motion.limits.a_max, 0.8 * base.motion.limits.a_max);
  EXPECT_TRUE(h.pending());  // the third is still offered
  PreparedTuning* r = h.take(true);
  ASSERT_NE(r, nullptr);
  h.to_tracker(r);
  h.applied(h.for_tracker());
  EXPECT_TRUE(h.collect());
  EXPECT_FALSE(h.pending());
  EXPECT_DOUBLE_EQ(h.config().motion.limits.a_max, 0.7 * base.motion.limits.a_max);
  EXPECT_EQ(h.texts().at("motion.yaml"), "third");
  // Only the tuned parts change: the rest is the configuration the engine runs.
  EXPECT_EQ(h.config().controller.sample_time, base.controller.sample_time);
}

TEST(TuningHandover, TheRealTimeSidesAllocateAndFreeNothing) {
  const config::Config base = config::load_config();
  TuningHandover h(base, {});
  h.offer(tuning_with_a_max(base, 0.9 * base.motion.limits.a_max), {});
  test::AllocationScope scope;
  PreparedTuning* p = h.take(true);
  h.to_tracker(p);
  h.applied(h.for_tracker());
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_FALSE(h.collect());  // texts unchanged (none offered)
}

/// An armed throw at T20 released at 1.0 s that hit the board `off` from T20's target point at
/// 1.36 s (the simulator's truth).
BackendOutcome t20_throw(const model::Dartboard& board, const Vec2& off) {
  BackendOutcome o;
  o.known = o.armed = o.impacted = true;
  o.target = o.area = {model::Ring::kTriple, 20};
  o.impact_board = board.target_position(o.target) + off;
  o.release_time = 1.0;
  o.impact_time = 1.36;
  return o;
}

TEST(ThrowScore, TruthCountsHitsAndTimesOnlyArmedThrows) {
  const config::Config c = config::load_config();
  ThrowScore score(c.board);
  const model::Dartboard board(c.board);
  BackendOutcome o = t20_throw(board, Vec2(0.001, 0.0));
  ThrowTiming tm;
  tm.detected = 1.03;
  tm.first_prediction = 1.05;
  score.score_truth(o, tm, 1.30, SeenImpact{});
  EXPECT_EQ(score.throws(), 1);
  EXPECT_EQ(score.hits(), 1);
  EXPECT_NEAR(score.last().miss_distance, 0.001, 1e-12);
  EXPECT_NEAR(score.last().release_to_detection, 0.03, 1e-12);
  EXPECT_NEAR(score.last().release_to_settled, 0.30, 1e-12);
  o.armed = false;  // thrown while not armed: the state machine's times are not this throw's
  o.area = {model::Ring::kOuterSingle, 20};
  score.score_truth(o, tm, 1.30, SeenImpact{});
  EXPECT_EQ(score.throws(), 2);
  EXPECT_EQ(score.hits(), 1);
  EXPECT_TRUE(std::isnan(score.last().release_to_detection));
  EXPECT_TRUE(std::isnan(score.last().release_to_settled));
  EXPECT_NEAR(score.last().release_to_impact, 0.36, 1e-12);
  score.score_estimate({model::Ring::kBull, 0}, Vec2::Zero(), SeenImpact{});  // a robot: estimated
  EXPECT_FALSE(score.last().truth);
  EXPECT_EQ(score.last().area, (model::TargetArea{model::Ring::kBull, 0}));
  EXPECT_EQ(score.hits(), 2);
  EXPECT_TRUE(std::isnan(score.last().release_to_impact));
}

/// A tracking message of one new frame with the seen board's points.
TrackingMessage seen_frame(std::uint64_t& frames, const Vec2* impact, const Vec2* tip) {
  TrackingMessage m;
  m.frames = ++frames;
  m.impact_on_board_valid = impact != nullptr;
  if (impact != nullptr) m.impact_on_board = *impact;
  m.tip_on_board_valid = tip != nullptr;
  if (tip != nullptr) m.tip_on_board = *tip;
  return m;
}

TEST(SeenImpact, KeepsTheLastCatchingPredictionAndAveragesTheHold) {
  SeenImpact seen;
  std::uint64_t n = 0;
  const Vec2 p1(0.010, 0.100), p2(0.011, 0.101), tip_a(0.0114, 0.1006), tip_b(0.0116, 0.1010);
  seen.on_cycle(CatchState::kArmed, seen_frame(n, nullptr, &tip_a), true);  // held in the hand
  seen.on_cycle(CatchState::kTracking, seen_frame(n, nullptr, &tip_a), true);
  EXPECT_EQ(seen.seen_frames(), 0);  // only the hold after the impact counts
  seen.on_cycle(CatchState::kCatching, seen_frame(n, &p1, nullptr), true);
  const TrackingMessage last = seen_frame(n, &p2, nullptr);
  seen.on_cycle(CatchState::kCatching, last, true);
  seen.on_cycle(CatchState::kCatching, seen_frame(n, nullptr, nullptr), true);  // no board fit
  EXPECT_EQ(seen.predicted(), p2);
  EXPECT_FALSE(seen.valid());
  seen.on_cycle(CatchState::kHold, seen_frame(n, &p1, &tip_a), true);  // a hold's prediction: no
  const TrackingMessage held = seen_frame(n, nullptr, &tip_b);
  seen.on_cycle(CatchState::kHold, held, true);
  seen.on_cycle(CatchState::kHold, held, false);  // the same frame again: counted once
  seen.on_cycle(CatchState::kReturning, seen_frame(n, nullptr, &tip_b), true);
  EXPECT_EQ(seen.predicted(), p2);
  EXPECT_EQ(seen.seen_frames(), 2);
  EXPECT_LT((seen.seen() - 0.5 * (tip_a + tip_b)).norm(), 1e-15);
  EXPECT_TRUE(seen.valid());
  // The next arm starts over.
  seen.on_cycle(CatchState::kArmed, seen_frame(n, nullptr, nullptr), true);
  EXPECT_EQ(seen.seen_frames(), 0);
  EXPECT_TRUE(std::isnan(seen.predicted().x()));
  EXPECT_TRUE(std::isnan(seen.seen().x()));
}

/// The seen impact of a throw whose last prediction was `predicted` and whose hold saw `tip`.
SeenImpact seen_throw(const Vec2& predicted, const Vec2& tip) {
  SeenImpact s;
  std::uint64_t n = 0;
  s.on_cycle(CatchState::kArmed, seen_frame(n, nullptr, nullptr), true);
  s.on_cycle(CatchState::kCatching, seen_frame(n, &predicted, nullptr), true);
  s.on_cycle(CatchState::kHold, seen_frame(n, nullptr, &tip), true);
  return s;
}

TEST(ThrowScore, SessionOffsetsAreMeansOfTheSeenImpactsWithTheirStandardErrors) {
  const config::Config c = config::load_config();
  ThrowScore score(c.board);
  const model::Dartboard board(c.board);
  BackendOutcome o = t20_throw(board, Vec2::Zero());
  const Vec2 t = board.target_position(o.target);
  const ThrowTiming tm;
  EXPECT_EQ(score.session_offset().throws, 0);
  EXPECT_TRUE(std::isnan(score.session_offset().landing.x()));
  // seen − predicted: (+0.3, −0.1), (+0.1, −0.1), (+0.2, −0.4) mm.
  const Vec2 d[3] = {{0.0003, -0.0001}, {0.0001, -0.0001}, {0.0002, -0.0004}};
  for (const Vec2& v : d) score.score_truth(o, tm, 1.3, seen_throw(t, t + v));
  EXPECT_LT((score.last().seen_minus_predicted - d[2]).norm(), 1e-15);
  EXPECT_EQ(score.last().seen_frames, 1);
  // An unarmed throw has no episode: the last throw's seen impact is not counted again.
  o.armed = false;
  score.score_truth(o, tm, 1.3, seen_throw(t, t + d[0]));
  EXPECT_TRUE(std::isnan(score.last().seen_minus_predicted.x()));
  // A throw without a seen impact (the stuck dart hidden) adds nothing either.
  o.armed = true;
  score.score_truth(o, tm, 1.3, SeenImpact{});
  const SessionOffset s = score.session_offset();
  EXPECT_EQ(s.throws, 3);
  // The predictions were on the target: landing (seen − target) and prediction offsets agree.
  for (const auto& [mean, se] :
       {std::pair{s.landing, s.landing_se}, std::pair{s.prediction, s.prediction_se}}) {
    EXPECT_NEAR(mean.x(), 0.0002, 1e-12);
    EXPECT_NEAR(mean.y(), -0.0002, 1e-12);
    EXPECT_NEAR(se.x(), 0.0001 / std::sqrt(3.0), 1e-12);              // s = 0.1 mm
    EXPECT_NEAR(se.y(), std::sqrt(0.03e-6) / std::sqrt(3.0), 1e-12);  // s = 0.173 mm
  }
  // With the aim offset applied the board aims at target + aim: a dart that lands there counts
  // as the same landing offset (the estimate does not move), seen − target shows the aim.
  const Vec2 aim(-0.0002, 0.0002);
  score.set_aim_offset(aim);
  EXPECT_EQ(score.session_offset().aim_offset, aim);
  score.score_truth(o, tm, 1.3, seen_throw(t + aim, t + aim + Vec2(0.0002, -0.0002)));
  EXPECT_LT((score.last().seen_minus_target - Vec2::Zero()).norm(), 1e-15);
  EXPECT_EQ(score.last().aim_offset, aim);
  EXPECT_EQ(score.session_offset().throws, 4);
  EXPECT_NEAR(score.session_offset().landing.x(), 0.0002, 1e-12);
  EXPECT_NEAR(score.session_offset().landing.y(), -0.0002, 1e-12);
  // A robot's throw is scored where the cameras saw the stuck dart.
  const Vec2 d20 = board.target_position({model::Ring::kDouble, 20});
  score.score_estimate(o.target, t, seen_throw(t, d20));
  EXPECT_EQ(score.last().area, (model::TargetArea{model::Ring::kDouble, 20}));
  EXPECT_EQ(score.session_offset().throws, 5);
}

}  // namespace
}  // namespace dartcatch::runtime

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

TEST(ThrowScore, TruthCountsHitsAndTimesOnlyArmedThrows) {
  const config::Config c = config::load_config();
  ThrowScore score(c.board);
  const model::Dartboard board(c.board);
  BackendOutcome o;
  o.known = o.armed = o.impacted = true;
  o.target = o.area = {model::Ring::kTriple, 20};
  o.impact_board = board.target_position(o.target) + Vec2(0.001, 0.0);
  o.release_time = 1.0;
  o.impact_time = 1.36;
  ThrowTiming tm;
  tm.detected = 1.03;
  tm.first_prediction = 1.05;
  score.score_truth(o, tm, 1.30);
  EXPECT_EQ(score.throws(), 1);
  EXPECT_EQ(score.hits(), 1);
  EXPECT_NEAR(score.last().miss_distance, 0.001, 1e-12);
  EXPECT_NEAR(score.last().release_to_detection, 0.03, 1e-12);
  EXPECT_NEAR(score.last().release_to_settled, 0.30, 1e-12);
  o.armed = false;  // thrown while not armed: the state machine's times are not this throw's
  o.area = {model::Ring::kOuterSingle, 20};
  score.score_truth(o, tm, 1.30);
  EXPECT_EQ(score.throws(), 2);
  EXPECT_EQ(score.hits(), 1);
  EXPECT_TRUE(std::isnan(score.last().release_to_detection));
  EXPECT_TRUE(std::isnan(score.last().release_to_settled));
  EXPECT_NEAR(score.last().release_to_impact, 0.36, 1e-12);
  score.score_estimate({model::Ring::kBull, 0}, Vec2::Zero());  // a robot: estimated
  EXPECT_FALSE(score.last().truth);
  EXPECT_EQ(score.last().area, (model::TargetArea{model::Ring::kBull, 0}));
  EXPECT_EQ(score.hits(), 2);
  EXPECT_TRUE(std::isnan(score.last().release_to_impact));
}

}  // namespace
}  // namespace dartcatch::runtime

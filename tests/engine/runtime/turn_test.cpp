// Darts in the board (issue 19): a dart stays in the board when the player throws the next one,
// moves with it and shows its markers; a dart whose body meets a stuck dart's is deflected and
// counted; a turn of three darts leaves them in the board until the player pulls them.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "config/config.hpp"
#include "runtime/catch_loop.hpp"
#include "runtime/replay/tracking_replay.hpp"
#include "runtime/sim_world.hpp"
#include "sim/rigid_plant.hpp"
#include "support/recorded_throw.hpp"
#include "support/test_config.hpp"

namespace dartcatch::runtime {
namespace {

const model::TargetArea kT20{model::Ring::kTriple, 20};

/// One throw of `seed` with the board held at home (drives off, brakes on) until it landed.
sim::ThrowOutcome throw_at_rest(SimWorld& w, std::uint64_t seed) {
  w.start_throw(seed, w.time() + 0.02, kT20);
  for (int k = 0; k < 8 * 8000; ++k) {
    w.advance_without_data();
    const sim::ThrowPhase p = w.thrower().phase();
    if (p == sim::ThrowPhase::kStuck || p == sim::ThrowPhase::kMissedBoard) break;
  }
  return w.thrower().outcome();
}

// The same throw twice at a board that does not move: the second dart flies exactly into the
// first. With the first still in the board its body meets the stuck dart's, it is deflected
// (it lands elsewhere) and the collision is counted; with the first pulled it lands where the
// first did.
TEST(SimWorldTurn, ADartThatMeetsAStuckDartIsDeflectedAndCounted) {
  const config::Config& c = test::shipped_config();
  SimWorld w(c, sim::PlantKind::kRigid, "amateur", 5);
  const sim::ThrowOutcome first = throw_at_rest(w, 41);
  ASSERT_TRUE(first.impacted);
  EXPECT_EQ(w.stuck_darts(), 0);
  EXPECT_EQ(w.collisions(), 0);

  const sim::ThrowOutcome second = throw_at_rest(w, 41);  // the first stays in the board
  EXPECT_EQ(w.stuck_darts(), 1);
  // … and weighs on it.
  const auto& plant = dynamic_cast<const sim::RigidPlant&>(w.plant());
  EXPECT_DOUBLE_EQ(plant.robot().payload(), c.dart.body.mass);
  EXPECT_GT(c.dart.body.mass, 0.0);
  EXPECT_TRUE(w.collided());
  EXPECT_EQ(w.collisions(), 1);
  EXPECT_GT((second.tip_world - first.tip_world).norm(), 0.005)
      << "a deflected dart does not land where the stuck one is";
  // The stuck dart is where the first one stuck, along its axis.
  const model::DartPose stuck = w.stuck_pose(0);
  EXPECT_LT((stuck.tip - first.tip_world).norm(), 1e-6);

  w.pull_darts();
  EXPECT_EQ(w.stuck_darts(), 0);
  EXPECT_EQ(plant.robot().payload(), 0.0);
  const sim::ThrowOutcome third = throw_at_rest(w, 41);
  EXPECT_FALSE(w.collided());
  EXPECT_EQ(w.collisions(), 1);
  EXPECT_LT((third.tip_world - first.tip_world).norm(), 1e-9);
}

// A stuck dart's three markers stay in the frames when the player picks up the next dart.
TEST(SimWorldTurn, AStuckDartShowsItsMarkersBesideTheNextDart) {
  config::Config c = test::shipped_config();
  c.camera.noise_sigma.setZero();
  c.camera.missing_probability = 0.0;
  c.camera.ghosts_max = 0;
  c.board.marker_count = 0;
  SimWorld w(c, sim::PlantKind::kRigid, "amateur", 5);
  ASSERT_TRUE(throw_at_rest(w, 41).impacted);
  w.start_throw(42, w.time() + 0.02, kT20);  // the next dart in the hand: the first stays
  int seen = 0;
  for (int k = 0; k < 800; ++k) {  // 0.1 s: the dart is in the hand after the first frames
    w.advance_without_data();
    if (const CameraFrame* f = w.next_arrived_frame()) seen = std::max(seen, f->count);
  }
  EXPECT_EQ(seen, 3 + 3) << "the stuck dart's markers and the next dart's in the hand";
  EXPECT_EQ(w.stuck_darts(), 1);
}

// A turn: three darts 2–4 s apart, each caught with the earlier ones in the board; the engine
// saw the stuck darts and the player pulled them at the end.
TEST(CatchLoopTurn, ThreeDartsStayInTheBoardUntilTheTurnIsOver) {
  CatchLoop loop(test::shipped_config(), CatchLoopOptions{});
  const std::vector<ThrowReport> r = loop.run_turn(kT20, {101, 102, 103}, 6);
  ASSERT_EQ(r.size(), 3u);
  const sim::TurnParams& turn = test::shipped_config().thrower_sim.turn;
  for (int k = 0; k < 3; ++k) {
    const ThrowReport& t = r[static_cast<std::size_t>(k)];
    EXPECT_EQ(t.index, 6 + k);
    EXPECT_EQ(t.dart_in_turn, k);
    EXPECT_TRUE(t.impacted) << k;
    EXPECT_FALSE(t.collided) << k;
    EXPECT_EQ(t.stuck_darts, k) << k;
    EXPECT_EQ(t.stuck_darts_seen, k) << "the engine tracks the darts in the board, dart " << k;
    if (k > 0) {
      const double gap = t.start_time - r[static_cast<std::size_t>(k - 1)].start_time;
      EXPECT_GE(gap, turn.interval_min - 1e-9) << k;
      EXPECT_LE(gap, turn.interval_max + 0.5) << k;  // + waiting for the board to be ready
      EXPECT_GE(t.plan_gap, test::shipped_config().rotation.clearance.margin) << k;
    }
  }
  EXPECT_EQ(loop.world().stuck_darts(), 0);
  EXPECT_FALSE(loop.world().dart_visible());
  // The controller's mass carries the darts its tracker holds in the board: the first two (the
  // third is still a static track when its hold ends, stuck_darts.settle_time).
  EXPECT_NEAR(loop.control().controller().payload(), 2 * test::shipped_config().dart.body.mass,
              1e-12);
}

// A turn's throw logs start where the engine's tracker started (the planner's turn, the darts
// already in the board: /start), so each dart's log replays bit for bit — without them the
// first dart's set-points differed by 14 mm (the turn's edge) and the later darts' from their
// first frame (a stuck dart's markers taken for no dart's).
TEST(CatchLoopTurn, EachDartsLogReplaysBitForBit) {
  const std::vector<io::ThrowLog> logs = test::record_catch_loop_turn(kT20, {101, 102, 103});
  ASSERT_EQ(logs.size(), 3u);
  for (std::size_t k = 0; k < logs.size(); ++k) {
    const io::ThrowLog& log = logs[k];
    ASSERT_TRUE(log.has_start) << k;
    EXPECT_EQ(log.start.turn, 1) << k;
    // The darts before it that the tracker held as darts in the board at the arm (the last
    // one may still be a static track then: it becomes a stuck dart at this throw's detection).
    EXPECT_LE(log.start.stuck_darts, k) << k;
    EXPECT_GE(log.start.stuck_darts, k == 0 ? 0 : 1) << k;
    const config::Config c = config::load_config_from_texts(log.config);
    const replay::ReplayResult r = replay::replay_tracking(log, c, c.recorder.replay_lead_time);
    EXPECT_TRUE(r.identical) << "dart " << k << ": " << r.first_difference;
    EXPECT_EQ(r.max_set_point_difference, 0.0) << k;
  }
}

}  // namespace
}  // namespace dartcatch::runtime

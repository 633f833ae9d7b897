// Throws of the closed-loop simulator replayed through the tracker: the camera frames the engine
// saw in `dartcatch-cli simulate` (amateur thrower, perturbed true dart, camera.yaml noise).
//
// Throw 773 of `simulate --throws 1000 --target T20 --seed 1` was the one tracking failure of
// that run: 36 ms after the airborne switch one update moved r̂_D by 26 cm (innovations ≤ 1 cm),
// the estimate flew off, a false impact dropped the track and the board went 146 mm from the
// dart. Cause: the covariance update after the P = 10⁸·I reset of Eq. 6.39 left P indefinite
// (see dart_observer.hpp); the square-root filter fixed it.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

#include "runtime/catch_loop.hpp"
#include "runtime/monte_carlo.hpp"
#include "sim/camera_system.hpp"
#include "sim/thrower.hpp"
#include "support/test_config.hpp"
#include "tracking/tracker.hpp"

namespace dartcatch::tracking {
namespace {

const model::TargetArea kT20{model::Ring::kTriple, 20};

struct RecordedFrame {
  CameraFrame frame;
  Vec3 true_position;  ///< r_D at the capture time [m] (truth); NaN once the dart has stopped
};

struct RecordedThrow {
  std::vector<RecordedFrame> frames;
  double release_time = 0.0;
  double impact_time = 0.0;    ///< NaN: the dart missed the board
  Vec2 impact = Vec2::Zero();  ///< true tip crossing, robot frame [m]
};

// The frames of throw `index` of a `simulate` run with `run_seed`, as run_monte_carlo makes them:
// a fresh CatchLoop, reset_ready (the drives' enable sequence sets the start time), arm, the
// throw starts 20 ms later. The frames depend only on the camera seed and exposure grid
// (sim::CameraSystem from t = 0) and the thrower (its RK4 grid does not depend on how often it
// is advanced), not on the robot, before the impact — so after the enable sequence the world is
// replayed without the 8 kHz control loop (which costs minutes under ASan), as SimWorld's
// expose_until does it, with the board held at home. Frames come in capture order (arrival
// times are non-decreasing). The true r_D is taken at each exposure.
RecordedThrow record_throw(std::uint64_t run_seed, int index) {
  const config::Config& cfg = test::shipped_config();
  const std::uint64_t seed = runtime::throw_seed(run_seed, index);
  double t_armed = 0.0;
  Pose home = Pose::Zero();
  {
    runtime::CatchLoop loop(cfg,
                            runtime::CatchLoopOptions{sim::PlantKind::kRigid, "amateur", run_seed});
    loop.reset_ready(seed);
    EXPECT_TRUE(loop.command(runtime::OperatorCommand::kArm, kT20).ok());
    t_armed = loop.time();
    home = loop.control().home();
  }
  const double t_start = t_armed + 0.02;  // as CatchLoop::run_throw
  sim::SimulatedThrower thrower(cfg.thrower_sim, cfg.dart, cfg.board, "amateur");
  sim::CameraSystem cameras(cfg.camera, seed);
  cameras.set_board_pose(home);
  bool started = false;
  RecordedThrow r;
  RecordedFrame rf;
  for (;;) {
    const double te = cameras.next_exposure_time();
    if (!started && te > t_armed + 1e-12) {  // frames up to t_armed were exposed without it
      thrower.start(seed, t_start, kT20);
      started = true;
    }
    std::array<Vec3, 3> markers{};
    int n = 0;
    if (started) {
      thrower.advance(te, home);
      if (thrower.phase() != sim::ThrowPhase::kIdle) {
        markers = thrower.markers();
        n = 3;
      }
    }
    cameras.capture(std::span<const Vec3>(markers.data(), static_cast<std::size_t>(n)), rf.frame);
    const bool flying = thrower.phase() == sim::ThrowPhase::kAirborne ||
                        thrower.phase() == sim::ThrowPhase::kHandHeld;
    rf.true_position = flying ? Vec3(thrower.true_state().head<3>()) : Vec3::Constant(std::nan(""));
    r.frames.push_back(rf);
    const sim::ThrowPhase phase = thrower.phase();
    const bool over = phase == sim::ThrowPhase::kStuck || phase == sim::ThrowPhase::kMissedBoard;
    if ((over && te > thrower.outcome().impact_time + 0.05) || te > t_start + 3.0) break;
  }
  const sim::ThrowOutcome& o = thrower.outcome();
  r.release_time = o.release_time;
  r.impact_time = o.impacted ? o.impact_time : std::nan("");
  r.impact = o.tip_world.head<2>();
  return r;
}

double min_eigenvalue(const StateCovariance& P) {
  return Eigen::SelfAdjointEigenSolver<StateCovariance>(P, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

// Throws 773 and 914 of `simulate --throws 1000 --target T20 --seed 1`: before the square-root
// filter 773 missed by 145 mm and 914's board went so far off that the dart missed the board
// face (the closing note of session 3 took 914 for a workspace limit). Both had P indefinite.
class ClosedLoopThrow : public ::testing::TestWithParam<int> {};

TEST_P(ClosedLoopThrow, IsTrackedToTheBoard) {
  const config::Config& cfg = test::shipped_config();
  const int index = GetParam();
  const RecordedThrow th = record_throw(1, index);
  ASSERT_TRUE(std::isfinite(th.impact_time)) << "the dart of throw " << index << " hits the board";
  Tracker tracker(cfg.observer, cfg.dart, cfg.board, cfg.robot, cfg.impact, cfg.rotation);
  TrackerOutput out;
  int detected = 0, impacts = 0, lost_after_detection = 0, rejected = 0;
  double detect_time = std::nan(""), impact_event_time = std::nan("");
  int indefinite = 0;  // airborne frames with P indefinite
  double first_indefinite = std::nan("");
  double worst_error = 0.0, worst_error_time = 0.0;
  Vec2 prediction_150ms = Vec2::Constant(std::nan("")), last_prediction = prediction_150ms;
  for (const RecordedFrame& rf : th.frames) {
    const double t = rf.frame.capture_time();
    (void)tracker.step(rf.frame, kT20, out);
    if (out.has(kEventThrowDetected)) {
      ++detected;
      detect_time = t;
    }
    if (detected > 0 && out.has(kEventTrackLost)) ++lost_after_detection;
    // After the impact the dart stops dead and the airborne model's prediction is rightly
    // rejected; count the flight only.
    if (out.has(kEventUpdateRejected) && t < th.impact_time) ++rejected;
    if (out.has(kEventImpact)) {
      ++impacts;
      impact_event_time = t;
    }
    if (detected == 1 && impacts == 0 && out.stage == model::FlightStage::kAirborne) {
      // From 10 ms after the switch (P = 10⁸·I needs a few frames for the rates), the estimate
      // stays with the dart; in throw 773 at t = 1.6444 s it had jumped 26 cm.
      const double e = (out.state.head<3>() - rf.true_position).norm();
      if (t > detect_time + 0.010 && std::isfinite(e) && e > worst_error) {
        worst_error = e;
        worst_error_time = t;
      }
      // P must stay positive semi-definite (throw 773: λ_min = −0.2 before the jump).
      if (min_eigenvalue(out.covariance) < -1e-9 * out.covariance.norm()) {
        if (indefinite++ == 0) first_indefinite = t;
      }
    }
    if (out.impact_valid) {
      if (t <= th.impact_time - 0.150) prediction_150ms = out.impact.new_impact;
      if (t <= th.impact_time) last_prediction = out.impact.new_impact;
    }
  }
  std::printf(
      "throw %d: worst |r̂_D − r_D| %.2f mm at t = %.4f s; prediction 150 ms before "
      "impact off by %.3f mm, last by %.3f mm; %d rejected updates\n",
      index, 1e3 * worst_error, worst_error_time, 1e3 * (prediction_150ms - th.impact).norm(),
      1e3 * (last_prediction - th.impact).norm(), rejected);
  EXPECT_EQ(indefinite, 0) << "P indefinite first at t = " << first_indefinite << " s";
  EXPECT_EQ(detected, 1);
  EXPECT_EQ(lost_after_detection, 0) << "the airborne track was dropped";
  EXPECT_EQ(impacts, 1);
  EXPECT_NEAR(impact_event_time, th.impact_time, 0.005) << "false impact event";
  EXPECT_LT(worst_error, 0.005) << "estimate 10 ms after the switch, worst at t = "
                                << worst_error_time << " s";
  EXPECT_LT((prediction_150ms - th.impact).norm(), 0.003)
      << "prediction 150 ms before impact " << prediction_150ms.transpose() << ", truth "
      << th.impact.transpose();
  EXPECT_LT((last_prediction - th.impact).norm(), 0.001)
      << "last prediction " << last_prediction.transpose() << ", truth " << th.impact.transpose();
  EXPECT_EQ(rejected, 0) << "the ekf.max_nis gate fired during the flight";
}

INSTANTIATE_TEST_SUITE_P(Seed1T20, ClosedLoopThrow, ::testing::Values(773, 914));

}  // namespace
}  // namespace dartcatch::tracking

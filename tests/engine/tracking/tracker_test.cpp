// The per-frame pipeline (Fig. 6.1): events, two darts, lost tracks, bad frames, no allocation.

#include "tracking/tracker.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <random>

#include "accuracy_harness.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"
#include "tracking_test_util.hpp"

namespace dartcatch::tracking {
namespace {

using sim::SyntheticThrow;  // the world generator (engine/sim)
using sim::ThrowGenerator;

const model::TargetArea kT20{model::Ring::kTriple, 20};

struct Fixture {
  const config::Config& c = test::shipped_config();
  model::DartModel model{c.dart};
  ThrowGenerator gen{model, c.camera, c.thrower, c.board.surface_z};
  std::unique_ptr<Tracker> tracker = accuracy::make_tracker(c);
};

TEST(Tracker, EventsOfOneThrowComeOnceAndInOrder) {
  Fixture f;
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(test_util::sweep(20, 5));
       ++seed) {
    const SyntheticThrow th = f.gen.generate(seed);
    f.tracker->reset();
    TrackerOutput out;
    std::vector<std::uint32_t> order;
    int started = 0;
    double t_detect = 0.0, t_first = 0.0;
    for (const CameraFrame& fr : th.frames) {
      // The status is a function of the output (status_of: what a log's row can tell).
      const TrackerStatus status = f.tracker->step(fr, kT20, out);
      ASSERT_EQ(status, status_of(out)) << "seed " << seed;
      for (std::uint32_t e : {kEventThrowDetected, kEventFirstValidPrediction, kEventImpact}) {
        if ((out.events & e) != 0u) order.push_back(e);
      }
      if (out.has(kEventTrackStarted)) ++started;
      if (out.has(kEventThrowDetected)) t_detect = fr.capture_time();
      if (out.has(kEventFirstValidPrediction)) {
        t_first = fr.capture_time();
        EXPECT_TRUE(out.impact_valid);
        EXPECT_TRUE(out.set_point_valid) << "seed " << seed;
        EXPECT_TRUE(out.plan.new_set_point.allFinite());
      }
      if (out.impact_valid) {
        EXPECT_EQ(out.stage, model::FlightStage::kAirborne);
        EXPECT_GT(fr.capture_time(), th.release_time) << "seed " << seed;
      }
      EXPECT_TRUE(out.state.allFinite());
      EXPECT_TRUE(out.covariance.allFinite());
    }
    EXPECT_EQ(order, (std::vector<std::uint32_t>{kEventThrowDetected, kEventFirstValidPrediction,
                                                 kEventImpact}))
        << "seed " << seed;
    EXPECT_GE(started, 1) << "seed " << seed;
    EXPECT_GT(t_detect, th.release_time) << "seed " << seed;
    EXPECT_GT(t_first, t_detect) << "seed " << seed;
  }
}

TEST(Tracker, RealTimeStepAllocatesNothing) {
  Fixture f;
  const SyntheticThrow th = f.gen.generate(7);
  TrackerOutput out;
  std::size_t allocations = 0;
  int valid = 0;
  {
    test::AllocationScope scope;
    for (const CameraFrame& fr : th.frames) {
      (void)f.tracker->step(fr, kT20, out);
      valid += out.impact_valid ? 1 : 0;
    }
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(valid, 50);  // the hot path ran through assignment, EKF, prediction and planning
}

// Two darts in view: the thrown one must be picked — a dart stuck in the board never arms, a
// dart held still never moves fast towards the board.
TEST(Tracker, PicksTheThrownDartWhenASecondDartIsInView) {
  Fixture f;
  const double l_t = f.c.dart.l_T;
  const std::array<Vec3, 3> second{Vec3(0.05, 0.05, f.c.board.surface_z + l_t),    // in the board
                                   Vec3(-0.10, -0.12, f.c.board.surface_z + l_t),  // in the board
                                   Vec3(0.30, 0.00, 2.30)};                        // held still
  for (std::uint64_t seed = 100; seed < 100u + static_cast<std::uint64_t>(test_util::sweep(30, 6));
       ++seed) {
    const Vec3& other = second[seed % 3];
    const SyntheticThrow th = f.gen.generate(seed, &other);
    f.tracker->reset();
    f.tracker->forget_stuck_darts();  // a new session: the last seed's dart is not in this board
    TrackerOutput out;
    bool detected = false;
    int max_tracks = 0, max_stuck = 0;
    Vec2 last_valid = Vec2::Constant(1e9);
    for (const CameraFrame& fr : th.frames) {
      const TrackerStatus status = f.tracker->step(fr, kT20, out);
      ASSERT_EQ(status, status_of(out)) << "seed " << seed;
      max_tracks = std::max(max_tracks, out.active_tracks);
      max_stuck = std::max(max_stuck, out.stuck_darts);
      if (out.has(kEventThrowDetected)) {
        detected = true;
        // The detected track is the thrown dart: it is where the true dart is.
        const std::size_t k = static_cast<std::size_t>(&fr - th.frames.data());
        EXPECT_LT((out.state.head<3>() - th.truth[k].z.head<3>()).norm(), 0.01) << "seed " << seed;
      }
      if (out.impact_valid &&
          1e-9 * static_cast<double>(fr.arrival_time_ns) < th.impact_time - 0.15) {
        last_valid = out.impact.new_impact;
      }
    }
    EXPECT_TRUE(detected) << "seed " << seed;
    EXPECT_EQ(max_tracks, 2) << "seed " << seed << ": both darts should have been followed";
    // A dart in the board becomes a stuck dart of the board (stuck_darts.hpp); one held still
    // never does.
    EXPECT_EQ(max_stuck, seed % 3 == 2 ? 0 : 1) << "seed " << seed;
    EXPECT_LT((last_valid - th.impact_point).norm(), 3e-3) << "seed " << seed;
  }
}

TEST(Tracker, BeforeAThrowTheFastestTrackIsReported) {
  Fixture f;
  const Vec3 board_dart(0.05, 0.05, f.c.board.surface_z + f.c.dart.l_T);
  const SyntheticThrow th = f.gen.generate(200, &board_dart);
  TrackerOutput out;
  int reported_thrown = 0, launch_frames = 0;
  for (std::size_t k = 0; k < th.frames.size(); ++k) {
    (void)f.tracker->step(th.frames[k], kT20, out);
    const double t = th.frames[k].capture_time();
    // During the launch (last 60 ms before release) the hand-held dart is the fast one.
    // (the dart in the board is a track, then a stuck dart of the board: stuck_darts.hpp)
    if (t > th.release_time - 0.06 && t < th.release_time &&
        out.active_tracks + out.stuck_darts == 2) {
      ++launch_frames;
      if ((out.state.head<3>() - th.truth[k].z.head<3>()).norm() < 0.01) ++reported_thrown;
    }
  }
  ASSERT_GT(launch_frames, 10);
  EXPECT_EQ(reported_thrown, launch_frames);
}

TEST(Tracker, LostDartIsDroppedAfterTLost) {
  Fixture f;
  const SyntheticThrow th = f.gen.generate(300);
  TrackerOutput out;
  // 100 frames of the hand-held dart, then frames without any marker.
  for (std::size_t k = 0; k < 100; ++k) (void)f.tracker->step(th.frames[k], kT20, out);
  ASSERT_EQ(out.active_tracks, 1);
  CameraFrame empty = th.frames[99];
  const double lost = f.c.observer.assignment.lost_time;
  bool dropped = false;
  double dropped_after = 0.0;
  for (int j = 1; j < 100 && !dropped; ++j) {
    empty.clear();
    empty.capture_time_ns = th.frames[99].capture_time_ns + j * 2777778;
    (void)f.tracker->step(empty, kT20, out);
    if (out.has(kEventTrackLost)) {
      dropped = true;
      dropped_after =
          1e-9 * static_cast<double>(empty.capture_time_ns - th.frames[99].capture_time_ns);
    }
  }
  ASSERT_TRUE(dropped);
  EXPECT_GT(dropped_after, lost);
  EXPECT_LT(dropped_after, lost + 0.003);
  EXPECT_EQ(out.active_tracks, 0);
}

TEST(Tracker, BadFramesAreSurvived) {
  Fixture f;
  const SyntheticThrow th = f.gen.generate(400);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TrackerOutput out;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(0, 9);
  int rejected = 0;
  for (std::size_t k = 0; k < th.frames.size(); ++k) {
    CameraFrame fr = th.frames[k];
    switch (pick(rng)) {
      case 0:  // NaN and inf markers
        for (int i = 0; i < fr.count; i += 2)
          fr.markers[static_cast<std::size_t>(i)].position.x() = nan;
        break;
      case 1:  // an old frame arrives late: rejected
        if (k > 5) fr = th.frames[k - 5];
        break;
      case 2:  // the frame is full of ghosts around the dart
        for (int i = fr.count; i < kMaxFrameMarkers; ++i) {
          RawMarker g = fr.markers[0];
          g.position += Vec3(0.01 * (i % 5), 0.013 * (i % 3), -0.007 * (i % 7));
          fr.add(g);
        }
        break;
      default:
        break;
    }
    (void)f.tracker->step(fr, kT20, out);
    rejected += out.has(kEventFrameRejected) ? 1 : 0;
    ASSERT_TRUE(out.state.allFinite()) << "frame " << k;
    ASSERT_TRUE(out.covariance.allFinite()) << "frame " << k;
    if (out.impact_valid) ASSERT_TRUE(out.impact.new_impact.allFinite()) << "frame " << k;
  }
  EXPECT_GT(rejected, 0);
}

// The defined reaction to an airborne filter that contradicts its markers (ekf.max_nis gate):
// after tracker.restart_after_rejections rejected updates in a row it restarts from the frame's
// triple (Eq. 6.39) instead of losing the thrown dart after T_lost. Provoked by shifting every
// marker 1 cm in x from 60 ms after the detection on (a camera bumped mid-flight: within the
// 2 cm assignment gate, 20 σ of the marker noise).
struct BumpResult {
  int rejected = 0, restarts = 0, lost = 0, impacts = 0;
  Vec2 last_prediction = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
};

BumpResult run_bumped_throw(const config::Config& c, const SyntheticThrow& th, const Vec3& bump) {
  const std::unique_ptr<Tracker> tracker = accuracy::make_tracker(c);
  TrackerOutput out;
  double detected = std::numeric_limits<double>::infinity();
  BumpResult r;
  for (const CameraFrame& original : th.frames) {
    CameraFrame fr = original;
    const double t = fr.capture_time();
    if (t > detected + 0.060) {
      for (int i = 0; i < fr.count; ++i) fr.markers[static_cast<std::size_t>(i)].position += bump;
    }
    (void)tracker->step(fr, kT20, out);
    if (out.has(kEventThrowDetected)) detected = t;
    if (t > detected && t < th.impact_time) {
      r.rejected += out.has(kEventUpdateRejected) ? 1 : 0;
      r.restarts += out.has(kEventFilterRestarted) ? 1 : 0;
      r.lost += out.has(kEventTrackLost) ? 1 : 0;
      if (out.impact_valid) r.last_prediction = out.impact.new_impact;
    }
    r.impacts += out.has(kEventImpact) ? 1 : 0;
  }
  return r;
}

TEST(Tracker, AnAirborneFilterThatContradictsItsMarkersRestartsInsteadOfLosingTheDart) {
  Fixture f;
  const Vec3 bump(0.01, 0.0, 0.0);
  const int restart_after = f.c.observer.tracker.restart_after_rejections;
  ASSERT_GT(restart_after, 0);
  for (int k = 0; k < test_util::sweep(3, 1); ++k) {
    const std::uint64_t seed = 501 + static_cast<std::uint64_t>(k);
    const SyntheticThrow th = f.gen.generate(seed);
    const BumpResult r = run_bumped_throw(f.c, th, bump);
    EXPECT_EQ(r.rejected, restart_after) << "seed " << seed;
    EXPECT_EQ(r.restarts, 1) << "seed " << seed;
    EXPECT_EQ(r.lost, 0) << "seed " << seed;
    EXPECT_EQ(r.impacts, 1) << "seed " << seed;
    // The restarted filter follows the (shifted) markers: the impact 1 cm to the right.
    const Vec2 shifted = th.impact_point + bump.head<2>();
    EXPECT_LT((r.last_prediction - shifted).norm(), 0.002)
        << "seed " << seed << ": " << r.last_prediction.transpose() << " vs "
        << shifted.transpose();
    // Without the restart the gate keeps rejecting and T_lost drops the thrown dart.
    config::Config no_restart = f.c;
    no_restart.observer.tracker.restart_after_rejections = 0;
    const BumpResult d = run_bumped_throw(no_restart, th, bump);
    EXPECT_EQ(d.restarts, 0);
    EXPECT_GE(d.lost, 1) << "seed " << seed;
  }
}

}  // namespace
}  // namespace dartcatch::tracking

namespace dartcatch::tracking {
namespace {

// Issue 19: a dart stuck in the board 12 mm beside where the thrown dart lands. Its markers sit
// where the thrown dart's markers arrive; the tracker makes it a stuck dart of the board (its
// tip and axis estimated from its markers) and never assigns one of its markers to the thrown
// dart — every marker assigned to the airborne track is nearer the thrown dart's true markers
// than the stuck dart's.
TEST(Tracker, AStuckDartsMarkerIsNeverTakenForTheFlyingDart) {
  Fixture f;
  const double l_t = f.c.dart.l_T;
  int checked = 0, near = 0;
  for (std::uint64_t seed = 300; seed < 300u + static_cast<std::uint64_t>(test_util::sweep(24, 6));
       ++seed) {
    const Vec2 impact = f.gen.generate(seed).impact_point;
    const Vec3 stuck_com(impact.x() + 0.012, impact.y(), f.c.board.surface_z + l_t);
    const SyntheticThrow th = f.gen.generate(seed, &stuck_com);
    const model::MarkerVector y_stuck =
        f.model.markers(test_util::dart_state(stuck_com));  // ϑ = ψ = 0: pointing at the board
    f.tracker->reset();
    f.tracker->forget_stuck_darts();
    TrackerOutput out;
    bool detected = false;
    for (std::size_t k = 0; k < th.frames.size(); ++k) {
      const CameraFrame& fr = th.frames[k];
      (void)f.tracker->step(fr, kT20, out);
      detected = detected || out.has(kEventThrowDetected);
      if (!detected || out.stage != model::FlightStage::kAirborne || out.track_id < 0) continue;
      ASSERT_EQ(out.stuck_darts, 1) << "seed " << seed << ": the dart in the board";
      const model::MarkerVector y_true = f.model.markers(th.truth[k].z);
      for (int s = 0; s < kNumDartMarkers; ++s) {
        if (!out.markers.present(s)) continue;
        const Vec3& p =
            fr.markers[static_cast<std::size_t>(out.markers.index[static_cast<std::size_t>(s)])]
                .position;
        double to_flying = 1e9, to_stuck = 1e9;
        for (int m = 0; m < 3; ++m) {
          to_flying = std::min(to_flying, (p - y_true.segment<3>(3 * m)).norm());
          to_stuck = std::min(to_stuck, (p - y_stuck.segment<3>(3 * m)).norm());
        }
        ++checked;
        near += to_stuck < 0.02 ? 1 : 0;
        ASSERT_LT(to_flying, to_stuck) << "seed " << seed << " frame " << k << " marker " << s;
      }
    }
    ASSERT_TRUE(detected) << "seed " << seed;
    // Its pose from its markers: the tip on the face where it is, the axis along +z.
    ASSERT_EQ(f.tracker->stuck_darts().count(), 1) << "seed " << seed;
    const model::DartPose& pose = f.tracker->stuck_darts().dart(0).pose;
    EXPECT_LT((pose.tip.head<2>() - stuck_com.head<2>()).norm(), 1e-3) << "seed " << seed;
    EXPECT_LT(std::abs(pose.tip.z()), 1e-3) << "seed " << seed;
    EXPECT_GT(pose.axis.z(), std::cos(0.02)) << "seed " << seed;
  }
  EXPECT_GT(near, 0) << "the stuck dart's markers came near the assigned ones: the test can fail";
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace dartcatch::tracking

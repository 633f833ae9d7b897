// Marker assignment (thesis Sect. 6.3): acquisition without prior, tracking with prior.

#include "tracking/marker_assignment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "support/test_config.hpp"
#include "tracking_test_util.hpp"

namespace dartcatch::tracking {
namespace {

using test_util::add_dart;
using test_util::dart_model;
using test_util::dart_state;
using test_util::raw;

const MarkerAssignment& assignment() {
  static const MarkerAssignment a(test::shipped_config().observer.assignment,
                                  test_util::geometry());
  return a;
}

model::DartState random_dart(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return dart_state(Vec3(0.5 * u(rng), 0.5 * u(rng), 1.2 + u(rng)), 0.6 * u(rng), 0.6 * u(rng));
}

void add_far_ghosts(CameraFrame& f, const Vec3& away_from, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int k = 0; k < n;) {
    const Vec3 g(u(rng), u(rng), 1.2 + u(rng));
    if ((g - away_from).norm() < 0.3) continue;
    f.add(raw(g));
    ++k;
  }
}

TEST(MarkerAssignment, AcquiresCompleteDartInAnyOrderAmongFarGhosts) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 2000; ++trial) {
    CameraFrame f;
    const model::DartState z = random_dart(rng);
    std::array<int, 3> idx = add_dart(f, z, rng, 3e-4);
    add_far_ghosts(f, z.head<3>(), trial % 6, rng);
    test_util::shuffle(f, rng, &idx);
    std::array<AssignedMarkers, kMaxDartsPerFrame> out{};
    ASSERT_EQ(assignment().acquire(f, {}, out), 1) << "trial " << trial;
    EXPECT_EQ(out[0].index, idx) << "trial " << trial << ": F, M, B mixed up";
    EXPECT_EQ(out[0].count(), 3);
  }
}

TEST(MarkerAssignment, GhostNextToTheDartDoesNotHideIt) {
  // The thesis accepts a box with exactly three markers; a ghost inside the box must not break
  // acquisition (we test all triples of the neighbourhood).
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-0.04, 0.04);
  int found = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    CameraFrame f;
    const model::DartState z = random_dart(rng);
    std::array<int, 3> idx = add_dart(f, z, rng, 3e-4);
    for (int k = 0; k < 1 + trial % 3; ++k) f.add(raw(z.head<3>() + Vec3(u(rng), u(rng), u(rng))));
    test_util::shuffle(f, rng, &idx);
    std::array<AssignedMarkers, kMaxDartsPerFrame> out{};
    const int n = assignment().acquire(f, {}, out);
    ASSERT_GE(n, 1) << "trial " << trial;
    if (out[0].index == idx) ++found;
  }
  // A ghost can by chance sit at a dart distance from two true markers and fit a little better;
  // that must stay rare.
  EXPECT_GE(found, 970) << "of 1000";
}

TEST(MarkerAssignment, TwoDartsAreReportedDisjoint) {
  std::mt19937 rng(13);
  CameraFrame f;
  std::array<int, 3> a = add_dart(f, dart_state(Vec3(0.05, 0.05, 0.03)), rng, 2e-4);
  std::array<int, 3> b = add_dart(f, dart_state(Vec3(0.0, 0.1, 2.2), 0.2, -0.1), rng, 2e-4);
  test_util::shuffle(f, rng, &a, &b);
  std::array<AssignedMarkers, kMaxDartsPerFrame> out{};
  ASSERT_EQ(assignment().acquire(f, {}, out), 2);
  EXPECT_TRUE((out[0].index == a && out[1].index == b) || (out[0].index == b && out[1].index == a));
  // Excluding one dart's markers leaves the other.
  MarkerMask ex;
  for (int i : a) ex.set(static_cast<std::size_t>(i));
  ASSERT_EQ(assignment().acquire(f, ex, out), 1);
  EXPECT_EQ(out[0].index, b);
}

TEST(MarkerAssignment, IncompleteOrWrongGeometryIsNotAcquired) {
  std::mt19937 rng(14);
  const model::DartState z = dart_state(Vec3(0.1, 0.0, 2.0));
  const model::MarkerVector y = dart_model().markers(z);
  std::array<AssignedMarkers, kMaxDartsPerFrame> out{};
  CameraFrame two;
  two.add(raw(y.segment<3>(0)));
  two.add(raw(y.segment<3>(3)));
  EXPECT_EQ(assignment().acquire(two, {}, out), 0);
  // Stretched dart: M–B 5 mm too long.
  CameraFrame wrong;
  wrong.add(raw(y.segment<3>(0)));
  wrong.add(raw(y.segment<3>(3)));
  const Vec3 axis = model::DartModel::axis(z);
  wrong.add(raw(Vec3(y.segment<3>(6)) + 0.005 * axis));
  EXPECT_EQ(assignment().acquire(wrong, {}, out), 0);
  // NaN and inf markers are ignored, the dart is still found.
  CameraFrame nan;
  add_dart(nan, z, rng);
  nan.add(raw(Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 2.0)));
  nan.add(raw(Vec3(0.0, std::numeric_limits<double>::infinity(), 2.0)));
  EXPECT_EQ(assignment().acquire(nan, {}, out), 1);
  CameraFrame empty;
  EXPECT_EQ(assignment().acquire(empty, {}, out), 0);
}

TEST(MarkerAssignment, TrackingAssignsOneTwoOrThreeMarkersToTheRightSlots) {
  std::mt19937 rng(15);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 3000; ++trial) {
    const model::DartState z = random_dart(rng);
    // Prediction off by a few mm.
    model::DartState zp = z;
    zp.head<3>() += 0.004 * Vec3(n(rng), n(rng), n(rng));
    zp[model::kPitch] += 0.02 * n(rng);
    const model::MarkerVector y_pred = dart_model().markers(zp);
    const model::MarkerVector y = dart_model().markers(z);
    const int keep_mask = 1 + trial % 7;  // bits F, M, B: every non-empty subset
    CameraFrame f;
    std::array<int, 3> idx{-1, -1, -1};
    for (int s = 0; s < 3; ++s) {
      if ((keep_mask >> s & 1) == 0) continue;
      idx[static_cast<std::size_t>(s)] = f.count;
      f.add(raw(Vec3(y.segment<3>(3 * s)) + 3e-4 * Vec3(n(rng), n(rng), n(rng))));
    }
    add_far_ghosts(f, z.head<3>(), trial % 4, rng);
    test_util::shuffle(f, rng, &idx);
    AssignedMarkers out;
    const AssignmentStatus st = assignment().track(f, {}, y_pred, zp.head<3>(), out);
    const int expected = __builtin_popcount(static_cast<unsigned>(keep_mask));
    ASSERT_EQ(st, expected == 3 ? AssignmentStatus::kComplete : AssignmentStatus::kPartial)
        << "trial " << trial << " mask " << keep_mask;
    EXPECT_EQ(out.index, idx) << "trial " << trial << " mask " << keep_mask;
  }
}

TEST(MarkerAssignment, TrackingRejectsGhostsNearThePredictionThatBreakTheGeometry) {
  // F and M present; a ghost 8 mm beyond B's prediction along the axis (inside the 20 mm gate)
  // is 8 mm off the M–B distance l_S and must not be taken as B.
  std::mt19937 rng(16);
  const model::DartState z = dart_state(Vec3(0.0, 0.0, 1.5), 0.1, 0.0);
  const model::MarkerVector y = dart_model().markers(z);
  CameraFrame f;
  f.add(raw(y.segment<3>(0)));
  f.add(raw(y.segment<3>(3)));
  f.add(raw(Vec3(y.segment<3>(6)) + 0.008 * model::DartModel::axis(z)));
  AssignedMarkers out;
  ASSERT_EQ(assignment().track(f, {}, y, z.head<3>(), out), AssignmentStatus::kPartial);
  EXPECT_EQ(out.index, (std::array<int, 3>{0, 1, -1}));
  // A lone marker far from every prediction: nothing.
  CameraFrame far;
  far.add(raw(z.head<3>() + Vec3(0.1, 0.0, 0.0)));
  EXPECT_EQ(assignment().track(far, {}, y, z.head<3>(), out), AssignmentStatus::kNone);
  // Excluded markers are not used.
  CameraFrame ex = f;
  MarkerMask mask;
  mask.set(0);
  ASSERT_EQ(assignment().track(ex, mask, y, z.head<3>(), out), AssignmentStatus::kPartial);
  EXPECT_EQ(out.index, (std::array<int, 3>{-1, 1, -1}));
  // A NaN prediction gives nothing instead of garbage.
  model::MarkerVector bad = y;
  bad[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(assignment().track(f, {}, bad, z.head<3>(), out), AssignmentStatus::kNone);
}

TEST(MarkerAssignment, FullFrameIsBounded) {
  CameraFrame f;
  for (int i = 0; i < kMaxFrameMarkers + 5; ++i) f.add(raw(Vec3(0.001 * i, 0.0, 2.0)));
  EXPECT_EQ(f.count, kMaxFrameMarkers);
  std::array<AssignedMarkers, kMaxDartsPerFrame> out{};
  (void)assignment().acquire(f, {}, out);  // many close markers: must terminate, no crash
}

TEST(MarkerAssignment, RejectsGeometryThatCannotSeparateThePairs) {
  AssignmentParams p = test::shipped_config().observer.assignment;
  p.distance_tolerance = 0.02;
  EXPECT_THROW(MarkerAssignment(p, test_util::geometry()), std::invalid_argument);
  p = test::shipped_config().observer.assignment;
  p.acquisition_radius = 0.05;
  EXPECT_THROW(MarkerAssignment(p, test_util::geometry()), std::invalid_argument);
}

}  // namespace
}  // namespace dartcatch::tracking

// The board seen by the cameras (board_pose.hpp): the Kabsch fit of board.yaml's marker layout,
// the outlier refit, refusals, claiming, motion between frames, and the tracker keeping the
// board's markers out of the darts'.

#include "tracking/board_pose.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"
#include "tracking/tracker.hpp"

namespace dartcatch::tracking {
namespace {

/// Rotation by the rotation vector w (small angles are fine: exact Rodrigues).
Matrix3 rotation(const Vec3& w) {
  const double a = w.norm();
  if (a == 0.0) return Matrix3::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

struct Scene {
  const model::BoardParams& board = test::shipped_config().board;
  Matrix3 r = rotation(Vec3(0.003, -0.002, 0.12));  // tilt and a board angle of 0.12 rad
  Vec3 t = Vec3(0.031, -0.047, board.surface_z + 0.002);
  double sigma = 0.0002;
  std::mt19937_64 rng{7};

  Vec3 marker(int i) const {
    const Vec2& b = board.markers[static_cast<std::size_t>(i)];
    return r * Vec3(b.x(), b.y(), 0.0) + t;
  }
  /// A frame with the board's markers (noisy), shuffled among `extra` markers.
  CameraFrame frame(std::int64_t ns, std::initializer_list<Vec3> extra = {}, int skip = -1) {
    std::normal_distribution<double> n(0.0, sigma);
    CameraFrame f;
    f.capture_time_ns = f.arrival_time_ns = ns;
    for (const Vec3& e : extra) f.add({e});
    for (int i = 0; i < board.marker_count; ++i) {
      if (i == skip) continue;
      f.add({marker(i) + Vec3(n(rng), n(rng), n(rng))});
    }
    std::shuffle(f.markers.begin(), f.markers.begin() + f.count, rng);
    return f;
  }
};

TEST(BoardPose, TheShippedLayoutIsFiveMarkersOutsideTheScoringArea) {
  const model::BoardParams& b = test::shipped_config().board;
  ASSERT_EQ(b.marker_count, 5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(b.markers[static_cast<std::size_t>(i)].norm(), 0.215, 1e-4);
  }
}

TEST(BoardPose, TheFitRecoversPoseTiltAndFacePlaneFromNoisyMarkers) {
  Scene s;
  BoardPoseEstimator est(test::shipped_config().observer.board, s.board);
  // The prior is only roughly right (the engine's belief before any fit).
  const BoardPose& p = est.step(s.frame(0), Pose(0.03, -0.04, 0.11));
  ASSERT_TRUE(p.valid()) << to_string(p.status);
  EXPECT_EQ(p.markers, 5);
  EXPECT_NEAR(p.planar[0], s.t.x(), 3e-4);
  EXPECT_NEAR(p.planar[1], s.t.y(), 3e-4);
  EXPECT_NEAR(p.planar[2], 0.12, 2e-3);
  EXPECT_NEAR(p.face_z, s.t.z(), 3e-4);
  // The normal's tilt: 3 and 2 mrad, to well under a milliradian.
  EXPECT_LT((p.rotation.col(2) - s.r.col(2)).norm(), 1e-3);
  EXPECT_LT(p.rms, 4 * s.sigma);
  EXPECT_EQ(static_cast<int>(p.claimed.count()), 5);
}

TEST(BoardPose, AStrayMarkerInTheGateIsDroppedAndTheFitRepeated) {
  Scene s;
  s.sigma = 0.0;
  BoardPoseEstimator est(test::shipped_config().observer.board, s.board);
  // Marker 2 is missing, and a stray marker (a ghost, a dart's) sits 6 mm from where it should
  // be: inside the 15 mm gate, beyond the 3 mm outlier limit.
  const Vec3 stray = s.marker(2) + Vec3(0.006, 0.0, 0.0);
  const CameraFrame f = s.frame(0, {stray}, 2);
  int stray_index = -1;
  for (int k = 0; k < f.count; ++k) {
    if (f.markers[static_cast<std::size_t>(k)].position == stray) stray_index = k;
  }
  ASSERT_GE(stray_index, 0);
  const BoardPose& p = est.step(f, Pose(0.031, -0.047, 0.12));
  ASSERT_TRUE(p.valid());
  EXPECT_EQ(p.markers, 4);
  EXPECT_NEAR(p.planar[0], s.t.x(), 1e-9);
  EXPECT_NEAR(p.planar[1], s.t.y(), 1e-9);
  EXPECT_NEAR(p.planar[2], std::atan2(s.r(1, 0), s.r(0, 0)), 1e-9);
  EXPECT_FALSE(p.claimed.test(static_cast<std::size_t>(stray_index)))
      << "the stray marker is no board marker: the tracker may still take it for a dart's";
}

TEST(BoardPose, TooFewMarkersOrNoLayoutGiveNoPose) {
  Scene s;
  BoardPoseEstimator est(test::shipped_config().observer.board, s.board);
  CameraFrame two;
  two.add({s.marker(0)});
  two.add({s.marker(1)});
  EXPECT_EQ(est.step(two, Pose(0.031, -0.047, 0.12)).status, BoardPoseStatus::kTooFew);
  EXPECT_EQ(est.last().claimed.count(), 0u);
  model::BoardParams none = s.board;
  none.marker_count = 0;
  BoardPoseEstimator empty(test::shipped_config().observer.board, none);
  EXPECT_EQ(empty.step(s.frame(0), Pose::Zero()).status, BoardPoseStatus::kNoLayout);
}

TEST(BoardPose, AMovingBoardIsFollowedFromFitToFitBeyondTheGate) {
  Scene s;
  const BoardPoseParams& params = test::shipped_config().observer.board;
  BoardPoseEstimator est(params, s.board);
  // 1.5 m/s: 4.2 mm per 360 Hz frame; after 20 frames the board is 83 mm from the prior, which
  // is never updated — only the last fits say where it is.
  const Pose prior(s.t.x(), s.t.y(), 0.12);
  const double v = 1.5, dt = 1.0 / 360.0;
  for (int k = 0; k < 20; ++k) {
    s.t.x() = 0.031 + v * dt * k;
    const BoardPose& p = est.step(s.frame(std::llround(k * dt * 1e9)), prior);
    ASSERT_TRUE(p.valid()) << "frame " << k;
    EXPECT_NEAR(p.planar[0], s.t.x(), 5e-4);
  }
}

TEST(BoardPose, StepDoesNotAllocate) {
  Scene s;
  BoardPoseEstimator est(test::shipped_config().observer.board, s.board);
  const CameraFrame f = s.frame(0);
  test::AllocationScope scope;
  for (int k = 0; k < 10; ++k) (void)est.step(f, Pose(0.031, -0.047, 0.12));
  EXPECT_EQ(scope.count(), 0);
}

TEST(BoardPose, ConfigRefusesTooFewMarkersAndMarkersOnTheScoringArea) {
  const auto parse = [](const char* yaml) {
    return model::parse_board_params(ConfigNode::from_string(yaml, "board.yaml"));
  };
  const std::string base =
      "surface_z: 0.0\nradii: {inner_bull: 0.00635, outer_bull: 0.0159, triple_inner: 0.099, "
      "triple_outer: 0.107, double_inner: 0.162, double_outer: 0.170, face: 0.2255}\n"
      "segments: [20, 1, 18, 4, 13, 6, 10, 15, 2, 17, 3, 19, 7, 16, 8, 11, 14, 9, 12, 5]\n"
      "mount: {offset: [0.0, 0.0], angle: 0.0}\n";
  EXPECT_THROW(parse(base.c_str()), ConfigError) << "markers is required (none: [])";
  EXPECT_EQ(parse((base + "markers: []\n").c_str()).marker_count, 0);
  EXPECT_THROW(parse((base + "markers: [{x: 0.2, y: 0.0}, {x: 0.0, y: 0.2}]\n").c_str()),
               ConfigError);
  EXPECT_THROW(
      parse((base + "markers: [{x: 0.2, y: 0.0}, {x: 0.0, y: 0.2}, {x: 0.1, y: 0.0}]\n").c_str()),
      ConfigError);
  EXPECT_EQ(
      parse((base + "markers: [{x: 0.2, y: 0.0}, {x: 0.0, y: 0.2}, {x: -0.2, y: 0.0}]\n").c_str())
          .marker_count,
      3);
}

}  // namespace
}  // namespace dartcatch::tracking

// The frame step's signal chain short of the simulated cameras (thesis Sect. 7.3): board markers
// in unlabelled frames → the board pose (planar Kabsch, calibration/planar_pose.hpp) → minus the
// forward kinematics (calibration/frame_deviation.hpp) → the damped-oscillation fit of Eq. 5.5.
// On synthetic frames with a known frame mode, marker noise, dropouts and a ghost, the chain
// recovers f₀ and ζ; the pose fit is exact without noise; a gap in the record is refused.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "calibration/frame_deviation.hpp"
#include "calibration/oscillation_fit.hpp"
#include "calibration/planar_pose.hpp"

namespace dartcatch::calibration {
namespace {

const std::array<Vec2, 4> kBoard = {Vec2(0.2, 0.2), Vec2(-0.2, 0.2), Vec2(-0.2, -0.2),
                                    Vec2(0.15, -0.2)};

TEST(PlanarPose, IsExactWithoutNoise) {
  const Pose truth(0.031, -0.012, 0.2);
  std::array<Vec3, 4> r{};
  for (std::size_t i = 0; i < 4; ++i) r[i] << place(truth, kBoard[i]), 0.4;
  const PlanarFit fit = fit_planar_pose(kBoard, r);
  ASSERT_TRUE(fit.ok);
  EXPECT_LT((fit.pose - truth).norm(), 1e-12);
  EXPECT_LT(fit.rms, 1e-12);
  EXPECT_EQ(fit.markers, 4);
  EXPECT_FALSE(
      fit_planar_pose(std::span<const Vec2>(kBoard.data(), 1), std::span<const Vec3>(r.data(), 1))
          .ok);
}

TEST(PlanarPose, AssociationSkipsAGhostAndAMissingMarker) {
  const Pose truth(0.01, 0.0, 0.0);
  CameraFrame f;
  f.add({Vec3(0.0, 0.0, 2.0)});          // a dart far from the board points
  for (std::size_t i = 0; i < 3; ++i) {  // the fourth board marker is missing
    RawMarker m;
    m.position << place(truth, kBoard[i]), 0.0;
    f.add(m);
  }
  f.add({Vec3(0.2 + 0.01 + 0.004, 0.2, 0.0)});  // a reflection 4 mm from the first marker
  const std::array<int, 4> idx = associate(kBoard, Pose(0.0, 0.0, 0.0), f, 0.02);
  EXPECT_EQ(idx[0], 1);
  EXPECT_EQ(idx[1], 2);
  EXPECT_EQ(idx[2], 3);
  EXPECT_EQ(idx[3], -1);
  const PlanarFit fit = measure_board_pose(kBoard, Pose(0.0, 0.0, 0.0), f, 0.02);
  ASSERT_TRUE(fit.ok);
  EXPECT_LT((fit.pose - truth).norm(), 1e-12);
}

TEST(FrameChain, RecoversTheFrameModeFromNoisyMarkerFrames) {
  const double f0 = 5.64, zeta = 0.024;  // typical_lab's frame (−6 %, −20 % of simulator.yaml)
  const Pose fk(0.05, -0.03, 0.1);       // the end effector at rest after the test move
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 3e-4);
  std::bernoulli_distribution missing(0.1);
  std::vector<PoseSample> measured, encoders;
  for (int k = 0; k <= 3 * 8000; ++k) encoders.push_back({k / 8000.0, fk});
  for (int k = 0; k < 3 * 360; ++k) {
    const double t = k / 360.0;
    const Pose truth = fk + Pose(damped_oscillation(t, 0.002, zeta, f0, 0.3, 0.0), 0.0, 0.0);
    CameraFrame frame;
    frame.add({Vec3(0.1, 0.0, 1.5)});  // a ghost off the board
    for (const Vec2& b : kBoard) {
      if (missing(rng)) continue;
      RawMarker m;
      m.position << place(truth, b) + Vec2(noise(rng), noise(rng)), 0.0;
      frame.add(m);
    }
    const PlanarFit fit = measure_board_pose(kBoard, fk, frame, 0.02);
    if (fit.ok) measured.push_back({t, fit.pose});
  }
  const DeviationSeries x = deviation_series(measured, encoders, 0.0, 360.0, 0.02);
  ASSERT_TRUE(x.message.empty()) << x.message;
  EXPECT_GT(x.x.size(), 1000u);
  const OscillationFit fit = fit_damped_oscillation(x.x, x.rate);
  ASSERT_EQ(fit.status, OscillationStatus::kOk) << fit.message;
  EXPECT_NEAR(fit.frequency, f0, 2.0 * fit.frequency_ci95);
  EXPECT_NEAR(fit.damping, zeta, 2.0 * fit.damping_ci95);
  EXPECT_LT(fit.frequency_ci95, 0.01 * f0);
}

TEST(FrameChain, AGapInTheCameraRecordIsRefused) {
  std::vector<PoseSample> measured, encoders = {{0.0, Pose::Zero()}, {2.0, Pose::Zero()}};
  for (int k = 0; k < 720; ++k) {
    if (k < 300 || k > 340) measured.push_back({k / 360.0, Pose::Zero()});  // 0.11 s unseen
  }
  const DeviationSeries x = deviation_series(measured, encoders, 0.0, 360.0, 0.02);
  EXPECT_TRUE(x.x.empty());
  EXPECT_NE(x.message.find("were not seen for"), std::string::npos) << x.message;
}

}  // namespace
}  // namespace dartcatch::calibration

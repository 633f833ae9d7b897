// The frame step's signal chain short of the simulated cameras (thesis Sect. 7.3): board markers
// in unlabelled frames → the board pose (the engine's fit, tracking::BoardPoseEstimator) → minus
// the forward kinematics (calibration/frame_deviation.hpp) → the damped-oscillation fit of
// Eq. 5.5. On synthetic frames with a known frame mode, marker noise, dropouts and a ghost, the
// chain recovers f₀ and ζ; a gap in the record is refused. (The whole step on the simulated
// robot: frame_mode_test.cpp.)

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "calibration/frame_deviation.hpp"
#include "calibration/oscillation_fit.hpp"
#include "config/config.hpp"
#include "tracking/board_pose.hpp"

namespace dartcatch::calibration {
namespace {

/// board.yaml's layout (five markers at radius 0.215 m), the engine's board fit.
model::BoardParams board_with_markers() { return config::load_config().board; }

TEST(FrameChain, RecoversTheFrameModeFromNoisyMarkerFrames) {
  const double f0 = 5.64, zeta = 0.024;  // typical_lab's frame (−6 %, −20 % of simulator.yaml)
  const Pose fk(0.05, -0.03, 0.1);       // the end effector at rest after the test move
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 3e-4);
  std::bernoulli_distribution missing(0.1);
  const model::BoardParams board = board_with_markers();
  tracking::BoardPoseEstimator estimator(tracking::BoardPoseParams{}, board);
  std::vector<PoseSample> measured, encoders;
  for (int k = 0; k <= 3 * 8000; ++k) encoders.push_back({k / 8000.0, fk});
  for (int k = 0; k < 3 * 360; ++k) {
    const double t = k / 360.0;
    const Pose truth = fk + Pose(damped_oscillation(t, 0.002, zeta, f0, 0.3, 0.0), 0.0, 0.0);
    CameraFrame frame;
    frame.capture_time_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    frame.add({Vec3(0.1, 0.0, 1.5)});  // a ghost off the board
    for (int i = 0; i < board.marker_count; ++i) {
      if (missing(rng)) continue;
      RawMarker m;
      m.position << model::board_to_world(truth, board.markers[static_cast<std::size_t>(i)]) +
                        Vec2(noise(rng), noise(rng)),
          board.surface_z + noise(rng);
      frame.add(m);
    }
    const tracking::BoardPose& fit = estimator.step(frame, fk);
    if (fit.valid()) measured.push_back({t, fit.planar});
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

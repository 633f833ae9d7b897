// The thesis's positioning tasks in closed loop (Sect. 7.2): OTG with the FIR jerk filter →
// PD+ controller at 8 kHz → rigid plant of Eq. 2.17 at 32 kHz.

#include <gtest/gtest.h>

#include <numbers>

#include "closed_loop.hpp"

namespace dartcatch::control {
namespace {

config::Config thesis_config(double v_max, double a_max, double omega_max, double omega_dot_max) {
  config::Config cfg = test::shipped_config();
  cfg.motion.limits = {v_max, a_max, omega_max, omega_dot_max};
  cfg.motion.filter.type = motion::JerkFilterType::kFir;  // "using the FIR filter" (Sect. 7.2)
  return cfg;
}

void expect_cables_taut(const test::LoopStats& s) {
  const ForceLimits& f = test::shipped_config().controller.forces;
  EXPECT_GE(s.min_cable_force, f.tau_min - 1e-9);
  EXPECT_LE(s.max_cable_force, f.tau_max + 1e-9);
  EXPECT_GT(s.min_plant_force, 0.0);
  EXPECT_LE(s.max_torque, test::shipped_config().robot.motor_peak_torque);
}

// Eq. 7.1: x0 = 0, x_set = [0.2 m, 0.2 m, 0], v_max = 2.5 m/s, a_max = 30 m/s². The thesis's
// tracking error stays below 1.5 mm on the prototype.
TEST(ClosedLoopMoves, TranslationOfEq7_1IsTrackedWellBelow1_5mm) {
  test::ClosedLoop loop(thesis_config(2.5, 30.0, 12.0, 120.0));
  const Pose target(0.2, 0.2, 0.0);
  const test::LoopStats s = loop.move(4000, target);  // 0.5 s
  EXPECT_EQ(s.faults, 0);
  EXPECT_LT(s.max_position_error, 1.5e-3);
  RecordProperty("max_position_error_m", std::to_string(s.max_position_error));
  RecordProperty("fallbacks", s.fallbacks);
  expect_cables_taut(s);
  EXPECT_LT((loop.plant().pose() - target).norm(), 1e-4);
}

// Eq. 7.3: x_set = [0, 0, π/2], ω_max = 12 rad/s, ω̇_max = 120 rad/s². The thesis sees ≈ 8 mrad
// of standstill error from friction, which the rigid model lacks: here the dynamic error alone.
TEST(ClosedLoopMoves, RotationOfEq7_3IsTrackedBelow8mrad) {
  test::ClosedLoop loop(thesis_config(2.5, 30.0, 12.0, 120.0));
  const Pose target(0.0, 0.0, std::numbers::pi / 2);
  const test::LoopStats s = loop.move(8000, target);  // 1 s
  EXPECT_EQ(s.faults, 0);
  EXPECT_LT(s.max_angle_error, 8e-3);
  EXPECT_LT(s.max_position_error, 1.5e-3);
  RecordProperty("max_angle_error_rad", std::to_string(s.max_angle_error));
  expect_cables_taut(s);
  EXPECT_LT((loop.plant().pose() - target).norm(), 1e-4);
}

}  // namespace
}  // namespace dartcatch::control

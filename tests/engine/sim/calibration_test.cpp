// The elastic plant in closed loop, calibrated against the thesis's figures (issue 5):
//  - the 0.1 m move of Eq. 7.4 without shaping leaves a residual frame amplitude near 1.58 mm
//    (Eq. 7.5);
//  - static friction leaves ≈ 0.5 mm (y) and ≈ 8 mrad (φ) of standstill error (Sect. 7.2);
//  - the translational move of Eq. 7.1 stays below the thesis's 1.5 mm tracking error.
// Each with the thesis's PD+: controller.yaml's friction compensation (beyond the thesis) off;
// the last test shows what it does to the standstill errors.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "runtime/lockstep_loop.hpp"
#include "support/test_config.hpp"

namespace dartcatch {
namespace {

config::Config unshaped() {
  config::Config cfg = test::shipped_config();
  cfg.shaper.type = motion::ShaperType::kNone;
  cfg.controller.friction = control::FrictionCompensation{};
  return cfg;
}

struct MoveOutcome {
  double residual_frame_amplitude = 0.0;  ///< first peak of |x_f| after the set-point rests [m]
  double max_tracking_error = 0.0;  ///< ‖x_rel − x_d‖ in the plane, relative to the frame [m]
  Pose final_error = Pose::Zero();  ///< x_true − target at the end
  double min_tension = 1e9;
};

MoveOutcome run(const config::Config& cfg, const Pose& target, double seconds) {
  runtime::LockstepLoop loop(cfg, sim::PlantKind::kElastic);
  MoveOutcome o;
  const int n = static_cast<int>(seconds / loop.sample_time());
  int rest_cycle = -1;
  for (int k = 0; k < n; ++k) {
    const runtime::CycleRecord& r = loop.step(target);
    // Tracking error as the thesis measures it (Fig. 7.3): relative to the robot's frame.
    const Pose rel = r.true_pose - Pose(r.frame_displacement, 0.0, 0.0);
    o.max_tracking_error =
        std::max(o.max_tracking_error, (rel - r.control.setpoint.position).head<2>().norm());
    o.min_tension = std::min(o.min_tension, r.plant_force.minCoeff());
    if (rest_cycle < 0 && r.setpoint_at_rest) rest_cycle = k;
    // One period of the 5.9 Hz mode after the set-point came to rest holds the first peak.
    if (rest_cycle >= 0 && k - rest_cycle < static_cast<int>(0.17 / loop.sample_time())) {
      o.residual_frame_amplitude =
          std::max(o.residual_frame_amplitude, std::abs(r.frame_displacement));
    }
    o.final_error = r.true_pose - target;
  }
  return o;
}

TEST(Calibration, UnshapedTenCentimetreMoveLeavesAbout1_6mmFrameVibration) {
  const MoveOutcome o = run(unshaped(), Pose(0.1, 0.0, 0.0), 0.6);
  RecordProperty("residual_frame_amplitude_mm", std::to_string(o.residual_frame_amplitude * 1e3));
  EXPECT_NEAR(o.residual_frame_amplitude, 1.58e-3, 0.25e-3);
}

TEST(Calibration, ZvShapingRemovesMostOfTheFrameVibration) {
  config::Config cfg = unshaped();
  cfg.shaper.type = motion::ShaperType::kZv;
  const MoveOutcome o = run(cfg, Pose(0.1, 0.0, 0.0), 0.8);
  RecordProperty("residual_frame_amplitude_mm", std::to_string(o.residual_frame_amplitude * 1e3));
  EXPECT_LT(o.residual_frame_amplitude, 0.3e-3);
}

TEST(Calibration, StaticFrictionLeavesThesisSizedStandstillErrors) {
  const MoveOutcome t = run(unshaped(), Pose(0.2, 0.2, 0.0), 0.8);
  RecordProperty("standstill_error_y_mm", std::to_string(t.final_error.y() * 1e3));
  RecordProperty("max_tracking_error_mm", std::to_string(t.max_tracking_error * 1e3));
  EXPECT_LT(t.max_tracking_error, 1.5e-3);
  EXPECT_LE(std::abs(t.final_error.y()), 0.6e-3);
  const MoveOutcome r = run(unshaped(), Pose(0.0, 0.0, std::numbers::pi / 2), 1.0);
  RecordProperty("standstill_error_phi_mrad", std::to_string(r.final_error.z() * 1e3));
  EXPECT_LE(std::abs(r.final_error.z()), 9e-3);
  EXPECT_GT(std::abs(r.final_error.z()), 2e-3);  // friction is there and the PD+ cannot remove it
  EXPECT_GT(r.min_tension, 0.0);
}

// The largest error at which the surface can hold the EE against the PD+ and the compensation:
// k e + c tanh(e / w) = F_s (monotonic in e; bisection).
double holding_band(double k, double c, double w, double break_away) {
  double lo = 0.0, hi = break_away / k;
  for (int i = 0; i < 100; ++i) {
    const double e = 0.5 * (lo + hi);
    (k * e + c * std::tanh(e / w) < break_away ? lo : hi) = e;
  }
  return hi;
}

TEST(Calibration, FrictionCompensationShrinksTheStandstillErrors) {
  // controller.yaml friction_compensation pushes with up to F_c, T_c against the following
  // error: the surface holds the EE only where K_P e + c(e) stays within its break-away force.
  config::Config cfg = unshaped();
  cfg.controller.friction = test::shipped_config().controller.friction;
  const control::FrictionCompensation& f = cfg.controller.friction;
  ASSERT_GT(f.force, 0.0);
  const sim::SurfaceFriction& s = cfg.simulator.friction;
  const double band = holding_band(cfg.controller.kp, f.force, f.width, s.static_force);
  const double angular_band =
      holding_band(cfg.controller.kp_phi, f.torque, f.angular_width, s.static_torque);
  const MoveOutcome plain = run(unshaped(), Pose(0.2, 0.2, 0.0), 0.8);
  const MoveOutcome t = run(cfg, Pose(0.2, 0.2, 0.0), 0.8);
  RecordProperty("standstill_error_y_mm", std::to_string(t.final_error.y() * 1e3));
  RecordProperty("holding_band_mm", std::to_string(band * 1e3));
  EXPECT_LT(t.max_tracking_error, plain.max_tracking_error);
  // y: x carries the frame's sideways vibration (as in the test above).
  EXPECT_LE(std::abs(t.final_error.y()), 1.05 * band);
  EXPECT_LT(std::abs(t.final_error.y()), std::abs(plain.final_error.y()));
  const MoveOutcome rp = run(unshaped(), Pose(0.0, 0.0, std::numbers::pi / 2), 1.0);
  const MoveOutcome r = run(cfg, Pose(0.0, 0.0, std::numbers::pi / 2), 1.0);
  RecordProperty("standstill_error_phi_mrad", std::to_string(r.final_error.z() * 1e3));
  RecordProperty("angular_holding_band_mrad", std::to_string(angular_band * 1e3));
  EXPECT_LE(std::abs(r.final_error.z()), 1.05 * angular_band);
  EXPECT_LT(std::abs(r.final_error.z()), std::abs(rp.final_error.z()));
  EXPECT_GT(r.min_tension, 0.0);
}

}  // namespace
}  // namespace dartcatch

// PD+ controller (Eq. 3.13–3.15) and its safety reactions, in closed loop with the rigid plant.

#include "control/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "closed_loop.hpp"
#include "support/alloc_counter.hpp"

namespace dartcatch::control {
namespace {

using test::ClosedLoop;

// A smooth rest-to-rest quintic move from a to b in `duration` seconds (test input only).
ControllerSetpoint quintic(const Pose& a, const Pose& b, double duration, double t) {
  const double s = std::clamp(t / duration, 0.0, 1.0);
  const double p = 10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5);
  const double v = (30 * s * s - 60 * s * s * s + 30 * s * s * s * s) / duration;
  const double acc = (60 * s - 180 * s * s + 120 * s * s * s) / (duration * duration);
  return {a + p * (b - a), v * (b - a), acc * (b - a)};
}

ControllerSetpoint at(const Pose& p) { return {p, Pose::Zero(), Pose::Zero()}; }

TEST(Controller, HoldsHomeWithStaticTorquesFromFeasibleForces) {
  ClosedLoop loop;
  const test::LoopStats s = loop.run(800, [](int) { return at(Pose::Zero()); });
  EXPECT_EQ(s.faults, 0);
  EXPECT_LT(s.max_position_error, 1e-6);
  const auto& f = test::shipped_config().controller.forces;
  EXPECT_GE(s.min_cable_force, f.tau_min - 1e-9);
  EXPECT_LE(s.max_cable_force, f.tau_max + 1e-9);
  EXPECT_GT(s.min_plant_force, 0.0);
}

TEST(Controller, TracksASmoothMoveWithTheCablesTaut) {
  ClosedLoop loop;
  const double dt = loop.dt();
  const Pose b(0.15, -0.1, 0.4);
  const test::LoopStats s =
      loop.run(4000, [&](int k) { return quintic(Pose::Zero(), b, 0.3, k * dt); });
  EXPECT_EQ(s.faults, 0);
  EXPECT_LT(s.max_position_error, 0.5e-3);
  EXPECT_LT(s.max_angle_error, 2e-3);
  EXPECT_GE(s.min_cable_force, test::shipped_config().controller.forces.tau_min - 1e-9);
  EXPECT_GT(s.min_plant_force, 0.0);
  EXPECT_LT((loop.plant().pose() - b).norm(), 1e-5);
}

TEST(Controller, NaNSetpointHoldsLastForcesThenStopsUnderControl) {
  ClosedLoop loop;
  const double dt = loop.dt();
  const Pose b(0.2, 0.0, 0.0);
  std::vector<runtime::CycleRecord> trace;
  const int k_bad = 800;  // mid-move at 0.1 s of a 0.25 s move: moving at speed
  const test::LoopStats s = loop.run(
      6000,
      [&](int k) {
        ControllerSetpoint sp = quintic(Pose::Zero(), b, 0.25, k * dt);
        if (k >= k_bad) sp.position.x() = std::numeric_limits<double>::quiet_NaN();
        return sp;
      },
      &trace);
  EXPECT_NE(trace[k_bad - 1].status, ControlStatus::kFault);  // kOk or kFallback (exact solver)
  EXPECT_EQ(trace[k_bad].control.reason, SafetyReason::kInputNotFinite);
  EXPECT_EQ(loop.controller().fault(), SafetyReason::kInputNotFinite);
  EXPECT_EQ(loop.controller().mode(), ControlMode::kStopped);
  // The stop ramp starts from the last valid set-point, moving, and brakes within the configured
  // deceleration and jerk (safety.stop_deceleration, stop_jerk): no faster than v0 / a_stop, no
  // slower than that plus the jerk's ramps (from the set-point's acceleration to −a_stop, and
  // back to zero at rest).
  const ControllerParams& cp = test::shipped_config().controller;
  const double v0 = trace[k_bad - 1].control.setpoint.velocity.head<2>().norm();
  const double a0 = trace[k_bad - 1].control.setpoint.acceleration.head<2>().norm();
  EXPECT_GT(v0, 0.5);
  const double a_stop = cp.stop_deceleration;
  int stop_cycles = 0;
  Vec2 a_prev = trace[k_bad - 1].control.setpoint.acceleration.head<2>();
  for (const auto& smp : trace) {
    if (smp.control.mode != ControlMode::kStopping) continue;
    ++stop_cycles;
    const Vec2 a = smp.control.setpoint.acceleration.head<2>();
    EXPECT_LE(a.norm(), a_stop * (1 + 1e-9));
    EXPECT_LE((a - a_prev).norm(), cp.stop_jerk * dt * (1 + 1e-9));
    a_prev = a;
  }
  EXPECT_GE(stop_cycles * dt, v0 / a_stop - 2 * dt);
  EXPECT_LE(stop_cycles * dt, v0 / a_stop + (a0 + 2 * a_stop) / cp.stop_jerk + 2 * dt);
  // Throughout: cables taut and within limits, torques finite, the robot comes to rest.
  EXPECT_GE(s.min_cable_force, test::shipped_config().controller.forces.tau_min - 1e-9);
  EXPECT_GT(s.min_plant_force, 0.0);
  EXPECT_LT(loop.plant().velocity().norm(), 1e-4);
  EXPECT_LT((loop.plant().pose() - loop.controller().stop_setpoint().position).norm(), 1e-4);
  // Cleared once stopped, it tracks again from the stop pose.
  EXPECT_TRUE(loop.controller().clear_fault());
  EXPECT_EQ(loop.controller().mode(), ControlMode::kTracking);
}

TEST(Controller, SetpointOutsideTheWorkspaceIsRefused) {
  ClosedLoop loop;
  const double r = test::shipped_config().robot.workspace_radius;
  const test::LoopStats s = loop.run(400, [&](int) { return at(Pose(r + 0.05, 0, 0)); });
  EXPECT_EQ(loop.controller().fault(), SafetyReason::kSetpointOutsideWorkspace);
  EXPECT_EQ(loop.controller().mode(), ControlMode::kStopped);
  EXPECT_LT(loop.plant().pose().norm(), 1e-5);  // never moved towards it
  EXPECT_GT(s.min_plant_force, 0.0);
}

TEST(Controller, InfeasibleWrenchHoldsLastFeasibleForces) {
  ClosedLoop loop;
  (void)loop.run(80, [](int) { return at(Pose::Zero()); });
  std::vector<runtime::CycleRecord> trace;
  // 2000 m/s² cannot be produced with 280 N per cable on 7.5 kg.
  const test::LoopStats s = loop.run(
      400,
      [](int k) {
        ControllerSetpoint sp = at(Pose::Zero());
        if (k == 0) sp.acceleration = Pose(2000, 0, 0);
        return sp;
      },
      &trace);
  EXPECT_EQ(trace[0].control.reason, SafetyReason::kForceInfeasible);
  EXPECT_EQ(trace[0].control.force_method, ForceMethod::kNone);
  EXPECT_EQ(loop.controller().fault(), SafetyReason::kForceInfeasible);
  EXPECT_GE(s.min_cable_force, test::shipped_config().controller.forces.tau_min - 1e-9);
  EXPECT_GT(s.min_plant_force, 0.0);
}

TEST(Controller, TorqueBeyondThePeakNeverReachesTheDrives) {
  config::Config cfg = test::shipped_config();
  cfg.robot.motor_peak_torque = 0.15;  // below ν_w·τ_min = 0.2 N·m: every cycle exceeds it
  ClosedLoop loop(cfg);
  std::vector<runtime::CycleRecord> trace;
  (void)loop.run(
      10, [](int) { return at(Pose::Zero()); }, &trace);
  EXPECT_EQ(trace[0].control.reason, SafetyReason::kTorqueLimit);
  for (const auto& smp : trace) {
    EXPECT_TRUE(smp.control.torque.allFinite());
    EXPECT_GE(smp.control.cable_force.minCoeff(), cfg.controller.forces.tau_min - 1e-9);
  }
}

TEST(Controller, LargeTrackingErrorStopsTheRobot) {
  // Soft gains so that a 5 cm error asks for a feasible wrench (with the shipped gains the force
  // distribution would refuse it first): the error exceeds safety.max_position_error (2 cm).
  config::Config cfg = test::shipped_config();
  cfg.controller.kp = 2000;
  cfg.controller.kd = 150;
  ClosedLoop loop(cfg);
  const test::LoopStats s = loop.run(4000, [](int) { return at(Pose(0.05, 0, 0)); });
  EXPECT_EQ(loop.controller().fault(), SafetyReason::kTrackingError);
  EXPECT_EQ(loop.controller().mode(), ControlMode::kStopped);
  EXPECT_GT(s.min_plant_force, 0.0);
}

TEST(Controller, NaNMeasurementIsAFault) {
  ClosedLoop loop;
  ControllerMeasurement m;
  m.motor_angle[3] = std::numeric_limits<double>::infinity();
  ControllerOutput out;
  EXPECT_EQ(loop.controller().step(at(Pose::Zero()), m, out), ControlStatus::kFault);
  EXPECT_EQ(out.reason, SafetyReason::kInputNotFinite);
  EXPECT_TRUE(out.torque.allFinite());
  EXPECT_GE(out.cable_force.minCoeff(), 10.0 - 1e-9);
}

TEST(Controller, StepAllocatesNothing) {
  ClosedLoop loop;
  const ControllerSetpoint sp = quintic(Pose::Zero(), Pose(0.1, 0.1, 0.2), 0.2, 0.05);
  ControllerMeasurement m{loop.plant().motor_angle(), loop.plant().motor_velocity()};
  ControllerOutput out;
  (void)loop.controller().step(sp, m, out);
  test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) (void)loop.controller().step(sp, m, out);
  EXPECT_EQ(scope.count(), 0u);
}

TEST(Controller, FrictionCompensationPushesAgainstTheFollowingError) {
  config::Config cfg = test::shipped_config();
  const FrictionCompensation& f = cfg.controller.friction;
  ASSERT_GT(f.force, 0.0);  // shipped on (controller.yaml friction_compensation)
  ASSERT_GT(f.torque, 0.0);
  const Controller c(cfg.robot, cfg.controller, cfg.force_distribution.exact);
  // c(e) = (F_c tanh(|e_xy|/w) e_xy/|e_xy|, T_c tanh(e_φ/w_φ)): along the error, odd, bounded.
  const Pose e(0.6 * f.width, -0.8 * f.width, -2.0 * f.angular_width);
  const Wrench w = c.friction_push(e);
  EXPECT_NEAR(w.head<2>().norm(), f.force * std::tanh(1.0), 1e-12);
  EXPECT_NEAR(w.x() / w.y(), -0.75, 1e-12);
  EXPECT_GT(w.x(), 0.0);
  EXPECT_NEAR(w.z(), -f.torque * std::tanh(2.0), 1e-12);
  EXPECT_TRUE((c.friction_push(-e) + w).isZero(1e-15));
  EXPECT_NEAR(c.friction_push(Pose(0.05, 0.0, 0.5)).head<2>().norm(), f.force, 1e-9);
  EXPECT_TRUE(c.friction_push(Pose::Zero()).isZero(0.0));
  cfg.controller.friction = FrictionCompensation{};  // off: the thesis's PD+
  const Controller off(cfg.robot, cfg.controller, cfg.force_distribution.exact);
  EXPECT_TRUE(off.friction_push(e).isZero(0.0));
}

TEST(Controller, FrictionCompensationActsWhileTrackingAndNeverInAStop) {
  // The same measurement and set-point with and without the compensation: f_d differs by
  // exactly −c(e) while tracking; once stopping, not at all (a stop never energises anything).
  config::Config on_cfg = test::shipped_config();
  config::Config off_cfg = on_cfg;
  off_cfg.controller.friction = FrictionCompensation{};
  ClosedLoop on(on_cfg), off(off_cfg);
  const ControllerSetpoint sp = at(Pose(0.0004, -0.0002, 0.003));  // a small standing error
  ControllerMeasurement m{on.plant().motor_angle(), on.plant().motor_velocity()};
  ControllerOutput a, b;
  (void)on.controller().step(sp, m, a);
  (void)off.controller().step(sp, m, b);
  ASSERT_TRUE(a.error.isApprox(b.error));
  EXPECT_TRUE((a.wrench - b.wrench + on.controller().friction_push(a.error)).isZero(1e-9));
  EXPECT_GT((a.wrench - b.wrench).head<2>().norm(), 0.5 * on_cfg.controller.friction.force);
  on.controller().request_stop(SafetyReason::kStopRequested);
  off.controller().request_stop(SafetyReason::kStopRequested);
  (void)on.controller().step(sp, m, a);
  (void)off.controller().step(sp, m, b);
  ASSERT_NE(on.controller().mode(), ControlMode::kTracking);
  EXPECT_TRUE(a.wrench.isApprox(b.wrench, 1e-12));
}

TEST(Controller, RejectsNonPositiveGains) {
  config::Config cfg = test::shipped_config();
  cfg.controller.kd = 0.0;
  EXPECT_THROW(Controller(cfg.robot, cfg.controller, cfg.force_distribution.exact),
               std::invalid_argument);
}

}  // namespace
}  // namespace dartcatch::control

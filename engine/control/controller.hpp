#pragma once
// PD+ task-space controller with winch-inertia compensation and safety checks (thesis Sect. 3.2).
//
//   f_d = M_EE ẍ_d + g − K_P e_x − K_D ė_x                                   (Eq. 3.13)
//   T_d = −ν_w τ*(f_d) + I_w/ν_w (J̇_ik ẋ_d + J_ik ẍ_d)                       (Eq. 3.15)
//
// and, beyond the thesis, while following set-points (never in a stop), f_d − c(e_x): the
// guiding surface's Coulomb friction pushed against along the following error,
// c(e) = (F_c tanh(|e_xy| / w) e_xy/|e_xy|, T_c tanh(e_φ / w_φ)) (controller.yaml
// friction_compensation; docs/control.md "Friction compensation").
//
// The pose x̂ comes from the forward kinematics of the measured motor angles (Eq. 2.8, warm
// started every cycle), the velocity from the motor velocities by least squares,
// ẋ̂ = (J_ikᵀ J_ik)⁻¹ J_ikᵀ ν_w ξ̇. J_ik is evaluated at x̂, J̇_ik at (x̂, ẋ_d).
//
// Safety (issue 2): a NaN/Inf input, a set-point outside the workspace, a measured pose outside
// the workspace, a failed forward kinematics, an infeasible force distribution, a torque beyond
// the motor's peak or a tracking error beyond its bound never reach the drives. The controller
// then holds the last feasible cable forces for that cycle and starts a controlled stop: the
// set-point decelerates from its last valid state to rest (safety.stop_deceleration) and is held
// there. The first reason is latched (`fault()`), until `clear_fault()` once stopped.
// Cables are never commanded below τ_min: every commanded torque comes from a feasible τ*.
//
// Real-time safe: `step()` allocates nothing, takes no lock, throws nothing.

#include <cstdint>

#include "control/controller_params.hpp"
#include "control/force_distribution.hpp"
#include "model/cable_robot.hpp"
#include "model/forward_kinematics.hpp"

namespace dartcatch::control {

/// Why the controller stopped the robot (latched), or kNone.
enum class SafetyReason : std::uint8_t {
  kNone = 0,
  kInputNotFinite,            ///< NaN/Inf in the set-point or the measurements
  kSetpointOutsideWorkspace,  ///< desired pose unreachable (robot.yaml `workspace`)
  kPoseOutsideWorkspace,      ///< measured pose x̂ outside the workspace
  kKinematicsFailed,          ///< forward kinematics found no pose for the measured lengths
  kForceInfeasible,           ///< no cable forces within [τ_min, τ_max] produce f_d
  kTorqueLimit,               ///< T_d beyond the motor's peak torque
  kTrackingError,             ///< |e_x| beyond safety.max_position_error / max_angle_error
  kStopRequested,             ///< request_stop() by the operator or a watchdog
};
[[nodiscard]] const char* to_string(SafetyReason r);

enum class ControlMode : std::uint8_t {
  kTracking = 0,  ///< following the set-point
  kStopping,      ///< controlled stop after a fault: decelerating
  kStopped,       ///< controlled stop complete: holding the stop pose
};
[[nodiscard]] const char* to_string(ControlMode m);

/// Desired trajectory sample x_d, ẋ_d, ẍ_d (from the OTG / input shaper).
struct ControllerSetpoint {
  Pose position = Pose::Zero();
  Pose velocity = Pose::Zero();
  Pose acceleration = Pose::Zero();
};

/// Drive feedback, one entry per axis.
struct ControllerMeasurement {
  CableVector motor_angle = CableVector::Zero();     ///< ξ [rad]
  CableVector motor_velocity = CableVector::Zero();  ///< ξ̇ [rad/s]
};

struct ControllerOutput {
  CableVector torque = CableVector::Zero();       ///< T_d [N·m], to the drives
  CableVector cable_force = CableVector::Zero();  ///< τ* behind T_d [N]
  Wrench wrench = Wrench::Zero();                 ///< f_d [N, N, N·m] (Eq. 3.13)
  Pose pose = Pose::Zero();                       ///< x̂ [m, m, rad]
  Pose velocity = Pose::Zero();                   ///< ẋ̂
  Pose error = Pose::Zero();                      ///< e_x = x̂ − x_d (Eq. 3.12)
  ControllerSetpoint setpoint;                    ///< what was tracked (the stop ramp if stopping)
  ControlMode mode = ControlMode::kTracking;
  ForceMethod force_method = ForceMethod::kNone;  ///< closed form, exact fallback, or held
  SafetyReason reason = SafetyReason::kNone;      ///< reason raised in this cycle, if any
  int fk_iterations = 0;
  /// The winch-inertia reserve (controller.yaml cable_forces.winch_inertia_reserve) left no
  /// feasible distribution this cycle: τ* was found within the plain limits instead.
  bool reserve_dropped = false;
};

/// What happened in one cycle: kOk, kFallback (the exact force solver was needed), or kFault
/// (a safety reaction is active: holding last forces / stopping / stopped after a fault).
enum class ControlStatus : std::uint8_t { kOk = 0, kFallback, kFault };

class Controller {
 public:
  /// Throws std::invalid_argument if the gains are not positive or the stop decelerations zero.
  Controller(const model::RobotParams& robot, const ControllerParams& params,
             const ExactSolverParams& exact_solver);

  /// Relates motor angles to cable lengths, q = q₀ + ν_w ξ, from one known pose (homing).
  /// Also resets the controller to hold that pose: mode kTracking, no fault.
  void calibrate(const Pose& known_pose, const CableVector& motor_angle);

  /// One control cycle (T_s). Real-time safe.
  [[nodiscard]] ControlStatus step(const ControllerSetpoint& setpoint,
                                   const ControllerMeasurement& measurement, ControllerOutput& out);

  /// Starts a controlled stop from the current set-point (operator stop, watchdog).
  void request_stop(SafetyReason reason);
  /// Leaves kStopped and tracks again; only once stopped. Returns false otherwise.
  [[nodiscard]] bool clear_fault();

  [[nodiscard]] ControlMode mode() const { return mode_; }
  /// The set-point of the controlled stop (where the robot holds once kStopped).
  [[nodiscard]] const ControllerSetpoint& stop_setpoint() const { return stop_; }
  [[nodiscard]] SafetyReason fault() const { return fault_; }
  /// Cable lengths q [m] for motor angles ξ (after calibrate).
  [[nodiscard]] CableVector cable_lengths(const CableVector& motor_angle) const;
  [[nodiscard]] const model::CableRobot& robot() const { return robot_; }
  [[nodiscard]] const ControllerParams& params() const { return params_; }
  /// Mass on the board besides m_EE (darts stuck in it, issue 19) [kg]: the PD+ feedforward's
  /// M_EE and g (Eq. 3.13) carry it. Real-time safe.
  void set_payload(double mass) {
    robot_.set_payload(mass);
    m_ee_ = robot_.ee_mass_matrix();
    gravity_ = robot_.gravity_wrench();
  }
  [[nodiscard]] double payload() const { return robot_.payload(); }
  /// c(e): the friction compensation's wrench for a following error e = x̂ − x_d (f_d gets
  /// −c(e)); zero while friction_compensation is off.
  [[nodiscard]] Wrench friction_push(const Pose& error) const;

 private:
  void begin_stop(SafetyReason reason);
  void advance_stop();
  [[nodiscard]] SafetyReason validate_setpoint(const ControllerSetpoint& s) const;
  void hold_last_forces(ControllerOutput& out, SafetyReason reason);

  model::CableRobot robot_;
  ControllerParams params_;
  ForceDistributor distributor_;
  Matrix3 kp_, kd_, m_ee_;
  Wrench gravity_;
  CableVector q_offset_ = CableVector::Zero();
  Pose x_hat_ = Pose::Zero();  ///< warm start of the forward kinematics
  CableVector last_tau_;       ///< last feasible cable forces
  double winch_mass_;          ///< m_w = I_w / ν_w² [kg]: a winch's inertia seen on its cable
  double approach_factor_;     ///< exp(−T_s/λ) of cable_forces.approach_time (0: off)
  ControllerSetpoint last_valid_setpoint_;
  ControllerSetpoint stop_;  ///< the controlled-stop set-point
  ControlMode mode_ = ControlMode::kTracking;
  SafetyReason fault_ = SafetyReason::kNone;
};

}  // namespace dartcatch::control

#include "control/controller.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

namespace dartcatch::control {

const char* to_string(SafetyReason r) {
  switch (r) {
    case SafetyReason::kNone:
      return "none";
    case SafetyReason::kInputNotFinite:
      return "set-point or measurement is not finite";
    case SafetyReason::kSetpointOutsideWorkspace:
      return "set-point outside the workspace";
    case SafetyReason::kPoseOutsideWorkspace:
      return "measured pose outside the workspace";
    case SafetyReason::kKinematicsFailed:
      return "forward kinematics failed";
    case SafetyReason::kForceInfeasible:
      return "no feasible cable force distribution";
    case SafetyReason::kTorqueLimit:
      return "motor torque beyond the peak limit";
    case SafetyReason::kTrackingError:
      return "tracking error beyond its limit";
    case SafetyReason::kStopRequested:
      return "stop requested";
  }
  return "unknown";
}

const char* to_string(ControlMode m) {
  switch (m) {
    case ControlMode::kTracking:
      return "tracking";
    case ControlMode::kStopping:
      return "stopping";
    case ControlMode::kStopped:
      return "stopped";
  }
  return "unknown";
}

Controller::Controller(const model::RobotParams& robot, const ControllerParams& params,
                       const ExactSolverParams& exact_solver)
    : robot_(robot),
      params_(params),
      distributor_(params.forces, exact_solver),
      kp_(params.kp_matrix()),
      kd_(params.kd_matrix()),
      m_ee_(robot_.ee_mass_matrix()),
      gravity_(robot_.gravity_wrench()),
      last_tau_(CableVector::Constant(params.forces.tau_d)),
      winch_mass_(robot.winch_inertia / (robot.winch_ratio * robot.winch_ratio)),
      approach_factor_(params.forces.approach_time > 0.0
                           ? std::exp(-params.sample_time / params.forces.approach_time)
                           : 0.0) {
  if (!(params.kp > 0 && params.kd > 0 && params.kp_phi > 0 && params.kd_phi > 0)) {
    throw std::invalid_argument("controller gains K_P, K_D, K_P,phi, K_D,phi must be positive");
  }
  if (!(params.stop_deceleration > 0 && params.stop_angular_deceleration > 0)) {
    throw std::invalid_argument("controlled-stop decelerations must be positive");
  }
  calibrate(Pose::Zero(), CableVector::Zero());
}

Wrench Controller::friction_push(const Pose& error) const {
  const FrictionCompensation& f = params_.friction;
  Wrench w = Wrench::Zero();
  const double r = error.head<2>().norm();
  if (f.force > 0.0 && r > 0.0)
    w.head<2>() = (f.force * std::tanh(r / f.width) / r) * error.head<2>();
  if (f.torque > 0.0) w[2] = f.torque * std::tanh(error[2] / f.angular_width);
  return w;
}

CableVector Controller::cable_lengths(const CableVector& motor_angle) const {
  return q_offset_ + robot_.params().winch_ratio * motor_angle;  // Eq. 2.12 integrated
}

void Controller::calibrate(const Pose& known_pose, const CableVector& motor_angle) {
  CableVector q;
  Jacobian J;
  if (robot_.inverse_kinematics(known_pose, q, &J) == model::PoseStatus::kOk) {
    q_offset_ = q - robot_.params().winch_ratio * motor_angle;
    CableVector tau;
    if (distributor_.solve(J, gravity_, tau).status == ForceStatus::kOk) last_tau_ = tau;
  }
  x_hat_ = known_pose;
  last_valid_setpoint_ = ControllerSetpoint{known_pose, Pose::Zero(), Pose::Zero()};
  stop_ = last_valid_setpoint_;
  mode_ = ControlMode::kTracking;
  fault_ = SafetyReason::kNone;
}

void Controller::request_stop(SafetyReason reason) { begin_stop(reason); }

bool Controller::clear_fault() {
  if (mode_ != ControlMode::kStopped) return false;
  mode_ = ControlMode::kTracking;
  fault_ = SafetyReason::kNone;
  last_valid_setpoint_ = stop_;
  return true;
}

void Controller::begin_stop(SafetyReason reason) {
  if (fault_ == SafetyReason::kNone) fault_ = reason;
  if (mode_ != ControlMode::kTracking) return;
  mode_ = ControlMode::kStopping;
  stop_ = last_valid_setpoint_;
}

namespace {

/// One cycle T of a jerk-limited brake of (v, a) towards rest, for a vector of dimension N: the
/// acceleration slews at ≤ j_max towards a_des = −v̂ · min(a_max, √(2 j_max |v|)) — the largest
/// deceleration from which the acceleration can still return to zero (at j_max, a change of
/// a²/(2 j_max) in velocity) as the velocity reaches zero. Position and velocity integrate the
/// piecewise-constant jerk exactly. Returns false once at rest (v and a zero).
template <int N>
bool brake_step(Eigen::Matrix<double, N, 1>& r, Eigen::Matrix<double, N, 1>& v,
                Eigen::Matrix<double, N, 1>& a, double a_max, double j_max, double T) {
  using V = Eigen::Matrix<double, N, 1>;
  const double speed = v.norm();
  if (speed <= 0.5 * j_max * T * T && a.norm() <= j_max * T) {  // within one cycle of rest
    r += v * T;
    v.setZero();
    a.setZero();
    return false;
  }
  const V a_des =
      speed > 0.0 ? V(-v / speed * std::min(a_max, std::sqrt(2.0 * j_max * speed))) : V::Zero();
  V da = a_des - a;
  const double step = j_max * T;
  if (da.norm() > step) da *= step / da.norm();
  const V j = da / T;
  r += v * T + 0.5 * a * T * T + j * (T * T * T / 6.0);
  v += a * T + 0.5 * j * T * T;
  a += da;
  // Never reverse: a velocity that would change sign has reached rest.
  if (v.dot(v - a * T) < 0.0) v.setZero();
  return true;
}

}  // namespace

// Brakes the stop set-point (translation and rotation separately) with the deceleration and
// jerk of controller.yaml `safety`, and holds it once at rest. A jerk-limited ramp: a step in
// the set-point's acceleration (the catch's +a_max to the stop's −a) excites the elastic cables
// and winches enough to leave a cable slack for milliseconds (tests/…/catch_loop_test.cpp).
void Controller::advance_stop() {
  const double T = params_.sample_time;
  Vec2 r = stop_.position.head<2>(), v = stop_.velocity.head<2>(), a = stop_.acceleration.head<2>();
  const bool moving = brake_step<2>(r, v, a, params_.stop_deceleration, params_.stop_jerk, T);
  stop_.position.head<2>() = r;
  stop_.velocity.head<2>() = v;
  stop_.acceleration.head<2>() = a;
  Eigen::Matrix<double, 1, 1> rp(stop_.position.z()), vp(stop_.velocity.z()),
      ap(stop_.acceleration.z());
  const bool turning =
      brake_step<1>(rp, vp, ap, params_.stop_angular_deceleration, params_.stop_angular_jerk, T);
  stop_.position.z() = rp(0);
  stop_.velocity.z() = vp(0);
  stop_.acceleration.z() = ap(0);
  if (!moving && !turning) mode_ = ControlMode::kStopped;
}

SafetyReason Controller::validate_setpoint(const ControllerSetpoint& s) const {
  if (!s.position.allFinite() || !s.velocity.allFinite() || !s.acceleration.allFinite()) {
    return SafetyReason::kInputNotFinite;
  }
  if (robot_.check_pose(s.position) != model::PoseStatus::kOk) {
    return SafetyReason::kSetpointOutsideWorkspace;
  }
  return SafetyReason::kNone;
}

void Controller::hold_last_forces(ControllerOutput& out, SafetyReason reason) {
  out.cable_force = last_tau_;
  out.torque = -robot_.params().winch_ratio * last_tau_;  // static: T = −ν_w τ (ERRATA, Eq. 2.13)
  out.force_method = ForceMethod::kNone;
  out.reason = reason;
  begin_stop(reason);
  out.mode = mode_;
}

ControlStatus Controller::step(const ControllerSetpoint& setpoint,
                               const ControllerMeasurement& measurement, ControllerOutput& out) {
  const model::RobotParams& rp = robot_.params();
  out.reason = SafetyReason::kNone;

  // Measured pose and velocity.
  if (!measurement.motor_angle.allFinite() || !measurement.motor_velocity.allFinite()) {
    hold_last_forces(out, SafetyReason::kInputNotFinite);
    return ControlStatus::kFault;
  }
  Pose x = x_hat_;
  const model::FkResult fk =
      model::forward_kinematics(robot_, cable_lengths(measurement.motor_angle), x);
  out.fk_iterations = fk.iterations;
  CableVector q;
  Jacobian J;
  if (fk.status == model::FkStatus::kInfeasible ||
      robot_.inverse_kinematics(x, q, &J) != model::PoseStatus::kOk) {
    hold_last_forces(out, SafetyReason::kKinematicsFailed);
    return ControlStatus::kFault;
  }
  x_hat_ = x;
  const Matrix3 JtJ = J.transpose() * J;
  const Pose xd_hat =
      JtJ.ldlt().solve(J.transpose() * (rp.winch_ratio * measurement.motor_velocity));
  out.pose = x;
  out.velocity = xd_hat;
  if (!robot_.within_workspace(x)) {  // realisable: its inverse kinematics just succeeded
    out.reason = SafetyReason::kPoseOutsideWorkspace;
    begin_stop(out.reason);
  }

  // The set-point: the caller's while tracking, the braking ramp after a fault.
  if (mode_ == ControlMode::kTracking) {
    const SafetyReason bad = validate_setpoint(setpoint);
    if (bad == SafetyReason::kNone) {
      last_valid_setpoint_ = setpoint;
    } else {
      out.reason = bad;
      begin_stop(bad);
    }
  }
  if (mode_ != ControlMode::kTracking) advance_stop();
  const ControllerSetpoint& sp = mode_ == ControlMode::kTracking ? last_valid_setpoint_ : stop_;
  out.setpoint = sp;

  // PD+ law, Eq. 3.13.
  out.error = x - sp.position;
  const Pose e_dot = xd_hat - sp.velocity;
  out.wrench = m_ee_ * sp.acceleration + gravity_ - kp_ * out.error - kd_ * e_dot;
  if (mode_ == ControlMode::kTracking) out.wrench -= friction_push(out.error);

  // Winch inertia compensation, Eq. 3.14: the desired cable accelerations q̈_d = J̇ ẋ_d + J ẍ_d.
  Jacobian J_dot;
  if (!robot_.jacobian_derivative(x, sp.velocity, J_dot)) {
    hold_last_forces(out, SafetyReason::kKinematicsFailed);
    return ControlStatus::kFault;
  }
  const CableVector qdd_d = J_dot * sp.velocity + J * sp.acceleration;
  const CableVector T_w = (rp.winch_inertia / rp.winch_ratio) * qdd_d;

  // Force distribution with a margin (docs/control.md "Slack cables"): the motor pulls cable i
  // with −T_i/ν = τ_i − m_w q̈_d,i (m_w = I_w/ν², Eq. 3.15). Where a cable is to pay out faster
  // (q̈_d,i > 0) the feedforward spends m_w q̈_d,i of its tension on the drum, and when the
  // commanded force falls fast the tension undershoots the pull (the drum–cable mode): at
  // τ_i = τ_min both left cables slack (issue 16). So τ_i ≥ τ_min + Δ + r·m_w·max(q̈_d,i, 0).
  // Should the raised bounds leave no solution, the plain limits are tried (the margin is a
  // margin, not a safety limit).
  CableVector tau;
  ForceResult fr;
  if (params_.forces.margin > 0.0 || params_.forces.winch_inertia_reserve > 0.0) {
    CableForceBounds b = distributor_.bounds();
    const CableVector floor =
        (b.tau_min.array() + params_.forces.margin +
         (params_.forces.winch_inertia_reserve * winch_mass_) * qdd_d.cwiseMax(0.0).array())
            .matrix();
    // … approached from last cycle's force no faster than exp(−T_s/λ) per cycle.
    // The motor's peak torque bounds the cable force too: |T_i| = |−ν τ_i + T_w,i| ≤ T_peak
    // gives τ_i ≤ (T_peak + T_w,i)/ν (issue 16: unshaped fast moves tripped the torque check at
    // τ_max plus the feedforward).
    // (Never below τ_min: the bounds stay valid, and a cycle the peak cannot serve is the
    // torque check's.)
    b.tau_max =
        b.tau_max.cwiseMin(((0.995 * rp.motor_peak_torque + T_w.array()) / rp.winch_ratio).matrix())
            .cwiseMax(b.tau_min);
    b.tau_min = (floor + approach_factor_ * (last_tau_ - floor).cwiseMax(0.0)).cwiseMin(b.tau_max);
    fr = distributor_.solve(J, out.wrench, b, tau);
    out.reserve_dropped = fr.status != ForceStatus::kOk;
    if (out.reserve_dropped) fr = distributor_.solve(J, out.wrench, tau);
  } else {
    out.reserve_dropped = false;
    fr = distributor_.solve(J, out.wrench, tau);
  }
  if (fr.status != ForceStatus::kOk) {
    hold_last_forces(out, fr.status == ForceStatus::kInfeasible ? SafetyReason::kForceInfeasible
                                                                : SafetyReason::kInputNotFinite);
    return ControlStatus::kFault;
  }

  // The control law, Eq. 3.15.
  const CableVector T = -rp.winch_ratio * tau + T_w;
  if (!T.allFinite() || T.cwiseAbs().maxCoeff() > rp.motor_peak_torque) {
    hold_last_forces(out, SafetyReason::kTorqueLimit);
    return ControlStatus::kFault;
  }
  last_tau_ = tau;
  out.cable_force = tau;
  out.torque = T;
  out.force_method = fr.method;

  if (std::abs(out.error.x()) > params_.max_position_error ||
      std::abs(out.error.y()) > params_.max_position_error ||
      std::abs(out.error.z()) > params_.max_angle_error) {
    if (out.reason == SafetyReason::kNone) out.reason = SafetyReason::kTrackingError;
    begin_stop(SafetyReason::kTrackingError);
  }
  out.mode = mode_;
  if (fault_ != SafetyReason::kNone || out.reason != SafetyReason::kNone) {
    return ControlStatus::kFault;
  }
  return fr.method == ForceMethod::kExact ? ControlStatus::kFallback : ControlStatus::kOk;
}

}  // namespace dartcatch::control

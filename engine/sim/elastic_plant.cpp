#include "sim/elastic_plant.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dartcatch::sim {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace

ElasticPlant::ElasticPlant(const model::RobotParams& robot, const SimParams& params)
    : robot_(robot), p_(params), dt_(1.0 / params.plant_rate) {
  if (!(p_.cables.axial_stiffness > 0))
    throw std::invalid_argument("cable stiffness EA must be > 0");
  if (!(p_.frame.modal_mass > 0 && p_.frame.frequency > 0)) {
    throw std::invalid_argument("frame modal mass and frequency must be > 0");
  }
  if (!(robot.ee_mass > 0 && robot.ee_inertia > 0 && robot.winch_inertia > 0)) {
    throw std::invalid_argument("masses and inertias must be > 0");
  }
  const double w0 = kTwoPi * p_.frame.frequency;
  frame_k_ = p_.frame.modal_mass * w0 * w0;
  frame_c_ = 2.0 * p_.frame.damping * p_.frame.modal_mass * w0;
  reset(Pose::Zero());
}

void ElasticPlant::reset(const Pose& pose) {
  CableVector l;
  Jacobian J;
  if (robot_.inverse_kinematics(pose, l, &J) != model::PoseStatus::kOk) {
    throw std::invalid_argument("plant reset: the pose is not realisable by the cables");
  }
  // Static equilibrium −J_ikᵀ τ = g closest to the pretension (Eq. 3.6 with τ_d = pretension).
  const CableVector tau_p = CableVector::Constant(p_.initial_pretension);
  const Wrench g = robot_.gravity_wrench();
  const CableVector tau = tau_p - J * (J.transpose() * J).ldlt().solve(g + J.transpose() * tau_p);
  if (tau.minCoeff() <= 0.0) {
    throw std::invalid_argument(
        "plant reset: no taut equilibrium at this pose with this pretension");
  }
  const double EA = p_.cables.axial_stiffness;
  for (int i = 0; i < kNumCables; ++i) {
    u0_[i] = l[i] / (1.0 + tau[i] / EA);  // τ = EA/u (l − u)
    stiffness_[i] = EA / u0_[i];
  }
  s_ = PlantState{};
  s_.pose = pose;
  f_ = PlantForces{};
  f_.tension = tau;
  holding_ = -robot_.params().winch_ratio * tau;
  last_torque_ = holding_;
  evaluate(holding_, xdd_, xi_dd_, frame_dd_);  // ≈ 0 at the equilibrium
}

CableVector ElasticPlant::unstretched_lengths() const {
  return u0_ + robot_.params().winch_ratio * s_.winch_angle;
}

Pose ElasticPlant::relative_pose() const { return s_.pose - Pose(s_.frame_x, 0.0, 0.0); }

// Stick-slip friction in the plane (isotropic). While sticking, a stiff damped bristle holds
// the EE; it breaks away when its force would exceed the static limit; sliding friction is
// Coulomb + viscous against the relative velocity; it sticks again when the relative velocity
// reverses or falls below stick_velocity.
Vec2 ElasticPlant::surface_force(const Vec2& v, const Vec2& applied) {
  const SurfaceFriction& f = p_.friction;
  const double kb = f.bristle_stiffness;
  const double cb = 2.0 * std::sqrt(kb * robot_.params().ee_mass);  // critically damped bristle
  const double speed = v.norm();
  if (s_.slipping) {
    if (speed < f.stick_velocity) {
      s_.slipping = false;  // stick, with the bristle carrying the current sliding force
      const Vec2 dir = speed > 0 ? Vec2(v / speed) : Vec2::Zero();
      s_.bristle = dir * (f.coulomb_force / kb);
    } else {
      return -(f.coulomb_force + f.viscous * speed) * (v / speed);
    }
  }
  const Vec2 bristle = s_.bristle + v * dt_;
  const Vec2 stick = -kb * bristle - cb * v;
  if (stick.norm() <= f.static_force) {
    s_.bristle = bristle;
    return stick;
  }
  // Break away: slide against the velocity, or against the applied force from rest.
  s_.slipping = true;
  s_.bristle.setZero();
  Vec2 dir = speed > f.stick_velocity ? Vec2(v / speed) : Vec2(applied);
  const double n = dir.norm();
  if (n == 0.0) return Vec2::Zero();
  dir /= n;
  return -(f.coulomb_force + f.viscous * speed) * dir;
}

double ElasticPlant::surface_torque(double w, double applied) {
  const SurfaceFriction& f = p_.friction;
  const double kb = f.bristle_torsion_stiffness;
  const double cb = 2.0 * std::sqrt(kb * robot_.params().ee_inertia);
  const double w_stick = f.stick_velocity / robot_.params().disk_radius;
  if (s_.slipping_phi) {
    if (std::abs(w) < w_stick) {
      s_.slipping_phi = false;
      s_.bristle_phi = (w > 0 ? 1.0 : w < 0 ? -1.0 : 0.0) * f.coulomb_torque / kb;
    } else {
      return -(f.coulomb_torque + f.viscous_torque * std::abs(w)) * (w > 0 ? 1.0 : -1.0);
    }
  }
  const double bristle = s_.bristle_phi + w * dt_;
  const double stick = -kb * bristle - cb * w;
  if (std::abs(stick) <= f.static_torque) {
    s_.bristle_phi = bristle;
    return stick;
  }
  s_.slipping_phi = true;
  s_.bristle_phi = 0.0;
  const double ref = std::abs(w) > w_stick ? w : applied;
  if (ref == 0.0) return 0.0;
  return -(f.coulomb_torque + f.viscous_torque * std::abs(w)) * (ref > 0 ? 1.0 : -1.0);
}

void ElasticPlant::evaluate(const CableVector& T, Pose& xdd, CableVector& xi_dd, double& frame_dd) {
  const model::RobotParams& rp = robot_.params();
  const Pose x_rel = relative_pose();
  const Pose v_rel = s_.velocity - Pose(s_.frame_velocity, 0.0, 0.0);
  CableVector l;
  Jacobian J;
  if (robot_.inverse_kinematics(x_rel, l, &J) != model::PoseStatus::kOk) {
    // Outside the realisable set (an anchor inside the disk): no cable can act geometrically;
    // keep the last Jacobian-free state: cables slack, only gravity and friction.
    l = unstretched_lengths();
    J.setZero();
  }
  const CableVector u = unstretched_lengths();
  const CableVector l_dot = J * v_rel;
  const CableVector u_dot = rp.winch_ratio * s_.winch_velocity;
  f_.slack_mask = 0;
  for (int i = 0; i < kNumCables; ++i) {
    const double k = stiffness_[i];
    const double t = k * (l[i] - u[i]) + p_.cables.damping_time * k * (l_dot[i] - u_dot[i]);
    if (l[i] <= u[i] || t <= 0.0) {
      f_.tension[i] = 0.0;
      f_.slack_mask = static_cast<std::uint8_t>(f_.slack_mask | (1u << i));
    } else {
      f_.tension[i] = t;
    }
  }
  f_.cable_wrench = -J.transpose() * f_.tension;
  const Wrench applied = f_.cable_wrench - robot_.gravity_wrench();
  f_.friction.head<2>() = surface_force(v_rel.head<2>(), applied.head<2>());
  f_.friction.z() = surface_torque(v_rel.z(), applied.z());

  const Wrench total = applied + f_.friction;
  xdd = Pose(total.x() / robot_.ee_mass(), total.y() / robot_.ee_mass(), total.z() / rp.ee_inertia);
  for (int i = 0; i < kNumCables; ++i) {
    const double w = s_.winch_velocity[i];
    const double coulomb = p_.winch.coulomb * std::clamp(w / p_.winch.smoothing, -1.0, 1.0);
    xi_dd[i] = (T[i] + rp.winch_ratio * f_.tension[i] - p_.winch.viscous * w - coulomb) /
               rp.winch_inertia;  // Eq. 2.13 plus friction
  }
  // The frame carries the reactions of the cables (at the anchors) and of the guiding surface.
  const double reaction = -f_.cable_wrench.x() - f_.friction.x();
  frame_dd =
      (reaction - frame_k_ * s_.frame_x - frame_c_ * s_.frame_velocity) / p_.frame.modal_mass;
}

// Störmer–Verlet (kick–drift–kick), one force evaluation per step: the accelerations of the
// previous step's end open the next step (the winch part corrected for the new torques).
void ElasticPlant::step(const CableVector& T) {
  const double h = 0.5 * dt_;
  s_.velocity += h * xdd_;
  s_.winch_velocity += h * (xi_dd_ + (T - last_torque_) / robot_.params().winch_inertia);
  s_.frame_velocity += h * frame_dd_;
  hold_braked_winches();
  s_.pose += dt_ * s_.velocity;
  s_.winch_angle += dt_ * s_.winch_velocity;
  s_.frame_x += dt_ * s_.frame_velocity;
  evaluate(T, xdd_, xi_dd_, frame_dd_);
  last_torque_ = T;
  s_.velocity += h * xdd_;
  s_.winch_velocity += h * xi_dd_;
  s_.frame_velocity += h * frame_dd_;
  hold_braked_winches();
}

void ElasticPlant::hold_braked_winches() {
  if (brakes_ == 0) return;
  for (int i = 0; i < kNumCables; ++i) {
    if ((brakes_ >> i) & 1u) s_.winch_velocity[i] = 0.0;  // held: the brake takes any torque
  }
}

double ElasticPlant::energy(const CableVector& T) const {
  const model::RobotParams& rp = robot_.params();
  double e = 0.5 * robot_.ee_mass() * s_.velocity.head<2>().squaredNorm() +
             0.5 * rp.ee_inertia * s_.velocity.z() * s_.velocity.z() +
             0.5 * rp.winch_inertia * s_.winch_velocity.squaredNorm() +
             0.5 * p_.frame.modal_mass * s_.frame_velocity * s_.frame_velocity +
             0.5 * frame_k_ * s_.frame_x * s_.frame_x +
             robot_.ee_mass() * rp.gravity * s_.pose.y() - T.dot(s_.winch_angle);
  CableVector l;
  if (robot_.inverse_kinematics(relative_pose(), l) == model::PoseStatus::kOk) {
    const CableVector u = unstretched_lengths();
    for (int i = 0; i < kNumCables; ++i) {
      if (l[i] > u[i]) e += 0.5 * stiffness_[i] * (l[i] - u[i]) * (l[i] - u[i]);
    }
  }
  return e;
}

}  // namespace dartcatch::sim

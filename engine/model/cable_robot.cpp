#include "model/cable_robot.hpp"

#include <Eigen/LU>
#include <cmath>

namespace dartcatch::model {
namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

const char* to_string(PoseStatus s) {
  switch (s) {
    case PoseStatus::kOk:
      return "ok";
    case PoseStatus::kAnchorInsideDisk:
      return "an anchor lies inside the end-effector disk";
    case PoseStatus::kCableUnwound:
      return "a cable would unwind past its attachment point";
    case PoseStatus::kOutsideWorkspace:
      return "pose outside the configured workspace";
    case PoseStatus::kNotFinite:
      return "pose is not finite";
  }
  return "unknown";
}

CableRobot::CableRobot(const RobotParams& params) : p_(params) {
  const double r = p_.disk_radius;
  for (int i = 0; i < kNumCables; ++i) {
    const CableParams& c = p_.cables[static_cast<std::size_t>(i)];
    const double dz = c.anchor_z - c.groove_z;
    dz2_[i] = dz * dz;
    home_dir_[i] = c.anchor.normalized();
    // Tangent point at the home pose: θ_B = β − s·acos(r/ρ); attachment w_home before it.
    const double beta = std::atan2(c.anchor.y(), c.anchor.x());
    const double theta_b = beta - c.wrap * std::acos(r / c.anchor.norm());
    attach_angle_[i] = theta_b - c.wrap * p_.wrap_at_home;
  }
}

CableGeometry CableRobot::cable_geometry(int i, const Pose& x) const {
  const CableParams& c = p_.cables[static_cast<std::size_t>(i)];
  const double r = p_.disk_radius;
  CableGeometry g;
  g.d = c.anchor - x.head<2>();
  g.rho2 = g.d.squaredNorm();
  const double planar2 = g.rho2 - r * r;
  g.planar = planar2 > 0.0 ? std::sqrt(planar2) : 0.0;
  g.free = std::sqrt(std::max(planar2, 0.0) + dz2_[i]);
  // β continuous around the home direction (the anchor direction never turns by π here).
  const Vec2& h = home_dir_[i];
  const double beta = std::atan2(h.y(), h.x()) + std::atan2(cross2(h, g.d), h.dot(g.d));
  const double rho = std::sqrt(g.rho2);
  const double theta_b = beta - c.wrap * std::acos(std::min(1.0, r / rho));
  g.wound = c.wrap * (theta_b - attach_angle_[i] - x.z());
  return g;
}

PoseStatus CableRobot::inverse_kinematics(const Pose& x, CableVector& q, Jacobian* J) const {
  if (!x.allFinite()) return PoseStatus::kNotFinite;
  const double r = p_.disk_radius;
  CableVector q_new;
  Jacobian J_new;
  for (int i = 0; i < kNumCables; ++i) {
    const CableGeometry g = cable_geometry(i, x);
    if (g.rho2 <= r * r * (1.0 + 1e-9)) return PoseStatus::kAnchorInsideDisk;
    if (g.wound < 0.0) return PoseStatus::kCableUnwound;
    q_new[i] = g.free + r * g.wound + p_.spare_length;  // Eq. 2.6
    if (J != nullptr) {
      const int s = p_.cables[static_cast<std::size_t>(i)].wrap;
      const Vec2 d_perp(g.d.y(), -g.d.x());
      const Vec2 jc =
          -g.d / g.free + (s * r / g.rho2) * d_perp + (r * r / (g.rho2 * g.planar)) * g.d;
      J_new(i, 0) = jc.x();
      J_new(i, 1) = jc.y();
      J_new(i, 2) = -s * r;  // ∂l_r/∂φ from Eq. 2.4
    }
  }
  q = q_new;
  if (J != nullptr) *J = J_new;
  return PoseStatus::kOk;
}

bool CableRobot::jacobian_derivative(const Pose& x, const Pose& xd, Jacobian& J_dot) const {
  if (!x.allFinite() || !xd.allFinite()) return false;
  const double r = p_.disk_radius;
  const Vec2 dd = -xd.head<2>();  // ḋ = −ċ
  Jacobian out;
  for (int i = 0; i < kNumCables; ++i) {
    const CableGeometry g = cable_geometry(i, x);
    if (g.rho2 <= r * r * (1.0 + 1e-9)) return false;
    const int s = p_.cables[static_cast<std::size_t>(i)].wrap;
    const double pdot = g.d.dot(dd);  // ½ d/dt |d|²
    const Vec2 d_perp(g.d.y(), -g.d.x());
    const Vec2 dd_perp(dd.y(), -dd.x());
    // d/dt of −d/|r_AB|
    const Vec2 t1 = -dd / g.free + g.d * (pdot / (g.free * g.free * g.free));
    // d/dt of s·r·d⊥/ρ²
    const Vec2 t2 = (s * r) * (dd_perp / g.rho2 - d_perp * (2.0 * pdot / (g.rho2 * g.rho2)));
    // d/dt of r²·d/(ρ²·planar)
    const double f = g.rho2 * g.planar;
    const double fdot = 2.0 * pdot * g.planar + g.rho2 * pdot / g.planar;
    const Vec2 t3 = (r * r) * (dd / f - g.d * (fdot / (f * f)));
    const Vec2 jc = t1 + t2 + t3;
    out(i, 0) = jc.x();
    out(i, 1) = jc.y();
    out(i, 2) = 0.0;
  }
  J_dot = out;
  return true;
}

bool CableRobot::within_workspace(const Pose& x) const {
  return x.head<2>().norm() <= p_.workspace_radius && std::abs(x.z()) <= p_.workspace_phi;
}

PoseStatus CableRobot::check_pose(const Pose& x) const {
  if (!x.allFinite()) return PoseStatus::kNotFinite;
  if (!within_workspace(x)) return PoseStatus::kOutsideWorkspace;
  CableVector q;
  return inverse_kinematics(x, q);
}

Matrix3 CableRobot::ee_mass_matrix() const {
  return Eigen::Vector3d(ee_mass(), ee_mass(), p_.ee_inertia).asDiagonal();
}

Wrench CableRobot::gravity_wrench() const { return Wrench(0.0, ee_mass() * p_.gravity, 0.0); }

Matrix3 CableRobot::mass_matrix(const Jacobian& J) const {
  const double k = p_.winch_inertia / (p_.winch_ratio * p_.winch_ratio);
  return ee_mass_matrix() + k * J.transpose() * J;
}

Matrix3 CableRobot::coriolis_matrix(const Jacobian& J, const Jacobian& J_dot) const {
  const double k = p_.winch_inertia / (p_.winch_ratio * p_.winch_ratio);
  return k * J.transpose() * J_dot;
}

PoseStatus CableRobot::forward_dynamics(const Pose& x, const Pose& xd, const CableVector& T,
                                        Pose& xdd, CableVector* tau) const {
  CableVector q;
  Jacobian J;
  Jacobian J_dot;
  if (!T.allFinite()) return PoseStatus::kNotFinite;
  const PoseStatus st = inverse_kinematics(x, q, &J);
  if (st != PoseStatus::kOk) return st;
  if (!jacobian_derivative(x, xd, J_dot)) return PoseStatus::kNotFinite;
  const Matrix3 M = mass_matrix(J);
  const Matrix3 C = coriolis_matrix(J, J_dot);
  const Pose rhs = J.transpose() * T / p_.winch_ratio - C * xd - gravity_wrench();  // Eq. 2.17
  xdd = M.partialPivLu().solve(rhs);
  if (tau != nullptr) {
    const CableVector xi_dd = (J * xdd + J_dot * xd) / p_.winch_ratio;  // from Eq. 2.12
    *tau = (p_.winch_inertia * xi_dd - T) / p_.winch_ratio;             // Eq. 2.13
  }
  return PoseStatus::kOk;
}

}  // namespace dartcatch::model

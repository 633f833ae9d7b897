#pragma once
// Kinematics and dynamics of the planar 6-cable robot (thesis ch. 2).
//
// Pose x = [x_C, y_C, φ] (Eq. 2.1), cable lengths q (Eq. 2.2). Each cable leaves the EE disk
// tangentially at B and runs straight to its anchor A, which sits at a z offset from the groove
// (thesis Fig. 2.1c), so |r_AB| = sqrt(|r_AB,xy|² + Δz²). The rolled length l_r = r·w, with w the
// angle the cable is wound around the disk, is the thesis's l_r = −s·r·(φ + γ) (Eq. 2.4/2.5) with
// γ measured from the cable's attachment point.
//
// All functions are real-time safe: no allocation, no exceptions, fixed-size Eigen types.

#include <cstdint>

#include "common/types.hpp"
#include "model/robot_params.hpp"

namespace dartcatch::model {

/// Why a pose cannot be realised by the cables.
enum class PoseStatus : std::uint8_t {
  kOk = 0,
  kAnchorInsideDisk,  ///< an anchor lies within the EE disk: no tangent exists (Sect. 2.1.1)
  kCableUnwound,      ///< a cable would have to unwind past its attachment point (w < 0)
  kOutsideWorkspace,  ///< |(x_C, y_C)| or |φ| beyond the configured workspace
  kNotFinite,         ///< NaN or Inf in the input
};

[[nodiscard]] const char* to_string(PoseStatus s);

/// Per-cable geometry at one pose, as needed by J_ik and its derivative.
struct CableGeometry {
  Vec2 d;         ///< A − C in the plane [m]
  double rho2;    ///< |d|² [m²]
  double planar;  ///< sqrt(|d|² − r²): planar free length [m]
  double free;    ///< |r_AB| including the z offset [m]
  double wound;   ///< w: wound angle [rad]
};

class CableRobot {
 public:
  explicit CableRobot(const RobotParams& params);

  [[nodiscard]] const RobotParams& params() const { return p_; }

  /// Inverse kinematics q = φ_ik(x) (Eq. 2.3–2.6) and optionally J_ik(x) (Eq. 2.9).
  /// Returns kOk, kAnchorInsideDisk, kCableUnwound or kNotFinite; on failure q and J are left
  /// unchanged. Does not check the configured workspace (see check_workspace).
  [[nodiscard]] PoseStatus inverse_kinematics(const Pose& x, CableVector& q,
                                              Jacobian* J = nullptr) const;

  /// J̇_ik(x, ẋ) = d/dt J_ik(x(t)), analytic. Returns false (J_dot untouched) if x is infeasible.
  [[nodiscard]] bool jacobian_derivative(const Pose& x, const Pose& xd, Jacobian& J_dot) const;

  /// kOk if x lies in the configured workspace and is realisable, else the first reason.
  [[nodiscard]] PoseStatus check_pose(const Pose& x) const;
  /// Only the configured workspace bounds (|(x_C, y_C)| and |φ|), for a pose whose inverse
  /// kinematics is already known to be fine.
  [[nodiscard]] bool within_workspace(const Pose& x) const;

  /// Mass matrix M(x) = M_EE + I_w/ν_w² J_ikᵀ J_ik (Eq. 2.17).
  [[nodiscard]] Matrix3 mass_matrix(const Jacobian& J) const;
  /// Coriolis matrix C(x, ẋ) = I_w/ν_w² J_ikᵀ J̇_ik (Eq. 2.17).
  [[nodiscard]] Matrix3 coriolis_matrix(const Jacobian& J, const Jacobian& J_dot) const;
  /// EE mass matrix M_EE (Eq. 2.15).
  [[nodiscard]] Matrix3 ee_mass_matrix() const;
  /// Mass carried on the board besides m_EE, e.g. darts stuck in it (issue 19) [kg]: added to the
  /// translational mass and the weight, not to I_EE (a 20 g dart 0.1 m out adds 2·10⁻⁴ kg·m²).
  /// Real-time safe.
  void set_payload(double mass) { payload_ = mass; }
  [[nodiscard]] double payload() const { return payload_; }
  /// m_EE + payload [kg].
  [[nodiscard]] double ee_mass() const { return p_.ee_mass + payload_; }
  /// Gravity vector g (Eq. 2.16).
  [[nodiscard]] Wrench gravity_wrench() const;

  /// Forward dynamics of Eq. 2.17: ẍ = M⁻¹ (Λ T − C ẋ − g), Λ = J_ikᵀ / ν_w.
  /// Also returns the cable forces τ = (I_w ξ̈ − T)/ν_w implied by Eq. 2.13 (cables rigid).
  [[nodiscard]] PoseStatus forward_dynamics(const Pose& x, const Pose& xd, const CableVector& T,
                                            Pose& xdd, CableVector* tau = nullptr) const;

  /// Geometry of cable i at pose x (no feasibility check beyond what the formulas need).
  [[nodiscard]] CableGeometry cable_geometry(int i, const Pose& x) const;

 private:
  RobotParams p_;
  double payload_ = 0.0;
  std::array<double, kNumCables> attach_angle_{};  ///< attachment angle on the disk at φ = 0
  std::array<double, kNumCables> dz2_{};           ///< (z_A − z_groove)² [m²]
  std::array<Vec2, kNumCables> home_dir_{};        ///< unit direction C→A at the home pose
};

}  // namespace dartcatch::model

#pragma once
// Full-fidelity plant of the cable robot (issue 5): what the controller would meet on the real
// machine, beyond the rigid model of Eq. 2.17 (sim::RigidPlant).
//
//  - End effector: rigid body in x, y, φ on a guiding surface, M_EE ẍ = f_cables + f_friction − g.
//  - Six winches: I_w ξ̈ = T + ν_w τ − b_w ξ̇ − c_w·sat(ξ̇) (Eq. 2.13 plus friction).
//  - Six elastic cables that carry tension only: τ_i = max(0, k_i·(l_i − u_i) + β·k_i·(l̇_i − u̇_i))
//    with l_i the geometric length φ_ik of the EE pose relative to the frame (Eq. 2.3–2.6),
//    u_i = u_i,0 + ν_w ξ_i the unstretched length paid out by the winch and k_i = EA/u_i,0 the
//    stiffness of the cable as set up at reset (constant, so that the cables are conservative
//    springs; the change of k over a move, ±30 %, is neglected). A cable with l_i ≤ u_i is slack:
//    it carries nothing and is reported.
//  - Stick-slip friction of the EE on the guiding surface (SurfaceFriction).
//  - The frame: one sideways (x) mode, m_f ẍ_f + c_f ẋ_f + k_f x_f = reaction forces. The anchors
//    and the guiding surface move with it; the cameras see the EE in the inertial frame, the
//    encoders (and the forward kinematics) relative to the frame (thesis Sect. 7.3).
//
// Integration: Störmer–Verlet (kick–drift–kick, second order, symplectic) at the plant rate with
// one force evaluation per step. Its energy error stays bounded for the undamped system
// (tests/engine/sim/elastic_plant_test.cpp states the tolerance).
// Real-time safe: no allocation in step().

#include <cstdint>

#include "common/types.hpp"
#include "model/cable_robot.hpp"
#include "sim/robot_plant.hpp"
#include "sim/sim_params.hpp"

namespace dartcatch::sim {

/// Full state of the plant (SI units, robot frame at rest = inertial frame).
struct PlantState {
  Pose pose = Pose::Zero();                       ///< EE pose x in the inertial frame [m, m, rad]
  Pose velocity = Pose::Zero();                   ///< ẋ
  CableVector winch_angle = CableVector::Zero();  ///< ξ [rad], 0 at reset
  CableVector winch_velocity = CableVector::Zero();  ///< ξ̇ [rad/s]
  double frame_x = 0.0;                              ///< frame displacement x_f [m]
  double frame_velocity = 0.0;                       ///< ẋ_f [m/s]
  // Friction memory (bristle deflection while sticking).
  Vec2 bristle = Vec2::Zero();  ///< [m]
  double bristle_phi = 0.0;     ///< [rad]
  bool slipping = false, slipping_phi = false;
};

/// Forces and diagnostics of the last step.
struct PlantForces {
  CableVector tension = CableVector::Zero();  ///< τ [N] (0 if slack)
  std::uint8_t slack_mask = 0;                ///< bit i set: cable i carried no tension
  Wrench cable_wrench = Wrench::Zero();       ///< −J_ikᵀ τ on the EE [N, N, N·m]
  Wrench friction = Wrench::Zero();           ///< surface friction on the EE [N, N, N·m]
};

class ElasticPlant final : public RobotPlant {
 public:
  /// Throws std::invalid_argument on non-physical parameters (zero stiffness, ...).
  ElasticPlant(const model::RobotParams& robot, const SimParams& params);

  /// At rest at `pose` with the frame at rest, the cables pre-stretched to carry a static force
  /// distribution around `initial_pretension` that holds the EE against gravity; winch angles 0.
  /// Throws std::invalid_argument if no taut equilibrium exists there (not real-time safe).
  void reset(const Pose& pose) override;
  /// The motor torques that keep the reset equilibrium (T = −ν_w τ).
  [[nodiscard]] const CableVector& holding_torques() const { return holding_; }

  /// Advances by one plant step 1/plant_rate with motor torques T [N·m] (held).
  void step(const CableVector& T);
  void advance(const CableVector& T, int n) override {
    for (int i = 0; i < n; ++i) step(T);
  }

  void set_brakes(std::uint8_t mask) override { brakes_ = mask; }
  [[nodiscard]] std::uint8_t brakes() const override { return brakes_; }
  [[nodiscard]] CableVector motor_angle() const override { return s_.winch_angle; }
  [[nodiscard]] CableVector motor_velocity() const override { return s_.winch_velocity; }
  [[nodiscard]] Pose pose() const override { return s_.pose; }
  [[nodiscard]] Pose velocity() const override { return s_.velocity; }
  [[nodiscard]] CableVector cable_force() const override { return f_.tension; }
  [[nodiscard]] double frame_displacement() const override { return s_.frame_x; }

  [[nodiscard]] const PlantState& state() const { return s_; }
  [[nodiscard]] const PlantForces& forces() const { return f_; }
  /// EE pose relative to the frame (what the encoders and the forward kinematics see).
  [[nodiscard]] Pose relative_pose() const;
  /// Total mechanical energy [J]: kinetic + cable strain + gravity + frame − Σ T_i ξ_i (the work
  /// potential of constant torques). Conserved when friction and damping are zero.
  [[nodiscard]] double energy(const CableVector& T) const;
  [[nodiscard]] double dt() const { return dt_; }
  [[nodiscard]] const model::CableRobot& robot() const { return robot_; }
  void set_payload(double mass) override { robot_.set_payload(mass); }
  [[nodiscard]] const SimParams& params() const { return p_; }
  /// Unstretched cable lengths u [m] for the current winch angles.
  [[nodiscard]] CableVector unstretched_lengths() const;

 private:
  /// Forces at the current state (cables, friction) and the accelerations they cause.
  void evaluate(const CableVector& T, Pose& xdd, CableVector& xi_dd, double& frame_dd);
  Vec2 surface_force(const Vec2& v_rel, const Vec2& applied);
  void hold_braked_winches();
  double surface_torque(double w_rel, double applied);

  model::CableRobot robot_;
  SimParams p_;
  double dt_;
  double frame_k_, frame_c_;
  CableVector u0_ = CableVector::Zero();         ///< unstretched lengths at ξ = 0
  std::uint8_t brakes_ = 0;                      ///< bit i: winch i held by its brake
  CableVector stiffness_ = CableVector::Zero();  ///< k_i = EA/u_i,0 [N/m]
  CableVector holding_ = CableVector::Zero();
  CableVector last_torque_ = CableVector::Zero();
  Pose xdd_ = Pose::Zero();  ///< accelerations at the end of the last step
  CableVector xi_dd_ = CableVector::Zero();
  double frame_dd_ = 0.0;
  PlantState s_;
  PlantForces f_;
};

}  // namespace dartcatch::sim

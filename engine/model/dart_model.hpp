#pragma once
// Dart kinematics and flight dynamics (thesis Sect. 6.2, Eq. 6.1–6.21, readings of ERRATA.md).
//
// State z (Eq. 6.8, dim 10): [x_D, y_D, z_D [m], ẋ_D, ẏ_D, ż_D [m/s], ϑ, ψ [rad], ω₁, ω₂ [rad/s]]
// in the robot frame (x right, y up, z towards the thrower; the dart flies in −z). The dart frame
// is R^D = R_y,ψ · R_x',ϑ (Eq. 6.3); e_zD = R^D e_z points from the tip to the flights.
// Output y = h(z) (Eq. 6.9/6.10, dim 9): markers F (front), M (middle), B (back).
//
// Pitch singularity: ψ̇ = ω₂ / cos ϑ (Eq. 6.7) is singular at ϑ = ±90° (dart pointing straight up
// or down, never a valid throw). Every function here replaces cos ϑ by ±kMinCosPitch when
// |cos ϑ| < kMinCosPitch (sign kept), so results stay finite; the Jacobians then differentiate
// that clamped function (∂ψ̇/∂ϑ = 0 inside the guard band). `pitch_singular()` reports the band so
// callers (observer, predictor) can reject such a state.
// Velocity singularity: the angles of attack (Eq. 6.14) use atan2 of velocity components, whose
// derivatives blow up at zero speed; below kMinSpeed the derivative terms of atan2 and of ‖ṙ_D‖
// are set to zero (the forces they multiply vanish there as v_D → 0 anyway).
//
// Everything in this header is real-time safe: fixed-size Eigen types, no allocation, no
// exceptions, no I/O (parse_dart_params excepted).

#include <cstdint>

#include "common/config_node.hpp"
#include "common/types.hpp"
#include "model/dart_body.hpp"

namespace dartcatch::model {

inline constexpr int kDartStateDim = 10, kMarkerDim = 9;
using DartState = Eigen::Matrix<double, kDartStateDim, 1>;  ///< z (Eq. 6.8)
using MarkerVector = Eigen::Matrix<double, kMarkerDim, 1>;  ///< y (Eq. 6.9): r_F, r_M, r_B
using DartJacobian = Eigen::Matrix<double, kDartStateDim, kDartStateDim>;  ///< ∂f/∂z
using OutputJacobian = Eigen::Matrix<double, kMarkerDim, kDartStateDim>;   ///< ∂h/∂z

/// Indices into DartState, so that code reads z[kPitch] rather than z[6].
enum DartIndex : int {
  kPosX = 0,
  kPosY = 1,
  kPosZ = 2,
  kVelX = 3,
  kVelY = 4,
  kVelZ = 5,
  kPitch = 6,  ///< ϑ: rotation about x' [rad]
  kYaw = 7,    ///< ψ: rotation about y [rad]
  kOmega1 = 8,
  kOmega2 = 9,
};

/// Switching variable u of Sect. 6.2.2.
enum class FlightStage : std::uint8_t { kHandHeld = 0, kAirborne = 1 };

/// Numerical guards (not physical parameters; see the header comment).
inline constexpr double kMinCosPitch = 1e-6;  ///< |cos ϑ| floor in ψ̇ = ω₂ / cos ϑ
inline constexpr double kMinSpeed = 1e-9;     ///< [m/s] below: no atan2 / ‖v‖ derivatives

/// Table A.1 with ERRATA's units.
struct DartParams {
  double l_T;       ///< [m] centre of mass D → tip T (Eq. 6.40)
  double l_S;       ///< [m] marker M → marker B (Eq. 6.10)
  double l_B;       ///< [m] marker F → marker M (Eq. 6.10)
  double l_D;       ///< [m] centre of mass D → front marker F (Eq. 6.10)
  double C_f;       ///< [1/m] lift constant C_0f/m_D (Eq. 6.20)
  double C_d;       ///< [m] damping constant C_0d/m_D (Eq. 6.20)
  double C_l;       ///< [1/m] lever constant l_ac m_D / I_D⊥ (Eq. 6.20)
  double gravity;   ///< g [m/s²]
  DartBody body{};  ///< its body for collisions (dart.yaml `body`, dart_body.hpp)
};

/// Reads resources/config/dart.yaml; throws ConfigError naming file, key and range.
DartParams parse_dart_params(const ConfigNode& node);

class DartModel {
 public:
  explicit DartModel(const DartParams& params);

  [[nodiscard]] const DartParams& params() const { return p_; }

  /// ż = f(z, u): Eq. 6.11 (hand-held, ten entries per ERRATA) or Eq. 6.21 (airborne).
  [[nodiscard]] DartState derivative(const DartState& z, FlightStage u) const;
  /// ∂f/∂z, analytic (checked against central differences in tests/engine/model/dart_model_test).
  [[nodiscard]] DartJacobian derivative_jacobian(const DartState& z, FlightStage u) const;

  /// h(z), Eq. 6.10: [r_F; r_M; r_B] [m].
  [[nodiscard]] MarkerVector markers(const DartState& z) const;
  /// ∂h/∂z, analytic.
  [[nodiscard]] OutputJacobian markers_jacobian(const DartState& z) const;

  /// Tip position r_T = r_D − l_T e_zD [m] (Eq. 6.40).
  [[nodiscard]] Vec3 tip(const DartState& z) const;
  /// e_zD, third column of R^D (Eq. 6.3): unit vector from the tip to the flights.
  [[nodiscard]] static Vec3 axis(const DartState& z);
  /// R^D (Eq. 6.3).
  [[nodiscard]] static Matrix3 rotation(const DartState& z);
  /// Angles of attack [α_x, α_y] [rad] (Eq. 6.14), wrapped to (−π, π].
  [[nodiscard]] static Vec2 angles_of_attack(const DartState& z);
  /// True when |cos ϑ| < kMinCosPitch, where ψ̇ is clamped (see header comment).
  [[nodiscard]] static bool pitch_singular(const DartState& z);

 private:
  DartParams p_;
};

}  // namespace dartcatch::model

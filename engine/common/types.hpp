#pragma once
// Fixed sizes of the robot, in the types (STYLE.md: "six cables, three DOF: say so in the types").

#include <Eigen/Core>

namespace dartcatch {

inline constexpr int kNumCables = 6;  ///< n_q: cables, winches, drives
inline constexpr int kPoseDim = 3;    ///< n_x: x_C, y_C, φ (Eq. 2.1)

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
/// EE pose x = [x_C [m], y_C [m], φ [rad]] (Eq. 2.1); also used for its derivatives.
using Pose = Eigen::Vector3d;
/// Task-space wrench f = [F_x [N], F_y [N], M_z [N·m]] (Eq. 2.10).
using Wrench = Eigen::Vector3d;
/// One value per cable: lengths q [m], forces τ [N], motor angles ξ [rad], torques T [N·m].
using CableVector = Eigen::Matrix<double, kNumCables, 1>;
/// J_ik = ∂φ_ik/∂x (Eq. 2.9), 6×3.
using Jacobian = Eigen::Matrix<double, kNumCables, kPoseDim>;
using Matrix3 = Eigen::Matrix3d;

}  // namespace dartcatch

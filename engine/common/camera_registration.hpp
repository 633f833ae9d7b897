#pragma once
// Where the cameras' frame meets the robot frame (camera.yaml `extrinsic`, `clock_offset`;
// identified by `dartcatch-cli calibrate cameras` / `calibrate latency`, docs/commissioning.md).
// A marker the cameras report at p_c is at
//
//   r = R(ω) p_c + t   (ω a rotation vector, R(ω) = exp([ω]×), t the cameras' origin [m])
//
// in the robot frame, and a frame the cameras stamp t_c was exposed at t_c − clock_offset on the
// engine's clock. The engine applies it to every frame before its tracking (runtime::TrackingStage)
// — so that the tracker, the board fit and the planner work in the robot frame — and nowhere
// else. The identity by default (the cameras' frame taken for the robot frame).
//
// to_robot() is real-time safe (no allocation).

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

#include "common/camera_frame.hpp"
#include "common/types.hpp"

namespace dartcatch {

/// R(ω) = exp([ω]×) of a rotation vector ω [rad].
[[nodiscard]] inline Matrix3 rotation_from_vector(const Vec3& omega) {
  const double angle = omega.norm();
  if (angle == 0.0) return Matrix3::Identity();
  return Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
}

/// ω of a rotation matrix R (the inverse of rotation_from_vector for |ω| < π) [rad].
[[nodiscard]] inline Vec3 rotation_vector(const Matrix3& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

struct CameraRegistration {
  Vec3 translation = Vec3::Zero();  ///< t: the cameras' origin in the robot frame [m]
  Vec3 rotation = Vec3::Zero();     ///< ω: the cameras' orientation (rotation vector) [rad]
  double clock_offset = 0.0;        ///< reported capture time − true exposure time [s]

  [[nodiscard]] bool identity() const {
    return translation.isZero() && rotation.isZero() && clock_offset == 0.0;
  }
  /// The frame in the robot frame and on the engine's clock. Real-time safe.
  void to_robot(CameraFrame& f) const {
    if (identity()) return;
    const Matrix3 r = rotation_from_vector(rotation);
    for (int i = 0; i < f.count; ++i) {
      Vec3& p = f.markers[static_cast<std::size_t>(i)].position;
      p = r * p + translation;
    }
    f.capture_time_ns -= std::llround(clock_offset * 1e9);
  }
};

}  // namespace dartcatch

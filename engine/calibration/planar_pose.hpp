#pragma once
// The board pose [x, y, φ] measured by the cameras from markers on the board (for the frame and
// board steps of docs/commissioning.md): the markers' known board coordinates b_i against their
// measured positions r_i, least squares of r_i,xy = t + R(φ) b_i — the planar case of the
// Kabsch/Umeyama rigid fit, in closed form. The board moves in the xy-plane of the robot frame
// (thesis Sect. 2.1); the pose convention is rotation_planner.hpp's (a board point b lands at
// r + R(φ) b).
//
// Offline helpers: no allocation beyond the outputs, not used in the real-time path.

#include <array>
#include <cmath>
#include <span>

#include "common/camera_frame.hpp"
#include "common/types.hpp"

namespace dartcatch::calibration {

struct PlanarFit {
  bool ok = false;           ///< at least two markers, not all at one point
  Pose pose = Pose::Zero();  ///< [x [m], y [m], φ [rad]]
  double rms = 0.0;          ///< residual RMS of the markers used [m]
  int markers = 0;           ///< markers used [1]
};

/// Closed-form fit of t, φ to the pairs (board_points[i], measured[i]) (x, y of the measured
/// positions used).
[[nodiscard]] PlanarFit fit_planar_pose(std::span<const Vec2> board_points,
                                        std::span<const Vec3> measured);

/// For each board point, the index of the frame marker nearest to where `predicted` puts it
/// (r + R(φ) b, compared in x and y), or −1 if none lies within `gate` [m] or it is nearer to
/// another board point's prediction. Unlabelled frames (ghosts, a dart) in, correspondences out.
template <std::size_t N>
[[nodiscard]] std::array<int, N> associate(const std::array<Vec2, N>& board_points,
                                           const Pose& predicted, const CameraFrame& frame,
                                           double gate);

/// The measured board pose of one frame: associate() with the prediction, then fit_planar_pose
/// on the associated markers.
template <std::size_t N>
[[nodiscard]] PlanarFit measure_board_pose(const std::array<Vec2, N>& board_points,
                                           const Pose& predicted, const CameraFrame& frame,
                                           double gate);

// ---------------------------------------------------------------------------------------------

/// r + R(φ) b.
[[nodiscard]] inline Vec2 place(const Pose& pose, const Vec2& b) {
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  return Vec2(pose.x() + c * b.x() - s * b.y(), pose.y() + s * b.x() + c * b.y());
}

template <std::size_t N>
std::array<int, N> associate(const std::array<Vec2, N>& board_points, const Pose& predicted,
                             const CameraFrame& frame, double gate) {
  std::array<int, N> index{};
  std::array<double, N> distance{};
  for (std::size_t i = 0; i < N; ++i) {
    index[i] = -1;
    distance[i] = gate;
    const Vec2 p = place(predicted, board_points[i]);
    for (int m = 0; m < frame.count; ++m) {
      const Vec3& r = frame.markers[static_cast<std::size_t>(m)].position;
      const double d = (r.head<2>() - p).norm();
      if (r.allFinite() && d < distance[i]) {
        distance[i] = d;
        index[i] = m;
      }
    }
  }
  // A marker claimed by two board points belongs to the nearer one.
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = i + 1; j < N; ++j) {
      if (index[i] >= 0 && index[i] == index[j])
        (distance[i] <= distance[j] ? index[j] : index[i]) = -1;
    }
  }
  return index;
}

template <std::size_t N>
PlanarFit measure_board_pose(const std::array<Vec2, N>& board_points, const Pose& predicted,
                             const CameraFrame& frame, double gate) {
  const std::array<int, N> index = associate(board_points, predicted, frame, gate);
  std::array<Vec2, N> b{};
  std::array<Vec3, N> r{};
  std::size_t n = 0;
  for (std::size_t i = 0; i < N; ++i) {
    if (index[i] < 0) continue;
    b[n] = board_points[i];
    r[n] = frame.markers[static_cast<std::size_t>(index[i])].position;
    ++n;
  }
  return fit_planar_pose(std::span<const Vec2>(b.data(), n), std::span<const Vec3>(r.data(), n));
}

}  // namespace dartcatch::calibration

#include "calibration/planar_pose.hpp"

#include <algorithm>
#include <cmath>

namespace dartcatch::calibration {

PlanarFit fit_planar_pose(std::span<const Vec2> board_points, std::span<const Vec3> measured) {
  PlanarFit fit;
  const std::size_t n = std::min(board_points.size(), measured.size());
  if (n < 2) return fit;
  Vec2 b_mean = Vec2::Zero(), r_mean = Vec2::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    b_mean += board_points[i];
    r_mean += measured[i].head<2>();
  }
  b_mean /= static_cast<double>(n);
  r_mean /= static_cast<double>(n);
  // Planar Kabsch: φ maximises Σ (R(φ) b'_i)·r'_i, i.e. tan φ = Σ b'×r' / Σ b'·r'.
  double dot = 0.0, cross = 0.0, spread = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 b = board_points[i] - b_mean, r = measured[i].head<2>() - r_mean;
    dot += b.dot(r);
    cross += b.x() * r.y() - b.y() * r.x();
    spread += b.squaredNorm();
  }
  if (!(spread > 1e-12)) return fit;  // all markers at one board point: no angle
  const double phi = std::atan2(cross, dot);
  const Pose rotation_only(0.0, 0.0, phi);
  const Vec2 t = r_mean - place(rotation_only, b_mean);
  fit.pose = Pose(t.x(), t.y(), phi);
  double ss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ss += (measured[i].head<2>() - place(fit.pose, board_points[i])).squaredNorm();
  }
  fit.rms = std::sqrt(ss / static_cast<double>(n));
  fit.markers = static_cast<int>(n);
  fit.ok = true;
  return fit;
}

}  // namespace dartcatch::calibration

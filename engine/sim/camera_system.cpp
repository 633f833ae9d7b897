#include "sim/camera_system.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dartcatch::sim {
namespace {

const sim::CameraParams& checked(const sim::CameraParams& p) {
  auto fail = [](const char* what) {
    throw std::invalid_argument(std::string("CameraSystem: ") + what);
  };
  if (!(p.rate > 0.0) || !std::isfinite(p.rate)) fail("rate must be > 0 [Hz]");
  if (!(p.noise_sigma.array() >= 0.0).all() || !p.noise_sigma.allFinite()) {
    fail("noise_sigma must be >= 0 [m]");
  }
  if (!(p.residual_scale >= 0.0)) fail("residual_scale must be >= 0 [m]");
  if (!(p.missing_probability >= 0.0 && p.missing_probability < 1.0)) {
    fail("missing.probability must lie in [0, 1)");
  }
  if (!(p.missing_mean_burst >= 1.0)) fail("missing.mean_burst must be >= 1 [frames]");
  if (p.ghosts_max < 0) fail("ghosts.max_per_frame must be >= 0");
  if (!(p.latency_min >= 0.0 && p.latency_max >= p.latency_min && p.latency_jitter >= 0.0)) {
    fail("latency needs 0 <= min <= max and jitter >= 0 [s]");
  }
  if (p.board_marker_count < 0 || p.board_marker_count > sim::kMaxStaticMarkers ||
      p.frame_marker_count < 0 || p.frame_marker_count > sim::kMaxStaticMarkers) {
    fail("static marker counts must lie in [0, kMaxStaticMarkers]");
  }
  return p;
}

}  // namespace

CameraSystem::CameraSystem(const sim::CameraParams& params, std::uint64_t seed)
    : params_(checked(params)), model_(params_), rng_(seed) {}

void CameraSystem::reset(std::uint64_t seed) {
  rng_.seed(seed);
  model_.reset();
  frame_ = 0;
}

double CameraSystem::next_exposure_time() const {
  return static_cast<double>(frame_) / params_.rate;
}

void CameraSystem::capture(std::span<const Vec3> true_markers, CameraFrame& out) {
  std::array<Vec3, 2 * sim::kMaxStaticMarkers> fixed;
  std::size_t n = 0;
  const double c = std::cos(board_pose_[2]), s = std::sin(board_pose_[2]);
  for (int i = 0; i < params_.board_marker_count; ++i) {  // r + R(φ) b
    const Vec3& b = params_.board_markers[static_cast<std::size_t>(i)];
    fixed[n++] =
        Vec3(board_pose_[0] + c * b.x() - s * b.y(), board_pose_[1] + s * b.x() + c * b.y(), b.z());
  }
  for (int i = 0; i < params_.frame_marker_count; ++i) {
    fixed[n++] = params_.frame_markers[static_cast<std::size_t>(i)];
  }
  model_.corrupt(rng_, next_exposure_time(), true_markers, std::span<const Vec3>(fixed.data(), n),
                 out);
  out.frame_number = frame_;
  ++frame_;
}

}  // namespace dartcatch::sim

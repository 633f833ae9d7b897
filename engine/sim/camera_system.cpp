#include "sim/camera_system.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/dartboard.hpp"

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
  if (p.face_marker_count < 0 || p.face_marker_count > model::kMaxBoardMarkers) {
    fail("face marker count must lie in [0, kMaxBoardMarkers]");
  }
  const CameraWorldEffects& fx = p.world;
  if (fx.board_spots.count < 0 || fx.board_spots.count > sim::kMaxReflectionSpots ||
      fx.hand_spots.count < 0 || fx.hand_spots.count > sim::kMaxReflectionSpots) {
    fail("reflection spot counts must lie in [0, kMaxReflectionSpots]");
  }
  return p;
}

}  // namespace

namespace {
/// A point fixed on the board (x, y in board coordinates, z in the robot frame) at pose x:
/// r + R(φ) b.
Vec3 on_board(const Pose& x, const Vec3& b) {
  const Vec2 w = model::board_to_world(x, b.head<2>());
  return {w.x(), w.y(), b.z()};
}
/// The world's and the board markers' streams: other seeds from the same one.
constexpr std::uint64_t kWorldStream = 0x9E3779B97F4A7C15ULL;
constexpr std::uint64_t kBoardStream = 0xD1B54A32D192ED03ULL;
}  // namespace

CameraSystem::CameraSystem(const sim::CameraParams& params, std::uint64_t seed)
    : params_(checked(params)),
      model_(params_),
      board_model_(params_),
      rng_(seed),
      world_rng_(seed ^ kWorldStream),
      board_rng_(seed ^ kBoardStream) {}

void CameraSystem::reset(std::uint64_t seed) {
  rng_.seed(seed);
  world_rng_.seed(seed ^ kWorldStream);
  board_rng_.seed(seed ^ kBoardStream);
  model_.reset();
  board_model_.reset();
  frame_ = 0;
}

std::uint32_t CameraSystem::occlusion(std::span<const Vec3> true_markers) {
  const CameraWorldEffects& fx = params_.world;
  std::uint32_t bits = 0;
  for (std::size_t i = 0; i < true_markers.size() && i < 32; ++i) {
    const Vec3& r = true_markers[i];
    // Distance to the board's face disc (centre at the board pose, in the face plane).
    const double lateral = std::max(
        0.0, std::hypot(r.x() - board_pose_[0], r.y() - board_pose_[1]) - fx.board_face_radius);
    const double to_board = std::hypot(lateral, r.z() - fx.board_surface_z);
    const bool near_board = to_board < fx.board_occlusion_distance;
    const bool near_hand = hand_in_view_ && (r - hand_).norm() < fx.hand_occlusion_distance;
    bool hidden = false;
    if (near_board) hidden = world_rng_.uniform() < fx.board_occlusion_probability;
    if (near_hand && !hidden) hidden = world_rng_.uniform() < fx.hand_occlusion_probability;
    if (hidden) bits |= 1u << i;
  }
  return bits;
}

std::size_t CameraSystem::reflections(std::array<Vec3, 2 * kMaxReflectionSpots>& out) {
  const CameraWorldEffects& fx = params_.world;
  std::size_t n = 0;
  for (int i = 0; i < fx.board_spots.count; ++i) {
    if (!(world_rng_.uniform() < fx.board_spots.probability)) continue;
    out[n++] = on_board(board_pose_, fx.board_spots.points[static_cast<std::size_t>(i)]);
  }
  if (!hand_in_view_) return n;
  for (int i = 0; i < fx.hand_spots.count; ++i) {
    if (!(world_rng_.uniform() < fx.hand_spots.probability)) continue;
    out[n++] = hand_ + fx.hand_spots.points[static_cast<std::size_t>(i)];
  }
  return n;
}

double CameraSystem::next_exposure_time() const {
  return static_cast<double>(frame_) / params_.rate;
}

void CameraSystem::capture(std::span<const Vec3> true_markers, CameraFrame& out,
                           std::uint32_t hidden) {
  std::array<Vec3, 2 * sim::kMaxStaticMarkers> fixed;
  std::size_t n = 0;
  for (int i = 0; i < params_.board_marker_count; ++i) {
    fixed[n++] = on_board(board_pose_, params_.board_markers[static_cast<std::size_t>(i)]);
  }
  for (int i = 0; i < params_.frame_marker_count; ++i) {
    fixed[n++] = params_.frame_markers[static_cast<std::size_t>(i)];
  }
  const CameraWorldEffects& fx = params_.world;
  const std::uint32_t occluded = (fx.occludes() ? occlusion(true_markers) : 0u) | hidden;
  std::array<Vec3, 2 * kMaxReflectionSpots> spots;
  const std::size_t m = reflections(spots);
  std::span<const Vec3> markers = true_markers;
  std::array<Vec3, kMaxFrameMarkers> seen;
  std::array<Vec3, model::kMaxBoardMarkers> face;
  const std::size_t nf = static_cast<std::size_t>(params_.face_marker_count);
  for (std::size_t i = 0; i < nf; ++i) {
    const Vec2& b = params_.face_markers[i];
    face[i] = on_board(board_pose_, Vec3(b.x(), b.y(), params_.face_marker_z));
  }
  if (fx.extrinsic) {  // reported in the cameras' frame: p_c = R_cr (r − t)
    auto to_camera = [&fx](const Vec3& r) -> Vec3 {
      return fx.robot_to_camera * (r - fx.camera_origin);
    };
    for (std::size_t i = 0; i < nf; ++i) face[i] = to_camera(face[i]);
    const std::size_t k = std::min(true_markers.size(), seen.size());
    for (std::size_t i = 0; i < k; ++i) seen[i] = to_camera(true_markers[i]);
    markers = std::span<const Vec3>(seen.data(), k);
    for (std::size_t i = 0; i < n; ++i) fixed[i] = to_camera(fixed[i]);
    for (std::size_t i = 0; i < m; ++i) spots[i] = to_camera(spots[i]);
  }
  model_.corrupt(rng_, next_exposure_time(), markers, std::span<const Vec3>(fixed.data(), n), out,
                 occluded, std::span<const Vec3>(spots.data(), m));
  board_model_.insert(board_rng_, std::span<const Vec3>(face.data(), nf), out);
  out.capture_time_ns += fx.clock_offset_ns;
  out.frame_number = frame_;
  ++frame_;
}

}  // namespace dartcatch::sim

#pragma once
// The simulator's virtual OptiTrack/Motive (issue 5 "Camera system"; shared/spec/PARAMETERS.md
// "Tracking cameras"): frames at `rate` on a 1/rate grid from t = 0, timestamped at mid-exposure,
// with the noise model of resources/config/camera.yaml — per-axis Gaussian noise, missing markers
// as a two-state Markov chain per marker (bursts), 0..n ghosts, optional static markers on the
// board and on the frame (camera.yaml static_markers, default none), the board's own markers
// (board.yaml `markers`, on a random stream of their own), shuffled order, latency
// min..max plus jitter. The corruption itself is sim::CameraModel, shared with the
// synthetic throws of sim::ThrowGenerator.
//
// Time base: simulation seconds → ns as llround(t · 1e9). Real-time: capture() and the setters do
// not allocate, throw or lock.

#include <array>
#include <cstdint>
#include <span>

#include "common/camera_frame.hpp"
#include "common/types.hpp"
#include "sim/camera_model.hpp"
#include "sim/camera_params.hpp"
#include "sim/throw_sampling.hpp"

namespace dartcatch::sim {

class CameraSystem {
 public:
  /// Throws std::invalid_argument if params are impossible (rate ≤ 0, negative σ, …) — the
  /// YAML parser already refuses them naming the key; this guards hand-built params.
  CameraSystem(const sim::CameraParams& params, std::uint64_t seed);

  /// Mid-exposure time of the next frame [s] (a 1/rate grid from t = 0).
  [[nodiscard]] double next_exposure_time() const;
  /// Builds the frame exposed at next_exposure_time() from the true marker positions then
  /// (robot frame; reported in the cameras' frame, which is the robot frame unless a simulated
  /// world says otherwise: params().world), advances to the next exposure: noise per axis,
  /// missing markers (bursty Markov chain), 0..n ghosts, static markers, shuffled order,
  /// frame_number increasing, capture_time_ns = exposure time, arrival_time_ns = exposure +
  /// latency (min..max + jitter). Arrival times are non-decreasing. No allocation. Markers
  /// beyond the frame's capacity (kMaxFrameMarkers) are dropped.
  /// `hidden`: bits of true markers (index < 32) that something in view hides in this frame
  /// (darts in the board, sim_world.hpp), on top of a world's occlusion.
  void capture(std::span<const Vec3> true_markers, CameraFrame& out, std::uint32_t hidden = 0u);

  /// Board pose [x [m], y [m], φ [rad]] the static board markers follow (default 0).
  void set_board_pose(const Pose& pose) { board_pose_ = pose; }
  /// Where the thrower's hand is (robot frame [m]), for a world's reflections and occlusion
  /// near the hand (params().world); `in_view` false: no hand.
  void set_hand(bool in_view, const Vec3& position) {
    hand_in_view_ = in_view;
    hand_ = position;
  }
  /// Starts over at t = 0, frame 0, with this seed.
  void reset(std::uint64_t seed);

  [[nodiscard]] const sim::CameraParams& params() const { return params_; }
  [[nodiscard]] std::int64_t frames_captured() const { return frame_; }

 private:
  sim::CameraParams params_;
  sim::CameraModel model_;
  sim::CameraModel board_model_;  ///< the board's markers (params().face_markers)
  /// A world's occlusion bits of the true markers (robot frame) for this frame.
  [[nodiscard]] std::uint32_t occlusion(std::span<const Vec3> true_markers);
  /// A world's reflections seen in this frame (robot frame) into `out`; returns how many.
  std::size_t reflections(std::array<Vec3, 2 * kMaxReflectionSpots>& out);

  sim::ThrowRng rng_;
  sim::ThrowRng world_rng_;  ///< a world's occlusion and reflections (own stream)
  sim::ThrowRng board_rng_;  ///< the board's markers (own stream)
  std::int64_t frame_ = 0;
  Pose board_pose_ = Pose::Zero();
  bool hand_in_view_ = false;
  Vec3 hand_ = Vec3::Zero();
};

}  // namespace dartcatch::sim

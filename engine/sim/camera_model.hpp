#pragma once
// The corruption of true marker positions into one camera frame (PARAMETERS.md "Tracking
// cameras", resources/config/camera.yaml): latency min..max plus jitter (never below min, never
// overtaking the previous frame), per marker a two-state Markov chain of missing frames (bursts),
// per-axis Gaussian noise and a reported residual, 0..ghosts_max ghosts in the ghost volume, and a
// shuffled order. Shared by sim::ThrowGenerator and sim::CameraSystem. No allocation.

#include <array>
#include <cstdint>
#include <span>

#include "common/camera_frame.hpp"
#include "common/types.hpp"
#include "sim/camera_params.hpp"
#include "sim/throw_sampling.hpp"

namespace dartcatch::sim {

class CameraModel {
 public:
  explicit CameraModel(const CameraParams& params);

  /// Clears the missing-marker chains and the arrival ordering.
  void reset();
  /// Fills out.markers (cleared first), capture_time_ns and arrival_time_ns for a frame exposed
  /// at t [s] showing `true_markers` (missing chain per index; markers beyond kMaxFrameMarkers
  /// are ignored) and then `static_markers` (the same chains continue with their indices).
  /// frame_number is the caller's. A simulated world (sim::World) adds: `occluded` (bit i: true
  /// marker i is hidden in this frame; its chain still advances) and `reflections` (spurious
  /// markers with the markers' noise, after the ghosts).
  void corrupt(ThrowRng& rng, double t, std::span<const Vec3> true_markers,
               std::span<const Vec3> static_markers, CameraFrame& out, std::uint32_t occluded = 0,
               std::span<const Vec3> reflections = {});

  /// Adds `markers` to a frame corrupt() filled: each with its own missing chain (indices from 0,
  /// this model's chains), the markers' noise, at a random place in the frame. For a second
  /// group of markers drawn from a stream of its own (the board's markers, CameraSystem).
  void insert(ThrowRng& rng, std::span<const Vec3> markers, CameraFrame& out);

  /// P(missing → visible) per frame = 1 / mean_burst, P(visible → missing) = p q / (1 − p).
  [[nodiscard]] double leave_probability() const { return p_leave_; }
  [[nodiscard]] double enter_probability() const { return p_enter_; }

 private:
  /// Appends r with the markers' noise; false if the frame is full.
  bool add(ThrowRng& rng, const Vec3& r, CameraFrame& out) const;
  /// Advances missing chain `i` by one frame; true: the marker is missing in this frame.
  bool missing(ThrowRng& rng, std::size_t i);
  CameraParams params_;
  double p_leave_ = 1.0, p_enter_ = 0.0;
  std::array<bool, kMaxFrameMarkers> missing_{};
  double last_arrival_ = -1e300;
};

}  // namespace dartcatch::sim

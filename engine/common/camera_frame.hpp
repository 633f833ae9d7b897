#pragma once
// One raw frame Y[j] of the optical tracking system (thesis Sect. 6.3): every marker the cameras
// triangulated, in the robot frame, with the frame's timestamps. Filled by the NatNet client, by
// the simulator's virtual cameras and by the synthetic throws of the tests. Fixed capacity, no
// heap: copying and filling a frame is real-time safe.

#include <array>
#include <cstdint>

#include "common/types.hpp"

namespace dartcatch {

/// Largest number of markers one frame carries; further markers are dropped by `add()`.
inline constexpr int kMaxFrameMarkers = 32;

/// What a source could fill in for one marker (bit set in RawMarker::flags).
enum RawMarkerFlag : std::uint32_t {
  kMarkerHasSize = 1u << 0,      ///< RawMarker::size is valid
  kMarkerHasResidual = 1u << 1,  ///< RawMarker::residual is valid
  kMarkerHasId = 1u << 2,        ///< RawMarker::id is the source's marker id
  kMarkerOccluded = 1u << 3,     ///< the source flagged the marker as model-filled / occluded
};

struct RawMarker {
  Vec3 position = Vec3::Zero();  ///< r_mk,i in the robot frame [m]
  double size = 0.0;             ///< marker diameter [m] (if kMarkerHasSize)
  double residual = 0.0;         ///< triangulation residual ρ_i [m] (if kMarkerHasResidual)
  std::int32_t id = -1;          ///< the source's id (if kMarkerHasId)
  std::uint32_t flags = 0;       ///< RawMarkerFlag bits

  [[nodiscard]] bool has(RawMarkerFlag f) const { return (flags & f) != 0u; }
};

struct CameraFrame {
  std::int64_t frame_number = 0;     ///< the source's frame counter
  std::int64_t capture_time_ns = 0;  ///< t_j: mid-exposure [ns] of the one monotonic clock
  std::int64_t arrival_time_ns = 0;  ///< when the frame reached the engine [ns], same clock
  int count = 0;                     ///< markers in use: markers[0 .. count)
  std::array<RawMarker, kMaxFrameMarkers> markers{};

  /// Appends a marker; returns false (and drops it) when the frame is full. Real-time safe.
  bool add(const RawMarker& m) {
    if (count >= kMaxFrameMarkers) return false;
    markers[static_cast<std::size_t>(count++)] = m;
    return true;
  }
  void clear() { count = 0; }
  /// Capture time t_j [s].
  [[nodiscard]] double capture_time() const { return 1e-9 * static_cast<double>(capture_time_ns); }
};

}  // namespace dartcatch

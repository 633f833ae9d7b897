#pragma once
// Noise model of the tracking cameras (resources/config/camera.yaml; PARAMETERS.md "Tracking
// cameras"). Consumed by the synthetic throws of the tests and by the simulator's cameras.

#include <array>
#include <cstdint>

#include "common/camera_registration.hpp"
#include "common/config_node.hpp"
#include "common/types.hpp"
#include "model/dartboard.hpp"

namespace dartcatch::sim {

/// Most static markers per group (board, frame) in camera.yaml static_markers.
inline constexpr int kMaxStaticMarkers = 8;
/// Most reflection spots per site of a simulated world (sim::World, world.hpp).
inline constexpr int kMaxReflectionSpots = 8;
/// Board reflections sit this far in front of the face, on the wires [m].
inline constexpr double kWireHeight = 0.003;

/// What a simulated world (sim::World, world.hpp: make_truth) changes in the cameras beyond
/// camera.yaml. camera.yaml sets none of it: the defaults are the configured cameras, whose
/// frame is the robot frame.
struct CameraWorldEffects {
  /// Markers are reported in the cameras' frame, p_c = robot_to_camera·(r − camera_origin).
  bool extrinsic = false;
  Matrix3 robot_to_camera = Matrix3::Identity();
  Vec3 camera_origin = Vec3::Zero();  ///< [m], robot frame
  std::int64_t clock_offset_ns = 0;   ///< added to every reported capture time [ns]
  /// Reflection spots: on the board, x, y in board coordinates and z in the robot frame (as the
  /// static board markers); at the hand, offsets from the hand [m]. Each is seen in a frame with
  /// `probability`.
  struct Spots {
    int count = 0;
    double probability = 0.0;
    std::array<Vec3, kMaxReflectionSpots> points{};
  };
  Spots board_spots;
  Spots hand_spots;
  /// A dart marker within `distance` [m] of the board's face disc / of the hand is missing in a
  /// frame with `probability` [1] (on top of the missing chain).
  double board_occlusion_distance = 0.0, board_occlusion_probability = 0.0;
  double hand_occlusion_distance = 0.0, hand_occlusion_probability = 0.0;
  double board_surface_z = 0.0;    ///< the true face plane [m]
  double board_face_radius = 0.0;  ///< [m]
  [[nodiscard]] bool occludes() const {
    return board_occlusion_probability > 0.0 || hand_occlusion_probability > 0.0;
  }
};

struct CameraParams {
  double rate;                 ///< frame rate [Hz]
  Vec3 noise_sigma;            ///< σ of the marker position per axis [m]
  double residual_scale;       ///< reported ρ = residual_scale·(0.5 + U(0,1)) [m]
  double missing_probability;  ///< stationary fraction of frames a marker is missing [1]
  double missing_mean_burst;   ///< mean run length of missing frames [frames] (≥ 1)
  int ghosts_max;              ///< 0..ghosts_max ghost markers per frame
  Vec3 ghost_min;              ///< ghost volume [m]
  Vec3 ghost_max;              ///< [m]
  double latency_min;          ///< [s]
  double latency_max;          ///< [s]
  double latency_jitter;       ///< σ [s]
  /// Static markers (camera.yaml static_markers; the simulator's cameras show them, default none):
  /// on the board [x_b, y_b] in board coordinates and z in the robot frame [m], they move with
  /// the board pose (r + R(φ) b); on the frame, fixed in the robot frame [m].
  int board_marker_count = 0;
  std::array<Vec3, kMaxStaticMarkers> board_markers{};
  int frame_marker_count = 0;
  std::array<Vec3, kMaxStaticMarkers> frame_markers{};
  /// The board's own markers (board.yaml `markers`; sim::make_truth copies them from the true
  /// board): board coordinates [m], in the true face plane z = face_marker_z (robot frame) [m].
  /// They move with the board pose, and their missing chains, noise and place in the frame are
  /// drawn from a stream of their own, so that the dart's markers, ghosts and reflections of a
  /// seed are the same with and without them.
  int face_marker_count = 0;
  std::array<Vec2, model::kMaxBoardMarkers> face_markers{};
  double face_marker_z = 0.0;
  /// A simulated world's changes (make_truth); default: none.
  CameraWorldEffects world{};
  /// The engine's belief where the cameras' frame and clock sit (camera.yaml `extrinsic`,
  /// `clock_offset`; common/camera_registration.hpp), applied by the engine to every frame before
  /// its tracking. The simulator's cameras ignore it: where they really are is the world's
  /// (CameraWorldEffects).
  CameraRegistration registration{};
};

/// Reads resources/config/camera.yaml; throws ConfigError naming file, key and range.
CameraParams parse_camera_params(const ConfigNode& node);

}  // namespace dartcatch::sim

#pragma once
// The board seen by the cameras (thesis Ch. 8 outlook; issue 17 item 2): the markers on the
// board's surround (board.yaml `markers`, in the face plane) are found in each camera frame near
// where they are expected, and the board's pose in the cameras' frame is the rigid transform
// that maps the layout onto them (Kabsch: the least-squares rotation from the SVD of the
// cross-covariance, det-corrected, then the translation of the centroids), refitted once without
// the markers whose residual exceeds `outlier`.
//
//   p_c,i ≈ R b_i + t,   b_i = (x_b,i, y_b,i, 0)   (board coordinates; z = 0 is the face plane)
//
// From it: the planar board pose [x, y, φ] the planner works in (t_x, t_y, φ = atan2(R₁₀, R₀₀)),
// the face plane's height at the board centre (t_z) and its normal (R e_z).
//
// Where the markers are expected: the last fit moved by the board's velocity since (two fits
// apart ≤ `coast` seconds), else the prior the caller gives — the engine's own belief, the
// end-effector pose it commands, with the nominal mounting. The seen markers are claimed
// (BoardPose::claimed) before the dart's markers are assigned, so that the tracker never takes a
// board marker for a dart's; a dart marker within `gate` of an expected board marker is taken
// for the board's only if it is the nearest one there.
//
// step() is real-time safe: fixed-size Eigen (3×3 SVD), no allocation, no exceptions.

#include <array>
#include <bitset>
#include <cstdint>

#include "common/camera_frame.hpp"
#include "common/config_node.hpp"
#include "common/types.hpp"
#include "model/dartboard.hpp"

namespace dartcatch::tracking {

struct BoardPoseParams {
  double gate = 0.015;     ///< a seen marker this close to an expected one is the board's [m]
  double outlier = 0.003;  ///< residual beyond which a matched marker is dropped and refitted [m]
  int min_markers = 3;     ///< fewer matched markers: no pose this frame
  double coast = 0.05;     ///< a fit older than this no longer predicts the next [s]
};

/// Reads the `board` section of resources/config/observer.yaml.
BoardPoseParams parse_board_pose_params(const ConfigNode& node);

enum class BoardPoseStatus : std::uint8_t {
  kOk = 0,
  kNoLayout,     ///< board.yaml has no markers
  kTooFew,       ///< fewer than min_markers markers matched
  kDegenerate,   ///< the matched markers are (nearly) collinear
};

[[nodiscard]] const char* to_string(BoardPoseStatus s);

struct BoardPose {
  BoardPoseStatus status = BoardPoseStatus::kNoLayout;
  std::int64_t capture_time_ns = 0;
  Matrix3 rotation = Matrix3::Identity();  ///< R: board → cameras
  Vec3 translation = Vec3::Zero();         ///< t: the bull in the cameras' frame [m]
  Pose planar = Pose::Zero();              ///< [t_x, t_y, φ] [m, m, rad]
  double face_z = 0.0;                     ///< the face plane at the bull, t_z [m]
  int markers = 0;                         ///< matched and kept
  double rms = 0.0;                        ///< residual RMS of the kept markers [m]
  /// The frame's markers taken for the board's (a tracking::MarkerMask).
  std::bitset<kMaxFrameMarkers> claimed;
  [[nodiscard]] bool valid() const { return status == BoardPoseStatus::kOk; }
};

class BoardPoseEstimator {
 public:
  BoardPoseEstimator(const BoardPoseParams& params, const model::BoardParams& board);

  /// The board in this frame. `prior`: where the engine believes the board is (planar pose in
  /// the cameras' frame taken as the robot frame, face at board.yaml surface_z), used when no
  /// recent fit predicts it. Real-time safe.
  const BoardPose& step(const CameraFrame& frame, const Pose& prior);

  /// Forgets the last fits (a new session). Real-time safe.
  void reset() { have_last_ = have_velocity_ = false; }

  [[nodiscard]] const BoardPose& last() const { return out_; }
  [[nodiscard]] int layout_size() const { return count_; }

 private:
  BoardPoseParams params_;
  int count_;
  std::array<Vec3, model::kMaxBoardMarkers> layout_{};  ///< b_i (z = 0)
  double surface_z_;
  BoardPose out_;
  BoardPose last_fit_;
  bool have_last_ = false, have_velocity_ = false;
  Pose velocity_ = Pose::Zero();  ///< planar, from the last two fits [m/s, m/s, rad/s]
};

}  // namespace dartcatch::tracking

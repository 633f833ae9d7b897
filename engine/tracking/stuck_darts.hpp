#pragma once
// The darts in the board (issue 19; thesis Ch. 8: "track three darts reliably … such that already
// caught darts do not interfere with the catching process"). A turn leaves up to three darts in
// the board until the player pulls them; each shows its three markers, moves with the board and
// sits close to where the next dart lands.
//
// A dart at rest in the board is first a static track of the tracker (re-acquired after its
// impact). Once it has rested in the board for observer.yaml `stuck.settle_time`, or at the next
// throw's detection, it becomes a StuckDart: its markers' positions in the seen board's
// coordinates (the board fit of the frame, board_pose.hpp; the board's prior when there is
// none), averaged over the frames that showed them. In every frame, right after the board's
// markers, each stuck dart claims the seen marker nearest to each of its markers within
// `stuck.gate` — so the flying dart's assignment never takes a stuck dart's marker. A stuck dart
// none of whose markers was seen for `stuck.lost_time` has been pulled.
//
// Its pose (tip and axis, dart_body.hpp) follows from its markers (Eq. 6.10, 6.40): the axis is
// F → B, the tip l_T − l_D ahead of F. The rotation planner keeps the incoming dart clear of
// these poses.
//
// Real-time safe after construction: fixed capacity, no allocation, no exceptions.

#include <array>
#include <bitset>

#include "common/camera_frame.hpp"
#include "common/config_node.hpp"
#include "common/types.hpp"
#include "model/dart_body.hpp"
#include "model/dart_model.hpp"

namespace dartcatch::tracking {

inline constexpr int kMaxStuckDarts = 3;  ///< a turn's darts

/// observer.yaml `stuck`.
struct StuckDartParams {
  double gate = 0.005;          ///< a seen marker this close to a stuck dart's is that dart's [m]
  double face_distance = 0.03;  ///< a static track with its tip this close to the face … [m]
  double max_speed = 0.5;       ///< … and slower than this … [m/s]
  double settle_time = 0.5;     ///< … for this long is a dart in the board [s]
  double lost_time = 0.3;       ///< no marker of it seen this long: pulled [s]
};

/// Reads the `stuck` section of resources/config/observer.yaml.
StuckDartParams parse_stuck_dart_params(const ConfigNode& node);

/// Where the board is in a frame: a board point b is seen at R b + t.
struct BoardFrame {
  Matrix3 rotation = Matrix3::Identity();
  Vec3 translation = Vec3::Zero();
  [[nodiscard]] Vec3 to_camera(const Vec3& b) const { return rotation * b + translation; }
  [[nodiscard]] Vec3 to_board(const Vec3& p) const {
    return rotation.transpose() * (p - translation);
  }
};

/// The board frame of a planar pose [x, y, φ] with the face at height `face_z`.
[[nodiscard]] BoardFrame board_frame(const Pose& planar, double face_z);

struct StuckDart {
  std::array<Vec3, 3> markers{};  ///< F, M, B in board coordinates [m]
  model::DartPose pose;           ///< tip and axis in board coordinates
  double last_seen = 0.0;         ///< [s]
  int sightings = 0;              ///< marker sightings averaged so far (capped)
};

class StuckDarts {
 public:
  StuckDarts(const StuckDartParams& params, const model::DartParams& dart);

  void reset() { count_ = 0; }
  /// Replaces the darts by `count` of `darts` (markers, last_seen, sightings; their poses follow
  /// from the markers): the state a throw log's replay starts from (io::ThrowStart).
  void restore(const std::array<StuckDart, kMaxStuckDarts>& darts, int count);

  /// Claims the stuck darts' markers in `frame` (board seen as `board`, capture time t [s]) into
  /// `claimed`, refines their positions, forgets the darts that were pulled. Real-time safe.
  void claim(const CameraFrame& frame, const BoardFrame& board, double t,
             std::bitset<kMaxFrameMarkers>& claimed);

  /// Adds the dart of estimate z (a static track) seen on `board` at t; false if full.
  bool add(const model::DartState& z, const BoardFrame& board, double t);

  /// Whether estimate z (speed `speed` [m/s]) is a dart resting in the board whose face is
  /// `face` (face plane z = 0 in board coordinates) and whose face radius is `face_radius`.
  [[nodiscard]] bool in_board(const model::DartState& z, const BoardFrame& face,
                              double face_radius) const;

  [[nodiscard]] int count() const { return count_; }
  [[nodiscard]] const StuckDart& dart(int i) const { return darts_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] const StuckDartParams& params() const { return params_; }

 private:
  void update_pose(StuckDart& d) const;

  StuckDartParams params_;
  model::DartModel model_;
  std::array<StuckDart, kMaxStuckDarts> darts_{};
  int count_ = 0;
};

}  // namespace dartcatch::tracking

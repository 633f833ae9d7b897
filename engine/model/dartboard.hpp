#pragma once
// Regulation dartboard geometry: scoring areas, their names and target points (thesis Sect. 6.6,
// Fig. 6.9; geometry in resources/config/board.yaml, values of shared/spec/PARAMETERS.md).
//
// Board coordinates: origin at the bull, x right, y up (as the thrower sees an unrotated board),
// metres. Polar angle φ counter-clockwise from 12 o'clock, φ = atan2(−x, y) (ERRATA Eq. 6.49), so
// segment 20 is centred at φ = 0 and segment 1 (clockwise next to 20) at φ = −18°.
// Ring boundaries are half-open, [r_inner, r_outer): a point exactly on a wire belongs to the area
// outside it; a point exactly on a segment edge belongs to the segment clockwise of it.
//
// area_at(), target_point(), score() are real-time safe (no allocation, no exceptions);
// parse_target(), to_string() and parse_board_params() are not.

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "common/config_node.hpp"
#include "common/types.hpp"

namespace dartcatch::model {

inline constexpr int kNumSegments = 20;
inline constexpr int kNumTargetAreas = 82;  ///< 4 × 20 numbered areas + outer bull + bull
/// Most markers on the board's surround (board.yaml `markers`).
inline constexpr int kMaxBoardMarkers = 8;

enum class Ring : std::uint8_t {
  kBull = 0,     ///< "BULL", inner bull (50)
  kOuterBull,    ///< "OB", outer bull (25)
  kInnerSingle,  ///< "S<n>", between outer bull and triple ring
  kTriple,       ///< "T<n>"
  kOuterSingle,  ///< "SO<n>", between triple and double ring
  kDouble,       ///< "D<n>"
  kMiss,         ///< on the board face outside the double ring (scores 0)
  kOffBoard,     ///< beyond the board face
};

/// A scoring area: ring and segment number (1…20; 0 for bulls, miss and off-board).
struct TargetArea {
  Ring ring = Ring::kMiss;
  int number = 0;
  friend constexpr bool operator==(const TargetArea&, const TargetArea&) = default;
};

/// Target point of an area in board polar coordinates (Fig. 6.9).
struct TargetPoint {
  double r;    ///< r_t [m]
  double phi;  ///< φ_t [rad], counter-clockwise from 12 o'clock, in (−π, π]
};

struct BoardParams {
  double inner_bull_radius;    ///< [m] 6.35 mm
  double outer_bull_radius;    ///< [m] 15.9 mm
  double triple_inner_radius;  ///< [m] 99 mm
  double triple_outer_radius;  ///< [m] 107 mm
  double double_inner_radius;  ///< [m] 162 mm
  double double_outer_radius;  ///< [m] 170 mm
  double face_radius;          ///< [m] 225.5 mm
  /// Segment numbers clockwise from 12 o'clock (20, 1, 18, …).
  std::array<int, kNumSegments> segments;
  double surface_z;  ///< z_p [m]: the board surface plane z = z_p in the robot frame (Sect. 6.5)
  /// Markers on the board's surround, in the face plane, for the board seen by the cameras
  /// (thesis Ch. 8 outlook; PARAMETERS.md "Board markers"): board coordinates [m]. None, or 3 to
  /// kMaxBoardMarkers of them.
  int marker_count = 0;
  std::array<Vec2, kMaxBoardMarkers> markers{};
  /// Where the board sits on the end effector (board.yaml `mount`, identified by `calibrate
  /// board`; nominal: zero): its centre in end-effector coordinates [m] and its rotation on the
  /// end effector [rad], board pose = (x + R(φ) offset, φ + angle). Commissioning uses it
  /// where it commands end-effector poses and looks for the board; a catch does not need it (the
  /// outer loop, docs/runtime.md, moves the set-point until the board is seen where it is
  /// planned). The simulator's true mounting is the world's.
  Vec2 mount_offset = Vec2::Zero();
  double mount_angle = 0.0;
};

/// Reads resources/config/board.yaml; throws ConfigError naming file, key and range (radii must
/// increase, segments must be a permutation of 1…20).
BoardParams parse_board_params(const ConfigNode& node);

class Dartboard {
 public:
  explicit Dartboard(const BoardParams& params);

  [[nodiscard]] const BoardParams& params() const { return p_; }

  /// The scoring area containing board point p = (x, y) [m]. Real-time safe.
  [[nodiscard]] TargetArea area_at(const Vec2& p) const;
  /// Target point (centroid) of a target area (Sect. 6.6). Numbered areas: centroid of the
  /// annular sector, r_c = 2/3·(r₂³−r₁³)/(r₂²−r₁²)·sin(Δ/2)/(Δ/2), Δ = 18°, φ_t = segment centre.
  /// BULL: the centre (r_t = 0). OB: the centroid of the full annulus is the centre, which lies in
  /// the bull, so OB uses the ring's mid-radius (r₁+r₂)/2 at φ_t = 0 (12 o'clock) instead.
  /// Miss/off-board: {0, 0}. Real-time safe.
  [[nodiscard]] TargetPoint target_point(const TargetArea& area) const;
  /// Target point in Cartesian board coordinates [m].
  [[nodiscard]] Vec2 target_position(const TargetArea& area) const;
  /// Polar angle of the centre of the segment with this number (1…20) [rad]; 0 if invalid.
  [[nodiscard]] double segment_angle(int number) const;
  /// Inner and outer radius of a ring [m] (bull: 0 inner; off-board: face to +∞).
  [[nodiscard]] std::array<double, 2> ring_radii(Ring ring) const;

 private:
  BoardParams p_;
  std::array<int, kNumSegments + 1> index_of_number_{};  ///< clockwise index of each number
};

/// Points: T = 3n, D = 2n, S/SO = n, OB = 25, BULL = 50, miss/off-board 0.
[[nodiscard]] int score(const TargetArea& area);
/// True for the 82 areas an operator can choose (not miss/off-board, valid number).
[[nodiscard]] bool is_target(const TargetArea& area);
/// The 82 target areas: T1…T20, D1…D20, S1…S20, SO1…SO20, OB, BULL.
[[nodiscard]] std::array<TargetArea, kNumTargetAreas> all_target_areas();
/// "T20", "D5", "S1", "SO13", "OB", "BULL", "MISS", "OFF". Allocates.
[[nodiscard]] std::string to_string(const TargetArea& area);
/// Inverse of to_string for the 82 target names (case-insensitive); nullopt otherwise.
[[nodiscard]] std::optional<TargetArea> parse_target(std::string_view name);

/// Where board point `b` (board frame, [m]) lies in the robot frame's x-y plane when the board
/// sits at pose x = [x, y, φ]: r + R(φ) b (Eq. 6.49). Real-time safe.
[[nodiscard]] inline Vec2 board_to_world(const Pose& x, const Vec2& b) {
  const double c = std::cos(x[2]), s = std::sin(x[2]);
  return {x[0] + c * b.x() - s * b.y(), x[1] + s * b.x() + c * b.y()};
}

/// The board pose of the end-effector pose `ee` with the board mounted at `offset` (its centre in
/// end-effector coordinates [m]) and `angle` [rad]: (r + R(φ) offset, φ + angle). Real-time safe.
[[nodiscard]] inline Pose mounted_board_pose(const Pose& ee, const Vec2& offset, double angle) {
  const Vec2 r = board_to_world(ee, offset);
  return {r.x(), r.y(), ee[2] + angle};
}
/// The inverse: the board point under robot-frame point `w`, R(φ)ᵀ (w − r). Real-time safe.
[[nodiscard]] inline Vec2 world_to_board(const Pose& x, const Vec2& w) {
  const double c = std::cos(x[2]), s = std::sin(x[2]);
  const Vec2 d(w.x() - x[0], w.y() - x[1]);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

}  // namespace dartcatch::model

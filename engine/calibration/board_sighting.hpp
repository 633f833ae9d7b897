#pragma once
// The board as the cameras see it during commissioning: every recorded camera frame through the
// engine's own board fit (tracking::BoardPoseEstimator, the one the tracker runs in a catch),
// with the prior the engine has — the set-point it commanded in that cycle, taken in the cameras'
// frame — and, for the registration steps, which of board.yaml's markers the fit used and where
// each was seen. Ghosts and dart markers in the gate are the estimator's problem, as in a catch.
//
// Offline: allocates, not real-time safe.

#include <array>
#include <bitset>
#include <string>
#include <vector>

#include "calibration/commissioning_rig.hpp"
#include "common/camera_registration.hpp"
#include "config/config.hpp"
#include "model/dartboard.hpp"
#include "tracking/board_pose.hpp"

namespace dartcatch::calibration {

struct BoardSighting {
  double time = 0.0;  ///< the frame's capture time [s] (the cameras' clock, as reported)
  tracking::BoardPose pose;
  /// Where layout marker i (board.yaml `markers`, in order) was seen, in the cameras' frame [m],
  /// if the fit used it (`used[i]`).
  std::array<Vec3, model::kMaxBoardMarkers> marker{};
  std::bitset<model::kMaxBoardMarkers> used;
};

struct BoardSightings {
  std::vector<BoardSighting> valid;  ///< frames with a valid fit, in capture order
  int frames = 0;                    ///< frames looked at (capture time in the window)
  int layout = 0;                    ///< board.yaml's markers
  std::array<int, model::kMaxBoardMarkers> used_count{};  ///< fits that used marker i
};

/// The frames of `rec` captured in [from, to] [s] (after `registration`) through the board fit,
/// each frame first taken through `registration` as the engine does (camera.yaml's, or the
/// identity for the frames as the cameras report them).
[[nodiscard]] BoardSightings sight_board(const config::Config& config, const Recording& rec,
                                         double from, double to,
                                         const CameraRegistration& registration);

/// Empty if every board.yaml marker was used in at least `min_fraction` of the valid fits and
/// at least `min_fraction` of the frames had a valid fit; otherwise why not (a marker missing:
/// fallen off, covered, or the layout of board.yaml is not the board's).
[[nodiscard]] std::string board_visibility_problem(const BoardSightings& s, double min_fraction);

}  // namespace dartcatch::calibration

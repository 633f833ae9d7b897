#pragma once
// The frame step of commissioning (thesis Sect. 7.3, Fig. 7.8–7.10): an unshaped test move
// (Eq. 7.4: 0.1 m in x from home) excites the frame's sideways mode; after the set-point has come
// to rest the board the cameras see (board_sighting.hpp) minus the forward kinematics x̂ of the
// encoders (frame_deviation.hpp) is the frame's free oscillation — the encoders move with the
// frame, the cameras do not — and its DFT plus the Levenberg–Marquardt fit of Eq. 5.5
// (oscillation_fit.hpp) give f₀ and ζ for shaper.yaml.
//
// Offline: allocates, not real-time safe.

#include <cstdint>
#include <string>
#include <vector>

#include "calibration/commissioning_rig.hpp"
#include "calibration/oscillation_fit.hpp"
#include "config/config.hpp"
#include "sim/world.hpp"

namespace dartcatch::calibration {

struct FrameModeOptions {
  Pose excursion = Pose(0.1, 0.0, 0.0);  ///< the test move, from home (Eq. 7.4) [m, m, rad]
  double settle = 0.0;    ///< the record starts this long after the set-point is at rest [s]
  double duration = 3.0;  ///< record length [s]
  double max_gap = 0.05;  ///< longest run of frames without a board fit [s]
  double min_seen = 0.5;  ///< every board marker in this fraction of the fits [1]
  OscillationFitOptions fit{};
};

struct FrameModeResult {
  bool ok = false;
  std::string message;            ///< why not, if !ok
  OscillationFit fit;             ///< f₀, ζ with their 95 % intervals
  std::vector<double> deviation;  ///< seen − FK x on the camera's grid from the record start [m]
  double rate = 0.0;              ///< its sample rate [Hz]
  double record_start = 0.0;      ///< [s] (the engine's clock)
  int frames = 0;                 ///< frames in the record
  int board_fits = 0;             ///< … with a valid board fit
};

/// Records the test move on the robot (the rig: enable, the unshaped move from home, the hold);
/// `rest_time` gets the time the set-point came to rest [s].
[[nodiscard]] Recording record_frame_test_move(CommissioningRig& rig, const config::Config& config,
                                               const FrameModeOptions& options, double& rest_time);

/// f₀, ζ from a recording of the test move (the set-point at rest at `rest_time` [s]). Refuses
/// (ok = false, message) a marker missing, the board not seen, a gap in the record, a record
/// too short, a move that did not excite the mode, a fit that does not converge.
[[nodiscard]] FrameModeResult identify_frame_mode(const config::Config& config,
                                                  const Recording& rec, double rest_time,
                                                  const FrameModeOptions& options);

}  // namespace dartcatch::calibration

#pragma once
// Replay of a throw log (issue 7): re-runs tracking and rotation planning (tracking::Tracker,
// Sect. 6.3–6.6) on the logged raw camera frames with the logged or a changed configuration, and
// compares with what the original run logged. Used by `dartcatch-cli replay` and the GUI.
// Offline: allocates.
//
// With the configuration of the log (no overrides) the replay is bit-exact: the same Tracker on
// the same frames gives the same outputs, provided the original run reset the tracker at the
// start of the throw (the catch loop does, at begin_throw). `identical` says so field by field.
//
// Whole-loop replay (the control stage and the simulated plant driven by the replayed tracker
// outputs) is the runtime layer's: replay::rerun_motion (runtime/replay/motion_replay.hpp) takes
// this result; this file stops at the tracker.

#include <string>
#include <vector>

#include "common/types.hpp"
#include "config/config.hpp"
#include "io/log/throw_log.hpp"

namespace dartcatch::replay {

/// What one run (the original, logged; or the replay) did in one frame.
struct ReplayFrameRun {
  std::uint32_t events = 0;  ///< tracking::TrackerEvent bits
  bool impact_valid = false;
  Vec2 impact = Vec2::Zero();  ///< predicted impact (x̂_p, ŷ_p) [m]
  bool set_point_valid = false;
  Pose set_point = Pose::Zero();  ///< x_set [m, m, rad]
  std::int32_t track_id = -1;     ///< reported track (−1: no dart, TrackerStatus::kNoDart)
  double time_to_impact = 0.0;    ///< t̂_p − capture time [s] (valid with impact_valid)
};

struct ReplayFrame {
  double time = 0.0;  ///< capture time [s]
  ReplayFrameRun original, replayed;
};

/// Key results of one run.
struct ReplaySummary {
  bool detected = false;
  double detection_time = 0.0;  ///< capture time of the throw-detected event [s]
  bool first_valid = false;
  double first_valid_time = 0.0;  ///< first valid prediction [s]
  bool impact_event = false;
  double impact_event_time = 0.0;  ///< the tracker's impact event [s]
  bool has_lead_prediction = false;
  double lead_prediction_time = 0.0;    ///< frame of the prediction at t_impact − lead [s]
  Vec2 lead_prediction = Vec2::Zero();  ///< last valid prediction at or before t_impact − lead [m]
  bool has_final_prediction = false;
  Vec2 final_prediction = Vec2::Zero();  ///< last valid prediction of the throw [m]
  bool has_final_set_point = false;
  Pose final_set_point = Pose::Zero();  ///< last valid set-point [m, m, rad]
};

struct ReplayResult {
  std::vector<ReplayFrame> frames;
  /// The re-run's frame rows as the flight recorder would have written them (the logged rows
  /// with the re-run tracker's output; the motion re-run feeds them to the control stage).
  std::vector<io::FrameSample> replayed_rows;
  ReplaySummary original, replayed;
  double impact_reference_time = 0.0;  ///< t_impact the lead time counts back from [s]
  double lead_time = 0.0;              ///< [s]
  /// max over frames where both set-points are valid: ‖Δ(x, y)‖ [m] and |Δφ| [rad].
  double max_set_point_difference = 0.0;
  double max_set_point_angle_difference = 0.0;
  int validity_differences = 0;  ///< frames where set_point_valid or impact_valid differ
  bool identical = true;         ///< every tracker output field equals the logged one, bit for bit
  std::string first_difference;  ///< "frame 12 (t = 1.234567 s): state" ("" if identical)
};

/// Re-runs the tracker on `log`'s raw frames with `config` (target: the log's). `lead_time`
/// [s]: report the prediction this long before the impact (recorder.yaml
/// replay.prediction_lead_time). Throws std::invalid_argument if `config` is inconsistent.
[[nodiscard]] ReplayResult replay_tracking(const io::ThrowLog& log, const config::Config& config,
                                           double lead_time);

}  // namespace dartcatch::replay

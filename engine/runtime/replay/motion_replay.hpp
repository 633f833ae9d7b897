#pragma once
// Motion re-run of a throw log (issue 8, "Replay and inspection": Re-run overlays the new
// prediction AND board motion on the recorded ones). Offline: allocates, throws.
//
//   replay::replay_tracking ──ReplayResult (per frame: events, x_set, prediction)──┐
//                                                                             ▼
//   SimWorld (plant, CiA 402 drives; no dart) ◄──RxPDO── ControlStage (catch state machine, OTG,
//                         └────────── TxPDO (encoders) ──►  shaper, PD+, CiA 402 master)
//
// The same components as the catch loop (CatchLoop, Fig. 1.2), minus the cameras and the
// tracker: the tracking messages come from a ReplayResult instead, each one delivered in the
// first control cycle at or after its frame's logged arrival time — as the lockstep loop does.
// So the control stage's own rules decide the board target (home before the throw, the newest
// valid set-point x_set from the cycle its frame arrives while catching, Sect. 6.6, the hold
// after the impact); nothing of them is repeated here.
//
// Start: the world at rest at home, the drives enabled as CatchLoop::reset_ready does on the
// log's clock, then "arm" with the log's target in the cycle before the log's first cycle (the
// first logged cycle time t₀ and T_s). The run covers the logged cycles. Not modelled: how long
// the original board had stood (a late episode's standstill differs by friction's share, ≈ 0.3
// mm), and a turn's dart (issue 19) — the board waited for it turned, with the darts before it in
// the board; its re-run starts at home without them, and says so (MotionReplayResult::note).
//
// Two runs: with the logged tracker outputs (the original set-points) — on a log of the
// lockstep simulator made with the same configuration and plant this reproduces the recorded
// board motion (the test of faithfulness; max differences in MotionReplayResult) — and with the
// re-run's outputs.

#include <cstdint>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "io/log/throw_log.hpp"
#include "model/dartboard.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/replay/tracking_replay.hpp"
#include "sim/robot_plant.hpp"

namespace dartcatch::replay {

struct MotionReplayOptions {
  /// The simulated plant (the simulator's default: elastic, frame vibration and friction).
  sim::PlantKind plant = sim::PlantKind::kElastic;
  /// Output samples at most at this rate (every n-th control cycle) [Hz]; the impact and
  /// settle results use every cycle.
  double max_sample_rate = 2000.0;
};

/// One output sample.
struct MotionSample {
  double time = 0.0;                                        ///< the log's clock [s]
  runtime::CatchState state = runtime::CatchState::kArmed;  ///< the control stage's state
  Pose target = Pose::Zero();                               ///< OTG target [m, m, rad]
  Pose shaped = Pose::Zero();    ///< x_d after the input shaper [m, m, rad]
  Pose pose = Pose::Zero();      ///< the plant's (true) pose [m, m, rad]
  Pose estimate = Pose::Zero();  ///< x̂ from the encoders (the log's measured_pose) [m, m, rad]
  CableVector force = CableVector::Zero();  ///< forces carried by the plant's cables [N]
};

/// Where the dart met the board in a run.
struct MotionImpact {
  bool valid = false;         ///< an impact point and time were known (see source)
  Pose pose = Pose::Zero();   ///< the run's board pose at the impact time [m, m, rad]
  Vec2 board = Vec2::Zero();  ///< impact point in board coordinates [m]
  model::TargetArea area{model::Ring::kMiss, 0};
  bool hit = false;            ///< area == the log's target
  double miss_distance = 0.0;  ///< |board − target point| [m]
};

/// One run of the control stage and plant.
struct MotionRun {
  std::vector<MotionSample> samples;  ///< decimated (MotionReplayOptions::max_sample_rate)
  MotionImpact impact;
  bool had_set_point = false;         ///< a valid x_set reached the control stage while catching
  double first_set_point_time = 0.0;  ///< the cycle it did [s] (had_set_point)
  /// Board at rest (runtime::SettleDetector on x_d while catching, up to the impact) [s]; NaN if
  /// the run never caught.
  double settled_time = 0.0;
  bool faulted = false;  ///< the control stage went to kFault
  std::string fault;     ///< its reason
};

/// Where the impact point (in the camera/robot frame) came from.
enum class ImpactSource : std::uint8_t {
  kNone,              ///< no impact known: MotionImpact::valid is false
  kSimulationTruth,   ///< the log's outcome is the simulator's true dart impact
  kLoggedEstimate,    ///< the log's outcome (estimated impact point, hardware)
  kLoggedPrediction,  ///< the original run's last valid prediction (no outcome in the log)
};
[[nodiscard]] const char* to_string(ImpactSource s);

struct MotionReplayResult {
  MotionRun original;  ///< driven by the logged tracker outputs
  MotionRun rerun;     ///< driven by the re-run's tracker outputs
  ImpactSource impact_source = ImpactSource::kNone;
  /// [s] (log clock): the logged outcome's, else the recorded run's impact event, else the
  /// impact time its last valid prediction gave; NaN if none.
  double impact_time = 0.0;
  Vec2 impact_world = Vec2::Zero();  ///< the dart's impact point, robot frame [m]
  // The log itself.
  bool recorded_truth = false;         ///< the logged pose is the simulator's true pose
  MotionImpact recorded;               ///< the log's board pose at the impact and its area
  double recorded_settled_time = 0.0;  ///< the log's "board at rest" event [s]; NaN if none
  /// Faithfulness: max over the logged cycles of |original run − logged pose| (true pose if the
  /// log has it, else x̂): ‖Δ(x, y)‖ [m] and |Δφ| [rad].
  double original_max_position_error = 0.0;
  double original_max_angle_error = 0.0;
  /// Effect of the change: max over cycles of |re-run − original run| [m], [rad].
  double rerun_max_position_change = 0.0;
  double rerun_max_angle_change = 0.0;
  /// rerun.settled_time − original.settled_time [s] (NaN if either is NaN).
  double settle_delay = 0.0;
  std::string note;  ///< a plain-words remark ("" if none), e.g. no valid prediction
};

/// Re-simulates the board motion of `log` with `config` (the re-run's configuration: motion
/// limits, shaper, controller, plant) driven by `replay`'s tracker outputs, and once with the
/// logged outputs. `replay` must come from replay::replay_tracking on the same log. Throws
/// std::invalid_argument (inconsistent config, replay of another log, a log without cycles).
[[nodiscard]] MotionReplayResult rerun_motion(const io::ThrowLog& log, const config::Config& config,
                                              const replay::ReplayResult& replay,
                                              const MotionReplayOptions& options = {});

}  // namespace dartcatch::replay

#pragma once
// The whole system in deterministic lockstep (issue 6): simulated world (plant, CiA 402 drives,
// thrower, cameras) + tracking stage + control stage, one control cycle T_s per step(), as fast
// as the CPU allows and the same for a given configuration and seed every time. Used by tests,
// by `dartcatch-cli simulate` (Monte Carlo over many throws) and by whole-loop replays.
//
// One cycle k at t_k = k·T_s:
//   1. every camera frame that has arrived by t_k goes through the tracking stage;
//   2. the control stage reads the drives' feedback of cycle k−1 and the newest tracking
//      message, runs state machine → OTG → shaper → PD+ → CiA 402 master;
//   3. the world advances to t_{k+1} with those process data.
// A frame that arrives in (t_{k−1}, t_k] is thus used by the torque command of cycle k: the
// simulated part of the engine latency is t_k − arrival (0…T_s), plus the measured CPU time
// (thread CPU clock, so preemption on a loaded machine does not count) of the tracking step and
// the control step.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/log/throw_log.hpp"
#include "runtime/catch_stages.hpp"
#include "runtime/episode_recorder.hpp"
#include "runtime/sim_world.hpp"

namespace dartcatch::runtime {

/// One simulated throw and what became of it (all times relative to the release [s]; NaN where
/// not reached).
struct ThrowReport {
  int index = 0;
  std::uint64_t seed = 0;
  model::TargetArea target;
  std::string profile;
  sim::ThrowOutcome outcome;      ///< ground truth of the simulated dart
  bool impacted = false;          ///< the dart hit the board face
  bool hit = false;               ///< … in the chosen area
  double miss_distance = 0.0;     ///< to the target point [m]
  double detection = 0.0;         ///< throw detected [s after release]
  double first_prediction = 0.0;  ///< first valid prediction
  double settled = 0.0;           ///< shaped set-point at rest for the last time before impact
  double impact = 0.0;            ///< the tip met the board (truth)
  double move_start = 0.0;        ///< first cycle catching [s after release]; NaN if none
  /// The move of the catch: the shaped set-point on its first catching cycle, and the set-point
  /// x_set the generator went to at the impact (NaN if none) [m, m, rad].
  Pose move_from = Pose::Zero();
  Pose move_to = Pose::Zero();
  /// |predicted − true impact point| of the newest valid prediction made ≥ 150 ms before the
  /// impact (from frames captured by then) [m]; NaN if there was none.
  double prediction_error_150ms = 0.0;
  /// … of the last valid prediction before the impact [m].
  double prediction_error_final = 0.0;
  /// … against the true impact point in the robot frame [m] (with a world's extrinsic offset, the
  /// offset itself; the other prediction and positioning errors are in the cameras' frame).
  double prediction_error_final_robot = 0.0;
  /// |planned − true position of the target point| at the impact [m]: where the board's target
  /// point was meant to be (x_set) against where it was (true board pose: frame vibration and a
  /// world's board mounting included), both in the cameras' frame, where the engine plans (the
  /// robot frame in a world without an extrinsic offset). The prediction errors above are in
  /// the cameras' frame too.
  double positioning_error = 0.0;
  /// … with the true target point in the robot frame: what a catch that relies on the cameras'
  /// frame being the robot frame misses by [m].
  double positioning_error_robot = 0.0;
  /// The outer loop's offset Δ at the impact (board_loop.hpp) [m, m, rad].
  Pose outer_loop_offset = Pose::Zero();
  /// What the cameras see after the impact (issue 17 item 3): the stuck dart's tip (its static
  /// track's estimate) in the seen board's coordinates, averaged over the hold's frames [m];
  /// `seen_frames` = 0 (and NaN) if no frame showed both the dart and the board.
  Vec2 seen_impact_board = Vec2::Zero();
  int seen_frames = 0;
  /// |seen − true impact point| on the board [m] (the simulation's truth, outcome.impact_board).
  double seen_impact_error = 0.0;
  /// The last valid prediction in the same board coordinates (the seen board at its frame) [m],
  /// and seen − predicted: one sample of the systematic offset a session estimates [m].
  Vec2 predicted_impact_board = Vec2::Zero();
  Vec2 seen_minus_predicted = Vec2::Zero();
  /// seen − the target point [m], and the aim offset in force (prediction.yaml
  /// rotation.aim_offset) [m]: the session's landing offset is the mean of their difference.
  Vec2 seen_minus_target = Vec2::Zero();
  Vec2 aim_offset = Vec2::Zero();
  /// Its two parts at the impact (target point, in the board plane) [m]: how far the shaped
  /// set-point x_d still was from x_set (the move still under way), and how far the board was
  /// from x_d (vibration, tracking lag).
  double setpoint_lag = 0.0;
  double tracking_error = 0.0;
  double frame_displacement = 0.0;  ///< at the impact [m]
  int force_fallbacks = 0;          ///< cycles that needed the exact force solver
  std::vector<double> latency;      ///< frame arrival → torque command [s], catching frames
  CatchState final_state = CatchState::kReady;
  FaultReason fault = FaultReason::kNone;
  std::string fault_text;
  int slack_cycles = 0;  ///< cycles with a slack cable (elastic plant)
  /// Smallest cable force over the throw [N]: planned (τ* of the controller) and carried by the
  /// plant's cables (the simulated truth).
  double min_planned_force = 0.0;
  double min_plant_force = 0.0;
  /// Frames whose EKF update the observer.yaml ekf.max_nis gate rejected, and restarts of the
  /// airborne filter (tracker.restart_after_rejections), processed before the dart's impact.
  int updates_rejected = 0;
  int filter_restarts = 0;
  /// A turn (run_turn): this dart's place in it (0, 1, 2), the darts the previous ones left in
  /// the board when it started (the simulation's truth) and those the engine tracked as stuck
  /// darts at its detection.
  int dart_in_turn = 0;
  double start_time = 0.0;  ///< the player picked the dart up then (simulation time) [s]
  int stuck_darts = 0;
  int stuck_darts_seen = 0;
  /// The engine said before the throw (armed, the last frame before its detection) that the
  /// area has no point clear of the darts in the board (TrackerOutput::target_blocked).
  bool blocked_before_throw = false;
  /// The last plan's: the board point put on the impact (the area's target point, or the one
  /// chosen around stuck darts) [m], and whether no point of the area was free.
  Vec2 planned_target_point = Vec2::Zero();
  bool plan_blocked = false;
  double plan_gap = 0.0;  ///< the last plan's smallest gap to a stuck dart [m] (+inf: none)
  /// How far nose-down the dart stuck in the board (its axis above the face plane's normal) [rad].
  double impact_angle = 0.0;
  /// The flying dart's body met a stuck dart's (and was deflected).
  bool collided = false;
};

struct CatchLoopOptions {
  sim::PlantKind plant = sim::PlantKind::kElastic;
  std::string profile = "amateur";
  std::uint64_t seed = 1;
  sim::World world;  ///< the simulated world's deviations from the configuration (nominal: none)
};

class CatchLoop {
 public:
  /// Throws std::invalid_argument (unknown profile, bad configuration).
  CatchLoop(const config::Config& config, const CatchLoopOptions& options);

  /// World and engine at rest at home, drives powered up (disabled), state kDisabled.
  void reset(std::uint64_t seed);
  /// As reset(), then enables the drives and runs until kReady (throws std::runtime_error if
  /// the drives do not come up).
  void reset_ready(std::uint64_t seed);

  /// One control cycle. Real-time safe.
  const ControlRecord& step();
  /// One control cycle at time `t` on a tracking message given from outside instead of the
  /// tracking stage's (the motion re-run of a log's messages, replay/motion_replay.hpp): the
  /// cameras' frames of the cycle are drawn and give only the board they see (the message's
  /// board — the log's, the original run's board — is replaced by it: the outer loop follows the
  /// re-run's board), the world advances as in step(), no episode is recorded. Real-time safe.
  const ControlRecord& step_with(double t, const TrackingMessage& tracking);

  CommandResult command(OperatorCommand c, const model::TargetArea& target = {});

  /// One whole throw: reset_ready, arm `target`, the player throws (seed), until the hold after
  /// the impact is over (or a fault, or `timeout` seconds). Allocates (the report).
  ThrowReport run_throw(const model::TargetArea& target, std::uint64_t seed, int index = 0,
                        double timeout = 6.0);
  /// A player's turn (issue 19): reset_ready, then one dart per seed at `target`, each started
  /// thrower.yaml turn.interval_min … interval_max after the one before (drawn from the first
  /// seed) and once the engine is ready again, armed before it; the darts stay in the board
  /// until the turn is over, then the player pulls them. Report i is dart i's, index
  /// first_index + i. A fault ends the turn's catches: the next dart starts after reset_ready,
  /// without the darts in the board. Allocates.
  std::vector<ThrowReport> run_turn(const model::TargetArea& target,
                                    const std::vector<std::uint64_t>& seeds, int first_index = 0,
                                    double timeout = 6.0);

  [[nodiscard]] SimWorld& world() { return world_; }
  [[nodiscard]] TrackingStage& tracking() { return tracking_; }
  [[nodiscard]] ControlStage& control() { return control_; }
  [[nodiscard]] const ControlRecord& record() const { return control_.record(); }
  [[nodiscard]] double time() const { return world_.time(); }
  /// Records every throw of run_throw() into `recorder` (nullptr: none). The recorder's logger
  /// thread writes the files; step() only pushes into its rings.
  void set_recorder(io::FlightRecorder* recorder);
  /// Simulates a drive bus that delivers no feedback (lockstep watchdog tests).
  void set_drive_link_lost(bool lost) { link_lost_ = lost; }
  /// CPU time of the last step()'s tracking and control work [s].
  [[nodiscard]] double last_compute() const { return last_compute_; }

 private:
  void record_cycle(const ControlRecord& rec);
  /// Arms `target`, starts the throw at `start` (at the earliest 20 ms from now) and runs it to
  /// the end of the hold (or a fault, or `timeout`).
  ThrowReport throw_dart(const model::TargetArea& target, std::uint64_t seed, int index,
                         double start, double timeout);
  void close_episode(const ControlRecord& rec);

  /// Frames of one cycle kept for the episode recorder (at 8 kHz and 360 Hz: one, rarely two).
  static constexpr std::size_t kFrameRows = 8;

  SimWorld world_;
  TrackingStage tracking_;
  ControlStage control_;
  std::string profile_;
  model::Dartboard board_;
  sim::TurnParams turn_;
  bool link_lost_ = false;
  double last_compute_ = 0.0;
  bool frame_this_cycle_ = false;
  io::FlightRecorder* recorder_ = nullptr;
  model::BoardParams board_params_;
  Vec2 aim_offset_;           ///< prediction.yaml rotation.aim_offset
  EpisodeRecorder episodes_;  ///< the throw files (episode_recorder.hpp), as PacedEngine's
  std::array<io::FrameSample, kFrameRows> frame_row_{};
  std::array<std::uint32_t, kFrameRows> frame_reset_{};
  std::size_t frame_start_row_ = kFrameRows;  ///< the row whose frame applied a reset (none)
  io::ThrowStart frame_start_;                ///< the tracker's start it found
  std::size_t frame_rows_ = 0;
  int episode_index_ = 0;
  std::uint64_t episode_seed_ = 0;
  std::int64_t frame_arrival_ns_ = 0;
  int updates_rejected_ = 0;  ///< frames with tracking::kEventUpdateRejected
  int filter_restarts_ = 0;   ///< frames with tracking::kEventFilterRestarted
  // step_with(): the board the re-run's own cameras see, and the message it is put into.
  tracking::BoardPoseEstimator rerun_board_estimator_;
  SeenBoard rerun_board_;
  TrackingMessage rerun_message_;
};

}  // namespace dartcatch::runtime

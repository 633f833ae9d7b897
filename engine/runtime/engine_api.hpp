#pragma once
// What an operator front end (the Qt application, a script) sees of the running system: the
// catch state machine's states, one Snapshot of everything worth showing, decimated telemetry
// for plots, and the operator's commands. The front end never computes physics: it shows
// snapshots and sends commands (issue 8).
//
// Implemented by the simulated engine (make_simulated_engine: the embedded simulator) and the
// robot engine (make_robot_engine: NatNet cameras and the UDP drive bus), both paced by the
// clock with control and tracking on their own threads (paced_engine.hpp). Every member function is
// thread safe and non-blocking for the caller: commands are queued to the engine's threads;
// snapshot() is a copy of the latest value published by the control thread.

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/types.hpp"
// The configuration and the log rows are part of the front end's API: ui/ includes only
// runtime/, model/ and common/ headers (docs/architecture.md).
#include "config/config.hpp"
#include "io/endpoint.hpp"  // RobotEngineOptions' endpoints; ui/ parses with it
#include "io/log/throw_log.hpp"
#include "model/dart_body.hpp"  // DartPose
#include "model/dart_model.hpp"
#include "model/dartboard.hpp"

namespace dartcatch::runtime {

/// The catch state machine (issue 6):
///   disabled → enabling → ready → armed → tracking → catching → hold → returning → ready,
///   fault from any state (emergency stop included, with a reason), fault → disabled by reset.
enum class CatchState : std::uint8_t {
  kDisabled = 0,  ///< drives off (CiA 402 switch-on disabled), no torque
  kEnabling,      ///< drives going through the CiA 402 enable sequence, pretension
  kReady,         ///< board held at home, no target
  kArmed,         ///< target chosen, waiting for a dart in hand
  kTracking,      ///< a dart is tracked in the thrower's hand
  kCatching,      ///< the dart is airborne: the board follows the prediction
  kHold,          ///< after impact: the board holds its pose for a moment
  kReturning,     ///< moving back home
  kFault,         ///< stopping or stopped — see the reason and StopPhase
};
inline constexpr int kNumCatchStates = 9;
[[nodiscard]] const char* to_string(CatchState s);
/// States in which parameter changes are applied at once (no motion planned or running):
/// disabled, ready, fault. Elsewhere a change is queued until the next safe state.
[[nodiscard]] bool is_safe_state(CatchState s);

/// The category-1 stop (IEC 60204-1) of a fault: the board decelerates with the drives enabled
/// and the cables tensioned, then the drives are disabled and their brakes hold the winches.
enum class StopPhase : std::uint8_t {
  kNone = 0,      ///< no stop (not in kFault)
  kDecelerating,  ///< the controller's stop ramp, drives enabled
  kDrivesOff,     ///< stop complete: drives disabled (switch on disabled), brakes engaged
};
[[nodiscard]] const char* to_string(StopPhase p);

/// Why the system went to kFault.
enum class FaultReason : std::uint8_t {
  kNone = 0,
  kEmergencyStop,      ///< the operator's emergency stop
  kController,         ///< a controller safety reaction (see Snapshot::controller_reason)
  kCameraSilent,       ///< no camera frame for watchdog.camera_timeout while tracking/catching
  kDriveCommLost,      ///< no valid drive process data for watchdog.drive_timeout
  kDriveFault,         ///< a drive reported CiA 402 fault
  kOverruns,           ///< watchdog.max_consecutive_overruns control overruns in a row
  kEnableTimeout,      ///< the drives did not reach operation enabled in time
  kOperatorHeartbeat,  ///< no Engine::heartbeat() for watchdog.operator_timeout while armed,
                       ///< tracking or catching (a hung front end)
  kShutdown,           ///< the engine is stopping: a controlled stop that ends in kDisabled
};
[[nodiscard]] const char* to_string(FaultReason r);

inline constexpr int kSnapshotMarkers = 32;
inline constexpr int kSnapshotPathPoints = 48;

/// The outcome of the last throw (simulation: ground truth of the simulated dart).
struct ThrowResult {
  bool valid = false;
  bool truth = true;  ///< area and miss are simulation truth; false: estimated from the last
                      ///< prediction and x̂ (a robot), timings after release then unknown (NaN)
  int index = 0;      ///< throw counter of the session
  bool armed = true;  ///< the board was armed at the release (false: nobody tried to catch it)
  model::TargetArea target;                  ///< what was chosen
  model::TargetArea area;                    ///< what was hit (kMiss / kOffBoard possible)
  double miss_distance = 0.0;                ///< to the target point [m]
  Vec2 impact_board = Vec2::Zero();          ///< impact point in board coordinates [m]
  double release_to_detection = 0.0;         ///< [s]
  double release_to_first_prediction = 0.0;  ///< [s]
  double release_to_settled = 0.0;           ///< board at rest [s]
  double release_to_impact = 0.0;            ///< [s]
  /// What the cameras saw (seen_impact.hpp), on the seen board [m]: the last valid prediction
  /// and the stuck dart's tip over the hold (`seen_frames` frames; NaN when none); seen −
  /// predicted (the prediction's error; NaN unless both exist) and seen − the target point
  /// (where the dart landed against the target), with the aim offset in force at the throw.
  Vec2 predicted_impact_board = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec2 seen_impact_board = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  int seen_frames = 0;
  Vec2 seen_minus_predicted = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec2 seen_minus_target = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec2 aim_offset = Vec2::Zero();
};

/// The session's systematic offsets from the seen impacts (seen_impact.hpp), board coordinates
/// [m], each a mean over the throws with its standard error (NaN without throws; the error
/// below two):
///   - `landing`: seen − target point − the aim offset in force at each throw — where the darts
///     land against the target without an aim offset: *Apply* sets rotation.aim_offset to
///     −landing, and the darts then land about landing + aim_offset from the target;
///   - `prediction`: seen − predicted, the prediction's own bias (a diagnostic).
struct SessionOffset {
  int throws = 0;  ///< throws with a seen impact (and a prediction, for `prediction`)
  Vec2 landing = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec2 landing_se = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec2 prediction = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec2 prediction_se = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec2 aim_offset = Vec2::Zero();  ///< prediction.yaml rotation.aim_offset in force
};

/// Everything the front end shows, published by the control thread (≈ 60–250 Hz). Trivially
/// copyable.
struct Snapshot {
  double time = 0.0;  ///< engine time [s]
  CatchState state = CatchState::kDisabled;
  FaultReason fault = FaultReason::kNone;
  std::uint8_t controller_reason = 0;       ///< control::SafetyReason if fault == kController
  std::array<char, 160> reason{};           ///< human-readable fault text ("" if none)
  StopPhase stop_phase = StopPhase::kNone;  ///< in kFault: decelerating or drives off

  bool target_set = false;
  model::TargetArea target;

  // Board / end effector.
  Pose home = Pose::Zero();
  Pose board_setpoint = Pose::Zero();         ///< what tracking asked for (x_set)
  Pose board_otg_setpoint = Pose::Zero();     ///< after the trajectory generator
  Pose board_shaped_setpoint = Pose::Zero();  ///< after the input shaper (x_d)
  Pose board_pose = Pose::Zero();             ///< x̂ (forward kinematics of the encoders)
  Pose board_true = Pose::Zero();             ///< simulation: the true pose, camera frame
  bool has_truth = false;
  CableVector cable_force = CableVector::Zero();   ///< τ* commanded [N]
  CableVector plant_force = CableVector::Zero();   ///< simulation: carried by the cables [N]
  CableVector motor_torque = CableVector::Zero();  ///< T_d [N·m]
  double force_min = 0.0;                          ///< τ_min [N]
  double force_max = 0.0;                          ///< τ_max [N]
  double frame_displacement = 0.0;                 ///< simulation: frame sideways displacement [m]

  // Cameras and tracking (robot frame).
  int raw_marker_count = 0;
  std::array<Vec3, kSnapshotMarkers> raw_markers{};
  bool dart_tracked = false;
  bool dart_airborne = false;
  std::array<Vec3, 3> dart_markers{};       ///< F, M, B of the estimate ẑ (model output h(ẑ))
  std::array<Vec3, 3> true_dart_markers{};  ///< simulation
  bool true_dart_visible = false;
  bool impact_valid = false;
  Vec2 predicted_impact = Vec2::Zero();   ///< (x̂_p, ŷ_p) [m]
  double predicted_time_to_impact = 0.0;  ///< [s]
  int path_count = 0;                     ///< estimated flight path ahead of the dart
  std::array<Vec3, kSnapshotPathPoints> predicted_path{};
  Vec3 target_world = Vec3::Zero();  ///< the target point on the board at its current pose
  /// The darts the tracker holds in the board (issue 19): their tips and axes in the seen
  /// board's coordinates (face z = 0, x right, y up [m]), and whether the chosen area has no
  /// point left that a dart arriving as expected could reach clear of them.
  int stuck_darts = 0;
  std::array<model::DartPose, 3> stuck{};
  bool target_blocked = false;

  ThrowResult last_throw;
  int throws = 0;  ///< throws completed in this session
  int hits = 0;    ///< … that hit the chosen area
  SessionOffset session_offset;

  // Health.
  double control_rate = 0.0;    ///< measured [Hz]
  std::uint64_t overruns = 0;   ///< control cycles that missed their deadline
  double camera_rate = 0.0;     ///< measured [Hz]
  double camera_latency = 0.0;  ///< arrival − mid-exposure, last frame [s]
  /// Engine latency: a camera frame handed to the tracking thread → the first torque command
  /// that used its result, since start [s] (p50, p99, max; 0 before the first frame).
  double latency_p50 = 0.0, latency_p99 = 0.0, latency_max = 0.0;
  double wake_latency_p99 = 0.0;     ///< control thread: actual start − deadline, p99 [s]
  std::uint64_t control_cycles = 0;  ///< cycles run since start
  std::array<std::uint16_t, 6> statusword{};  ///< CiA 402 per axis
  bool drive_link_ok = true;                  ///< the drive bus delivers feedback (not timed out)
  bool camera_link_ok = true;                 ///< camera frames arrive (no stream timeout)
  std::uint64_t camera_frames_dropped = 0;    ///< frames lost before the tracker (CameraSource)
  /// Processed camera frames the control thread never received because the tracking → control
  /// ring was full (the control thread fell > 0.35 s behind): missing from the flight log.
  /// Tracking itself used them; only the log lacks them. Since start.
  std::uint64_t frames_unlogged = 0;
  bool params_pending = false;  ///< a tuning change waits for a safe state
  bool auto_throw = false;
  bool stay_armed = false;  ///< Engine::set_stay_armed
  int darts_per_turn = 1;   ///< simulation: Engine::set_darts_per_turn
};

/// Snapshot::predicted_path: the flight path ahead of an airborne dart from the estimate ẑ, the
/// airborne model (Eq. 6.21) in Euler steps of 10 ms until the board plane `surface_z` [m] or
/// kSnapshotPathPoints. The engine fills it so; a replay of a log's ẑ does the same.
/// Real-time safe.
void fill_predicted_path(const model::DartModel& model, const model::DartState& z0,
                         double surface_z, Snapshot& s);

/// One decimated sample for the live plots (≈ 1 kHz).
struct TelemetrySample {
  double time = 0.0;  ///< [s]
  CatchState state = CatchState::kDisabled;
  Pose setpoint = Pose::Zero();                    ///< x_d (shaped) [m, m, rad]
  Pose pose = Pose::Zero();                        ///< x̂
  Pose error = Pose::Zero();                       ///< x̂ − x_d
  CableVector cable_force = CableVector::Zero();   ///< [N]
  CableVector motor_torque = CableVector::Zero();  ///< [N·m]
  double frame_displacement = 0.0;                 ///< [m]
  bool impact_valid = false;
  Vec2 predicted_impact = Vec2::Zero();  ///< [m]
};

struct CommandResult {
  enum class Kind : std::uint8_t { kAccepted, kQueued, kRefused };
  Kind kind = Kind::kAccepted;
  std::string message;  ///< why refused / what is pending
  [[nodiscard]] bool ok() const { return kind != Kind::kRefused; }
};

/// What an engine is connected to (shown in the window title and the status bar).
struct EngineInfo {
  /// True for the embedded simulator: a simulated player exists (throw_now, set_auto_throw,
  /// set_profile work) and snapshots carry the simulation's ground truth.
  bool simulated = true;
  /// "embedded simulator (simulated cameras, world nominal)" / "robot: cameras HOST:PORT, drives
  /// HOST:PORT"
  std::string description;
  std::filesystem::path log_folder;  ///< flight recorder folder ("" = not recording)
};

class Engine {
 public:
  virtual ~Engine() = default;

  [[nodiscard]] virtual EngineInfo info() const = 0;
  /// The flight recorder's counters and status (not real-time; state kOk and zeros when not
  /// recording).
  [[nodiscard]] virtual io::RecorderHealth recorder_health() const = 0;

  /// Starts the engine's threads (idempotent). The simulated engine starts in kDisabled.
  virtual void start() = 0;
  /// Brings the robot to the category-1 stop (decelerate, then disable the drives; bounded by
  /// runtime.yaml `stop.max_time`), then ends the threads; the state is kDisabled afterwards.
  /// Idempotent; called by the destructor too. Blocks the caller for the stop (≤ ~1 s).
  virtual void stop() = 0;

  /// The front end shows life: call at least every runtime.yaml `watchdog.operator_timeout` / 2
  /// (the window's frame timer, a script's own thread). While armed, tracking or catching, none
  /// for operator_timeout → controlled stop, fault kOperatorHeartbeat. Wait-free, any thread.
  /// Every command (arm, enable, …) counts as one too.
  virtual void heartbeat() = 0;

  /// The latest snapshot.
  [[nodiscard]] virtual Snapshot snapshot() const = 0;
  /// Moves decimated telemetry samples published since the last call into `out`; returns how
  /// many. Samples beyond the buffer's capacity are dropped (oldest first).
  virtual std::size_t drain_telemetry(std::span<TelemetrySample> out) = 0;

  // Operator commands: refused (with the reason) where the state machine does not allow them.
  virtual CommandResult enable() = 0;   ///< disabled → enabling → ready
  virtual CommandResult disable() = 0;  ///< → disabled (from ready / fault)
  virtual CommandResult arm(const model::TargetArea& target) = 0;  ///< ready → armed
  virtual CommandResult disarm() = 0;                              ///< armed/tracking → ready
  /// A turn of darts (issue 19): after a throw that ended normally the board is armed again at
  /// home, same target (arm() while armed changes it); a disarm or a fault ends it
  /// (CatchSupervisor::set_stay_armed). Never refused.
  virtual CommandResult set_stay_armed(bool on) = 0;
  /// Any state → fault "emergency stop", a category-1 stop: from a state with the drives
  /// enabled the board decelerates, then the drives are disabled; from disabled nothing is
  /// enabled. Wait-free (an atomic flag the control cycle reads), never refused, any thread.
  virtual CommandResult emergency_stop() = 0;
  /// Fault, stop complete (drives off) → disabled: the drives' faults are reset, nothing is
  /// enabled (the operator enables again). Queued until the stop is complete.
  virtual CommandResult reset_fault() = 0;
  /// Simulation: the simulated player throws now (needs a dart: armed or ready).
  virtual CommandResult throw_now() = 0;
  /// Simulation: a throw every `period` seconds while armed.
  virtual CommandResult set_auto_throw(bool on, double period) = 0;
  /// Simulation: the darts stay in the board (issue 19): the player throws `n` darts (1–3)
  /// before pulling them, kPullDelay (1 s) after the last one landed; 1 (the default) pulls
  /// each dart. Refused outside 1–3 and on a robot (a person throws).
  virtual CommandResult set_darts_per_turn(int n) = 0;
  /// Simulation: the player pulls the darts out of the board now (console `pull`, the Turn
  /// dock's Pull darts). Refused while a dart is in the hand or in the air, and on a robot,
  /// where the player pulls them by hand and the tracker sees them go (observer.yaml
  /// stuck.lost_time).
  virtual CommandResult pull_darts() = 0;
  /// Simulation: thrower profile by name (amateur, fast, pro, slow, left_handed, wild).
  virtual CommandResult set_profile(const std::string& profile) = 0;
  [[nodiscard]] virtual std::vector<std::string> profiles() const = 0;

  /// Tuning: the motion limits, jerk filter, input shaper, rotation weight and observer noise
  /// of `tuned.config` replace the running ones — at once in a safe state, else queued
  /// (pending). `tuned.texts`, the files it was parsed from, go into later throw logs so that
  /// a replay uses the parameters in force.
  virtual CommandResult apply_tuning(const config::LoadedConfig& tuned) = 0;
  /// The configuration in force (tuning included).
  [[nodiscard]] virtual config::Config config() const = 0;
  /// The files the configuration in force came from (the start's, replaced by each applied
  /// tuning's): what the throw logs carry, and what an engine that replaces this one goes on with.
  [[nodiscard]] virtual io::ConfigTexts config_texts() const = 0;
};

struct SimulatedEngineOptions {
  std::uint64_t seed = 1;
  std::string profile = "amateur";
  /// The simulated world: a name of resources/worlds or a world file (sim::load_world).
  std::string world = "nominal";
  bool auto_enable = true;         ///< enable the drives and go to ready at start
  bool auto_throw = false;         ///< a throw every auto_throw_period while armed
  double auto_throw_period = 4.0;  ///< [s]
  int darts_per_turn = 1;          ///< Engine::set_darts_per_turn at start (1–3)
  std::string log_folder;          ///< flight recorder folder ("" = no logs)
  io::ConfigTexts config_texts;    ///< the files `config` came from: written into every throw log
};

/// The embedded simulator behind the Engine interface, real-time paced: make_engine with
/// bus.backend in_process and camera.source simulated, whatever `config` says.
[[nodiscard]] std::unique_ptr<Engine> make_simulated_engine(const config::Config& config,
                                                            const SimulatedEngineOptions& options);

struct RobotEngineOptions {
  /// NatNet server (Motive, or dartcatch-sim's virtual cameras) "IPv4[:COMMAND_PORT]"
  /// (io::parse_endpoint); "" =
  /// natnet.yaml as it stands (address, ports and transport). Given: unicast unless
  /// camera_multicast names a group.
  std::string camera_server;
  std::string camera_multicast;  ///< with camera_server: receive frames from this group
  /// UDP drive-bus peer (dartcatch-sim, a drive gateway) "IPv4[:PORT]"; "" = drives.yaml bus.
  std::string drive_peer;
  bool auto_enable = false;  ///< enable the drives at start (the operator presses Enable otherwise)
  std::string log_folder;    ///< flight recorder folder ("" = no logs)
  io::ConfigTexts config_texts;  ///< the files `config` came from: written into every throw log
};

/// An engine for an external robot: camera frames from a NatNet client, drive process data over
/// the UDP drive bus, paced by the clock. The same state machine, stages and threads as the
/// simulated engine; no simulated player (throw_now etc. are refused with the reason). Throws
/// std::runtime_error naming the server if the sockets cannot be opened or no camera server
/// answers within natnet.yaml's connect timeout. make_engine with bus.backend udp and
/// camera.source natnet, whatever `config` says.
[[nodiscard]] std::unique_ptr<Engine> make_robot_engine(const config::Config& config,
                                                        const RobotEngineOptions& options);

/// Everything an engine may be given besides the configuration; make_engine uses the part that
/// fits the hardware the configuration names.
struct EngineOptions {
  bool auto_enable = true;       ///< enable the drives at start
  std::string log_folder;        ///< flight recorder folder ("" = no logs)
  io::ConfigTexts config_texts;  ///< the files `config` came from: written into every throw log
  // The simulated player (camera.source: simulated).
  std::uint64_t seed = 1;
  std::string profile = "amateur";
  std::string world = "nominal";   ///< the simulated world (SimulatedEngineOptions::world)
  int darts_per_turn = 1;          ///< SimulatedEngineOptions::darts_per_turn
  bool auto_throw = false;         ///< a throw every auto_throw_period while armed
  double auto_throw_period = 4.0;  ///< [s]
  // Endpoints instead of natnet.yaml's and drives.yaml's (camera.source: natnet, bus.backend:
  // udp), as RobotEngineOptions.
  std::string camera_server;
  std::string camera_multicast;
  std::string drive_peer;
};

/// The engine the configuration describes (docs/runtime.md "Hardware"): drives.yaml
/// `bus.backend` picks the drives (in_process: the simulated drives; udp: the UDP drive bus) and
/// runtime.yaml `camera.source` the cameras (simulated | natnet). The simulated drives and
/// cameras share one simulated world on simulated time: in_process goes with simulated, udp with
/// natnet; a mix throws std::invalid_argument naming both keys. Also throws what the parts
/// throw (an unknown profile, a bad endpoint, a socket, no camera server answering).
[[nodiscard]] std::unique_ptr<Engine> make_engine(const config::Config& config,
                                                  const EngineOptions& options);

}  // namespace dartcatch::runtime

#pragma once
// The two halves of the running system of thesis Fig. 1.2, each usable on its own thread:
//
//   camera frame ──► TrackingStage ──TrackingMessage──► ControlStage ──RxPDO──► drives
//                  (tracker: EKF, detection,          (catch state machine, OTG, input
//                   prediction, rotation planning)     shaper, PD+ controller, CiA 402 master)
//                        ▲                                      │
//                        └──────────TrackingRequest─────────────┘ (target, forget tracks)
//
// In lockstep (CatchLoop) both run on one thread, the tracking stage first in each cycle; in
// real-time mode (SimulatedEngine) the tracking stage runs on the tracking thread, woken by
// frames, and the messages travel through lock-free latest-value mailboxes. Messages are plain
// values; events are cumulative counters so that none is lost when two frames arrive within one
// control cycle. Both stages are real-time safe after construction (no allocation, no locks, no
// exceptions in their per-frame / per-cycle calls).

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "common/camera_registration.hpp"
#include "common/clock.hpp"  // thread_cpu_seconds
#include "config/config.hpp"
#include "control/controller.hpp"
#include "io/log/throw_log.hpp"
#include "motion/input_shaper.hpp"
#include "motion/trajectory_generator.hpp"
#include "runtime/board_loop.hpp"
#include "runtime/catch_supervisor.hpp"
#include "runtime/drive_master.hpp"
#include "runtime/log_samples.hpp"
#include "runtime/motion_chain.hpp"
#include "runtime/seen_impact.hpp"
#include "tracking/tracker.hpp"

namespace dartcatch::runtime {

/// A tuning change made ready for the real-time threads (docs/runtime.md "Live tuning"):
/// prepare_tuning() validates and builds everything that allocates — the new tracker, the
/// shaper's filter, the jerk filter's coefficients — off the real-time threads; the stages then
/// take it over at a cycle boundary without allocating or freeing (ControlStage::apply_tuning,
/// TrackingStage::apply_tuning), and what they replaced comes back in it, to be freed by its
/// owner off those threads.
struct PreparedTuning {
  config::Config config;  ///< the whole configuration in force afterwards
  motion::JerkFilterCoefficients jerk;
  motion::InputShaper::Filter shaper;
  CorrectionLimits correction;  ///< of the shaper's design and the motion limits
  std::unique_ptr<tracking::Tracker> tracker;
};

/// Takes the tunable parts of `tuned` (motion limits, jerk filter, input shaper, rotation
/// weight, observer noise) into a copy of `in_force` and prepares them. Throws
/// std::invalid_argument (or ConfigError) naming the field and its range. Not real-time safe.
[[nodiscard]] std::unique_ptr<PreparedTuning> prepare_tuning(const config::Config& in_force,
                                                             const config::Config& tuned);

/// The tracker of configuration `c`, set up as the tracking stage runs it (the seen face plane
/// with runtime.yaml outer_loop.enabled; the board's prior at home) — for the stage, a tuning
/// and the tracking replay of a log. Not real-time safe.
[[nodiscard]] std::unique_ptr<tracking::Tracker> make_tracker(const config::Config& c);

/// Control → tracking: what to aim for.
struct TrackingRequest {
  model::TargetArea target{model::Ring::kTriple, 20};
  std::uint32_t reset_count = 0;  ///< forget every track when this changes
  /// Where the board is commanded to be (the shaped set-point x_d, in the planner's frame): where
  /// the tracker looks for the board's markers when no recent fit says where they are.
  Pose board_prior = Pose::Zero();
  /// A turn of several darts is under way (RotationPlanner::set_turn: the first dart to an edge
  /// of the area, the darts after it clear of those in the board).
  bool turn = false;
  /// The rotation the board waits at for the throw (SupervisorOutput::wait_phi): a turn's catch
  /// plans from it (RotationPlanner::set_wait_phi) [rad].
  double wait_phi = 0.0;
};

/// The board seen by the cameras (tracking::BoardPose), as the control stage's outer loop takes
/// it: the newest valid fit.
struct SeenBoard {
  std::uint64_t fits = 0;       ///< valid fits so far (a new one: this changed)
  std::int64_t capture_ns = 0;  ///< its mid-exposure [ns]
  Pose pose = Pose::Zero();     ///< planar [x, y, φ] in the cameras' frame
  double face_z = 0.0;          ///< the face plane at the bull [m]
  int markers = 0;              ///< markers it used
  double rms = 0.0;             ///< its residual RMS [m]
  /// Counts and keeps `b` if it is a valid fit. Real-time safe.
  void take(const tracking::BoardPose& b);
};

/// Tracking → control: the newest tracking result.
struct TrackingMessage {
  std::uint64_t frames = 0;     ///< frames processed so far (0: none yet)
  std::int64_t arrival_ns = 0;  ///< arrival of the newest frame [ns]
  std::int64_t capture_ns = 0;  ///< its mid-exposure [ns]
  tracking::TrackerStatus status = tracking::TrackerStatus::kNoDart;
  std::uint32_t events = 0;           ///< events of the newest frame (display)
  std::uint32_t throws_detected = 0;  ///< cumulative count of kEventThrowDetected
  std::uint32_t impacts = 0;          ///< cumulative count of kEventImpact
  bool set_point_valid = false;
  Pose set_point = Pose::Zero();  ///< x_set (Sect. 6.6)
  bool impact_valid = false;
  Vec2 predicted_impact = Vec2::Zero();  ///< [m]
  double predicted_impact_time = 0.0;    ///< absolute [s]
  double time_to_impact = 0.0;           ///< [s] from the frame's capture
  std::array<Vec3, 3> dart_markers{};    ///< h(ẑ): F, M, B of the estimate [m]
  bool dart_airborne = false;
  model::DartState state = model::DartState::Zero();
  double compute_seconds = 0.0;  ///< CPU time of the newest tracker step [s]
  SeenBoard board;               ///< the board seen by the cameras
  /// In the coordinates of this frame's board fit (board.yaml's; seen_impact.hpp) [m]: the
  /// frame's valid impact prediction on the face plane, and the tip of a dart at rest (a
  /// static track: in the hand, or stuck in the board). Each false without a board fit.
  bool impact_on_board_valid = false;
  Vec2 impact_on_board = Vec2::Zero();
  bool tip_on_board_valid = false;
  Vec2 tip_on_board = Vec2::Zero();
  int stuck_darts = 0;  ///< darts the tracker holds in the board (stuck_darts.hpp)
  /// Their tips and axes in the seen board's coordinates (face z = 0; TrackerOutput::stuck).
  std::array<model::DartPose, tracking::kMaxStuckDarts> stuck{};
  /// The target area has no point clear of them (TrackerOutput::target_blocked).
  bool target_blocked = false;
  /// The message after the tracker's output `out` for a frame — the one definition, for the
  /// tracking stage and for the motion re-run of a log's rows (replay/motion_replay.hpp). Keeps
  /// the cumulative counters and the last valid set-point and impact; `dart_markers` and
  /// `compute_seconds` are the tracking stage's. Real-time safe.
  void take(tracking::TrackerStatus tracker_status, const tracking::TrackerOutput& out);
};

class TrackingStage {
 public:
  explicit TrackingStage(const config::Config& config);

  /// One camera frame (as the cameras report it: taken into the robot frame and onto the
  /// engine's clock with camera.yaml's extrinsic and clock_offset first). Real-time safe.
  const TrackingMessage& process(const CameraFrame& frame, const TrackingRequest& req);

  /// Forgets every track and the last message (a new episode). Real-time safe.
  void reset();

  [[nodiscard]] const TrackingMessage& message() const { return msg_; }
  [[nodiscard]] const tracking::TrackerOutput& output() const { return out_; }
  [[nodiscard]] tracking::Tracker& tracker() { return *tracker_; }
  /// camera.yaml's extrinsic and clock offset, applied to every frame.
  [[nodiscard]] const CameraRegistration& registration() const { return registration_; }
  /// The tracker as the last process() call found it after applying a new request's reset, before
  /// its frame (a throw log's start, io::ThrowStart); `reset_applied()`: that call did.
  struct Start {
    bool turn = false;
    int stuck_darts = 0;
    std::array<tracking::StuckDart, tracking::kMaxStuckDarts> stuck{};
  };
  [[nodiscard]] bool reset_applied() const { return reset_applied_; }
  [[nodiscard]] const Start& start() const { return start_; }
  /// Takes over the prepared tracker (observer noise, rotation weight); the one it replaces goes
  /// back into `tuning`. Forgets every track. Real-time safe; call only between throws.
  void apply_tuning(PreparedTuning& tuning);

 private:
  std::unique_ptr<tracking::Tracker> tracker_;  ///< replaced by apply_tuning()
  CameraRegistration registration_;             ///< camera.yaml extrinsic, clock_offset
  CameraFrame frame_;                           ///< the frame in the robot frame (registered)
  tracking::TrackerOutput out_;
  TrackingMessage msg_;
  std::uint32_t reset_seen_ = 0;
  bool reset_applied_ = false;
  Start start_;
};

/// What one control cycle did (telemetry, logs, tests).
struct ControlRecord {
  double time = 0.0;  ///< [s]
  CatchState state = CatchState::kDisabled;
  Pose target = Pose::Zero();   ///< OTG target (x_set or home)
  motion::TrajectoryPoint otg;  ///< before shaping
  /// The generator's status of this cycle (kFinished while disabled: it rests at the pose).
  motion::OtgStatus otg_status = motion::OtgStatus::kFinished;
  motion::TrajectoryPoint shaped;  ///< after shaping (x_d)
  control::ControllerOutput control;
  control::ControlStatus status = control::ControlStatus::kOk;
  bool setpoint_at_rest = true;
  bool new_tracking = false;  ///< a tracking message newer than the last cycle's was used
  bool unshaped = false;      ///< this catch's move bypasses the input shaper (its deadline)
  /// The catch's shaped move is frozen: the target's changes go unshaped (correction_lead).
  bool corrections_unshaped = false;
  /// The outer loop's offset Δ (board_loop.hpp): the controller's set-point is shaped + Δ.
  Pose outer_offset = Pose::Zero();
  cia402::RxArray rx{};
};

class ControlStage {
 public:
  /// Throws std::invalid_argument if home is outside the workspace (and what the parts throw).
  explicit ControlStage(const config::Config& config);

  /// Homing with the drives' feedback `tx` (encoders; MotionChain::home: at home, or with
  /// runtime.yaml homing.motor_angles where the encoders put the board), everything at rest
  /// there, state `state`. `fresh` = `tx` came from the drives; if not (a robot's bus before its
  /// first answer), the homing waits for the first cycle with fresh feedback.
  void reset(const cia402::TxArray& tx, CatchState state, bool fresh = true);

  /// One control cycle at time t: reads the drive feedback `tx` of the last cycle and the newest
  /// tracking message, runs the state machine, the OTG, the shaper and the controller, and fills
  /// the RxPDOs for the drives. `drive_data_fresh`: the bus delivered new feedback this cycle;
  /// `operator_silent`: the front end's heartbeat timed out (real-time engines). Real-time safe.
  const ControlRecord& step(double t, const cia402::TxArray& tx, bool drive_data_fresh,
                            const TrackingMessage& tracking, int consecutive_overruns,
                            bool operator_silent = false);

  /// An operator command (applied at once, on the control thread). Real-time safe.
  CommandResult::Kind command(OperatorCommand c, const model::TargetArea& target, const char** why);

  /// What the tracking stage should do.
  [[nodiscard]] const TrackingRequest& request() const { return request_; }
  /// A turn of several darts is under way (TrackingRequest::turn); kept over reset().
  void set_turn(bool on) { request_.turn = on; }
  [[nodiscard]] const CatchSupervisor& supervisor() const { return supervisor_; }
  [[nodiscard]] CatchSupervisor& supervisor() { return supervisor_; }
  [[nodiscard]] const DriveMaster& drives() const { return master_; }
  [[nodiscard]] const ControlRecord& record() const { return rec_; }
  [[nodiscard]] control::Controller& controller() { return chain_.controller(); }
  [[nodiscard]] const control::Controller& controller() const { return chain_.controller(); }
  [[nodiscard]] motion::TrajectoryGenerator& generator() { return chain_.generator(); }
  [[nodiscard]] motion::InputShaper& shaper() { return chain_.shaper(); }
  [[nodiscard]] const Pose& home() const { return home_; }
  [[nodiscard]] const BoardOuterLoop& outer_loop() const { return outer_; }
  /// The episode's predicted and seen impact on the seen board (seen_impact.hpp).
  [[nodiscard]] const SeenImpact& seen_impact() const { return seen_impact_; }
  /// Stages the prepared motion limits, jerk filter and shaper: each takes them over at its
  /// next rest (TrajectoryGenerator::stage, InputShaper::stage); the shaper filter staged before
  /// goes back into `tuning`. Real-time safe; call in a safe state (no motion planned).
  void apply_tuning(PreparedTuning& tuning);

 private:
  /// Homing on the encoders read last (MotionChain::home), everything at rest where the board
  /// stands (the record's poses too).
  void home_on_encoders();
  void rest_at(const Pose& pose);
  /// The rotation the board should wait at for the next throw: a turn's (turn_wait_phi of
  /// wait_darts_), else 0.
  [[nodiscard]] double desired_wait_phi() const {
    return request_.turn ? tracking::turn_wait_phi(rotation_, robot_phi_, wait_darts_) : 0.0;
  }
  /// The deadline of a catch (shaper.yaml deadline_margin): at the first set-point of a catch,
  /// whether the shaped move can end deadline_margin before the predicted impact; if not, this
  /// catch's move is not shaped. Back to shaping once the generator is at rest after it.
  void choose_shaping(CatchState s, const SupervisorOutput& so, const TrackingMessage& tracking,
                      double t);
  /// Late corrections (shaper.yaml correction_lead): from correction_lead plus the shaper's
  /// duration before the predicted impact, the catch's shaped move is frozen and the target's
  /// later changes go unshaped (MotionChain::freeze_shaped_move).
  void freeze_late_corrections(CatchState s, const SupervisorOutput& so,
                               const TrackingMessage& tracking, double t);

  MotionChain chain_;     ///< OTG → input shaper → PD+ (motion_chain.hpp)
  BoardOuterLoop outer_;  ///< the board seen by the cameras (board_loop.hpp)
  SeenImpact seen_impact_;
  std::uint64_t last_board_fits_ = 0;
  CatchSupervisor supervisor_;
  DriveMaster master_;
  long master_counts_;
  Pose home_;
  std::optional<CableVector> homing_;  ///< runtime.yaml homing.motor_angles
  bool homed_ = false;                 ///< the encoders were read for the homing
  TrackingRequest request_;
  ControlRecord rec_;
  std::uint64_t last_frames_ = 0;
  std::uint32_t last_detected_ = 0;
  std::uint32_t last_impacts_ = 0;
  double last_frame_time_ = -1.0;
  int cycles_without_drive_data_ = 0;
  CatchState last_state_ = CatchState::kDisabled;
  motion::MotionParams motion_params_;
  tracking::RotationPlannerParams rotation_;  ///< prediction.yaml rotation (turn_wait_phi)
  double robot_phi_;                          ///< robot.yaml workspace.phi_max
  bool shaping_chosen_ = false;               ///< this catch's choice is made
  double dart_mass_;                          ///< dart.yaml body.mass [kg]
  int payload_darts_ = 0;                     ///< stuck darts the controller's mass carries
  /// The darts in the board the waiting rotation counts: a dart the tracker newly holds at
  /// once; fewer (the player pulled) only at an arm or while the board returns or is disabled —
  /// the board never turns as darts are pulled.
  int wait_darts_ = 0;
};

/// "Board at rest" of a throw (the Sect. 7.4 timeline): the last moment the shaped set-point
/// x_d was farther than runtime.yaml's settle tolerances from its value at the impact. Fed every
/// control cycle while catching (up to the impact); asked at the end of the throw. Keeps the
/// newest `capacity` samples (a longer catch reports the oldest one kept). Real-time safe after
/// construction.
class SettleDetector {
 public:
  SettleDetector(const CatchParams& params, std::size_t capacity);
  void clear() { count_ = head_ = 0; }
  void add(double t, const Pose& x_d);
  /// The settle time [s] over the samples before `until` (the impact) [s]; NaN if there are
  /// none. Samples are added in time order.
  [[nodiscard]] double settled_time(double until = std::numeric_limits<double>::infinity()) const;

 private:
  struct Sample {
    double t;
    Pose x_d;
  };
  double tolerance_, angle_tolerance_;
  std::vector<Sample> samples_;
  std::size_t head_ = 0, count_ = 0;
};

/// One control cycle as a flight-recorder row (simulation truth fields left as they are: the
/// caller fills them). Real-time safe.
void fill_cycle_sample(const ControlRecord& rec, const DriveMaster& drives, io::CycleSample& out);
/// The flight-recorder events of a state change ("armed -> tracking", throw detected, the
/// fault's reason); `recorded_state` is the last state recorded, updated. Real-time safe.
void record_state_events(io::FlightRecorder& recorder, const ControlRecord& rec,
                         const char* fault_reason, CatchState& recorded_state);

}  // namespace dartcatch::runtime

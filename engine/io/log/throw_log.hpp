#pragma once
// Flight recorder (issue 7, "Throw logs"): everything of one throw in one HDF5 file, written by a
// logger thread from bounded single-producer rings that the control thread fills without ever
// waiting. Layout of the files: docs/log-format.md.
//
//   control thread ──push()──► SPSC rings (cycles, frames, events, begin/end) ──► logger thread
//        (never blocks: a full ring drops and counts)         throw_0007.h5.part → throw_0007.h5
//                                                             → session.csv (one line per throw)
//
// The sample types are plain (trivially copyable, fixed size, std::array instead of Eigen) so
// that a push is a memcpy into a pre-allocated slot. Enumerations are stored as their raw
// std::uint8_t values (the enum of each field is named in its comment and in the docs).
//
// Real-time safe: begin_throw(), push(), push_event(), end_throw(), recording(), the fill_*
// helpers. Everything else (construction, health(), wait_idle(), read_throw_log()) allocates.

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "common/camera_frame.hpp"
#include "common/config_node.hpp"
#include "common/types.hpp"
#include "io/config_texts.hpp"
#include "io/log/recorder_params.hpp"
#include "model/dart_model.hpp"
#include "model/dartboard.hpp"

namespace dartcatch::io {

/// Dart markers (F, M, B) of a tracker output row (tracking::kNumDartMarkers).
inline constexpr int kLogDartMarkers = 3;

/// Version of the file layout (root attribute `schema_version`); the reader refuses others.
inline constexpr int kLogSchemaVersion = 2;  ///< 2: the board seen by the cameras (frames)

using Array3 = std::array<double, 3>;
using Array6 = std::array<double, kNumCables>;
using Array10 = std::array<double, model::kDartStateDim>;

// ---------------------------------------------------------------------------------------------
// Samples (filled by the control / tracking thread)

/// One control cycle (8 kHz). Poses are [x [m], y [m], φ [rad]], their derivatives [m/s, rad/s]
/// and [m/s², rad/s²].
struct CycleSample {
  double time = 0.0;       ///< engine time t = k·T_s [s] (same clock as FrameSample::time)
  Array3 target{};         ///< x_set: the board set-point tracking asked for (OTG target)
  Array3 otg_pose{};       ///< OTG output x_otg (before the input shaper)
  Array3 otg_vel{};        ///< ẋ_otg
  Array3 otg_acc{};        ///< ẍ_otg
  Array3 shaped_pose{};    ///< x_d after the input shaper (the controller's set-point)
  Array3 shaped_vel{};     ///< ẋ_d
  Array3 shaped_acc{};     ///< ẍ_d
  Array3 measured_pose{};  ///< x̂ from the forward kinematics of the encoders
  Array3 true_pose{};      ///< simulation: the plant's true pose (has_truth)
  double frame_displacement = 0.0;  ///< simulation: sideways displacement of the frame [m]
  Array6 force_setpoint{};          ///< τ* commanded cable forces [N]
  Array6 motor_torque{};            ///< T_d motor torques [N·m]
  Array6 plant_force{};             ///< simulation: forces carried by the plant's cables [N]
  std::array<std::uint16_t, kNumCables> statusword{};  ///< CiA 402 statusword per drive
  std::uint8_t control_mode = 0;                       ///< control::ControlMode
  std::uint8_t control_status = 0;                     ///< control::ControlStatus
  std::uint8_t safety_reason = 0;                      ///< control::SafetyReason
  std::uint8_t otg_status = 0;                         ///< motion::OtgStatus
  std::uint8_t catch_state = 0;                        ///< runtime::CatchState
  std::uint8_t has_truth = 0;  ///< 1: true_pose, frame_displacement, plant_force are sim truth
};

/// One camera frame: the raw frame (CameraFrame), the tracker's output for it
/// (tracking::TrackerOutput) and, in simulation, the true dart state.
struct FrameSample {
  double time = 0.0;  ///< capture time t_j on the engine clock [s] (same clock as cycles)

  // Raw frame (CameraFrame), robot frame.
  std::int64_t frame_number = 0;
  std::int64_t capture_time_ns = 0;                        ///< mid-exposure [ns]
  std::int64_t arrival_time_ns = 0;                        ///< arrival at the engine [ns]
  std::int32_t marker_count = 0;                           ///< markers in use: [0, marker_count)
  std::array<Array3, kMaxFrameMarkers> marker_position{};  ///< [m]
  std::array<double, kMaxFrameMarkers> marker_size{};      ///< [m]
  std::array<double, kMaxFrameMarkers> marker_residual{};  ///< [m]
  std::array<std::int32_t, kMaxFrameMarkers> marker_id{};
  std::array<std::uint32_t, kMaxFrameMarkers> marker_flags{};  ///< RawMarkerFlag bits

  // Tracker output (tracking::TrackerOutput).
  std::uint32_t events = 0;  ///< tracking::TrackerEvent bits
  std::int32_t active_tracks = 0;
  std::int32_t track_id = -1;
  std::array<Array3, kLogDartMarkers> assigned_position{};               ///< F, M, B [m]
  Array3 assigned_residual{};                                            ///< ρ_i [m]
  std::array<std::int32_t, kLogDartMarkers> assigned_index{-1, -1, -1};  ///< in frame
  double assignment_cost = 0.0;
  std::uint8_t assignment_status = 0;                      ///< tracking::AssignmentStatus
  std::uint8_t observer_status = 0;                        ///< tracking::ObserverStatus
  std::uint8_t stage = 0;                                  ///< model::FlightStage u
  std::uint8_t throw_state = 0;                            ///< tracking::ThrowState
  Array10 state{};                                         ///< EKF ẑ⁺ (Eq. 6.8) [SI]
  std::array<Array10, model::kDartStateDim> covariance{};  ///< P⁺ (row-major) [SI²]
  std::uint8_t impact_status = 0;                          ///< tracking::ImpactStatus
  std::uint8_t impact_valid = 0;
  std::array<double, 2> impact_point{};  ///< (x̂_p, ŷ_p) robot frame [m] (Eq. 6.46)
  double time_to_impact = 0.0;           ///< t̂_p − t_j [s]
  Array10 impact_state{};                ///< z̄_p (Eq. 6.45)
  double flight_time_estimate = 0.0;     ///< T̂_tot (Eq. 6.47) [s]
  std::int32_t impact_steps = 0;         ///< n_p
  std::uint8_t plan_status = 0;          ///< tracking::PlanStatus
  std::uint8_t plan_clipped = 0;
  std::uint8_t set_point_valid = 0;
  Array3 set_point{};  ///< x_set (Eq. 6.49–6.50) [m, m, rad]
  double phi_p = 0.0;  ///< accepted polar angle of the impact [rad]
  // The board seen by the cameras (tracking::BoardPose), cameras' frame.
  std::uint8_t board_status = 0;   ///< tracking::BoardPoseStatus
  std::int32_t board_markers = 0;  ///< markers of the fit
  Array3 board_pose{};             ///< planar [x, y, φ] [m, m, rad]
  double board_face_z = 0.0;       ///< face plane at the bull [m]
  Array3 board_normal{};           ///< face normal R e_z [1]
  double board_rms = 0.0;          ///< residual RMS [m]
  // The tracking request of the frame (runtime::TrackingRequest) — optional columns: logs from
  // before them read as home (ThrowLog::frames_have_request).
  /// Where the tracker expected the board without a recent fit (the shaped set-point, planner
  /// frame) [m, m, rad].
  Array3 board_prior{};
  double wait_phi = 0.0;  ///< the rotation the board waited at (a turn's) [rad]

  // Simulation truth.
  std::uint8_t has_truth = 0;
  std::uint8_t true_phase = 0;  ///< the simulator's dart phase (its enum, e.g. hand-held, flight)
  Array10 true_state{};         ///< true z [SI]
};

enum class EventKind : std::uint8_t {
  kThrowDetected = 0,         ///< hand-held → airborne
  kFirstValidPrediction = 1,  ///< first impact prediction passing the Sect. 7.4 gates
  kBoardSettled = 2,          ///< the board reached its final set-point and is at rest
  kImpact = 3,                ///< the dart hit the board plane
  kFault = 4,                 ///< a fault (text: the reason)
  kStateChange = 5,           ///< catch state machine transition (text: "armed → tracking")
  kOther = 6,                 ///< anything else worth a line
};
[[nodiscard]] const char* to_string(EventKind k);

inline constexpr int kEventTextSize = 64;

struct EventSample {
  double time = 0.0;                        ///< engine time [s]
  std::uint8_t kind = 0;                    ///< EventKind
  std::array<char, kEventTextSize> text{};  ///< NUL-terminated, truncated to 63 characters
};

/// Written at begin_throw(). Plain: the logger turns the target into its name.
struct ThrowHeader {
  std::uint32_t index = 0;        ///< throw counter of the session; file throw_<index:04>.h5
  double start_time = 0.0;        ///< engine time of begin_throw [s]
  std::int64_t wall_time_ns = 0;  ///< std::chrono::system_clock at begin_throw [ns since epoch]
  model::TargetArea target{model::Ring::kBull, 0};  ///< the chosen area
  std::array<char, 32> thrower_profile{};  ///< simulation: thrower profile name ("" on hardware)
  std::uint64_t seed = 0;                  ///< simulation seed of the throw
  std::uint8_t simulated = 0;              ///< 1: simulation (truth fields valid)
};

/// Darts the tracker held in the board (tracking::StuckDart) [board coordinates, s].
inline constexpr int kLogMaxStuckDarts = 3;
struct LoggedStuckDart {
  std::array<double, 9> markers{};  ///< F, M, B in the seen board's coordinates [m]
  double last_seen = 0.0;           ///< [s]
  std::int32_t sightings = 0;       ///< marker sightings averaged so far
};

/// The tracker as the episode's first frame found it, after the arm's reset (which keeps the
/// darts in the board): what a replay must start from to run as the engine did (issue 19: a
/// turn's darts). Written by set_throw_start() (group `/start`; a log without it starts from a
/// tracker as built, outside a turn).
struct ThrowStart {
  std::uint8_t turn = 0;         ///< a turn of several darts was under way (the planner's)
  std::uint8_t stuck_darts = 0;  ///< ≤ kLogMaxStuckDarts
  std::array<LoggedStuckDart, kLogMaxStuckDarts> stuck{};
};

/// Written at end_throw().
struct ThrowOutcome {
  double end_time = 0.0;        ///< engine time of end_throw [s]
  std::uint8_t has_impact = 0;  ///< the dart reached the board
  std::uint8_t truth = 0;       ///< 1: area/impact are simulation truth, 0: estimated
  model::TargetArea area{model::Ring::kMiss, 0};  ///< area hit (kMiss / kOffBoard possible)
  double miss_distance = 0.0;                     ///< impact point to the target point [m]
  std::array<double, 2> impact_board{};           ///< impact point in board coordinates [m]
  double impact_time = 0.0;                       ///< engine time of the impact [s]
  double release_time = 0.0;  ///< simulation: engine time of the release [s] (0: unknown)
};

/// Simulation truth of a frame. Real-time safe.
void fill_frame_truth(const model::DartState& z, std::uint8_t phase, FrameSample& sample);
/// Event with a text (truncated). Real-time safe.
[[nodiscard]] EventSample make_event(double time, EventKind kind, const char* text);
template <int N>
void copy_to(std::array<double, static_cast<std::size_t>(N)>& dst,
             const Eigen::Matrix<double, N, 1>& src) {
  for (int i = 0; i < N; ++i) dst[static_cast<std::size_t>(i)] = src[i];
}

/// Inverse (offline, replay): the raw frame stored in a sample (the tracker output:
/// runtime::tracker_output, runtime/log_samples.hpp).
[[nodiscard]] CameraFrame raw_frame(const FrameSample& sample);

static_assert(std::is_trivially_copyable_v<CycleSample>);
static_assert(std::is_trivially_copyable_v<FrameSample>);
static_assert(std::is_trivially_copyable_v<EventSample>);
static_assert(std::is_trivially_copyable_v<ThrowHeader>);
static_assert(std::is_trivially_copyable_v<ThrowOutcome>);
static_assert(std::is_trivially_copyable_v<ThrowStart>);

// ---------------------------------------------------------------------------------------------
// Recorder

/// What every file of the session carries besides the samples.
struct RecorderContext {
  ConfigTexts config;            ///< the full parameter set (config::load_config_with_texts)
  std::string software_version;  ///< default: io::software_version()
};

/// DARTCATCH_VERSION, plus `git describe` of the source tree at configure time if available.
[[nodiscard]] std::string software_version();

enum class PushStatus : std::uint8_t {
  kOk = 0,
  kDropped,       ///< ring full: the sample is lost (counted)
  kNotRecording,  ///< no throw open (push outside begin_throw … end_throw)
};

enum class RecorderState : std::uint8_t {
  kOk = 0,          ///< writing, or idle
  kWriteFailed,     ///< the last file could not be written (disk full, I/O error): see message
  kFolderUnusable,  ///< the folder cannot be created or written: nothing is recorded
};
[[nodiscard]] const char* to_string(RecorderState s);

/// Counters and the status a UI shows. Snapshot taken by health() (not real-time safe).
struct RecorderHealth {
  RecorderState state = RecorderState::kOk;
  std::string message;  ///< human-readable reason of the last failure ("" if none)
  std::uint64_t throws_begun = 0;
  std::uint64_t throws_written = 0;  ///< closed, renamed and in session.csv
  std::uint64_t throws_failed = 0;   ///< given up (write error): the .part file is removed
  std::uint64_t cycles_dropped = 0;  ///< ring full on push
  std::uint64_t frames_dropped = 0;
  std::uint64_t events_dropped = 0;
  std::uint64_t markers_dropped = 0;  ///< begin/end lost (ring full): the throw is incomplete
  std::uint64_t bytes_written = 0;    ///< sample bytes handed to HDF5
  std::filesystem::path last_file;    ///< last file written
  /// Found at start in the folder, left by a process that died while writing: `.part` files
  /// (kept, renamed to `*.h5.broken`, which the replay browser lists with the reader's error) and
  /// a half-written last line of session.csv (removed). Not a failure: `state` stays kOk.
  std::uint64_t stale_parts = 0;
  std::string recovery;  ///< what was done ("" if the folder was clean), one clause per item
};

class FlightRecorder {
 public:
  /// Allocates the rings and starts the logger thread. Throws std::invalid_argument for bad
  /// params; an unusable folder is NOT an exception but RecorderState::kFolderUnusable.
  /// Cleans up after a crash first (RecorderHealth::stale_parts, recovery): every `*.h5.part`
  /// no process holds open is renamed to `*.h5.broken`, a half-written last line of
  /// session.csv is cut off.
  FlightRecorder(const RecorderParams& params, RecorderContext context);
  /// Writes what is queued (an open throw is closed as incomplete), stops the thread.
  ~FlightRecorder();
  FlightRecorder(const FlightRecorder&) = delete;
  FlightRecorder& operator=(const FlightRecorder&) = delete;

  // Real-time side: ONE producer thread calls these. Never block, never allocate.
  /// Opens throw `header.index` (a throw still open is closed first, without outcome).
  PushStatus begin_throw(const ThrowHeader& header);
  /// Samples outside begin_throw … end_throw are not recorded (kNotRecording).
  PushStatus push(const CycleSample& s);
  PushStatus push(const FrameSample& s);
  PushStatus push(const EventSample& s);
  PushStatus push_event(double time, EventKind kind, const char* text);
  /// The tracker's state at the open throw's first frame (ThrowStart); the last one given
  /// before end_throw is written.
  PushStatus set_throw_start(const ThrowStart& start);
  PushStatus end_throw(const ThrowOutcome& outcome);
  [[nodiscard]] bool recording() const { return open_; }

  // Non-real-time side.
  /// Replaces the configuration texts written into the files of throws begun from now on
  /// (tuning changed the parameters; replay must see the ones in force). Any thread.
  void set_context(RecorderContext context);
  [[nodiscard]] RecorderHealth health() const;
  /// Waits until every queued sample is written and no file is open (tests, shutdown).
  /// Returns false on timeout.
  bool wait_idle(double timeout_s);
  [[nodiscard]] const RecorderParams& params() const { return params_; }
  [[nodiscard]] std::filesystem::path session_index() const;

  struct Impl;  // the rings and the logger (recorder.cpp)

 private:
  PushStatus end_throw_incomplete();

  RecorderParams params_;
  std::unique_ptr<Impl> impl_;
  bool open_ = false;      ///< producer side: a throw is open
  std::uint32_t seq_ = 0;  ///< producer side: sequence number of the open throw
};

// ---------------------------------------------------------------------------------------------
// Reader (offline: allocates, throws)

/// A file that is not a complete throw log of this schema. what() names the file and the
/// problem ("throw_0003.h5: dataset /cycles/time: 12 rows, /cycles/otg_pose: 11").
class LogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ThrowLog {
  std::filesystem::path path;
  int schema_version = 0;
  std::string software_version;
  ThrowHeader header;
  std::string target_name;      ///< model::to_string(header.target)
  std::string thrower_profile;  ///< header.thrower_profile as text
  bool has_outcome = false;     ///< false: the throw was closed without end_throw (shutdown)
  ThrowOutcome outcome;
  bool has_start = false;  ///< false: a log without `/start` (written before it existed)
  /// false: the frames have no `board_prior` and `wait_phi` columns (written before them).
  bool frames_have_request = true;
  ThrowStart start;
  std::string area_name;  ///< model::to_string(outcome.area)
  ConfigTexts config;
  std::uint64_t cycles_dropped = 0;  ///< during this throw (ring full)
  std::uint64_t frames_dropped = 0;
  std::uint64_t events_dropped = 0;
  std::vector<CycleSample> cycles;
  std::vector<FrameSample> frames;
  std::vector<EventSample> events;
};

// Limits of the reader: a file is untrusted input (a crafted one must give a LogError, never a
// crash or an allocation the file's own bytes cannot back). docs/log-format.md "Untrusted files".
/// Decoded samples of one file, all tables together [bytes] (≈ 13 min of an armed episode at
/// 8 kHz with 360 frames/s; the reader holds a whole file in memory).
inline constexpr std::uint64_t kMaxLogSampleBytes = std::uint64_t{4} << 30;
/// A dataset may claim at most this many bytes per byte it stores: deflate's best ratio is
/// 1032 : 1, shuffle and Fletcher-32 do not shrink anything.
inline constexpr std::uint64_t kMaxLogCompressionRatio = 1100;
/// Largest chunk (HDF5 allocates a whole chunk to read it); the writer's are ≤ 64 KiB.
inline constexpr std::uint64_t kMaxLogChunkBytes = std::uint64_t{16} << 20;
/// Largest string attribute and configuration text, most entries in /config.
inline constexpr std::size_t kMaxLogAttributeText = 64 * 1024;
inline constexpr std::size_t kMaxLogConfigText = 16 * 1024 * 1024;
inline constexpr std::uint64_t kMaxLogConfigFiles = 256;

/// Reads a whole file; throws LogError (naming the file and the attribute or dataset) for
/// anything missing, truncated, corrupt (HDF5 checksums), of another schema version, of the
/// wrong rank, shape or element type, or claiming more data than its storage or the limits above.
[[nodiscard]] ThrowLog read_throw_log(const std::filesystem::path& path);
/// The same from the bytes of a file in memory (HDF5's core driver; the fuzz target). `name`
/// stands for the file in messages and in ThrowLog::path.
[[nodiscard]] ThrowLog read_throw_log_image(std::span<const std::byte> bytes,
                                            const std::string& name);

}  // namespace dartcatch::io

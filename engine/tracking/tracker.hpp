#pragma once
// The per-frame tracking pipeline (thesis Fig. 6.1): camera frame → marker assignment (Sect. 6.3)
// → EKF (Sect. 6.4) → throw detection (Sect. 6.4/7.4) → impact prediction (Sect. 6.5) →
// rotation planning (Sect. 6.6) → board set-point x_set, with validity flags and events.
//
// Several darts in view: before a throw the tracker follows up to max_tracks darts (a dart in
// the board, one in the thrower's hand, …), each with its own EKF and throw detector; the
// markers are claimed track by track so that two tracks never share a marker. The thrown dart
// is the first track whose detector fires — it was seen on the thrower's side (ẑ_D > arm_z) and
// then crossed ẑ_D < airborne_z moving towards the board faster than min_speed — so a dart stuck
// in the board, which never arms, or a dart held still, which never moves fast, is never
// taken for the throw. From then on only that track is followed. Before a throw the reported
// track is the fastest one. After the impact event the track is released; the dart in the board
// is then re-acquired as a static track that can never arm again.
//
// Darts in the board (issue 19, stuck_darts.hpp): a static track resting in the board for
// observer.yaml stuck.settle_time — or at the next throw's detection — becomes a stuck dart of
// the board, whose markers are claimed in every frame right after the board's, so the flying
// dart never takes one of them. Their poses go to the rotation planner, which keeps the incoming
// dart's path clear of them, and out with each frame (TrackerOutput::stuck).
//
// step() is real-time safe after construction: no allocation, no exceptions, no I/O, bounded
// loops (tested with test::AllocationScope).

#include <array>
#include <cstdint>

#include "common/camera_frame.hpp"
#include "model/dart_model.hpp"
#include "model/dartboard.hpp"
#include "model/robot_params.hpp"
#include "tracking/board_pose.hpp"
#include "tracking/dart_observer.hpp"
#include "tracking/impact_predictor.hpp"
#include "tracking/marker_assignment.hpp"
#include "tracking/observer_params.hpp"
#include "tracking/rotation_planner.hpp"
#include "tracking/stuck_darts.hpp"
#include "tracking/throw_detector.hpp"

namespace dartcatch::tracking {

inline constexpr int kMaxTracks = 4;  ///< capacity; observer.yaml tracker.max_tracks ≤ this

/// Events of one frame, as bits of TrackerOutput::events.
enum TrackerEvent : std::uint32_t {
  kEventTrackStarted = 1u << 0,          ///< a dart was acquired (Sect. 6.3 without prior)
  kEventTrackLost = 1u << 1,             ///< a track was dropped (T_lost, gap or divergence)
  kEventThrowDetected = 1u << 2,         ///< hand-held → airborne switch (Eq. 6.39)
  kEventFirstValidPrediction = 1u << 3,  ///< first impact prediction passing the Sect. 7.4 gates
  kEventImpact = 1u << 4,                ///< the tip reached the board plane
  kEventFrameRejected = 1u << 5,         ///< frame older than the tracked state: ignored
  kEventUpdateRejected = 1u << 6,        ///< a track's EKF update failed the ekf.max_nis gate
  kEventFilterRestarted = 1u << 7,       ///< the airborne EKF restarted after rejected updates
  kEventTrackerReset = 1u << 8,          ///< the first frame after reset(): every track forgotten
};

enum class TrackerStatus : std::uint8_t {
  kNoDart,    ///< nothing tracked
  kHandHeld,  ///< a dart is tracked, not thrown yet
  kAirborne,  ///< the thrown dart is tracked; see impact_valid / set_point_valid
};

struct TrackerOutput {
  std::int64_t frame_number = 0;
  std::int64_t capture_time_ns = 0;
  std::int64_t arrival_time_ns = 0;
  std::uint32_t events = 0;  ///< TrackerEvent bits
  int active_tracks = 0;
  int track_id = -1;  ///< id of the reported track (increments per acquisition)

  // Reported track (the thrown dart, else the fastest one).
  AssignedMarkers markers;  ///< F, M, B assigned in this frame
  AssignmentStatus assignment = AssignmentStatus::kNone;
  ObserverStatus observer = ObserverStatus::kNotInitialised;
  model::DartState state = model::DartState::Zero();         ///< ẑ⁺ [SI]
  StateCovariance covariance = StateCovariance::Zero();      ///< P⁺
  model::FlightStage stage = model::FlightStage::kHandHeld;  ///< u
  ThrowState throw_state = ThrowState::kHandHeld;
  double nis = 0.0;          ///< normalised innovation squared of its last update [1]
  int rejected_updates = 0;  ///< its updates rejected by the ekf.max_nis gate

  // Impact prediction (Sect. 6.5) and set-point (Sect. 6.6), airborne only.
  ImpactStatus impact_status = ImpactStatus::kNotAirborne;
  ImpactOutput impact;
  bool impact_valid = false;  ///< impact_status == kOk
  PlanStatus plan_status = PlanStatus::kInvalidInput;
  PlanOutput plan;
  bool set_point_valid = false;  ///< a plan from a valid prediction (may be clipped)

  /// The board seen by the cameras in this frame (board.yaml markers; fitted before the darts'
  /// markers are assigned, board_pose.hpp).
  BoardPose board;

  /// The darts in the board (stuck_darts.hpp): tip and axis in the seen board's coordinates.
  int stuck_darts = 0;
  std::array<model::DartPose, kMaxStuckDarts> stuck{};
  /// With darts in the board: before the throw, the target area has no point a dart arriving
  /// as expected could reach clear of them (RotationPlanner::area_free); during the throw, the
  /// plan's `blocked`.
  bool target_blocked = false;
  /// Where the board was expected without a recent fit (set_board_prior) this frame.
  Pose board_prior = Pose::Zero();
  double wait_phi = 0.0;  ///< … and the rotation it waited at (set_wait_phi)
  [[nodiscard]] bool has(TrackerEvent e) const { return (events & e) != 0u; }
};

/// The status Tracker::step returned for `out`, from the output alone (a log's frame row has
/// it; tracking_test.cpp checks both agree frame by frame): no reported track — no dart; the
/// reported track's filter runs the airborne model — the thrown dart, because only the primary
/// track is switched to it at the detection (Eq. 6.39) and every other track is dropped then;
/// else a dart in the hand. Real-time safe.
[[nodiscard]] inline TrackerStatus status_of(const TrackerOutput& out) {
  if (out.track_id < 0) return TrackerStatus::kNoDart;
  return out.stage == model::FlightStage::kAirborne ? TrackerStatus::kAirborne
                                                    : TrackerStatus::kHandHeld;
}

class Tracker {
 public:
  /// Throws std::invalid_argument / ConfigError for inconsistent parameters.
  Tracker(const ObserverParams& observer, const model::DartParams& dart,
          const model::BoardParams& board, const model::RobotParams& robot,
          const ImpactPredictorParams& impact, const RotationPlannerParams& rotation);

  Tracker(const Tracker&) = delete;  // tracks keep references to model_
  Tracker& operator=(const Tracker&) = delete;

  /// One camera frame; `target` is the area the board should put under the dart. The board's
  /// markers are fitted first (board_pose.hpp) and are no dart's. Real-time safe.
  TrackerStatus step(const CameraFrame& frame, const model::TargetArea& target, TrackerOutput& out);

  /// Where the engine believes the board is when no recent fit says it (the planar pose the
  /// board is commanded to, in the frame the planner works in). Real-time safe.
  void set_board_prior(const Pose& pose) { board_prior_ = pose; }
  /// true: the impact is predicted on the face plane as the cameras see it, at the last predicted
  /// impact point (the board's fit; board.yaml surface_z while there is none); false: on
  /// board.yaml surface_z (the outer loop off, runtime.yaml outer_loop.enabled). Real-time safe.
  void use_seen_face(bool on) { seen_face_ = on; }

  /// A turn of several darts is under way (RotationPlanner::set_turn). Real-time safe.
  void set_turn(bool on) { planner_.set_turn(on); }
  /// The rotation the board waits at for the throw (RotationPlanner::set_wait_phi). Real-time
  /// safe.
  void set_wait_phi(double phi) { planner_.set_wait_phi(phi); }
  [[nodiscard]] bool turn() const { return planner_.turn(); }
  /// Forgets every track (e.g. when the operator arms or disarms, or the armed engine lost the
  /// dart) — not the darts in the board, which stay there. The next step reports
  /// kEventTrackerReset, so a throw log shows where to reset a replay's tracker. Real-time safe.
  void reset();
  /// Forgets the darts in the board too (a new session). Real-time safe.
  void forget_stuck_darts() { stuck_.reset(); }
  /// The darts in the board as a throw log's start gives them (StuckDarts::restore).
  void restore_stuck_darts(const std::array<StuckDart, kMaxStuckDarts>& darts, int count) {
    stuck_.restore(darts, count);
  }

  [[nodiscard]] const model::DartModel& model() const { return model_; }
  [[nodiscard]] const MarkerAssignment& assignment() const { return assignment_; }
  [[nodiscard]] const ImpactPredictor& predictor() const { return predictor_; }
  [[nodiscard]] const BoardPoseEstimator& board() const { return board_; }
  [[nodiscard]] const StuckDarts& stuck_darts() const { return stuck_; }

 private:
  struct Track {
    Track(const EkfParams& ekf, const model::DartModel& m, const ThrowDetectorParams& t)
        : observer(ekf, m), detector(t) {}
    bool active = false;
    int id = -1;
    double last_seen = 0.0;
    bool had_valid_prediction = false;
    int rejections = 0;            ///< consecutive updates rejected by the ekf.max_nis gate
    double in_board_since = -1.0;  ///< [s] resting in the board since then; < 0: not
    DartObserver observer;
    ThrowDetector detector;
    AssignedMarkers markers;
    AssignmentStatus assignment = AssignmentStatus::kNone;
    ObserverStatus status = ObserverStatus::kNotInitialised;
  };

  void drop(Track& t, TrackerOutput& out);
  /// The board in this frame: the fit, else the prior on the predictor's face plane.
  [[nodiscard]] BoardFrame board_frame_now(const BoardPose& seen) const;
  /// Static tracks that rested in the board for stuck.settle_time (`now`: every one that rests
  /// there at all) become stuck darts.
  void settle_stuck_darts(const BoardFrame& board, double t, bool now);
  /// The stuck darts into `out` and into the planner's input.
  void report_stuck_darts(TrackerOutput& out, PlanInput& plan) const;

  ObserverParams params_;
  model::DartModel model_;
  MarkerAssignment assignment_;
  ImpactPredictor predictor_;
  RotationPlanner planner_;
  BoardPoseEstimator board_;
  StuckDarts stuck_;
  Pose board_prior_ = Pose::Zero();
  bool seen_face_ = false;
  double configured_face_z_;
  Vec2 last_impact_ = Vec2::Zero();
  std::array<Track, kMaxTracks> tracks_;
  int primary_ = -1;            ///< index of the airborne track, −1 before a throw
  bool reset_pending_ = false;  ///< reset() since the last step: report kEventTrackerReset
  int next_id_ = 0;
};

}  // namespace dartcatch::tracking

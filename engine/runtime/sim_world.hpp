#pragma once
// The simulated world of one catch loop: the robot plant (elastic by default) behind six CiA 402
// drives (sim::DriveSet), the thrower with its true dart, and the virtual cameras (issue 5).
// Advanced one control cycle at a time with the process data the master wrote; camera frames
// come out with their simulated arrival times.
//
// Within a cycle the drives run their torque loop and the plant its substeps. A camera exposure
// inside the cycle sees the dart advanced to the exposure instant; the board pose handed to the
// thrower for the impact test is the one at the end of the cycle (≤ 125 µs old: ≤ 0.3 mm at
// 2.5 m/s, and the board is at rest at a well-timed impact). Frames wait in a small in-flight
// queue until their arrival time (3–5 ms of latency).
// A drive that is not in "operation enabled" holds its winch with the brake (CiA 402 brake
// control), so a disabled or faulted axis keeps its cable length and tension.
//
// The world runs on the truth of a sim::World (sim/world.hpp, issue 17): the configuration
// plus the world's deviations — plant masses, stiffness, frame mode, torque constant, the
// cameras' frame, clock, noise, reflections and occlusion, the board's mounting and face plane,
// the dart. The engine beside it keeps the configuration. The default world, nominal, is the
// configuration itself.
//
// Darts in the board (issue 19): a dart that stuck stays in the board when the player starts the
// next one (start_throw), up to kMaxStuckDarts, until pull_darts(). Each keeps its true pose on
// the board, moves with it, shows its three markers to the cameras and hides the markers behind
// it (seen along the cameras' view, −z: within its barrel or flights' radius and nearer the
// board). The flying dart's body is checked against theirs at every advance; where they meet
// (dart_body.hpp) the flying dart is deflected (SimulatedThrower::deflect) and the collision
// counted.
//
// Real-time safe after construction (no allocation in advance()).

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "common/camera_frame.hpp"
#include "common/cia402.hpp"
#include "config/config.hpp"
#include "io/log/throw_log.hpp"
#include "runtime/truth_source.hpp"
#include "sim/camera_system.hpp"
#include "sim/cia402_drive.hpp"
#include "sim/robot_plant.hpp"
#include "sim/thrower.hpp"
#include "sim/world.hpp"

namespace dartcatch::runtime {

/// The truth of `world` on the configuration `config` (sim::make_truth of its parts).
[[nodiscard]] sim::Truth make_truth(const config::Config& config, const sim::World& world);

class SimWorld final : public TruthSource {
 public:
  /// Throws std::invalid_argument (unknown profile, unrealisable home pose, …).
  SimWorld(const config::Config& config, sim::PlantKind plant, std::string_view profile,
           std::uint64_t seed, const sim::World& world = {});

  /// Everything at rest at `home`, time 0, no dart, cameras restarted with `seed`.
  void reset(const Pose& home, std::uint64_t seed);

  /// Advances one control cycle with the master's process data. Real-time safe.
  void advance(const cia402::RxArray& rx);
  /// Advances one control cycle in which no process data reached the drives (a lost bus).
  void advance_without_data();
  /// The drives' feedback at the end of the last cycle.
  [[nodiscard]] const cia402::TxArray& feedback() const { return drives_.read(); }
  /// Injects a drive fault (lockstep tests, the simulator's command line).
  void inject(const sim::FaultCommand& c) { drives_.inject(c); }
  /// Stops delivering camera frames (a lost camera stream) until resumed.
  void set_cameras_silent(bool silent) { cameras_silent_ = silent; }

  /// The next frame that has arrived by now (arrival ≤ time()), or nullptr. Real-time safe.
  [[nodiscard]] const CameraFrame* next_arrived_frame();
  /// Exposed frames lost because more than kInFlight were on their way (a camera.yaml latency
  /// beyond kInFlight frame periods, ≈ 44 ms at 360 Hz): the oldest is dropped. Since reset().
  [[nodiscard]] std::uint64_t frames_dropped() const { return frames_dropped_; }

  /// A throw starts at time t0 [s] (the player picks up a dart). Real-time safe.
  void start_throw(std::uint64_t seed, double t0, const model::TargetArea& target);
  /// The player pulls the dart out of the board: no dart in view until the next throw.
  void remove_dart() { dart_visible_ = false; }
  /// The player pulls every dart out of the board (the stuck ones and the last one).
  void pull_darts() {
    stuck_count_ = 0;
    plant_->set_payload(0.0);
    dart_visible_ = false;
  }
  /// Darts left in the board by earlier throws (not counting the current dart).
  [[nodiscard]] int stuck_darts() const { return stuck_count_; }
  /// The flying dart's body met a stuck dart's since this throw started, and all such meetings
  /// since reset().
  [[nodiscard]] bool collided() const { return collided_; }
  [[nodiscard]] int collisions() const { return collisions_; }
  /// The stuck darts' bodies now (robot frame), for tests and views.
  [[nodiscard]] model::DartPose stuck_pose(int i) const;
  /// Replaces the thrower's profile (throws std::invalid_argument if unknown; not real-time).
  void set_profile(std::string_view profile);

  /// The simulation truth of a flight-recorder row (true pose, frame displacement, cable
  /// forces / the true dart and its phase). Real-time safe.
  void fill_truth(io::CycleSample& c) const override;
  void fill_truth(io::FrameSample& f) const override;

  [[nodiscard]] double time() const { return time_; }
  /// The true board pose [x, y, φ]: the plant's end-effector pose with the world's board
  /// mounting (sim::BoardMount; the end-effector pose itself in a nominal world).
  [[nodiscard]] Pose board_pose() const { return truth_.mount.board_pose(plant_->pose()); }
  /// The parameters this world runs on (configuration + world).
  [[nodiscard]] const sim::Truth& truth() const { return truth_; }
  [[nodiscard]] const std::string& world_name() const { return world_name_; }
  [[nodiscard]] sim::RobotPlant& plant() { return *plant_; }
  [[nodiscard]] const sim::RobotPlant& plant() const { return *plant_; }
  [[nodiscard]] const sim::SimulatedThrower& thrower() const { return *thrower_; }
  [[nodiscard]] const sim::DriveSet& drives() const { return drives_; }
  /// The drives themselves, for a drive bus that writes to them (sim::InProcessDriveBus) and
  /// then advance_without_data().
  [[nodiscard]] sim::DriveSet& drive_set() { return drives_; }
  [[nodiscard]] bool dart_visible() const { return dart_visible_; }
  [[nodiscard]] double sample_time() const { return dt_; }
  static constexpr int max_stuck_darts() { return kMaxStuckDarts; }

 private:
  void expose_until(double t);
  /// The true markers of the flying dart (if any) and of the stuck darts, and which of them a
  /// stuck dart hides; returns their count.
  int visible_markers(std::array<Vec3, 3 * (1 + 3)>& out, std::uint32_t* hidden) const;
  /// A stuck dart's point in board coordinates and back (planar board pose, z kept).
  [[nodiscard]] Vec3 on_board(const Vec3& b) const;
  void check_collision();

  sim::Truth truth_;
  std::string world_name_;
  sim::ThrowerSimParams thrower_params_;
  std::unique_ptr<sim::RobotPlant> plant_;
  std::unique_ptr<sim::SimulatedThrower> thrower_;
  sim::CameraSystem cameras_;
  sim::DriveSet drives_;
  double dt_;
  bool cameras_silent_ = false;
  double time_ = 0.0;
  long cycle_ = 0;
  bool dart_visible_ = false;
  static constexpr int kInFlight = 16;  ///< frames in flight (5 ms at 360 Hz: ≤ 2)
  std::array<CameraFrame, kInFlight> in_flight_{};
  int head_ = 0, count_ = 0;
  CameraFrame delivered_{};
  static constexpr int kMaxStuckDarts = 3;
  struct StuckDart {
    std::array<Vec3, 3> markers{};  ///< in board coordinates (planar pose; z of the robot frame)
    model::DartPose pose;           ///< the same
  };
  std::array<StuckDart, kMaxStuckDarts> stuck_{};
  int stuck_count_ = 0;
  bool collided_ = false;
  int collisions_ = 0;
  model::DartModel dart_model_;       ///< the true dart's geometry (tip, axis)
  std::uint64_t frames_dropped_ = 0;  ///< in-flight queue full (camera.yaml latency > 44 ms)
};

}  // namespace dartcatch::runtime

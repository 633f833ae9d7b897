#pragma once
// What the real-time engine runs against, in small parts with a lifecycle (the ros2_control
// shape: unconfigured → configure() → inactive → activate() → active → deactivate() →
// inactive; STYLE.md "Hardware behind a lifecycle"):
//
//   EngineClock       the engine's time: simulated (the control thread's cycles) or
//                     CLOCK_MONOTONIC since the engine was built (a robot)
//   DriveInterface    the six drives' process data, read at the start of a control cycle and
//                     written at its end: the UDP drive bus (drives.yaml `bus.backend: udp`) or
//                     the simulated drives through sim::InProcessDriveBus (`in_process`)
//   CameraSource      camera frames for the tracking thread, which it wakes the moment it hands
//                     one over: NatNet (runtime.yaml `camera.source: natnet`) or the simulated
//                     cameras (`simulated`); later a log being replayed
//   SimulatedPlayer   the simulated thrower (throw_now, profiles, its bookkeeping, the outcome)
//   SimulationTruth   the simulated world's ground truth (true pose, forces, the true dart)
//
// A robot has no player and no truth: those parts are null, not stubs. Which parts an engine
// gets is decided from the configuration (make_engine, engine_api.hpp), not by the caller.
//
// Threads: every function is called on the control thread unless its comment says otherwise;
// those marked real-time safe must not allocate, lock or block. configure / activate /
// deactivate are not real-time: they run on the engine's front-end thread, activate before the
// engine's threads start, deactivate after they stopped.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "common/camera_frame.hpp"
#include "common/cia402.hpp"
#include "io/log/throw_log.hpp"
#include "runtime/catch_stages.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/rt/executor.hpp"

namespace dartcatch::runtime {

/// The lifecycle of a hardware part (ros2_control `SystemInterface`, without error returns:
/// configure throws std::runtime_error with the reason, e.g. "no NatNet server answered").
class HardwareComponent {
 public:
  virtual ~HardwareComponent() = default;
  /// unconfigured → inactive: open what the part needs (sockets, a handshake). Not real-time.
  virtual void configure() {}
  /// inactive → active: start delivering (a receiver thread). Not real-time. Idempotent.
  virtual void activate() {}
  /// active → inactive: stop delivering (join the receiver). Not real-time. Idempotent.
  virtual void deactivate() {}
  /// One line for EngineInfo::description ("cameras 127.0.0.1:1510 (unicast)").
  [[nodiscard]] virtual std::string describe() const = 0;
};

/// The engine's clock.
class EngineClock {
 public:
  virtual ~EngineClock() = default;
  /// Engine time of the cycle about to run [s]. Real-time safe.
  [[nodiscard]] virtual double time() const = 0;
};

/// The drives: read at the start of a control cycle, written at its end.
class DriveInterface : public HardwareComponent {
 public:
  /// The drives' newest feedback; `fresh` = new data arrived since the last cycle, `link_ok` =
  /// the bus has not timed out. Real-time safe.
  [[nodiscard]] virtual const cia402::TxArray& read(bool& fresh, bool& link_ok) = 0;
  /// This cycle's process data for the drives; the cycle ends here. Real-time safe.
  virtual void write(const cia402::RxArray& rx) = 0;
};

/// Camera frames for the tracking thread.
class CameraSource : public HardwareComponent {
 public:
  /// Tracking thread: the next camera frame that has arrived, on the engine clock, and the
  /// CLOCK_MONOTONIC time it reached the engine [ns] (the latency's start); false if none.
  /// Real-time safe.
  [[nodiscard]] virtual bool poll_frame(CameraFrame& out, std::int64_t& handed_ns) = 0;
  /// Camera frames arrive (no stream timeout). Any thread; real-time safe.
  [[nodiscard]] virtual bool link_ok() const = 0;
  /// Frames that reached the source but never the tracking thread, since activate(): its
  /// hand-over ring was full (the NatNet receiver's, the simulated cameras'), or, simulated,
  /// lost in flight (SimWorld::frames_dropped). For the snapshot. Any thread; real-time safe.
  [[nodiscard]] virtual std::uint64_t frames_dropped() const = 0;
  /// The engine, before activate(): the tracking thread, woken by frame_handed().
  void set_frame_wake(EventThread* wake) { frame_wake_ = wake; }

 protected:
  /// After a frame was queued for poll_frame() (any thread): wakes the tracking thread at once.
  /// Real-time safe (EventThread::notify: wait-free).
  void frame_handed() const noexcept {
    if (frame_wake_ != nullptr) frame_wake_->notify();
  }

 private:
  EventThread* frame_wake_ = nullptr;
};

/// How a throw ended, as the simulated player knows it (ground truth).
struct BackendOutcome {
  bool known = false;  ///< false: nobody knows (robot): the engine estimates
  bool armed = false;  ///< the throw started while the board was armed (it tried to catch)
  model::TargetArea target{model::Ring::kTriple, 20};  ///< what the player aimed at
  bool impacted = false;                               ///< the dart reached the board
  model::TargetArea area{model::Ring::kMiss, 0};
  Vec2 impact_board = Vec2::Zero();                                ///< [m]
  double impact_time = 0.0;                                        ///< engine time [s]
  double release_time = std::numeric_limits<double>::quiet_NaN();  ///< engine time [s]
};

/// The simulated player after a control cycle.
struct PlayerStatus {
  bool idle = true;             ///< no dart in the player's hand, in flight or in the board
  bool throw_finished = false;  ///< a throw ended in this cycle: outcome() has its result
};

/// The simulated thrower.
class SimulatedPlayer {
 public:
  virtual ~SimulatedPlayer() = default;
  /// Throws at `aim`; `state`: the catch state. Real-time safe; `why` points to a static text.
  virtual CommandResult::Kind throw_now(CatchState state, const model::TargetArea& aim,
                                        const char** why) = 0;
  /// Once per cycle after the controller ran: the player's bookkeeping (pulls the dart out of
  /// the board …). Real-time safe.
  virtual PlayerStatus after_cycle(const ControlRecord& rec) = 0;
  /// How the current throw ended. Real-time safe.
  [[nodiscard]] virtual BackendOutcome outcome() const = 0;
  /// The darts stay in the board for `n` throws (1–3), then the player pulls them
  /// (Engine::set_darts_per_turn). Real-time safe.
  virtual void set_darts_per_turn(int n) = 0;
  [[nodiscard]] virtual int darts_per_turn() const = 0;
  /// Pulls the darts out of the board now; refused (`why`, a static text) while a dart is in
  /// the hand or in the air. Real-time safe.
  virtual CommandResult::Kind pull_darts(const char** why) = 0;
  /// Not real-time: the thrower profile; only while the engine's threads are paused.
  virtual CommandResult set_profile(const std::string& profile) = 0;
  [[nodiscard]] virtual std::vector<std::string> profiles() const = 0;  ///< any thread
  /// The thrower profile of the throws (log header). Real-time safe.
  [[nodiscard]] virtual const char* profile() const = 0;
};

/// The simulated world's ground truth, for snapshots and logs.
class SimulationTruth {
 public:
  virtual ~SimulationTruth() = default;
  /// Real-time safe.
  virtual void fill_truth(Snapshot& s) const = 0;
  virtual void fill_truth(io::CycleSample& c) const = 0;
  virtual void fill_truth(io::FrameSample& f) const = 0;
  [[nodiscard]] virtual double frame_displacement() const = 0;
  /// Not real-time: the world at rest at `home` (the engine's construction).
  virtual void reset(const Pose& home) = 0;
};

/// The parts of one engine. clock, drives and cameras are always there; player and truth only
/// in simulation.
struct EngineHardware {
  bool simulated = false;
  std::unique_ptr<EngineClock> clock;
  std::unique_ptr<DriveInterface> drives;
  std::unique_ptr<CameraSource> cameras;
  std::unique_ptr<SimulatedPlayer> player;  ///< null on a robot (a person throws)
  std::unique_ptr<SimulationTruth> truth;   ///< null on a robot
};

/// The embedded simulator's parts over one simulated world (simulated_engine.cpp): simulated
/// drives through sim::InProcessDriveBus, simulated cameras, the player, the truth. Throws
/// std::invalid_argument (unknown profile, unrealisable home pose).
[[nodiscard]] EngineHardware make_simulated_hardware(const config::Config& config,
                                                     const SimulatedEngineOptions& options);
/// A robot's parts (robot_engine.cpp), configured: the UDP drive bus and the NatNet cameras
/// (handshake done); no player, no truth. Throws std::invalid_argument (a bad endpoint) or
/// std::runtime_error (a socket, no camera server answering).
[[nodiscard]] EngineHardware make_robot_hardware(const config::Config& config,
                                                 const RobotEngineOptions& options);

}  // namespace dartcatch::runtime

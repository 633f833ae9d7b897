#pragma once
// The clock-paced engine behind engine_api.hpp, shared by the embedded simulator and the robot
// engine: what differs between them — where drive feedback and camera frames come from, and
// what is known as ground truth — sits behind PacedBackend.
//
//   control thread (PeriodicThread, 8 kHz, realtime.yaml `control`):
//     operator commands (SPSC ring) → state machine; backend.feedback() → control stage (newest
//     tracking message from the mailbox) → backend.command(rx); tracked frames (SPSC ring from
//     the tracking thread) → flight recorder; snapshots (mailbox) and telemetry (SPSC ring) out.
//   tracking thread (EventThread, realtime.yaml `tracking`): woken by the backend the moment it
//     hands a camera frame over (set_frame_wake; wait-free futex wake, no polling hop), drains
//     backend.poll_frame(): tracking stage per frame → tracking message (mailbox) + frame record
//     (ring).
//
// Nothing in the control cycle allocates, locks or blocks: commands arrive through a ring whose
// producer side (the front end) is serialised by a mutex, their results go back through
// atomics, and the flight recorder's rings have one producer — the control thread (frames reach
// it from the tracking thread through a ring of their own). Changes that must allocate (tuning,
// thrower profile) are applied in a safe state by pausing both threads (docs/runtime.md).
//
// A throw file spans one armed episode: from the arm command (the state machine resets the
// tracker there; only frames processed after that reset are written, so that `dartcatch-cli
// replay` reproduces the file bit for bit) to the return home, a fault, or a disarm.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "io/log/throw_log.hpp"
#include "runtime/catch_stages.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/rt/executor.hpp"

namespace dartcatch::runtime {

/// How a throw ended, as the backend knows it (simulation: ground truth).
struct BackendOutcome {
  bool known = false;  ///< false: the backend knows nothing (robot): the engine estimates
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

/// What a PacedEngine runs against. Every function is called on the control thread unless its
/// comment says otherwise, and those marked real-time safe must not allocate, lock or block.
class PacedBackend {
 public:
  virtual ~PacedBackend() = default;

  [[nodiscard]] virtual EngineInfo info() const = 0;  ///< any thread (immutable)
  /// Not real-time: called before the engine's threads start / after they stopped (the robot
  /// starts and stops its camera receiver thread here).
  virtual void start() {}
  virtual void stop() {}
  /// Engine time of the cycle about to run [s]. Real-time safe.
  [[nodiscard]] virtual double time() const = 0;
  /// The drives' newest feedback; `fresh` = new data arrived since the last cycle, `link_ok` =
  /// the bus has not timed out. Real-time safe.
  [[nodiscard]] virtual const cia402::TxArray& feedback(bool& fresh, bool& link_ok) = 0;
  /// This cycle's process data for the drives; the cycle ends here. Real-time safe.
  virtual void command(const cia402::RxArray& rx) = 0;
  /// Tracking thread: the next camera frame that has arrived, on the engine clock, and the
  /// CLOCK_MONOTONIC time it reached the engine [ns] (the latency's start); false if none.
  /// Real-time safe.
  [[nodiscard]] virtual bool poll_frame(CameraFrame& out, std::int64_t& handed_ns) = 0;
  /// The engine, before start(): the tracking thread, woken by frame_handed().
  void set_frame_wake(EventThread* wake) { frame_wake_ = wake; }
  /// Camera frames arrive (no stream timeout). Real-time safe.
  [[nodiscard]] virtual bool camera_link_ok() const = 0;

  /// Ground truth for snapshots and logs (simulation); nothing on a robot. Real-time safe.
  virtual void fill_truth(Snapshot& s) const = 0;
  virtual void fill_truth(io::CycleSample& c) const = 0;
  virtual void fill_truth(io::FrameSample& f) const = 0;
  [[nodiscard]] virtual double frame_displacement() const = 0;

  /// The simulated player throws at `aim` (refused with the reason on a robot). `state`: the
  /// catch state. Real-time safe; `why` points to a static text.
  virtual CommandResult::Kind throw_now(CatchState state, const model::TargetArea& aim,
                                        const char** why) = 0;
  /// Once per cycle after the controller ran: the simulated player's bookkeeping (pulls the
  /// dart out of the board …). Real-time safe.
  virtual PlayerStatus after_cycle(const ControlRecord& rec) = 0;
  /// How the current throw ended, if the backend knows (simulation). Real-time safe.
  [[nodiscard]] virtual BackendOutcome outcome() const = 0;
  /// Not real-time: the thrower profile (refused on a robot); only while the threads are paused.
  virtual CommandResult set_profile(const std::string& profile) = 0;
  [[nodiscard]] virtual std::vector<std::string> profiles() const = 0;  ///< any thread
  /// Not real-time: resets the world to rest at `home` (the engine's construction).
  virtual void reset(const Pose& home) = 0;
  /// The thrower profile of the throws (log header); "" on a robot. Real-time safe.
  [[nodiscard]] virtual const char* profile() const = 0;

 protected:
  /// After a frame was queued for poll_frame() (any thread): wakes the tracking thread at once.
  /// Real-time safe (EventThread::notify).
  void frame_handed() const noexcept {
    if (frame_wake_ != nullptr) frame_wake_->notify();
  }

 private:
  EventThread* frame_wake_ = nullptr;
};

struct PacedEngineOptions {
  std::uint64_t seed = 1;          ///< throw seeds (simulation)
  bool auto_enable = true;         ///< enable the drives at start
  bool auto_throw = false;         ///< simulation: a throw every auto_throw_period while armed
  double auto_throw_period = 4.0;  ///< [s]
  std::string log_folder;          ///< flight recorder folder ("" = no logs)
  io::ConfigTexts config_texts;    ///< written into every throw file (log_folder set)
};

/// The engine: both threads, the state machine, the flight recorder. Owns the backend.
[[nodiscard]] std::unique_ptr<Engine> make_paced_engine(const config::Config& config,
                                                        std::unique_ptr<PacedBackend> backend,
                                                        const PacedEngineOptions& options);

}  // namespace dartcatch::runtime

#pragma once
// The clock-paced engine behind engine_api.hpp, shared by the embedded simulator and the robot
// engine: what differs between them — where drive feedback and camera frames come from, and
// what is known as ground truth — sits in the parts of EngineHardware (hardware.hpp).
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
#include <memory>
#include <string>
#include <vector>

#include "io/log/throw_log.hpp"
#include "runtime/catch_stages.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/hardware.hpp"
#include "runtime/rt/executor.hpp"

namespace dartcatch::runtime {

/// The engine's view of its hardware (hardware.hpp): the parts of EngineHardware behind the
/// calls the engine makes. Where a robot has no part (player, truth), the call does what a
/// robot does: nothing, no truth, a refusal with the reason. Threads and real-time safety as
/// documented on the parts.
class PacedBackend {
 public:
  explicit PacedBackend(EngineHardware parts);
  ~PacedBackend() { stop(); }
  PacedBackend(const PacedBackend&) = delete;
  PacedBackend& operator=(const PacedBackend&) = delete;

  [[nodiscard]] EngineInfo info() const { return info_; }  ///< any thread (immutable)
  /// The tracking thread the cameras wake (before start()).
  void set_frame_wake(EventThread* wake) { hw_.cameras->set_frame_wake(wake); }
  /// activate(): before the engine's threads start; deactivate(): after they stopped.
  void start();
  void stop();

  [[nodiscard]] double time() const { return hw_.clock->time(); }
  [[nodiscard]] const cia402::TxArray& feedback(bool& fresh, bool& link_ok) {
    return hw_.drives->read(fresh, link_ok);
  }
  void command(const cia402::RxArray& rx) { hw_.drives->write(rx); }
  [[nodiscard]] bool poll_frame(CameraFrame& out, std::int64_t& handed_ns) {
    return hw_.cameras->poll_frame(out, handed_ns);
  }
  [[nodiscard]] bool camera_link_ok() const { return hw_.cameras->link_ok(); }

  void fill_truth(Snapshot& s) const {
    if (hw_.truth) hw_.truth->fill_truth(s);
  }
  void fill_truth(io::CycleSample& c) const {
    if (hw_.truth) hw_.truth->fill_truth(c);
  }
  void fill_truth(io::FrameSample& f) const {
    if (hw_.truth) hw_.truth->fill_truth(f);
  }
  [[nodiscard]] double frame_displacement() const {
    return hw_.truth ? hw_.truth->frame_displacement() : 0.0;
  }
  void reset(const Pose& home) {
    if (hw_.truth) hw_.truth->reset(home);
  }

  CommandResult::Kind throw_now(CatchState state, const model::TargetArea& aim, const char** why);
  PlayerStatus after_cycle(const ControlRecord& rec) {
    return hw_.player ? hw_.player->after_cycle(rec) : PlayerStatus{};
  }
  [[nodiscard]] BackendOutcome outcome() const {
    return hw_.player ? hw_.player->outcome() : BackendOutcome{};
  }
  CommandResult set_profile(const std::string& profile);
  [[nodiscard]] std::vector<std::string> profiles() const {
    return hw_.player ? hw_.player->profiles() : std::vector<std::string>{};
  }
  [[nodiscard]] const char* profile() const { return hw_.player ? hw_.player->profile() : ""; }

 private:
  EngineHardware hw_;
  EngineInfo info_;
  bool active_ = false;
};

struct PacedEngineOptions {
  std::uint64_t seed = 1;          ///< throw seeds (simulation)
  bool auto_enable = true;         ///< enable the drives at start
  bool auto_throw = false;         ///< simulation: a throw every auto_throw_period while armed
  double auto_throw_period = 4.0;  ///< [s]
  std::string log_folder;          ///< flight recorder folder ("" = no logs)
  io::ConfigTexts config_texts;    ///< written into every throw file (log_folder set)
};

/// The engine: both threads, the state machine, the flight recorder, over `hardware` (its
/// parts configured already: make_engine). Owns the parts.
[[nodiscard]] std::unique_ptr<Engine> make_paced_engine(const config::Config& config,
                                                        EngineHardware hardware,
                                                        const PacedEngineOptions& options);

}  // namespace dartcatch::runtime

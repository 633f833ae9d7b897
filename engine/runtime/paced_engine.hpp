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
// Nothing in the control cycle allocates, locks or blocks. Its parts, each in its own file:
//   - commands (command_channel.hpp): a ring whose producer side is serialised by a mutex; the
//     front end sleeps on a futex until the control thread has answered;
//   - live tuning (tuning_handover.hpp): prepared off the real-time threads, handed over
//     through atomic slots in a safe state; only the simulated thrower profile pauses both
//     threads (docs/runtime.md);
//   - throw files (episode_recorder.hpp, the lockstep loop's too): the flight recorder's rings
//     have one producer, the control thread (frames reach it from the tracking thread through
//     a ring of their own);
//   - the front end's view: snapshot_fill.hpp (catch core), throw_score.hpp (results),
//     engine_health.hpp (rates, latencies); paced_backend.hpp: the hardware parts.
//
// A throw file spans one armed episode: from the arm command (the state machine resets the
// tracker there; only frames processed after that reset are written, so that `dartcatch-cli
// replay` reproduces the file bit for bit) to the return home, a fault, or a disarm.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/config_texts.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/hardware.hpp"

namespace dartcatch::runtime {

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

#pragma once
// The engine of the clock-paced commands (`realtime`, `console`): the one the configuration
// names (drives.yaml bus.backend, runtime.yaml camera.source; the embedded simulator as
// shipped), the robot's parts with --camera / --drives. One set of options and one function that
// builds the engine from them, so that both commands connect the same way.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "config/config.hpp"
#include "model/dartboard.hpp"
#include "runtime/engine_api.hpp"

namespace dartcatch::cli {

struct EngineChoice {
  std::uint64_t seed = 1;           ///< simulator: seed
  std::string profile = "amateur";  ///< simulator: thrower profile (thrower.yaml)
  std::string world = "nominal";    ///< simulator: world, a name of resources/worlds or a file
  int darts_per_turn = 1;           ///< simulator: darts the player leaves in the board (1–3)
  std::string camera;               ///< robot: NatNet server IPv4[:PORT]
  std::string multicast;            ///< robot: camera frames from this multicast group
  std::string drives;               ///< robot: UDP drive-bus peer IPv4[:PORT]
  std::string log;                  ///< flight recorder folder ("" = no logs)
  /// With --camera or --drives the engine drives an external robot; nobody is simulated.
  [[nodiscard]] bool robot() const { return !camera.empty() || !drives.empty(); }
};

/// Adds --seed, --profile, --world, --darts-per-turn, --camera, --multicast, --drives and --log
/// to `cmd`.
void add_engine_options(CLI::App* cmd, EngineChoice& choice);
/// Adds --world NAME|FILE (the simulated world, sim::load_world; default nominal) to `cmd`.
void add_world_option(CLI::App* cmd, std::string& world);

/// "" if `profile` names a thrower profile of `cfg`, else the message naming the allowed ones.
[[nodiscard]] std::string profile_error(const std::string& profile, const config::Config& cfg);

/// The --target and --profile of the simulated throws (simulate, realtime, envelope): the area,
/// or nullopt with *error naming what is allowed.
[[nodiscard]] std::optional<model::TargetArea> target_and_profile(const std::string& target,
                                                                  const std::string& profile,
                                                                  const config::Config& cfg,
                                                                  std::string* error);

/// The progress of a lockstep run for runtime::run_monte_carlo: a bar on stderr if stderr is a
/// terminal, else nothing.
[[nodiscard]] std::function<void(int, int)> terminal_progress();

/// The engine the configuration names, or the robot's if `choice` names its endpoints; not
/// started. `auto_enable`: the engine
/// enables the drives at start. Throws std::runtime_error (unknown profile, sockets, no camera
/// server) with the reason.
[[nodiscard]] std::unique_ptr<runtime::Engine> make_engine(const EngineChoice& choice,
                                                           const config::LoadedConfig& loaded,
                                                           bool auto_enable);

/// make_engine() for command `command`, which starts its session log first (console at
/// `log_level`, --log DIR/session.log): on failure logs the error ("COMMAND: reason" on stderr)
/// and throws CLI::RuntimeError(2); else logs the engine's description ("COMMAND: …").
[[nodiscard]] std::unique_ptr<runtime::Engine> make_engine_or_fail(
    const char* command, const EngineChoice& choice, const config::LoadedConfig& loaded,
    bool auto_enable, const std::string& log_level);

/// The snapshot's fault text ("" if none), read up to its array's end even without a NUL.
[[nodiscard]] std::string reason_text(const runtime::Snapshot& s);

}  // namespace dartcatch::cli

// The engine of `realtime` and `console` (engine_setup.hpp).

#include "cli/engine_setup.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>

#include "common/session_log.hpp"
#include "sim/thrower.hpp"

namespace dartcatch::cli {

void add_world_option(CLI::App* cmd, std::string& world) {
  cmd->add_option("--world", world,
                  "simulated world: nominal, typical_lab, rough_lab (resources/worlds) or a world "
                  "file; the engine keeps its configuration (docs/simulator.md \"Worlds\")")
      ->capture_default_str();
}

void add_engine_options(CLI::App* cmd, EngineChoice& choice) {
  cmd->add_option("--seed", choice.seed, "seed of the simulator")->capture_default_str();
  cmd->add_option("--profile", choice.profile, "thrower profile of the simulator")
      ->capture_default_str();
  add_world_option(cmd, choice.world);
  cmd->add_option("--darts-per-turn", choice.darts_per_turn,
                  "simulator: the player throws this many darts (1-3) before pulling them out of "
                  "the board (the console's `pull` pulls them at once)")
      ->capture_default_str()
      ->check(CLI::Range(1, 3));
  cmd->add_option("--camera", choice.camera,
                  "robot: NatNet camera server IPv4[:PORT] (Motive, dartcatch-sim); with --camera "
                  "or --drives the engine drives an external robot and nobody is simulated");
  cmd->add_option("--multicast", choice.multicast,
                  "robot: camera frames from this multicast group");
  cmd->add_option("--drives", choice.drives, "robot: UDP drive-bus peer IPv4[:PORT]");
  cmd->add_option("--log", choice.log, "flight recorder folder: one HDF5 file per armed throw");
}

std::string profile_error(const std::string& profile, const config::Config& cfg) {
  if (cfg.thrower_sim.find(profile) != nullptr) return "";
  std::string names;
  for (const std::string& n : sim::SimulatedThrower::profile_names(cfg.thrower_sim)) {
    names += (names.empty() ? "" : ", ") + n;
  }
  return "unknown profile '" + profile + "': one of " + names;
}

std::optional<model::TargetArea> target_and_profile(const std::string& target,
                                                    const std::string& profile,
                                                    const config::Config& cfg, std::string* error) {
  const std::optional<model::TargetArea> area = model::parse_target(target);
  if (!area) {
    *error = "unknown target '" + target + "': use T1…T20, D1…D20, S1…S20, SO1…SO20, OB or BULL";
    return std::nullopt;
  }
  if (std::string e = profile_error(profile, cfg); !e.empty()) {
    *error = std::move(e);
    return std::nullopt;
  }
  return area;
}

std::function<void(int, int)> terminal_progress() {
  if (::isatty(STDERR_FILENO) == 0) return {};
  return [](int done, int total) {
    const int width = 40, filled = done * width / total;
    std::fprintf(stderr, "\r[%.*s%*s] %d/%d", filled, "########################################",
                 width - filled, "", done, total);
    if (done == total) std::fprintf(stderr, "\n");
  };
}

std::unique_ptr<runtime::Engine> make_engine(const EngineChoice& choice,
                                             const config::LoadedConfig& loaded, bool auto_enable) {
  // The configuration picks the hardware (drives.yaml bus.backend, runtime.yaml camera.source);
  // --camera / --drives name a robot's endpoints and so pick the robot's parts.
  config::Config cfg = loaded.config;
  if (choice.robot()) {
    cfg.drive_bus.backend = io::DriveBusBackend::kUdp;
    cfg.runtime.camera_source = runtime::CameraSourceKind::kNatNet;
  }
  const bool simulated = cfg.runtime.camera_source == runtime::CameraSourceKind::kSimulated;
  if (!simulated && choice.darts_per_turn != 1) {
    throw std::runtime_error(
        "--darts-per-turn: the simulated player's; on a robot a person throws");
  }
  if (!simulated && choice.world != "nominal") {
    throw std::runtime_error("--world " + choice.world +
                             ": a simulated world needs the embedded simulator, not a robot");
  }
  if (simulated) {
    if (const std::string e = profile_error(choice.profile, cfg); !e.empty()) {
      throw std::runtime_error(e);
    }
  }
  runtime::EngineOptions o;
  o.seed = choice.seed;
  o.profile = choice.profile;
  o.world = choice.world;
  o.darts_per_turn = choice.darts_per_turn;
  o.camera_server = choice.camera;
  o.camera_multicast = choice.multicast;
  o.drive_peer = choice.drives;
  o.auto_enable = auto_enable;
  o.log_folder = choice.log;
  o.config_texts = loaded.texts;
  return runtime::make_engine(cfg, o);
}

std::unique_ptr<runtime::Engine> make_engine_or_fail(const char* command,
                                                     const EngineChoice& choice,
                                                     const config::LoadedConfig& loaded,
                                                     bool auto_enable,
                                                     const std::string& log_level) {
  std::unique_ptr<runtime::Engine> engine;
  try {
    const std::filesystem::path file =
        start_session_log(command, choice.log, parse_log_level(log_level));
    if (!file.empty()) spdlog::debug("session log {}", file.string());
    engine = make_engine(choice, loaded, auto_enable);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    throw CLI::RuntimeError(2);
  }
  spdlog::info("{}", engine->info().description);
  return engine;
}

std::string reason_text(const runtime::Snapshot& s) {
  return {s.reason.data(), strnlen(s.reason.data(), s.reason.size())};
}

}  // namespace dartcatch::cli

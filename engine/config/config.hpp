#pragma once
// The whole configuration: one validated, immutable value built from the YAML files in a folder
// (default resources/config/). Each layer owns its parameter struct and parser; this file only
// gathers them. Documented key by key in docs/configuration.md.

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "control/controller_params.hpp"
#include "control/force_distribution_params.hpp"
#include "io/config_texts.hpp"
#include "io/drive_bus/drive_bus_params.hpp"
#include "io/log/recorder_params.hpp"
#include "io/natnet/natnet_params.hpp"
#include "io/natnet/server.hpp"
#include "model/dart_model.hpp"
#include "model/dartboard.hpp"
#include "model/robot_params.hpp"
#include "motion/shaper_params.hpp"
#include "motion/trajectory.hpp"
#include "runtime/rt/realtime_params.hpp"
#include "runtime/runtime_params.hpp"
#include "sim/camera_params.hpp"
#include "sim/drive_params.hpp"
#include "sim/sim_params.hpp"
#include "sim/synthetic_throw_params.hpp"
#include "sim/thrower_params.hpp"
#include "tracking/impact_predictor.hpp"
#include "tracking/observer_params.hpp"
#include "tracking/rotation_planner.hpp"

namespace dartcatch::config {

struct Config {
  model::RobotParams robot;                             ///< robot.yaml
  control::ControllerParams controller;                 ///< controller.yaml
  sim::SimParams simulator;                             ///< simulator.yaml
  motion::ShaperParams shaper;                          ///< shaper.yaml
  motion::MotionParams motion;                          ///< motion.yaml (OTG limits, jerk filter)
  control::ForceDistributionParams force_distribution;  ///< force_distribution.yaml
  model::DartParams dart;                               ///< dart.yaml
  model::BoardParams board;                             ///< board.yaml
  tracking::ObserverParams observer;                    ///< observer.yaml
  sim::CameraParams camera;                             ///< camera.yaml
  sim::ThrowerParams thrower;                ///< thrower.yaml, profile "amateur" (ThrowGenerator)
  sim::ThrowerSimParams thrower_sim;         ///< thrower.yaml: profiles + true dart (simulator)
  tracking::ImpactPredictorParams impact;    ///< prediction.yaml, impact (+ observer gates)
  tracking::RotationPlannerParams rotation;  ///< prediction.yaml, rotation
  io::natnet::NatNetParams natnet;           ///< natnet.yaml (NatNet client, docs/natnet.md)
  runtime::CatchParams runtime;              ///< runtime.yaml (catch state machine, watchdogs)
  io::natnet::NatNetServerParams natnet_server;  ///< natnet_server.yaml (simulator's Motive)
  runtime::RealtimeParams realtime;  ///< realtime.yaml (thread priorities, CPUs, overruns)
  sim::DriveParams drives;           ///< drives.yaml, drive (simulated CiA 402 drives)
  io::DriveBusParams drive_bus;      ///< drives.yaml, bus (docs/drive-bus.md)
  io::RecorderParams recorder;       ///< recorder.yaml (flight recorder, docs/log-format.md)
};

using io::ConfigTexts;  ///< io/config_texts.hpp

/// The folder shipped with the sources (resources/config).
[[nodiscard]] std::filesystem::path default_config_dir();

/// Loads and validates every file of `dir`. Throws ConfigError with file, key and range.
/// Checks between files (issue 14, item 8; docs/configuration.md "Checks between files"):
/// runtime.yaml `watchdog.drive_timeout_cycles` < drives.yaml `drive.watchdog_cycles`, and
/// runtime.yaml `watchdog.camera_timeout` < shortest_flight(). Throws ConfigError naming both
/// files and keys with their values. Called by every load_config*; call it again after a live
/// change of any of these keys.
void check_config_consistency(const Config& c, const std::string& runtime_file = "runtime.yaml",
                              const std::string& drives_file = "drives.yaml",
                              const std::string& thrower_file = "thrower.yaml",
                              const std::string& board_file = "board.yaml");
/// A lower bound of the flight time of every thrower.yaml profile [s]: (release z min − board
/// surface_z) / release speed max; `profile` gets the name of the fastest profile.
[[nodiscard]] double shortest_flight(const Config& c, std::string* profile = nullptr);

[[nodiscard]] Config load_config(const std::filesystem::path& dir = default_config_dir());

struct LoadedConfig {
  Config config;
  ConfigTexts texts;  ///< the text of every file load_config read
};
/// load_config() that also keeps the text of every file it read (flight recorder, replay).
[[nodiscard]] LoadedConfig load_config_with_texts(
    const std::filesystem::path& dir = default_config_dir());
/// Builds and validates a Config from texts (a throw log's /config, `--set` overrides applied).
/// `origin` prefixes the file names in messages ("throw_0007.h5:/config/"). A missing file is a
/// ConfigError naming it.
[[nodiscard]] Config load_config_from_texts(const ConfigTexts& texts,
                                            const std::string& origin = "");

/// Adds to `logged` what `defaults` has and it lacks: a whole file, or a map key (recursively
/// into the maps both have); keeps every value `logged` has (sequences whole). Returns what it
/// added ("dart.yaml", "thrower.yaml turn", "dart.yaml body"). config_override.cpp.
std::vector<std::string> complete_config_texts(ConfigTexts& logged, const ConfigTexts& defaults);

/// A throw log's configuration (its /config texts), as load_logged_config rebuilt it.
struct LoggedConfig {
  Config config;
  ConfigTexts texts;                   ///< the texts `config` was parsed from
  std::vector<std::string> completed;  ///< keys taken from the shipped defaults (none: as logged)
  /// "" when complete as logged, else a sentence naming the completed keys (for the operator).
  [[nodiscard]] std::string note() const;
};

/// The configuration a throw log was made with: its texts as logged when they parse; a log
/// written before keys were added (a new required section) fails that, and is then completed
/// from the shipped files of `defaults_dir` (complete_config_texts) and parsed again — its own
/// values kept, the keys it predates named in `completed`. Throws ConfigError with the logged
/// texts' error when completing adds nothing or does not help. config_override.cpp.
[[nodiscard]] LoggedConfig load_logged_config(
    const ConfigTexts& logged, const std::string& origin,
    const std::filesystem::path& defaults_dir = default_config_dir());

/// Applies one override `<file>.<key path>=<value>` to the texts before parsing, e.g.
/// "motion.v_max=2.0", "prediction.rotation.k_phi=0", "camera.noise.0=1e-4" (sequence index).
/// The value is YAML ("2.0", "[0, 1, 2]", "true", "name"). Throws ConfigError for a malformed
/// assignment, an unknown file, or an unknown key (listing the valid keys of that file); a value
/// out of range is found later by the parser (load_config_from_texts). config_override.cpp.
void apply_override(ConfigTexts& texts, std::string_view assignment);
/// Every leaf key path of one YAML text ("v_max", "jerk_filter.enabled", "offset.0", …).
[[nodiscard]] std::vector<std::string> config_keys(const std::string& yaml);

}  // namespace dartcatch::config

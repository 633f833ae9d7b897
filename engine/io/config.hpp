#pragma once
// The whole configuration: one validated, immutable value built from the YAML files in a folder
// (default resources/config/). Each layer owns its parameter struct and parser; this file only
// gathers them. Documented key by key in docs/configuration.md.

#include <filesystem>
#include <string>

#include "control/controller_params.hpp"
#include "control/force_distribution_params.hpp"
#include "io/drive_bus/drive_bus_params.hpp"
#include "io/natnet/natnet_params.hpp"
#include "runtime/rt/realtime_params.hpp"
#include "model/dart_model.hpp"
#include "model/dartboard.hpp"
#include "model/robot_params.hpp"
#include "sim/drive_params.hpp"
#include "sim/sim_params.hpp"
#include "motion/shaper_params.hpp"
#include "motion/trajectory.hpp"
#include "tracking/camera_params.hpp"
#include "tracking/impact_predictor.hpp"
#include "tracking/observer_params.hpp"
#include "tracking/rotation_planner.hpp"
#include "tracking/synthetic_throw_params.hpp"

namespace dartcatch::io {

struct Config {
  model::RobotParams robot;             ///< robot.yaml
  control::ControllerParams controller;  ///< controller.yaml
  sim::SimParams simulator;              ///< simulator.yaml
  motion::ShaperParams shaper;           ///< shaper.yaml
  motion::MotionParams motion;           ///< motion.yaml (OTG limits, jerk filter)
  control::ForceDistributionParams force_distribution;  ///< force_distribution.yaml
  model::DartParams dart;                ///< dart.yaml
  model::BoardParams board;              ///< board.yaml
  tracking::ObserverParams observer;     ///< observer.yaml
  tracking::CameraParams camera;         ///< camera.yaml
  tracking::ThrowerParams thrower;       ///< thrower.yaml
  tracking::ImpactPredictorParams impact;  ///< prediction.yaml, impact (+ observer gates)
  tracking::RotationPlannerParams rotation;  ///< prediction.yaml, rotation
  io::natnet::NatNetParams natnet;          ///< natnet.yaml (NatNet client, docs/natnet.md)
  runtime::RealtimeParams realtime;         ///< realtime.yaml (thread priorities, CPUs, overruns)
  sim::DriveParams drives;                  ///< drives.yaml, drive (simulated CiA 402 drives)
  io::DriveBusParams drive_bus;             ///< drives.yaml, bus (docs/drive-bus.md)
};

/// The folder shipped with the sources (resources/config).
[[nodiscard]] std::filesystem::path default_config_dir();

/// Loads and validates every file of `dir`. Throws ConfigError with file, key and range.
[[nodiscard]] Config load_config(const std::filesystem::path& dir = default_config_dir());

}  // namespace dartcatch::io

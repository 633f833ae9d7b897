#pragma once
// Parameters of the catch state machine and its watchdogs (resources/config/runtime.yaml,
// documented in docs/configuration.md and docs/runtime.md). They belong to the runtime layer
// (namespace dartcatch::runtime) but live here because io::Config gathers every layer's
// parameters and the runtime layer sits above io.

#include "common/config_node.hpp"
#include "common/types.hpp"

namespace dartcatch::runtime {

struct WatchdogParams {
  double camera_timeout;         ///< no camera frame this long while armed/tracking/catching [s]
  int drive_timeout_cycles;      ///< control cycles without valid drive process data → fault
  int max_consecutive_overruns;  ///< control overruns in a row → fault
  double enable_timeout;         ///< drives must reach operation enabled within this [s]
};

struct CatchParams {
  Pose home;                       ///< board home pose [m, m, rad]
  double hold_time;                ///< board holds its pose this long after the impact [s]
  double impact_timeout;           ///< no impact this long after the last predicted impact time:
                                   ///< the throw is over (missed the board, lost dart) [s]
  double lost_dart_timeout;        ///< tracking → armed when no dart is tracked this long [s]
  double settle_tolerance;        ///< board at rest: shaped set-point within this of its value at
                                  ///< the impact from then on [m] (catch timing reports)
  double settle_angle_tolerance;  ///< … and within this angle [rad]
  double home_tolerance;           ///< returning → ready once x̂ is this close to home [m]
  WatchdogParams watchdog;
  double snapshot_rate;   ///< snapshots published for the front end [Hz]
  double telemetry_rate;  ///< decimated telemetry samples [Hz]
};

/// Reads resources/config/runtime.yaml; throws ConfigError naming file, key and range.
CatchParams parse_catch_params(const ConfigNode& node);

}  // namespace dartcatch::runtime

#pragma once
// Parameters of the catch state machine and its watchdogs (resources/config/runtime.yaml,
// documented in docs/configuration.md and docs/runtime.md). They belong to the runtime layer
// (namespace dartcatch::runtime) but live here because config::Config gathers every layer's
// parameters and the runtime layer sits above io.

#include <cstdint>
#include <optional>

#include "common/config_node.hpp"
#include "common/types.hpp"

namespace dartcatch::runtime {

struct WatchdogParams {
  double camera_timeout;         ///< no camera frame this long while armed/tracking/catching [s]
  int drive_timeout_cycles;      ///< control cycles without valid drive process data → fault
  int max_consecutive_overruns;  ///< control overruns in a row → fault
  double enable_timeout;         ///< drives must reach operation enabled within this [s]
  /// No Engine::heartbeat() from the front end this long while armed/tracking/catching →
  /// controlled stop, fault "operator heartbeat lost" [s] (real-time engines only).
  double operator_timeout;
};

/// The category-1 stop (IEC 60204-1 §9.2.2): the controller's stop ramp brings the board to rest
/// with the cables tensioned (Sect. 3.2), then the drives are disabled and their brakes hold.
struct StopParams {
  double max_time;            ///< the drives are disabled at the latest this long after the
                              ///< stop began, at rest or not [s]
  double rest_speed;          ///< "at rest": stop ramp done and |ẋ̂, ẏ̂| below this [m/s]
  double rest_angular_speed;  ///< … and |φ̂̇| below this [rad/s]
};

/// Where the real-time engine's camera frames come from (runtime.yaml `camera.source`).
enum class CameraSourceKind : std::uint8_t {
  kSimulated,  ///< the embedded simulator's cameras (with drives.yaml bus.backend: in_process)
  kNatNet,     ///< a NatNet server (natnet.yaml: Motive, dartcatch-sim; with bus.backend: udp)
};

[[nodiscard]] const char* to_string(CameraSourceKind k);

/// The board seen by the cameras closes an outer loop around the controller (board_loop.hpp).
struct OuterLoopParams {
  bool enabled;             ///< off: the set-points go to the controller as planned
  double gain;              ///< share of the seen error taken into the offset per board fit [1]
  double still_time;        ///< the set-point at rest this long before a fit counts [s]
  double rest_distance;     ///< "at rest": x_d within this of the generator's target [m]
  double rest_angle;        ///< … and within this angle [rad]
  double max_rate;          ///< the offset (x, y) the controller sees moves at most this fast [m/s]
  double max_angular_rate;  ///< … (φ) [rad/s]
  double max_offset;        ///< |offset| (x, y) beyond this: clamped, and counted [m]
  double max_angle;         ///< |offset φ| beyond this: clamped [rad]
  double standstill_time_constant;  ///< τ of the standstill integrator [s]; 0: off
  double standstill_max;            ///< |I x, y| clamped here [m]
  double standstill_max_angle;      ///< |I φ| clamped here [rad]
};

struct CatchParams {
  Pose home;  ///< board home pose [m, m, rad]
  /// `homing.motor_angles`: what the encoders read with the board at home [rad] (a robot's
  /// absolute encoders, recorded by `calibrate`); nullopt ([]): the board stands at home when a
  /// master starts, and the encoders are read there.
  std::optional<CableVector> homing_motor_angles;
  double hold_time;               ///< board holds its pose this long after the impact [s]
  double impact_timeout;          ///< no impact this long after the last predicted impact time:
                                  ///< the throw is over (missed the board, lost dart) [s]
  double lost_dart_timeout;       ///< tracking → armed when no dart is tracked this long [s]
  double settle_tolerance;        ///< board at rest: shaped set-point within this of its value at
                                  ///< the impact from then on [m] (catch timing reports)
  double settle_angle_tolerance;  ///< … and within this angle [rad]
  double home_tolerance;          ///< returning → ready once x̂ is this close to home [m]
  WatchdogParams watchdog;
  StopParams stop;
  double snapshot_rate;            ///< snapshots published for the front end [Hz]
  double telemetry_rate;           ///< decimated telemetry samples [Hz]
  CameraSourceKind camera_source;  ///< `camera.source`
  OuterLoopParams outer_loop;      ///< `outer_loop`
};

/// Reads resources/config/runtime.yaml; throws ConfigError naming file, key and range.
CatchParams parse_catch_params(const ConfigNode& node);

}  // namespace dartcatch::runtime

// The engine's composition from the configuration (engine_api.hpp make_engine): which drives
// and which cameras the real-time engine runs against is read from drives.yaml `bus.backend`
// and runtime.yaml `camera.source`; the factories of one kind (make_simulated_engine,
// make_robot_engine) set those two keys and compose the same way.

#include <stdexcept>
#include <string>

#include "runtime/engine_api.hpp"
#include "runtime/hardware.hpp"
#include "runtime/paced_engine.hpp"

namespace dartcatch::runtime {

namespace {

PacedEngineOptions paced_options(const EngineOptions& o) {
  PacedEngineOptions p;
  p.seed = o.seed;
  p.auto_enable = o.auto_enable;
  p.auto_throw = o.auto_throw;
  p.auto_throw_period = o.auto_throw_period;
  p.log_folder = o.log_folder;
  p.config_texts = o.config_texts;
  return p;
}

/// The options both factories have.
template <class Options>
EngineOptions common_options(const Options& options) {
  EngineOptions o;
  o.auto_enable = options.auto_enable;
  o.log_folder = options.log_folder;
  o.config_texts = options.config_texts;
  return o;
}

/// `config` with the two keys that pick the hardware set.
config::Config with_hardware(config::Config config, io::DriveBusBackend drives,
                             CameraSourceKind cameras) {
  config.drive_bus.backend = drives;
  config.runtime.camera_source = cameras;
  return config;
}

}  // namespace

std::unique_ptr<Engine> make_engine(const config::Config& config, const EngineOptions& options) {
  const bool sim_drives = config.drive_bus.backend == io::DriveBusBackend::kInProcess;
  const bool sim_cameras = config.runtime.camera_source == CameraSourceKind::kSimulated;
  if (sim_drives != sim_cameras) {
    throw std::invalid_argument(
        std::string("drives.yaml bus.backend: ") + (sim_drives ? "in_process" : "udp") +
        " with runtime.yaml camera.source: " + to_string(config.runtime.camera_source) +
        ": the simulated drives and the simulated cameras share one simulated world on "
        "simulated time, so in_process goes with simulated and udp with natnet");
  }
  EngineHardware hw;
  if (sim_drives) {
    SimulatedEngineOptions so;
    so.seed = options.seed;
    so.profile = options.profile;
    so.world = options.world;
    so.darts_per_turn = options.darts_per_turn;
    hw = make_simulated_hardware(config, so);
  } else {
    RobotEngineOptions ro;
    ro.camera_server = options.camera_server;
    ro.camera_multicast = options.camera_multicast;
    ro.drive_peer = options.drive_peer;
    hw = make_robot_hardware(config, ro);
  }
  return make_paced_engine(config, std::move(hw), paced_options(options));
}

std::unique_ptr<Engine> make_simulated_engine(const config::Config& config,
                                              const SimulatedEngineOptions& options) {
  EngineOptions o = common_options(options);
  o.seed = options.seed;
  o.profile = options.profile;
  o.world = options.world;
  o.darts_per_turn = options.darts_per_turn;
  o.auto_throw = options.auto_throw;
  o.auto_throw_period = options.auto_throw_period;
  return make_engine(
      with_hardware(config, io::DriveBusBackend::kInProcess, CameraSourceKind::kSimulated), o);
}

std::unique_ptr<Engine> make_robot_engine(const config::Config& config,
                                          const RobotEngineOptions& options) {
  EngineOptions o = common_options(options);
  o.camera_server = options.camera_server;
  o.camera_multicast = options.camera_multicast;
  o.drive_peer = options.drive_peer;
  return make_engine(with_hardware(config, io::DriveBusBackend::kUdp, CameraSourceKind::kNatNet),
                     o);
}

}  // namespace dartcatch::runtime

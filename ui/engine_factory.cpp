#include "common/session_log.hpp"
#include "ui/main_window.hpp"

namespace dartcatch::ui {

EngineFactory make_engine_factory(const runtime::SimulatedEngineOptions& simulator) {
  return [simulator](const ConnectionSettings& c, const config::LoadedConfig& config) {
    std::unique_ptr<runtime::Engine> e;
    if (c.mode == ConnectionSettings::Mode::kRobot) {
      runtime::RobotEngineOptions robot = to_robot_engine(c);
      robot.log_folder = simulator.log_folder;
      robot.config_texts = config.texts;
      e = runtime::make_robot_engine(config.config, robot);
    } else {
      runtime::SimulatedEngineOptions sim = simulator;
      sim.config_texts = config.texts;
      e = runtime::make_simulated_engine(config.config, sim);
    }
    e->start();
    spdlog::info("engine started: {}", e->info().description);
    return e;
  };
}

}  // namespace dartcatch::ui

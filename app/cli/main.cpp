// dartcatch-cli: the headless commands of the Dartcatch engine (docs in README.md).

#include <iostream>

#include "cli/commands.hpp"
#include "common/config_node.hpp"
#include "common/session_log.hpp"
#include "config/config.hpp"

int main(int argc, char** argv) {
  using namespace dartcatch;
  CLI::App app{"dartcatch-cli: headless commands of the Dartcatch engine"};
  app.require_subcommand(1);
  // The global options may also follow the subcommand (`simulate --config DIR`): a subcommand
  // hands what it does not know to its parent. Set before the subcommands are made, which
  // inherit it. Callbacks run after the whole command line is parsed, so they see the value.
  app.fallthrough();
  cli::GlobalOptions global;
  global.config_dir = config::default_config_dir().string();
  app.add_option("--config", global.config_dir, "configuration folder")->capture_default_str();
  app.add_option("--log-level", global.log_level,
                 "console level of the session log (realtime, console): trace, debug, info, "
                 "warn, error; --log DIR/session.log takes debug and up")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();
  // Until a session starts its log, what the libraries log goes to stderr: stdout is the
  // commands' tables and JSON.
  (void)start_session_log("dartcatch-cli", {}, spdlog::level::info);

  cli::register_move_commands(app, global);
  cli::register_shaper_commands(app, global);
  cli::register_natnet_commands(app, global);
  cli::register_workspace_commands(app, global);
  cli::register_dart_commands(app, global);
  cli::register_trajectory_commands(app, global);
  cli::register_log_commands(app, global);
  cli::register_rt_commands(app, global);
  cli::register_simulate_commands(app, global);
  cli::register_envelope_commands(app, global);
  cli::register_realtime_commands(app, global);
  cli::register_console_commands(app, global);
  cli::register_calibrate_commands(app, global);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const ConfigError& e) {
    std::cerr << "configuration error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

#pragma once
// Each command group of dartcatch-cli lives in its own app/cli/cmd_<group>.cpp and registers
// its subcommands here. A command returns its exit status through CLI11's callback by throwing
// CLI::RuntimeError(code) on failure, after printing a clear message to stderr.

#include <CLI/CLI.hpp>

namespace dartcatch::cli {

/// Common options of every command.
struct GlobalOptions {
  std::string config_dir;  ///< --config DIR, default: the shipped resources/config
  /// --log-level: the console level of the session log (common/session_log.hpp) of `realtime`
  /// and `console`; their DIR/session.log beside the throw logs (--log DIR) takes debug and up.
  std::string log_level = "info";
};

void register_move_commands(CLI::App& app, const GlobalOptions& global);
void register_shaper_commands(CLI::App& app, const GlobalOptions& global);
void register_natnet_commands(CLI::App& app, const GlobalOptions& global);
void register_workspace_commands(CLI::App& app, const GlobalOptions& global);
void register_dart_commands(CLI::App& app, const GlobalOptions& global);
void register_trajectory_commands(CLI::App& app, const GlobalOptions& global);
void register_log_commands(CLI::App& app, const GlobalOptions& global);
void register_rt_commands(CLI::App& app, const GlobalOptions& global);
void register_simulate_commands(CLI::App& app, const GlobalOptions& global);
void register_envelope_commands(CLI::App& app, const GlobalOptions& global);
void register_realtime_commands(CLI::App& app, const GlobalOptions& global);
void register_console_commands(CLI::App& app, const GlobalOptions& global);
void register_calibrate_commands(CLI::App& app, const GlobalOptions& global);

}  // namespace dartcatch::cli

// Placeholder registration until the closed-loop move command lands (lead).
#include "cli/commands.hpp"

namespace dartcatch::cli {
void register_move_commands(CLI::App&, const GlobalOptions&) {}
}  // namespace dartcatch::cli

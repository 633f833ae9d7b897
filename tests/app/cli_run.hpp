#pragma once
// dartcatch-cli as a user runs it, for the CLI tests: a child process through the shell, its
// exit status, stdout and stderr (kept in files in a folder of the test).

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace dartcatch::test_cli {

struct CliRun {
  int status;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::stringstream ss;
  ss << std::ifstream(p, std::ios::binary).rdbuf();
  return ss.str();
}

/// `dartcatch-cli ARGS` (a shell command line: quote what the shell must not split) with stdout
/// and stderr in `dir`.
inline CliRun cli(const std::filesystem::path& dir, const std::string& args) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd =
      std::string(DARTCATCH_CLI_EXE) + " " + args + " > " + out.string() + " 2> " + err.string();
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(out), slurp(err)};
}

}  // namespace dartcatch::test_cli

// dartcatch-cli export / replay as a user runs them (child process): results, exit status, and
// bad input refused with a message naming it and nothing overwritten; the session log of a
// realtime run.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "app/cli_run.hpp"
#include "engine/io/log_test_util.hpp"
#include "io/log/throw_log_writer.hpp"

namespace dartcatch {
namespace {

namespace fs = std::filesystem;

using test_cli::CliRun;
using test_cli::slurp;

CliRun cli(const test_log::TempDir& dir, const std::string& args) {
  return test_cli::cli(dir.path, args);
}

struct LogDir {
  test_log::TempDir dir{"cli_log"};
  fs::path file = dir.path / "throw_0003.h5";
  LogDir() {
    io::ThrowLog log = test_log::make_log(61, 400, 3);
    io::write_throw_log(file, log, test_log::recorder_params(dir.path));
  }
};

TEST(CliLog, ExportWritesCsvAndNeverOverwritesWithoutForce) {
  LogDir d;
  const fs::path out = d.dir.path / "csv";
  CliRun r = cli(d.dir, "export " + d.file.string() + " --csv --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f :
       {"throw_0003_cycles.csv", "throw_0003_frames.csv", "throw_0003_events.csv"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_NE(r.out.find(f), std::string::npos) << r.out;
  }
  std::ofstream(out / "throw_0003_cycles.csv") << "edited\n";
  r = cli(d.dir, "export " + d.file.string() + " --csv --out " + out.string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("throw_0003_cycles.csv: exists"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(out / "throw_0003_cycles.csv"), "edited\n");
  r = cli(d.dir, "export " + d.file.string() + " --csv --out " + out.string() + " --force");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(slurp(out / "throw_0003_cycles.csv"), "edited\n");
}

TEST(CliLog, ReplayWithoutOverridesIsIdentical) {
  LogDir d;
  CliRun r = cli(d.dir, "replay " + d.file.string() + " --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // one object on one line
  EXPECT_TRUE(j.at("identical").get<bool>()) << r.out;
  EXPECT_EQ(j.at("difference").at("max_set_point").get<double>(), 0.0) << r.out;
  EXPECT_TRUE(j.at("difference").at("final_prediction").is_number()) << r.out;
  r = cli(d.dir, "replay " + d.file.string() + " --set prediction.rotation.k_phi=0");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("differs from frame"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("prediction 150 ms before impact"), std::string::npos) << r.out;
}

TEST(CliLog, BadInputIsRefusedNamingIt) {
  LogDir d;
  CliRun r = cli(d.dir, "replay " + d.file.string() + " --set motion.limits.v_mx=2");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown key 'limits.v_mx' in motion.yaml; valid keys: limits.v_max"),
            std::string::npos)
      << r.err;
  r = cli(d.dir, "replay " + d.file.string() + " --set motion.limits.v_max=-3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/config/motion.yaml: key 'limits.v_max'"), std::string::npos) << r.err;
  // A truncated log: refused, naming the file; export writes nothing.
  const fs::path cut = d.dir.path / "throw_0004.h5";
  {
    const std::string bytes = slurp(d.file);
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  r = cli(d.dir, "replay " + cut.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("throw_0004.h5"), std::string::npos) << r.err;
  r = cli(d.dir, "export " + cut.string() + " --csv");
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(fs::exists(d.dir.path / "throw_0004_cycles.csv"));
}

// simulate and realtime refuse a bad --target or --profile before anything runs, naming what is
// allowed (one check for both commands).
TEST(CliLog, SimulateAndRealtimeNameABadTargetOrProfile) {
  LogDir d;
  for (const char* command : {"simulate --throws 1", "realtime --seconds 1"}) {
    CliRun r = cli(d.dir, std::string(command) + " --target T21");
    EXPECT_EQ(r.status, 2) << command;
    EXPECT_NE(r.err.find("unknown target 'T21': use T1…T20"), std::string::npos) << r.err;
    r = cli(d.dir, std::string(command) + " --profile champion");
    EXPECT_EQ(r.status, 2) << command;
    EXPECT_NE(r.err.find("unknown profile 'champion': one of amateur"), std::string::npos) << r.err;
  }
}

// A realtime session writes its session log beside its throw logs (--log DIR): time-stamped
// lines with levels, from the engine's set-up to its stop; the console shows info and up as
// "realtime: …" (--log-level warn hides them there, never in the file).
TEST(CliLog, RealtimeWritesItsSessionLogBesideTheThrowLogs) {
  const test_log::TempDir dir("cli_session_log");
  const fs::path logs = dir.path / "logs";
  CliRun r = cli(dir, "realtime --seconds 1 --log " + logs.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = slurp(logs / "session.log");
  for (const char* line : {"] [debug] session log ", "] [info] embedded simulator",
                           "] [info] engine started: 1 s at T20, a simulated throw every 3 s",
                           "] [info] engine stopped after "}) {
    EXPECT_NE(text.find(line), std::string::npos) << "missing '" << line << "' in\n" << text;
  }
  EXPECT_EQ(text.front(), '[') << "each line starts with its time stamp";
  EXPECT_NE(r.err.find("realtime: engine started"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("session log "), std::string::npos) << "debug is not on the console";

  // A second session appends; the console at warn shows none of the info lines.
  r = cli(dir, "--log-level warn realtime --seconds 1 --log " + logs.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("engine started"), std::string::npos) << r.err;
  const std::string twice = slurp(logs / "session.log");
  EXPECT_GT(twice.size(), text.size());
  EXPECT_NE(twice.find("engine started", text.size()), std::string::npos);
  // A bad level is refused by name.
  r = cli(dir, "--log-level loud realtime --seconds 1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--log-level"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dartcatch

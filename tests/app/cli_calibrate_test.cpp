// `dartcatch-cli calibrate` (issue 18) as a user runs it: the dart step on typical_lab writes a
// configuration folder the engine loads, with the identified constants and marker spacing, an
// overlay and a report that holds the world's truth beside them; too few flights are refused with
// exit status 3 and no configuration; a missing --out and an unknown step are usage errors.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "app/cli_run.hpp"
#include "config/config.hpp"
#include "engine/io/log_test_util.hpp"

namespace dartcatch {
namespace {

using Json = nlohmann::json;

TEST(CliCalibrate, DartWritesAConfigurationTheEngineLoads) {
  const test_log::TempDir dir("cli_calibrate");
  const std::filesystem::path out = dir.path / "calibrated";
  const test_cli::CliRun r = test_cli::cli(
      dir.path, "calibrate dart --world typical_lab --throws 12 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("dart.aerodynamics.lift"), std::string::npos) << r.out;
  const config::Config c = config::load_config(out);
  const Json report = Json::parse(test_cli::slurp(out / "report.json"));
  EXPECT_EQ(report["status"], "identified");
  EXPECT_EQ(report["source"]["world"], "typical_lab");
  ASSERT_EQ(report["parameters"].size(), 5u);
  const double written[3] = {c.dart.C_f, c.dart.C_d, c.dart.C_l};
  const double shipped[3] = {0.065, 0.008, 115.0};
  for (int j = 0; j < 3; ++j) {
    const Json& p = report["parameters"][j];
    EXPECT_NEAR(p["after"].get<double>(), written[j], 1e-5 * written[j]) << p.dump();
    EXPECT_DOUBLE_EQ(p["before"].get<double>(), shipped[j]) << p.dump();
    EXPECT_GT(p["ci95"].get<double>(), 0.0) << p.dump();
    EXPECT_TRUE(p["truth"].contains("world")) << p.dump();
  }
  // typical_lab's dart: lift +10 %, damping −10 %, lever +10 % of dart.yaml.
  EXPECT_DOUBLE_EQ(report["parameters"][0]["truth"]["world"].get<double>(), 0.0715);
  // The marker spacing, measured: typical_lab's dart has l_B −0.5 mm, l_S +0.5 mm.
  EXPECT_EQ(report["parameters"][3]["key"], "dart.geometry.marker_fm_distance");
  EXPECT_NEAR(c.dart.l_B, 0.0551, 1e-4);
  EXPECT_NEAR(c.dart.l_S, 0.0304, 1e-4);
  EXPECT_TRUE(std::filesystem::exists(out / "overlay.yaml"));
  EXPECT_LT(report["fit"]["residual_rms_mm_after"].get<double>(),
            report["fit"]["residual_rms_mm_before"].get<double>());
}

TEST(CliCalibrate, DartFromThrowLogs) {
  // What a lab has: the throw logs of a session (here simulate --log); no truth in the report.
  const test_log::TempDir dir("cli_calibrate");
  const std::filesystem::path logs = dir.path / "logs", out = dir.path / "calibrated";
  const test_cli::CliRun sim =
      test_cli::cli(dir.path, "simulate --world typical_lab --throws 10 --log " + logs.string());
  ASSERT_EQ(sim.status, 0) << sim.err;
  const test_cli::CliRun r =
      test_cli::cli(dir.path, "calibrate dart --logs " + logs.string() + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const Json report = Json::parse(test_cli::slurp(out / "report.json"));
  EXPECT_EQ(report["source"]["kind"], "logs");
  EXPECT_EQ(report["source"]["files"], 10);
  EXPECT_FALSE(report["parameters"][0].contains("truth"));
  const config::Config c = config::load_config(out);
  EXPECT_NEAR(c.dart.C_f, report["parameters"][0]["after"].get<double>(), 1e-6);
  // A folder without logs is refused naming it.
  const test_cli::CliRun none =
      test_cli::cli(dir.path, "calibrate dart --logs " + out.string() + " --out " + out.string());
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("no throw logs"), std::string::npos) << none.err;
}

TEST(CliCalibrate, TooFewFlightsAreRefused) {
  const test_log::TempDir dir("cli_calibrate");
  const std::filesystem::path out = dir.path / "calibrated";
  const test_cli::CliRun r =
      test_cli::cli(dir.path, "calibrate dart --throws 3 --out " + out.string());
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("too few flights"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out / "dart.yaml"));
  EXPECT_EQ(Json::parse(test_cli::slurp(out / "report.json"))["status"], "refused");
}

TEST(CliCalibrate, UsageErrors) {
  const test_log::TempDir dir("cli_calibrate");
  EXPECT_NE(test_cli::cli(dir.path, "calibrate dart --throws 3").status, 0);
  // The throw logs of a lab and a simulated world are two sources, not one.
  const test_cli::CliRun both = test_cli::cli(
      dir.path, "calibrate dart --logs " + dir.path.string() + " --world typical_lab --out x");
  EXPECT_NE(both.status, 0);
  EXPECT_NE(both.err.find("excludes"), std::string::npos) << both.err;
  const test_cli::CliRun unknown = test_cli::cli(dir.path, "calibrate gyro --out x");
  EXPECT_NE(unknown.status, 0);
  const test_cli::CliRun world =
      test_cli::cli(dir.path, "calibrate dart --world no_such_lab --out " + dir.path.string());
  EXPECT_EQ(world.status, 2);
  EXPECT_NE(world.err.find("unknown world 'no_such_lab'"), std::string::npos) << world.err;
}

}  // namespace
}  // namespace dartcatch

// `dartcatch-cli calibrate` (issue 18) as a user runs it: the dart step on typical_lab writes a
// configuration folder the engine loads, with the identified constants and marker spacing, an
// overlay and a report that holds the world's truth beside them; too few flights are refused with
// exit status 3 and no configuration; a missing --out and an unknown step are usage errors.

#include <gtest/gtest.h>

#include <algorithm>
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

TEST(CliCalibrate, AMeasuredCentreOfGravityEntersTheFitAndTheFolder) {
  // l_D, which the cameras cannot see, as the lab balanced the dart: the same flights (same
  // seed) fitted with the balance point 1 mm further back give a lift constant about 10 % larger
  // (docs/commissioning.md "calibrate dart"), and the folder carries the measured value.
  const test_log::TempDir dir("cli_calibrate");
  const auto run = [&](const std::string& cg, const std::string& name) {
    const std::filesystem::path out = dir.path / name;
    const test_cli::CliRun r = test_cli::cli(dir.path,
                                             "calibrate dart --world typical_lab --throws 12 "
                                             "--centre-of-gravity " +
                                                 cg + " --out " + out.string());
    EXPECT_EQ(r.status, 0) << r.err << r.out;
    return out;
  };
  const std::filesystem::path front = run("0.0275", "front"), back = run("0.0285", "back");
  const Json report = Json::parse(test_cli::slurp(front / "report.json"));
  EXPECT_EQ(report["fit"]["centre_of_gravity"]["source"], "measured (--centre-of-gravity)");
  ASSERT_EQ(report["parameters"].size(), 6u);
  const Json& l_D = report["parameters"][5];
  EXPECT_EQ(l_D["key"], "dart.geometry.marker_f_offset");
  EXPECT_DOUBLE_EQ(l_D["before"].get<double>(), 0.027);  // dart.yaml
  EXPECT_DOUBLE_EQ(l_D["after"].get<double>(), 0.0275);
  EXPECT_NEAR(l_D["truth"]["world"].get<double>(), 0.0275, 1e-12);  // typical_lab: +0.5 mm
  EXPECT_TRUE(l_D["truth"]["within_tolerance"].get<bool>());
  const config::Config c_front = config::load_config(front), c_back = config::load_config(back);
  EXPECT_DOUBLE_EQ(c_front.dart.l_D, 0.0275);
  EXPECT_DOUBLE_EQ(c_back.dart.l_D, 0.0285);
  EXPECT_GT(c_back.dart.C_f, 1.05 * c_front.dart.C_f) << c_front.dart.C_f << " " << c_back.dart.C_f;

  // A balance point off the dart is refused before anything runs.
  const test_cli::CliRun off = test_cli::cli(
      dir.path, "calibrate dart --centre-of-gravity 0.2 --out " + (dir.path / "off").string());
  EXPECT_EQ(off.status, 2);
  EXPECT_NE(off.err.find("between markers F and B"), std::string::npos) << off.err;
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
  const Json report = Json::parse(test_cli::slurp(out / "report.json"));
  EXPECT_EQ(report["status"], "refused");
  EXPECT_TRUE(report["parameters"].empty()) << report["parameters"];  // nothing identified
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
  const test_cli::CliRun no_poses =
      test_cli::cli(dir.path, "calibrate cameras --poses 0 --out " + dir.path.string());
  EXPECT_EQ(no_poses.status, 2);
  EXPECT_NE(no_poses.err.find("--poses must be positive"), std::string::npos) << no_poses.err;
  EXPECT_NE(unknown.status, 0);
  const test_cli::CliRun world =
      test_cli::cli(dir.path, "calibrate dart --world no_such_lab --out " + dir.path.string());
  EXPECT_EQ(world.status, 2);
  EXPECT_NE(world.err.find("unknown world 'no_such_lab'"), std::string::npos) << world.err;
}

/// `written` reads as report.json's `after` (which holds 6 significant digits).
void expect_json_eq(double written, const Json& after) {
  EXPECT_NEAR(written, after.get<double>(), 1e-5 * std::abs(written)) << after;
}

/// The report's row of `key`.
Json row(const Json& section, const std::string& key) {
  for (const Json& p : section["parameters"]) {
    if (p["key"] == key) return p;
  }
  ADD_FAILURE() << "no row " << key << " in " << section.dump();
  return Json::object();
}

TEST(CliCalibrate, FrameWritesTheShaperDesign) {
  const test_log::TempDir dir("cli_calibrate");
  const std::filesystem::path out = dir.path / "frame";
  const test_cli::CliRun r =
      test_cli::cli(dir.path, "calibrate frame --world typical_lab --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const config::Config c = config::load_config(out);
  const Json report = Json::parse(test_cli::slurp(out / "report.json"));
  EXPECT_EQ(report["status"], "identified");
  const Json f = row(report, "shaper.frequency");
  EXPECT_DOUBLE_EQ(f["before"].get<double>(), 6.0);
  expect_json_eq(c.shaper.frequency, f["after"]);
  // typical_lab: simulator.yaml's 5.873 Hz −6 %, ζ 0.0373 −20 %.
  EXPECT_NEAR(f["truth"]["world"].get<double>(), 5.873 * 0.94, 1e-9);
  EXPECT_TRUE(f["truth"]["within_tolerance"].get<bool>()) << f.dump();
  EXPECT_TRUE(row(report, "shaper.damping")["truth"]["within_tolerance"].get<bool>());
  expect_json_eq(c.shaper.damping, row(report, "shaper.damping")["after"]);
}

TEST(CliCalibrate, AMoveThatDoesNotExciteTheFrameIsRefused) {
  const test_log::TempDir dir("cli_calibrate");
  const std::filesystem::path out = dir.path / "frame";
  const test_cli::CliRun r = test_cli::cli(
      dir.path, "calibrate frame --world typical_lab --move 0.0005 --out " + out.string());
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("did not excite the mode"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out / "shaper.yaml"));
  EXPECT_EQ(Json::parse(test_cli::slurp(out / "report.json"))["status"], "refused");
}

TEST(CliCalibrate, TooFewPosesAndNoMoveAreRefused) {
  const test_log::TempDir dir("cli_calibrate");
  const test_cli::CliRun cams =
      test_cli::cli(dir.path, "calibrate cameras --world typical_lab --poses 3 --out " +
                                  dir.path.string() + "/c");
  EXPECT_EQ(cams.status, 3) << cams.err;
  EXPECT_NE(cams.err.find("too few poses: 3 given, at least 6 needed"), std::string::npos)
      << cams.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path / "c" / "camera.yaml"));
  const test_cli::CliRun lat =
      test_cli::cli(dir.path, "calibrate latency --world typical_lab --distance 0 --out " +
                                  dir.path.string() + "/l");
  EXPECT_EQ(lat.status, 3) << lat.err;
  EXPECT_NE(lat.err.find("did not move the board"), std::string::npos) << lat.err;
}

TEST(CliCalibrate, AllWritesOneFolderThatSimulateTakesAfterTheSubcommand) {
  const test_log::TempDir dir("cli_calibrate");
  const std::filesystem::path out = dir.path / "all";
  const test_cli::CliRun r = test_cli::cli(
      dir.path, "calibrate all --world typical_lab --throws 12 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const Json report = Json::parse(test_cli::slurp(out / "report.json"));
  EXPECT_EQ(report["status"], "identified");
  EXPECT_EQ(report["steps"], Json({"cameras", "board", "frame", "latency", "dart"}));
  const config::Config c = config::load_config(out);
  // Every step's keys are in the one folder, as its section of the report has them.
  const Json& cams = report["cameras"];
  expect_json_eq(c.camera.registration.translation.x(),
                 row(cams, "camera.extrinsic.translation[0]")["after"]);
  expect_json_eq(c.camera.registration.rotation.z(),
                 row(cams, "camera.extrinsic.rotation[2]")["after"]);
  expect_json_eq(c.board.mount_angle, row(report["board"], "board.mount.angle")["after"]);
  expect_json_eq(c.board.surface_z, row(report["board"], "board.surface_z")["after"]);
  expect_json_eq(c.shaper.frequency, row(report["frame"], "shaper.frequency")["after"]);
  expect_json_eq(c.camera.registration.clock_offset,
                 row(report["latency"], "camera.clock_offset")["after"]);
  expect_json_eq(c.dart.C_f, report["dart"]["parameters"][0]["after"]);
  for (const char* step : {"cameras", "board", "frame", "latency"}) {
    for (const Json& p : report[step]["parameters"])
      EXPECT_TRUE(p["truth"]["within_tolerance"].get<bool>()) << step << ": " << p.dump();
  }
  // Each step's fit as the wizard plots it: the registration's residual per pose falls, the
  // frame's Eq. 5.5 follows the oscillation, the latency scan has its minimum at the offset.
  for (const char* step : {"cameras", "board", "frame", "latency", "dart"}) {
    const Json& plot = report[step]["plot"];
    ASSERT_TRUE(plot.is_object()) << step;
    EXPECT_FALSE(plot["x_label"].get<std::string>().empty()) << step;
    ASSERT_FALSE(plot["series"].empty()) << step;
    for (const Json& series : plot["series"]) {
      EXPECT_FALSE(series["x"].empty()) << step << " " << series["name"];
      EXPECT_EQ(series["x"].size(), series["y"].size()) << step << " " << series["name"];
    }
  }
  const Json& poses = report["cameras"]["plot"]["series"];
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0]["x"].size(), 12u);  // --poses 12
  for (std::size_t j = 0; j < poses[1]["y"].size(); ++j)
    EXPECT_LT(poses[1]["y"][j].get<double>(), poses[0]["y"][j].get<double>()) << "pose " << j;
  const Json& frame = report["frame"]["plot"]["series"];
  ASSERT_EQ(frame.size(), 2u);
  EXPECT_EQ(frame[0]["y"].size(), frame[1]["y"].size());
  double seen2 = 0.0, res2 = 0.0;
  for (std::size_t k = 0; k < frame[0]["y"].size(); ++k) {
    const double a = frame[0]["y"][k].get<double>(), b = frame[1]["y"][k].get<double>();
    seen2 += a * a;
    res2 += (a - b) * (a - b);
  }
  EXPECT_LT(res2, 0.1 * seen2);  // the fit explains > 90 % of the oscillation's power
  const Json& scan = report["latency"]["plot"]["series"];
  ASSERT_EQ(scan.size(), 2u);
  double lowest = 1e9;
  for (const Json& y : scan[0]["y"]) lowest = std::min(lowest, y.get<double>());
  EXPECT_NEAR(scan[1]["y"][0].get<double>(), lowest, 0.05 * lowest);
  // The board step ran on the cameras step's registration: its residual is the noise's.
  EXPECT_LT(report["board"]["fit"]["residual_rms_mm_after"].get<double>(), 0.3);
  // `--config DIR` after the subcommand, as before it.
  const test_cli::CliRun sim = test_cli::cli(
      dir.path, "simulate --world typical_lab --throws 2 --json - --config " + out.string());
  ASSERT_EQ(sim.status, 0) << sim.err;
  EXPECT_EQ(Json::parse(sim.out)["throws"], 2) << sim.out;
  const test_cli::CliRun missing =
      test_cli::cli(dir.path, "simulate --throws 1 --config " + (dir.path / "none").string());
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.err.find("none"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace dartcatch

// `dartcatch-cli calibrate STEP`: the commissioning procedures of issue 18 (docs/commissioning.md).
// Each step identifies keys the configuration lacks from what the engine receives (camera
// frames through its own tracking chain), writes a complete configuration folder with them into
// --out DIR (validated by reading it back through the engine's loader), DIR/overlay.yaml with
// the identified keys alone, and DIR/report.json (fit, residuals, confidence intervals, before
// and after; in simulation the world's truth beside them — used for the report only).
//
// Steps: dart (C_f, C_d, C_l of dart.yaml, thesis Eq. 6.20, and the marker spacing l_B, l_S,
// Eq. 6.10, from simulated flights).
// Exit status: 0 identified and written; 2 bad input; 3 the data cannot support the fit (the
// refusal's reason on stderr and in DIR/report.json; no configuration written).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "calibration/config_overlay.hpp"
#include "calibration/dart_fit.hpp"
#include "calibration/dart_flights.hpp"
#include "cli/commands.hpp"
#include "cli/engine_setup.hpp"
#include "cli/json_output.hpp"
#include "config/config.hpp"
#include "runtime/sim_world.hpp"
#include "sim/world.hpp"

namespace dartcatch::cli {
namespace {

/// Options every step shares.
struct StepOptions {
  std::string world = "nominal";
  std::optional<std::uint64_t> world_seed;
  std::uint64_t seed = 1;
  std::string out;
};

void add_step_options(CLI::App* cmd, StepOptions& o) {
  add_world_option(cmd, o.world);
  cmd->add_option("--world-seed", o.world_seed,
                  "replace the world file's seed (it places the reflection spots)");
  cmd->add_option("--seed", o.seed, "seed of the simulation (throws, noise)")
      ->capture_default_str();
  cmd->add_option("--out", o.out, "folder for the configuration, overlay.yaml and report.json")
      ->required();
}

[[noreturn]] void fail(const char* step, const std::string& m, int code = 2) {
  std::cerr << "calibrate " << step << ": " << m << '\n';
  throw CLI::RuntimeError(code);
}

void write_report(const std::filesystem::path& dir, const Json& report) {
  std::filesystem::create_directories(dir);
  std::ofstream out(dir / "report.json", std::ios::trunc);
  out << report.dump(2) << '\n';
  if (!out) throw std::runtime_error((dir / "report.json").string() + ": cannot write the file");
}

sim::World load_world_or_fail(const char* step, const StepOptions& o) {
  try {
    sim::World w = sim::load_world(o.world);
    if (o.world_seed) w.seed = *o.world_seed;
    return w;
  } catch (const ConfigError& e) {
    fail(step, std::string("--world: ") + e.what());
  }
}

Json num(double v) { return json_number(v); }

// ---------------------------------------------------------------------------------------------
// dart

struct DartOptions {
  StepOptions common;
  int throws = 40;
  std::string profile = "amateur";
  std::string logs;  ///< a folder of throw logs instead of the simulation
  calibration::DartFitOptions fit;
};

/// Documented tolerances of the dart step (docs/commissioning.md "calibrate dart"):
/// |identified − true| of the world's dart relative to the true value [1]; the constants'
/// (lift, damping, lever) and the marker spacing's.
constexpr double kDartTolerance[3] = {0.10, 0.15, 0.10};
constexpr double kSpacingTolerance = 0.005;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// A flight ends this close to board.yaml's plane (calibration::FlightCollector) [m].
constexpr double kBoardMargin = 0.02;

/// One identified key of the dart step and what the report says about it.
struct DartRow {
  std::string key;
  double before, after, ci95, ci95_noise, ci95_flights;  ///< [unit of the key]
  double truth;            ///< the world's dart (simulation: the report only)
  double mean_of_flights;  ///< mean of the flights' drawn values (NaN: not drawn per flight)
  double tolerance;        ///< relative [1]
};

/// A row of report.json; `truth` only in simulation (NaN truth: from logs).
Json row_json(const DartRow& r) {
  Json j = {{"key", r.key},
            {"before", num(r.before)},
            {"after", num(r.after)},
            {"ci95", num(r.ci95)},
            {"ci95_noise", num(r.ci95_noise)},
            {"ci95_flights", num(r.ci95_flights)}};
  if (std::isnan(r.truth)) return j;
  const double err = (r.after - r.truth) / r.truth;
  j["truth"] = {{"world", num(r.truth)},
                {"mean_of_flights", num(r.mean_of_flights)},
                {"error_relative", num(err)},
                {"tolerance_relative", r.tolerance},
                {"within_tolerance", std::abs(err) <= r.tolerance}};
  return j;
}

void run_dart(const GlobalOptions& global, const DartOptions& o) {
  const char* step = "dart";
  if (o.throws <= 0) fail(step, "--throws must be positive (got " + std::to_string(o.throws) + ")");
  const config::LoadedConfig loaded = config::load_config_with_texts(global.config_dir);
  const config::Config& cfg = loaded.config;
  std::string error = profile_error(o.profile, cfg);
  if (!error.empty()) fail(step, error);
  const bool from_logs = !o.logs.empty();
  const sim::World world = from_logs ? sim::World{} : load_world_or_fail(step, o.common);
  const auto t0 = std::chrono::steady_clock::now();

  // The flights: a lab's throw logs, or recorded in the simulated world (with its truth).
  calibration::RecordedFlights recorded;
  std::vector<std::string> names;
  if (from_logs) {
    try {
      recorded.flights =
          calibration::flights_from_logs(o.logs, cfg.board.surface_z, kBoardMargin, &names);
    } catch (const std::exception& e) {
      fail(step, std::string("--logs: ") + e.what());
    }
  } else {
    calibration::FlightRecordingOptions ro;
    ro.throws = o.throws;
    ro.seed = o.common.seed;
    ro.profile = o.profile;
    ro.world = world;
    ro.board_margin = kBoardMargin;
    recorded = calibration::record_simulated_flights(cfg, ro);
    for (std::size_t i = 0; i < recorded.flights.size(); ++i)
      names.push_back("throw " + std::to_string(i));
  }
  // Flights too short for the fit (the tracker lost the dart, a throw that missed the board's
  // cameras) are left out and named; the fit refuses if too few remain.
  std::vector<calibration::Flight> flights;
  std::vector<std::size_t> used;
  Json excluded = Json::array();
  for (std::size_t i = 0; i < recorded.flights.size(); ++i) {
    const int v = calibration::valid_frames(recorded.flights[i]);
    if (v >= o.fit.min_frames) {
      flights.push_back(recorded.flights[i]);
      used.push_back(i);
    } else {
      excluded.push_back(
          {{"flight", names[i]},
           {"valid_frames", v},
           {"reason", "too short: " + std::to_string(v) + " valid frames, at least " +
                          std::to_string(o.fit.min_frames) + " needed"}});
    }
  }
  // The marker spacing is measured directly (Eq. 6.10); the fit's model uses it, since a
  // millimetre of spacing error biases the constants by several per cent.
  const calibration::MarkerSpacing spacing = calibration::measure_marker_spacing(flights);
  model::DartParams start = cfg.dart;
  if (spacing.pairs_fm > 0) start.l_B = spacing.l_B;
  if (spacing.pairs_mb > 0) start.l_S = spacing.l_S;
  const calibration::DartFitResult fit = calibration::fit_dart_aerodynamics(start, flights, o.fit);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // In simulation the world's dart and the mean of the constants drawn for the flights used
  // (what the fit estimates), for the report only; NaN from logs.
  model::DartParams true_dart = cfg.dart;
  Vec3 drawn = Vec3::Constant(kNaN);
  if (from_logs) {
    true_dart.C_f = true_dart.C_d = true_dart.C_l = true_dart.l_B = true_dart.l_S = kNaN;
  } else {
    true_dart = runtime::make_truth(cfg, world).dart;
    drawn.setZero();
    for (std::size_t i : used) {
      const calibration::FlightTruth& t = recorded.truth[i];
      drawn += Vec3(t.C_f, t.C_d, t.C_l) / static_cast<double>(used.size());
    }
  }
  const std::vector<DartRow> rows = {
      {"dart.aerodynamics.lift", cfg.dart.C_f, fit.value[0], fit.ci95[0], fit.ci95_noise[0],
       fit.ci95_flights[0], true_dart.C_f, drawn[0], kDartTolerance[0]},
      {"dart.aerodynamics.damping", cfg.dart.C_d, fit.value[1], fit.ci95[1], fit.ci95_noise[1],
       fit.ci95_flights[1], true_dart.C_d, drawn[1], kDartTolerance[1]},
      {"dart.aerodynamics.lever", cfg.dart.C_l, fit.value[2], fit.ci95[2], fit.ci95_noise[2],
       fit.ci95_flights[2], true_dart.C_l, drawn[2], kDartTolerance[2]},
      {"dart.geometry.marker_fm_distance", cfg.dart.l_B, spacing.l_B, spacing.l_B_ci95,
       spacing.l_B_ci95, kNaN, true_dart.l_B, kNaN, kSpacingTolerance},
      {"dart.geometry.marker_mb_distance", cfg.dart.l_S, spacing.l_S, spacing.l_S_ci95,
       spacing.l_S_ci95, kNaN, true_dart.l_S, kNaN, kSpacingTolerance},
  };

  Json report;
  report["step"] = step;
  report["status"] = fit.status == calibration::DartFitStatus::kOk ? "identified" : "refused";
  if (fit.status != calibration::DartFitStatus::kOk) report["refusal"] = fit.message;
  if (from_logs) {
    report["source"] = {{"kind", "logs"},
                        {"folder", o.logs},
                        {"files", names.size()},
                        {"flights_used", flights.size()},
                        {"flights_excluded", excluded}};
  } else {
    report["source"] = {{"kind", "simulation"},           {"world", o.common.world},
                        {"world_seed", world.seed},       {"seed", o.common.seed},
                        {"profile", o.profile},           {"throws", o.throws},
                        {"flights_used", flights.size()}, {"flights_excluded", excluded}};
  }
  report["fit"] = {{"method", "Levenberg-Marquardt, block-arrow (Schur complement), Eq. 6.21"},
                   {"iterations", fit.iterations},
                   {"markers_used", fit.markers_used},
                   {"markers_rejected", fit.markers_rejected},
                   {"marker_pairs_measured", spacing.pairs_fm + spacing.pairs_mb},
                   {"residual_rms_mm_before", num(1e3 * fit.initial_residual_rms)},
                   {"residual_rms_mm_after", num(1e3 * fit.residual_rms)}};
  Json params = Json::array();
  for (const DartRow& r : rows) params.push_back(row_json(r));
  report["parameters"] = params;
  report["wall_seconds"] = num(wall);

  const std::filesystem::path dir = o.common.out;
  if (fit.status != calibration::DartFitStatus::kOk) {
    write_report(dir, report);
    fail(step, fit.message + " (report: " + (dir / "report.json").string() + ")", 3);
  }
  std::vector<calibration::Assignment> assignments;
  for (const DartRow& r : rows) assignments.push_back({r.key, r.after});
  const config::Config written =
      calibration::write_calibrated_config(loaded.texts, assignments, dir);
  const double read_back[5] = {written.dart.C_f, written.dart.C_d, written.dart.C_l,
                               written.dart.l_B, written.dart.l_S};
  for (std::size_t j = 0; j < rows.size(); ++j) {
    if (std::abs(read_back[j] - rows[j].after) > 1e-6 * std::abs(rows[j].after)) {
      fail(step, "the written configuration reads " + rows[j].key + " = " +
                     calibration::yaml_number(read_back[j]) + ", not " +
                     calibration::yaml_number(rows[j].after));
    }
  }
  report["written"] = {{"config_dir", dir.string()}, {"overlay", (dir / "overlay.yaml").string()}};
  write_report(dir, report);

  const std::string source = from_logs
                                 ? std::to_string(names.size()) + " throw logs in " + o.logs
                                 : std::to_string(o.throws) + " throws, world " + o.common.world;
  std::printf("calibrate dart: %zu flights of %s (%.1f s wall)\n", flights.size(), source.c_str(),
              wall);
  std::printf("  residual RMS %.3f mm -> %.3f mm, %d markers (%d rejected), %d iterations\n",
              1e3 * fit.initial_residual_rms, 1e3 * fit.residual_rms, fit.markers_used,
              fit.markers_rejected, fit.iterations);
  // The truth columns only in simulation (a lab's logs have none).
  std::printf("  %-33s %10s %10s %10s", "key", "before", "after", "ci95");
  std::printf(from_logs ? "\n" : " %10s %8s\n", "truth", "error");
  for (const DartRow& r : rows) {
    std::printf("  %-33s %10.5g %10.5g %10.3g", r.key.c_str(), r.before, r.after, r.ci95);
    if (from_logs) {
      std::printf("\n");
    } else {
      std::printf(" %10.5g %+7.1f%%\n", r.truth, 100.0 * (r.after - r.truth) / r.truth);
    }
  }
  std::printf("  written: %s (use --config %s)\n", dir.string().c_str(), dir.string().c_str());
}

}  // namespace

void register_calibrate_commands(CLI::App& app, const GlobalOptions& global) {
  CLI::App* group = app.add_subcommand(
      "calibrate",
      "Commissioning (docs/commissioning.md): identify what the configuration lacks from camera "
      "data and write a validated configuration folder, overlay.yaml and report.json into "
      "--out DIR. Steps: dart (C_f, C_d, C_l of dart.yaml from N flights)");
  group->require_subcommand(1);

  auto dart = std::make_shared<DartOptions>();
  CLI::App* cmd = group->add_subcommand(
      "dart",
      "Fit the dart's aerodynamic constants C_f, C_d, C_l (dart.yaml aerodynamics, thesis Eq. "
      "6.20) and measure the marker spacing (Eq. 6.10) on N flights as the tracker saw them "
      "(simulated, or from throw logs with --logs), with 95 % confidence intervals");
  add_step_options(cmd, dart->common);
  cmd->add_option("--throws", dart->throws, "flights to record (> 0)")->capture_default_str();
  CLI::Option* logs =
      cmd->add_option("--logs", dart->logs,
                      "fit the flights of these throw logs (throw_*.h5, e.g. from the robot or "
                      "'simulate --log') instead of simulating; the report then has no truth");
  cmd->add_option("--profile", dart->profile, "thrower profile (thrower.yaml)")
      ->capture_default_str();
  cmd->add_option("--min-flights", dart->fit.min_flights, "fewer usable flights: refused")
      ->capture_default_str();
  cmd->add_option("--min-frames", dart->fit.min_frames,
                  "valid frames (two or more markers) a flight needs to be used")
      ->capture_default_str();
  for (const char* simulation_only : {"--world", "--world-seed", "--seed", "--throws", "--profile"})
    logs->excludes(cmd->get_option(simulation_only));
  cmd->callback([dart, &global] { run_dart(global, *dart); });
}

}  // namespace dartcatch::cli

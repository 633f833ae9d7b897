// `dartcatch-cli simulate`: N throws of the simulated player against the simulated robot in
// deterministic lockstep, in parallel over the cores (issue 6). Prints a summary table, or with
// `--json -` one JSON object (keys in docs/benchmarks.md "Closed loop"); `--detail` adds every
// throw under `throws_detail`.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <thread>

#include "cli/commands.hpp"
#include "cli/engine_setup.hpp"
#include "cli/json_output.hpp"
#include "common/session_log.hpp"
#include "config/config.hpp"
#include "io/log/throw_log.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/monte_carlo.hpp"
#include "sim/world.hpp"

namespace dartcatch::cli {

namespace {

/// JSON number of 6 significant digits (NaN/Inf: null), times `scale`.
Json num(double v, double scale = 1.0) { return json_number(v * scale); }

Json median_p95(double median, double p95, double scale) {
  return {{"median", num(median, scale)}, {"p95", num(p95, scale)}};
}

/// A board pose [x, y, φ] as {"x_mm", "y_mm", "phi_deg"}.
Json pose_json(const Pose& p) {
  return {{"x_mm", num(p.x(), 1e3)},
          {"y_mm", num(p.y(), 1e3)},
          {"phi_deg", num(p.z(), 180.0 / std::numbers::pi)}};
}

void print_json(const runtime::MonteCarloSummary& s, const std::vector<runtime::ThrowReport>& r,
                const std::string& target, const std::string& profile, const std::string& world,
                bool outer_loop, std::uint64_t seed, bool detail, double wall) {
  Json j;
  j["throws"] = s.throws;
  j["hits"] = s.hits;
  j["hit_rate"] = num(s.hit_rate);
  j["target"] = target;
  j["profile"] = profile;
  j["world"] = world;
  j["outer_loop"] = outer_loop;
  j["seed"] = seed;
  j["impacted"] = s.impacted;
  j["faults"] = s.faults;
  j["miss_mm"] = {{"median", num(s.miss_median, 1e3)},
                  {"p95", num(s.miss_p95, 1e3)},
                  {"max", num(s.miss_max, 1e3)}};
  j["prediction_error_mm_150ms"] = median_p95(s.prediction_150_median, s.prediction_150_p95, 1e3);
  j["prediction_error_mm_final"] =
      median_p95(s.prediction_final_median, s.prediction_final_p95, 1e3);
  j["prediction_error_mm_final_robot"] =
      median_p95(s.prediction_final_robot_median, s.prediction_final_robot_p95, 1e3);
  j["positioning_error_mm"] = median_p95(s.positioning_median, s.positioning_p95, 1e3);
  j["positioning_error_robot_mm"] =
      median_p95(s.positioning_robot_median, s.positioning_robot_p95, 1e3);
  j["seen_impact_error_mm"] = median_p95(s.seen_error_median, s.seen_error_p95, 1e3);
  // The session's offsets from the seen impacts (engine_api.hpp SessionOffset), mean ± SE.
  auto offset = [&s](const Vec2& mean, const Vec2& se) {
    return Json{{"x", num(mean.x(), 1e3)},
                {"y", num(mean.y(), 1e3)},
                {"x_standard_error", num(se.x(), 1e3)},
                {"y_standard_error", num(se.y(), 1e3)},
                {"throws", s.seen_throws}};
  };
  j["landing_offset_mm"] = offset(s.landing_offset, s.landing_offset_se);
  j["prediction_offset_mm"] = offset(s.prediction_offset, s.prediction_offset_se);
  j["release_to_detection_ms"] = median_p95(s.detection_median, s.detection_p95, 1e3);
  j["release_to_first_prediction_ms"] =
      median_p95(s.first_prediction_median, s.first_prediction_p95, 1e3);
  j["release_to_settled_ms"] = median_p95(s.settled_median, s.settled_p95, 1e3);
  j["release_to_impact_ms"] = median_p95(s.impact_median, s.impact_p95, 1e3);
  j["latency_us"] = {{"p50", num(s.latency_p50, 1e6)},
                     {"p99", num(s.latency_p99, 1e6)},
                     {"max", num(s.latency_max, 1e6)}};
  j["force_fallbacks"] = s.force_fallbacks;
  j["overruns"] = 0;
  j["slack_cycles"] = s.slack_cycles;
  j["min_planned_force_n"] = s.min_planned_force;
  j["min_plant_force_n"] = s.min_plant_force;
  j["settled_after_impact"] = s.settled_after_impact;
  j["ekf_updates_rejected"] = s.updates_rejected;
  j["throws_with_rejected_updates"] = s.throws_with_rejections;
  j["ekf_restarts"] = s.filter_restarts;
  j["darts_per_turn"] = s.darts_per_turn;
  j["turns"] = s.turns;
  Json by_dart = Json::array();
  for (const double h : s.hit_rate_by_dart) by_dart.push_back(num(h));
  j["hit_rate_by_dart"] = std::move(by_dart);
  j["throws_by_dart"] = s.throws_by_dart;
  j["dart_collisions"] = s.dart_collisions;
  j["blocked_before_throw"] = s.blocked_before_throw;
  j["plan_blocked"] = s.plan_blocked;
  j["wall_time_s"] = num(wall);
  if (detail) {
    Json throws = Json::array();
    for (const runtime::ThrowReport& t : r) {
      Json d;
      d["index"] = t.index;
      d["seed"] = t.seed;
      d["hit"] = t.hit;
      d["area"] = t.impacted ? model::to_string(t.outcome.area) : std::string("NONE");
      d["miss_mm"] = num(t.miss_distance, 1e3);
      d["impact_board_mm"] = {num(t.outcome.impact_board.x(), 1e3),
                              num(t.outcome.impact_board.y(), 1e3)};
      d["prediction_error_mm_150ms"] = num(t.prediction_error_150ms, 1e3);
      d["prediction_error_mm_final"] = num(t.prediction_error_final, 1e3);
      d["prediction_error_mm_final_robot"] = num(t.prediction_error_final_robot, 1e3);
      d["positioning_error_mm"] = num(t.positioning_error, 1e3);
      d["positioning_error_robot_mm"] = num(t.positioning_error_robot, 1e3);
      d["outer_loop_offset"] = pose_json(t.outer_loop_offset);
      d["seen_impact_board_mm"] = {num(t.seen_impact_board.x(), 1e3),
                                   num(t.seen_impact_board.y(), 1e3)};
      d["seen_impact_error_mm"] = num(t.seen_impact_error, 1e3);
      d["seen_minus_predicted_mm"] = {num(t.seen_minus_predicted.x(), 1e3),
                                      num(t.seen_minus_predicted.y(), 1e3)};
      d["seen_minus_target_mm"] = {num(t.seen_minus_target.x(), 1e3),
                                   num(t.seen_minus_target.y(), 1e3)};
      d["setpoint_lag_mm"] = num(t.setpoint_lag, 1e3);
      d["tracking_error_mm"] = num(t.tracking_error, 1e3);
      d["frame_displacement_mm"] = num(t.frame_displacement, 1e3);
      d["detection_ms"] = num(t.detection, 1e3);
      d["first_prediction_ms"] = num(t.first_prediction, 1e3);
      d["settled_ms"] = num(t.settled, 1e3);
      d["impact_ms"] = num(t.impact, 1e3);
      d["move_start_ms"] = num(t.move_start, 1e3);
      d["move_from"] = pose_json(t.move_from);
      d["move_to"] = pose_json(t.move_to);
      d["force_fallbacks"] = t.force_fallbacks;
      d["slack_cycles"] = t.slack_cycles;
      d["min_planned_force_n"] = t.min_planned_force;
      d["min_plant_force_n"] = t.min_plant_force;
      d["ekf_updates_rejected"] = t.updates_rejected;
      d["ekf_restarts"] = t.filter_restarts;
      d["dart_in_turn"] = t.dart_in_turn;
      d["stuck_darts"] = t.stuck_darts;
      d["stuck_darts_seen"] = t.stuck_darts_seen;
      d["collided"] = t.collided;
      d["impact_angle_deg"] = num(t.impact_angle, 180.0 / std::numbers::pi);
      d["blocked_before_throw"] = t.blocked_before_throw;
      d["plan_blocked"] = t.plan_blocked;
      d["plan_gap_mm"] = num(t.plan_gap, 1e3);
      d["target_point_mm"] = {num(t.planned_target_point.x(), 1e3),
                              num(t.planned_target_point.y(), 1e3)};
      d["state"] = runtime::to_string(t.final_state);
      d["fault"] = t.fault_text;
      throws.push_back(std::move(d));
    }
    j["throws_detail"] = std::move(throws);
  }
  print_json_line(std::cout, j);
}

void print_table(const runtime::MonteCarloSummary& s, const std::string& target,
                 const std::string& profile, const std::string& world, double wall) {
  auto ms = [](double v) {
    return std::isfinite(v) ? v * 1e3 : std::numeric_limits<double>::quiet_NaN();
  };
  std::printf("%d throws at %s, profile %s, world %s (%.1f s wall)\n", s.throws, target.c_str(),
              profile.c_str(), world.c_str(), wall);
  std::printf("  hits                      %d (%.1f %%), on the board %d, faults %d\n", s.hits,
              100.0 * s.hit_rate, s.impacted, s.faults);
  std::printf("  %-34s %9s %9s\n", "", "median", "p95");
  std::printf("  %-34s %9.2f %9.2f   max %.2f\n", "miss distance [mm]", ms(s.miss_median),
              ms(s.miss_p95), ms(s.miss_max));
  std::printf("  %-34s %9.2f %9.2f\n", "prediction error 150 ms before [mm]",
              ms(s.prediction_150_median), ms(s.prediction_150_p95));
  std::printf("  %-34s %9.2f %9.2f\n", "prediction error, last [mm]", ms(s.prediction_final_median),
              ms(s.prediction_final_p95));
  std::printf("  %-34s %9.2f %9.2f\n", "positioning error at impact [mm]", ms(s.positioning_median),
              ms(s.positioning_p95));
  std::printf("  %-34s %9.1f %9.1f\n", "release → detection [ms]", ms(s.detection_median),
              ms(s.detection_p95));
  std::printf("  %-34s %9.1f %9.1f\n", "release → first prediction [ms]",
              ms(s.first_prediction_median), ms(s.first_prediction_p95));
  std::printf("  %-34s %9.1f %9.1f\n", "release → board at rest [ms]", ms(s.settled_median),
              ms(s.settled_p95));
  std::printf("  %-34s %9.1f %9.1f\n", "release → impact [ms]", ms(s.impact_median),
              ms(s.impact_p95));
  std::printf("  latency frame → torque [µs]      p50 %.1f  p99 %.1f  max %.1f\n",
              s.latency_p50 * 1e6, s.latency_p99 * 1e6, s.latency_max * 1e6);
  std::printf("  force fallbacks %ld, slack-cable cycles %ld, board moving at impact %d\n",
              s.force_fallbacks, s.slack_cycles, s.settled_after_impact);
  std::printf("  smallest cable force: planned %.1f N, carried by the plant %.1f N\n",
              s.min_planned_force, s.min_plant_force);
  std::printf("  EKF updates rejected %ld (in %d throws), airborne filter restarts %ld\n",
              s.updates_rejected, s.throws_with_rejections, s.filter_restarts);
  if (s.darts_per_turn > 1) {
    std::printf("  %d turns of %d darts: hits by dart", s.turns, s.darts_per_turn);
    for (std::size_t k = 0; k < s.hit_rate_by_dart.size(); ++k) {
      std::printf(" %.1f %% (%d)", 100.0 * s.hit_rate_by_dart[k], s.throws_by_dart[k]);
    }
    std::printf("; collisions %d; no free point: before the throw %d, in the plan %d\n",
                s.dart_collisions, s.blocked_before_throw, s.plan_blocked);
  }
}

}  // namespace

void register_simulate_commands(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    int throws = 100;
    std::string target = "T20";
    std::uint64_t seed = 1;
    std::string profile = "amateur";
    std::string plant = "elastic";
    std::string world = "nominal";
    std::string shaper;
    std::string outer_loop;
    std::string json;
    std::string log;
    bool detail = false;
    int threads = 0;
    int darts_per_turn = 1;
    double v_max = 0.0, a_max = 0.0, omega_max = 0.0, omega_dot_max = 0.0, k_phi = -1.0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Simulate N throws of the simulated player against the simulated robot in lockstep (in "
      "parallel over the cores) and report hits, miss distances, prediction errors, timings "
      "and latencies");
  cmd->add_option("--throws", opt->throws, "number of throws (> 0)")->capture_default_str();
  cmd->add_option("--target", opt->target,
                  "target area: T1…T20, D1…D20, S1…S20, SO1…SO20, OB, BULL")
      ->capture_default_str();
  cmd->add_option("--seed", opt->seed, "seed of the run")->capture_default_str();
  cmd->add_option("--profile", opt->profile,
                  "thrower profile (thrower.yaml: amateur, fast, pro, slow, left_handed, wild)")
      ->capture_default_str();
  cmd->add_option("--plant", opt->plant, "simulated robot: elastic or rigid")
      ->check(CLI::IsMember({"elastic", "rigid"}))
      ->capture_default_str();
  add_world_option(cmd, opt->world);
  cmd->add_option("--outer-loop", opt->outer_loop,
                  "the board seen by the cameras moves the set-point: on or off (default: "
                  "runtime.yaml outer_loop.enabled)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--shaper", opt->shaper,
                  "input shaper instead of shaper.yaml's: none, notch, zv, zvd, ei, robust")
      ->check(CLI::IsMember({"none", "notch", "zv", "zvd", "ei", "robust"}));
  cmd->add_option("--v-max", opt->v_max, "OTG speed limit instead of motion.yaml's [m/s]");
  cmd->add_option("--a-max", opt->a_max, "OTG acceleration limit [m/s²]");
  cmd->add_option("--omega-max", opt->omega_max, "OTG angular speed limit [rad/s]");
  cmd->add_option("--omega-dot-max", opt->omega_dot_max, "OTG angular acceleration limit [rad/s²]");
  cmd->add_option("--k-phi", opt->k_phi, "rotation weight K_φ ∈ [0, 1] (Eq. 6.49a)");
  cmd->add_option("--threads", opt->threads, "worker threads (0: one per core)")
      ->capture_default_str();
  cmd->add_option("--darts-per-turn", opt->darts_per_turn,
                  "darts per turn (1…3): the darts stay in the board until the turn is over; "
                  "--throws counts darts")
      ->capture_default_str();
  cmd->add_option("--json", opt->json, "print one JSON object to '-' (stdout)");
  cmd->add_flag("--detail", opt->detail, "with --json: every throw under throws_detail");
  cmd->add_option("--log", opt->log,
                  "record every throw into this folder (HDF5 throw logs + session.csv, "
                  "docs/log-format.md); runs single-threaded");
  cmd->callback([opt, &global] {
    auto fail = [](const std::string& m) {
      std::cerr << "simulate: " << m << '\n';
      throw CLI::RuntimeError(2);
    };
    if (opt->throws <= 0)
      fail("--throws must be positive (got " + std::to_string(opt->throws) + ")");
    if (!opt->json.empty() && opt->json != "-") fail("--json takes '-' (stdout)");
    if (opt->darts_per_turn < 1 || opt->darts_per_turn > 3) {
      fail("--darts-per-turn must lie in 1…3 (got " + std::to_string(opt->darts_per_turn) + ")");
    }
    config::LoadedConfig loaded = config::load_config_with_texts(global.config_dir);
    if (!opt->outer_loop.empty()) {  // on the texts, so that a --log records it
      config::apply_override(
          loaded.texts,
          "runtime.outer_loop.enabled=" + std::string(opt->outer_loop == "on" ? "true" : "false"));
      loaded.config = config::load_config_from_texts(loaded.texts);
    }
    config::Config& cfg = loaded.config;
    std::string error;
    const std::optional<model::TargetArea> target =
        target_and_profile(opt->target, opt->profile, cfg, &error);
    if (!target) fail(error);
    if (!opt->shaper.empty()) {
      for (motion::ShaperType t :
           {motion::ShaperType::kNone, motion::ShaperType::kNotch, motion::ShaperType::kZv,
            motion::ShaperType::kZvd, motion::ShaperType::kEi, motion::ShaperType::kRobust}) {
        if (motion::to_string(t) == opt->shaper) cfg.shaper.type = t;
      }
    }
    auto limit = [&](double v, double& field, const char* name) {
      if (v == 0.0) return;
      if (!(v > 0.0)) fail(std::string(name) + " must be positive");
      field = v;
    };
    limit(opt->v_max, cfg.motion.limits.v_max, "--v-max");
    limit(opt->a_max, cfg.motion.limits.a_max, "--a-max");
    limit(opt->omega_max, cfg.motion.limits.omega_max, "--omega-max");
    limit(opt->omega_dot_max, cfg.motion.limits.omega_dot_max, "--omega-dot-max");
    if (opt->k_phi != -1.0) {
      if (!(opt->k_phi >= 0.0 && opt->k_phi <= 1.0)) fail("--k-phi must lie in [0, 1]");
      cfg.rotation.k_phi = opt->k_phi;
    }

    runtime::MonteCarloOptions mo;
    mo.throws = opt->throws;
    mo.target = *target;
    mo.seed = opt->seed;
    mo.profile = opt->profile;
    mo.plant = opt->plant == "rigid" ? sim::PlantKind::kRigid : sim::PlantKind::kElastic;
    try {
      mo.world = sim::load_world(opt->world);
    } catch (const ConfigError& e) {
      fail(std::string("--world: ") + e.what());
    }
    mo.threads = opt->threads;
    mo.darts_per_turn = opt->darts_per_turn;
    std::unique_ptr<io::FlightRecorder> recorder;
    if (!opt->log.empty()) {
      io::RecorderParams rp = cfg.recorder;
      rp.folder = opt->log;
      recorder = std::make_unique<io::FlightRecorder>(
          rp, io::RecorderContext{loaded.texts, io::software_version()});
      if (recorder->health().state != io::RecorderState::kOk) {
        fail("--log " + opt->log + ": " + recorder->health().message);
      }
      mo.recorder = recorder.get();
    }
    const std::function<void(int, int)> progress = terminal_progress();
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<runtime::ThrowReport> reports;
    try {
      reports = runtime::run_monte_carlo(cfg, mo, progress);
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const runtime::MonteCarloSummary s = runtime::summarise(reports, opt->darts_per_turn);
    const std::string name = model::to_string(*target);
    if (opt->json == "-") {
      print_json(s, reports, name, opt->profile, opt->world, cfg.runtime.outer_loop.enabled,
                 opt->seed, opt->detail, wall);
    } else {
      print_table(
          s, name, opt->profile,
          opt->world + (cfg.runtime.outer_loop.enabled ? ", outer loop on" : ", outer loop off"),
          wall);
    }
  });
}

void register_realtime_commands(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    double seconds = 30.0;
    std::string target = "T20";
    double throw_every = 3.0;
    std::string json;
    EngineChoice engine;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "realtime",
      "Run the engine paced by the clock against the embedded simulator (the operator "
      "application's engine, without the window): arm a target, let the simulated player throw "
      "every few seconds, and report hits, control rate, overruns and the engine latency");
  cmd->add_option("--seconds", opt->seconds, "how long to run [s]")
      ->check(CLI::Range(1.0, 3600.0))
      ->capture_default_str();
  cmd->add_option("--target", opt->target, "target area (T20, D5, BULL, …)")->capture_default_str();
  cmd->add_option("--throw-every", opt->throw_every, "seconds between throws")
      ->check(CLI::Range(1.0, 60.0))
      ->capture_default_str();
  cmd->add_option("--json", opt->json, "print one JSON object to '-' (stdout)");
  add_engine_options(cmd, opt->engine);
  cmd->callback([opt, &global] {
    auto fail = [](const std::string& m) {
      std::cerr << "realtime: " << m << '\n';
      throw CLI::RuntimeError(2);
    };
    const config::LoadedConfig loaded = config::load_config_with_texts(global.config_dir);
    const config::Config& cfg = loaded.config;
    std::string error;
    const std::optional<model::TargetArea> target =
        target_and_profile(opt->target, opt->engine.profile, cfg, &error);
    if (!target) fail(error);
    const std::unique_ptr<runtime::Engine> engine = make_engine_or_fail(
        "realtime", opt->engine, loaded, /*auto_enable=*/true, global.log_level);
    const bool robot = !engine->info().simulated;
    engine->start();
    spdlog::info("engine started: {:g} s at {}{}", opt->seconds, opt->target,
                 robot ? "" : fmt::format(", a simulated throw every {:g} s", opt->throw_every));
    auto wait_state = [&](runtime::CatchState s, double timeout) {
      const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
      while (engine->snapshot().state != s && std::chrono::steady_clock::now() < end) {
        engine->heartbeat();
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      return engine->snapshot().state == s;
    };
    if (!wait_state(runtime::CatchState::kReady, 10.0)) {
      fail(std::string("the engine did not get ready: ") + engine->snapshot().reason.data());
    }
    if (const runtime::CommandResult r = engine->arm(*target); !r.ok()) fail(r.message);
    if (!robot) (void)engine->set_auto_throw(true, opt->throw_every);
    const auto t0 = std::chrono::steady_clock::now();
    const auto t_end = t0 + std::chrono::duration<double>(opt->seconds);
    while (std::chrono::steady_clock::now() < t_end) {
      engine->heartbeat();  // this loop is the operator (runtime.yaml watchdog.operator_timeout)
      // A robot has no simulated player to re-arm: arm again after each catch, as an operator.
      if (robot && engine->snapshot().state == runtime::CatchState::kReady) {
        (void)engine->arm(*target);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const runtime::Snapshot s = engine->snapshot();
    engine->stop();
    spdlog::info("engine stopped after {:.1f} s: {} throws, {} hits, state {}", wall, s.throws,
                 s.hits, runtime::to_string(s.state));
    const io::RecorderHealth rh = engine->recorder_health();
    const double minutes = wall / 60.0;
    if (opt->json == "-") {
      Json j;
      j["seconds"] = num(wall);
      j["throws"] = s.throws;
      j["hits"] = s.hits;
      j["state"] = runtime::to_string(s.state);
      j["fault"] = reason_text(s);
      j["control_rate_hz"] = num(s.control_rate);
      j["control_cycles"] = s.control_cycles;
      j["overruns"] = s.overruns;
      j["overruns_per_minute"] = num(static_cast<double>(s.overruns) / minutes);
      j["latency_us"] = {{"p50", num(s.latency_p50, 1e6)},
                         {"p99", num(s.latency_p99, 1e6)},
                         {"max", num(s.latency_max, 1e6)}};
      j["wake_latency_p99_us"] = num(s.wake_latency_p99, 1e6);
      j["camera_rate_hz"] = num(s.camera_rate);
      j["camera_frames_dropped"] = s.camera_frames_dropped;
      j["throws_logged"] = rh.throws_written;
      print_json_line(std::cout, j);
    } else {
      std::printf("%.1f s real time at %s: %d throws, %d hits; state %s %s\n", wall,
                  model::to_string(*target).c_str(), s.throws, s.hits, runtime::to_string(s.state),
                  s.reason.data());
      std::printf(
          "  control %.0f Hz, %llu cycles, %llu overruns (%.0f per minute), wake p99 %.1f µs\n",
          s.control_rate, static_cast<unsigned long long>(s.control_cycles),
          static_cast<unsigned long long>(s.overruns), static_cast<double>(s.overruns) / minutes,
          s.wake_latency_p99 * 1e6);
      std::printf("  latency frame → torque [µs]: p50 %.1f  p99 %.1f  max %.1f; cameras %.0f Hz\n",
                  s.latency_p50 * 1e6, s.latency_p99 * 1e6, s.latency_max * 1e6, s.camera_rate);
    }
  });
}

}  // namespace dartcatch::cli

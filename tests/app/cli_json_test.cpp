// The JSON of dartcatch-cli's `--json -` (simulate, realtime, move, rt-latency, natnet-dump) as
// a script reads it (child process): stdout parses with nlohmann/json, every key that scripts
// and docs/benchmarks.md use is there with a value of its type, and a string with a quote and a
// backslash in it comes out escaped (issue 15, item 6).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_run.hpp"
#include "engine/io/log_test_util.hpp"
#include "engine/io/natnet_test_util.hpp"

namespace dartcatch {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using Keys = std::set<std::string>;

/// Every line of `out` as one JSON object (a failure names the line that is not).
std::vector<Json> parse_lines(const std::string& out) {
  std::vector<Json> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    Json j = Json::parse(line, nullptr, /*allow_exceptions=*/false);
    EXPECT_TRUE(j.is_object()) << "not a JSON object: " << line;
    if (j.is_object()) lines.push_back(std::move(j));
  }
  return lines;
}

/// The one JSON object a command printed.
Json parse_one(const test_cli::CliRun& r) {
  EXPECT_EQ(r.status, 0) << r.err;
  std::vector<Json> lines = parse_lines(r.out);
  EXPECT_EQ(lines.size(), 1u) << r.out;
  return lines.empty() ? Json() : lines.front();
}

Keys keys_of(const Json& j) {
  Keys k;
  for (auto it = j.begin(); it != j.end(); ++it) k.insert(it.key());
  return k;
}

/// A measured value: a number, or null where it is not defined (NaN, nothing measured).
bool number_or_null(const Json& j) { return j.is_number() || j.is_null(); }

/// Each of `keys` of `j` is a number or null.
void expect_numbers(const Json& j, const Keys& keys, const std::string& where) {
  for (const std::string& k : keys) {
    EXPECT_TRUE(j.contains(k) && number_or_null(j[k])) << where << "." << k << ": " << j.dump();
  }
}

const Keys kMedianP95{"median", "p95"};

void expect_simulate_summary(const Json& j) {
  EXPECT_EQ(keys_of(j), (Keys{"throws",
                              "hits",
                              "hit_rate",
                              "target",
                              "profile",
                              "world",
                              "outer_loop",
                              "seed",
                              "impacted",
                              "faults",
                              "miss_mm",
                              "prediction_error_mm_150ms",
                              "prediction_error_mm_final",
                              "prediction_error_mm_final_robot",
                              "positioning_error_mm",
                              "positioning_error_robot_mm",
                              "seen_impact_error_mm",
                              "landing_offset_mm",
                              "prediction_offset_mm",
                              "release_to_detection_ms",
                              "release_to_first_prediction_ms",
                              "release_to_settled_ms",
                              "release_to_impact_ms",
                              "latency_us",
                              "force_fallbacks",
                              "overruns",
                              "slack_cycles",
                              "min_planned_force_n",
                              "min_plant_force_n",
                              "settled_after_impact",
                              "ekf_updates_rejected",
                              "throws_with_rejected_updates",
                              "ekf_restarts",
                              "darts_per_turn",
                              "turns",
                              "hit_rate_by_dart",
                              "throws_by_dart",
                              "dart_collisions",
                              "blocked_before_throw",
                              "plan_blocked",
                              "wall_time_s",
                              "throws_detail"}));
  for (const char* k : {"throws", "hits", "seed", "impacted", "faults", "force_fallbacks",
                        "overruns", "slack_cycles", "settled_after_impact", "ekf_updates_rejected",
                        "throws_with_rejected_updates", "ekf_restarts"}) {
    EXPECT_TRUE(j[k].is_number_integer()) << k;
  }
  expect_numbers(j, {"hit_rate", "wall_time_s", "min_planned_force_n", "min_plant_force_n"},
                 "simulate");
  EXPECT_TRUE(j["outer_loop"].is_boolean());
  for (const char* k : {"landing_offset_mm", "prediction_offset_mm"}) {
    EXPECT_EQ(keys_of(j[k]), (Keys{"x", "y", "x_standard_error", "y_standard_error", "throws"}))
        << k;
  }
  EXPECT_EQ(keys_of(j["seen_impact_error_mm"]), kMedianP95);
  EXPECT_EQ(keys_of(j["miss_mm"]), (Keys{"median", "p95", "max"}));
  expect_numbers(j["miss_mm"], {"median", "p95", "max"}, "miss_mm");
  for (const char* k :
       {"prediction_error_mm_150ms", "prediction_error_mm_final", "prediction_error_mm_final_robot",
        "positioning_error_mm", "positioning_error_robot_mm", "release_to_detection_ms",
        "release_to_first_prediction_ms", "release_to_settled_ms", "release_to_impact_ms"}) {
    EXPECT_EQ(keys_of(j[k]), kMedianP95) << k;
    expect_numbers(j[k], kMedianP95, k);
  }
  EXPECT_EQ(keys_of(j["latency_us"]), (Keys{"p50", "p99", "max"}));
  expect_numbers(j["latency_us"], {"p50", "p99", "max"}, "latency_us");
}

TEST(CliJson, SimulateDetailHasEveryKey) {
  const test_log::TempDir dir("cli_json");
  const Json j = parse_one(
      test_cli::cli(dir.path, "simulate --throws 2 --threads 1 --seed 3 --detail --json -"));
  ASSERT_TRUE(j.is_object());
  expect_simulate_summary(j);
  EXPECT_EQ(j["throws"], 2);
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["target"], "T20");
  EXPECT_EQ(j["profile"], "amateur");
  EXPECT_EQ(j["overruns"], 0);
  ASSERT_TRUE(j["throws_detail"].is_array());
  ASSERT_EQ(j["throws_detail"].size(), 2u);
  for (const Json& t : j["throws_detail"]) {
    EXPECT_EQ(keys_of(t), (Keys{"index",
                                "seed",
                                "hit",
                                "area",
                                "miss_mm",
                                "impact_board_mm",
                                "prediction_error_mm_150ms",
                                "prediction_error_mm_final",
                                "prediction_error_mm_final_robot",
                                "positioning_error_mm",
                                "positioning_error_robot_mm",
                                "outer_loop_offset",
                                "seen_impact_board_mm",
                                "seen_impact_error_mm",
                                "seen_minus_predicted_mm",
                                "seen_minus_target_mm",
                                "setpoint_lag_mm",
                                "tracking_error_mm",
                                "frame_displacement_mm",
                                "detection_ms",
                                "first_prediction_ms",
                                "settled_ms",
                                "impact_ms",
                                "move_start_ms",
                                "move_from",
                                "move_to",
                                "force_fallbacks",
                                "slack_cycles",
                                "min_planned_force_n",
                                "min_plant_force_n",
                                "ekf_updates_rejected",
                                "ekf_restarts",
                                "dart_in_turn",
                                "stuck_darts",
                                "stuck_darts_seen",
                                "collided",
                                "impact_angle_deg",
                                "blocked_before_throw",
                                "plan_blocked",
                                "plan_gap_mm",
                                "target_point_mm",
                                "state",
                                "fault"}));
    EXPECT_TRUE(t["hit"].is_boolean());
    EXPECT_TRUE(t["area"].is_string());
    EXPECT_TRUE(t["state"].is_string());
    EXPECT_TRUE(t["fault"].is_string());
    for (const char* k : {"move_from", "move_to", "outer_loop_offset"}) {
      EXPECT_EQ(keys_of(t[k]), (Keys{"x_mm", "y_mm", "phi_deg"})) << k;
      expect_numbers(t[k], {"x_mm", "y_mm", "phi_deg"}, k);
    }
    ASSERT_TRUE(t["impact_board_mm"].is_array());
    EXPECT_EQ(t["impact_board_mm"].size(), 2u);
    expect_numbers(
        t,
        {"miss_mm", "prediction_error_mm_150ms", "prediction_error_mm_final",
         "prediction_error_mm_final_robot", "positioning_error_mm", "positioning_error_robot_mm",
         "setpoint_lag_mm", "tracking_error_mm", "frame_displacement_mm", "detection_ms",
         "first_prediction_ms", "settled_ms", "impact_ms"},
        "throws_detail");
  }
}

// A turn (issue 19): three darts that stay in the board; the rates per dart of the turn and the
// collisions come with the summary, and each dart says where it was in its turn.
TEST(CliJson, SimulateTurnsReportRatesPerDartAndCollisions) {
  const test_log::TempDir dir("cli_json");
  const Json j = parse_one(test_cli::cli(
      dir.path, "simulate --darts-per-turn 3 --throws 3 --threads 1 --seed 2 --detail --json -"));
  ASSERT_TRUE(j.is_object());
  expect_simulate_summary(j);
  EXPECT_EQ(j["darts_per_turn"], 3);
  EXPECT_EQ(j["turns"], 1);
  ASSERT_TRUE(j["hit_rate_by_dart"].is_array());
  ASSERT_EQ(j["hit_rate_by_dart"].size(), 3u);
  int hits = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    ASSERT_TRUE(j["hit_rate_by_dart"][k].is_number()) << k;
    EXPECT_EQ(j["throws_by_dart"][k], 1) << k;
    hits += j["hit_rate_by_dart"][k].get<double>() > 0.5 ? 1 : 0;
  }
  EXPECT_EQ(j["hits"], hits);  // hit_rate is over every dart
  EXPECT_TRUE(j["dart_collisions"].is_number_integer());
  for (std::size_t k = 0; k < 3; ++k) {
    const Json& t = j["throws_detail"][k];
    EXPECT_EQ(t["dart_in_turn"], static_cast<int>(k));
    EXPECT_EQ(t["stuck_darts"], static_cast<int>(k)) << "the darts before it stay in the board";
    EXPECT_TRUE(t["collided"].is_boolean());
  }
  // One dart per turn is what simulate always did; a turn has 1…3 darts.
  const Json one = parse_one(test_cli::cli(dir.path, "simulate --throws 1 --threads 1 --json -"));
  EXPECT_EQ(one["darts_per_turn"], 1);
  EXPECT_EQ(one["turns"], 1);
  for (const char* bad : {"0", "4", "-1"}) {
    const test_cli::CliRun r =
        test_cli::cli(dir.path, std::string("simulate --throws 3 --darts-per-turn ") + bad);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find("--darts-per-turn must lie in 1"), std::string::npos) << r.err;
  }
}

// A profile named with a quote and a backslash (thrower.yaml is the user's): the JSON stays
// valid and carries the name as it is — pasted between quotes it would end the string early.
TEST(CliJson, SimulateEscapesAQuoteInTheProfileName) {
  const test_log::TempDir dir("cli_json");
  const fs::path config = dir.path / "config";
  fs::copy(fs::path(DARTCATCH_SOURCE_DIR) / "resources" / "config", config,
           fs::copy_options::recursive);
  const fs::path thrower = config / "thrower.yaml";
  std::string yaml = test_cli::slurp(thrower);
  const std::string from = "- name: fast ";
  const std::size_t at = yaml.find(from);
  ASSERT_NE(at, std::string::npos) << "thrower.yaml has no profile 'fast'";
  yaml.replace(at, from.size(), "- name: 'o\"brien\\x' ");
  std::ofstream(thrower, std::ios::binary) << yaml;
  const std::string name = "o\"brien\\x";
  const Json j = parse_one(test_cli::cli(
      dir.path,
      "--config " + config.string() + " simulate --throws 1 --profile 'o\"brien\\x' --json -"));
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["profile"], name);
  EXPECT_EQ(j["throws"], 1);
}

TEST(CliJson, RealtimeHasEveryKey) {
  const test_log::TempDir dir("cli_json");
  const Json j = parse_one(test_cli::cli(dir.path, "realtime --seconds 1 --json -"));
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(keys_of(j), (Keys{"seconds", "throws", "hits", "state", "fault", "control_rate_hz",
                              "control_cycles", "overruns", "overruns_per_minute", "latency_us",
                              "wake_latency_p99_us", "camera_rate_hz", "camera_frames_dropped",
                              "throws_logged"}));
  for (const char* k :
       {"throws", "hits", "control_cycles", "overruns", "camera_frames_dropped", "throws_logged"}) {
    EXPECT_TRUE(j[k].is_number_integer()) << k;
  }
  EXPECT_TRUE(j["state"].is_string());
  EXPECT_TRUE(j["fault"].is_string());
  expect_numbers(j,
                 {"seconds", "control_rate_hz", "overruns_per_minute", "wake_latency_p99_us",
                  "camera_rate_hz"},
                 "realtime");
  EXPECT_EQ(keys_of(j["latency_us"]), (Keys{"p50", "p99", "max"}));
  expect_numbers(j["latency_us"], {"p50", "p99", "max"}, "latency_us");
}

TEST(CliJson, MoveHasEveryKey) {
  const test_log::TempDir dir("cli_json");
  const Json j = parse_one(test_cli::cli(dir.path, "move --to 0.1,0.05,0.2 --time 0.05 --json -"));
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(keys_of(j), Keys{"moves"});
  ASSERT_TRUE(j["moves"].is_array());
  ASSERT_EQ(j["moves"].size(), 1u);
  const Json& m = j["moves"][0];
  EXPECT_EQ(keys_of(m),
            (Keys{"name", "target", "duration_ms", "max_position_error_mm", "max_angle_error_mrad",
                  "final_position_error_mm", "final_angle_error_mrad", "min_cable_force_n",
                  "max_cable_force_n", "max_torque_nm", "fallbacks", "faults", "slack_ms",
                  "residual_frame_mm", "fault"}));
  EXPECT_EQ(m["name"], "to 0.1,0.05,0.2");
  EXPECT_EQ(m["target"], Json({0.1, 0.05, 0.2}));
  EXPECT_TRUE(m["fault"].is_string());
  EXPECT_TRUE(m["fallbacks"].is_number_integer());
  EXPECT_TRUE(m["faults"].is_number_integer());
  expect_numbers(m,
                 {"duration_ms", "max_position_error_mm", "max_angle_error_mrad",
                  "final_position_error_mm", "final_angle_error_mrad", "min_cable_force_n",
                  "max_cable_force_n", "max_torque_nm", "slack_ms", "residual_frame_mm"},
                 "moves[0]");
  // Translation [mm] and rotation [mrad] apart (they were once summed as one "mm"): 50 ms into
  // the move from home to (0.1 m, 0.05 m, 0.2 rad) the board is still short of both.
  const double xy = m["final_position_error_mm"], phi = m["final_angle_error_mrad"];
  EXPECT_GT(xy, 90.0);
  EXPECT_LE(xy, std::hypot(100.0, 50.0) + 0.1);
  EXPECT_GT(phi, 100.0);
  EXPECT_LE(phi, 200.1);
}

TEST(CliJson, RtLatencyHasEveryKey) {
  const test_log::TempDir dir("cli_json");
  const Json j = parse_one(test_cli::cli(dir.path, "rt-latency --seconds 0.1 --compare --json -"));
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(keys_of(j), (Keys{"rate_hz", "overrun_policy", "work_us", "load_average", "runs"}));
  expect_numbers(j, {"rate_hz", "work_us"}, "rt-latency");
  EXPECT_TRUE(j["overrun_policy"].is_string());
  EXPECT_TRUE(j["load_average"].is_string());
  ASSERT_TRUE(j["runs"].is_array());
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs"][0]["label"], "normal");
  for (const Json& r : j["runs"]) {
    EXPECT_EQ(keys_of(r), (Keys{"label", "seconds", "cycles", "overruns", "overruns_per_minute",
                                "skipped_cycles", "max_consecutive_overruns", "wake_latency_us",
                                "cycle_time_us", "bootstrap"}));
    for (const char* k : {"cycles", "overruns", "skipped_cycles", "max_consecutive_overruns"}) {
      EXPECT_TRUE(r[k].is_number_integer()) << k;
    }
    expect_numbers(r, {"seconds", "overruns_per_minute"}, "runs");
    for (const char* h : {"wake_latency_us", "cycle_time_us"}) {
      EXPECT_EQ(keys_of(r[h]), (Keys{"p50", "p99", "p999", "max", "mean"})) << h;
      expect_numbers(r[h], {"p50", "p99", "p999", "max", "mean"}, h);
    }
    const Json& b = r["bootstrap"];
    EXPECT_EQ(keys_of(b), (Keys{"mlockall", "sched_fifo", "fifo_priority", "affinity", "cpu",
                                "timer_slack", "name", "stack_prefault"}));
    for (const char* k :
         {"mlockall", "sched_fifo", "affinity", "timer_slack", "name", "stack_prefault"}) {
      EXPECT_TRUE(b[k].is_string()) << k;
    }
    EXPECT_TRUE(b["fifo_priority"].is_number_integer());
    EXPECT_TRUE(b["cpu"].is_number_integer());
  }
}

// natnet-dump against the real NatNet server on loopback (streaming 3 labeled markers a frame,
// bitstream 4.1): one object per frame with every key of docs/natnet.md.
TEST(CliJson, NatnetDumpPrintsOneObjectPerFrame) {
  namespace nn = test::natnet;
  const test_log::TempDir dir("cli_json");
  nn::ServerOptions so;
  so.version = {4, 1, 0, 0};
  nn::LoopbackServer server(so);
  const std::string args =
      "natnet-dump --server 127.0.0.1:" + std::to_string(server.command_port()) +
      " --local 127.0.0.1" + " --data-port " + std::to_string(nn::free_udp_port()) +
      " --frames 3 --timeout 5 --json -";
  const test_cli::CliRun r = test_cli::cli(dir.path, args);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<Json> frames = parse_lines(r.out);
  ASSERT_EQ(frames.size(), 3u) << r.out;
  for (const Json& f : frames) {
    EXPECT_EQ(keys_of(f),
              (Keys{"frame", "bitstream", "timestamp", "timecode", "params", "ticks",
                    "precision_timestamp", "latency_ms", "capture_time_ns", "arrival_time_ns",
                    "clock_synchronised", "markers", "legacy_markers", "rigid_bodies"}));
    EXPECT_EQ(f["bitstream"], "4.1");
    EXPECT_TRUE(f["frame"].is_number_integer());
    EXPECT_TRUE(f["timecode"].is_string());
    EXPECT_TRUE(f["clock_synchronised"].is_boolean());
    EXPECT_EQ(keys_of(f["ticks"]), (Keys{"mid_exposure", "data_received", "transmit"}));
    EXPECT_EQ(keys_of(f["precision_timestamp"]), (Keys{"seconds", "fraction"}));
    EXPECT_EQ(keys_of(f["latency_ms"]), (Keys{"system", "software", "transit", "total"}));
    expect_numbers(f["latency_ms"], {"system", "software", "transit", "total"}, "latency_ms");
    EXPECT_TRUE(f["latency_ms"]["system"].is_number());  // the server sends MidExposure
    ASSERT_EQ(f["markers"].size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      const Json& m = f["markers"][i];
      EXPECT_EQ(keys_of(m),
                (Keys{"id", "model", "member", "position", "size", "residual", "params"}));
      EXPECT_EQ(m["model"], 5);
      EXPECT_EQ(m["member"], static_cast<int>(i) + 1);
      ASSERT_EQ(m["position"].size(), 3u);
      // Floats with all their digits (%.9g): they read back as the same float.
      EXPECT_EQ(m["position"][0].get<float>(), 0.1f * static_cast<float>(i));
      EXPECT_EQ(m["size"].get<float>(), 0.014f);
    }
    EXPECT_TRUE(f["legacy_markers"].is_array());
    EXPECT_TRUE(f["rigid_bodies"].is_array());
  }
}

}  // namespace
}  // namespace dartcatch

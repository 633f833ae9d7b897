// Throw logs of the flight recorder (docs/log-format.md):
//   `dartcatch-cli export FILE --csv [--out DIR] [--force]`: CSV files PlotJuggler opens, one per
//     rate (FILE's stem + _cycles.csv, _frames.csv, _events.csv); never overwrites without --force.
//   `dartcatch-cli replay FILE [--set file.key=value …] [--json -|PATH]`: re-runs tracking and
//     rotation planning on the logged raw frames with the logged configuration (overrides
//     applied) and reports the difference to the original run.
// A corrupt or truncated log, an unknown --set key or an out-of-range value is refused with a
// message naming it (exit 1 for the log, 2 for the configuration); nothing is written then.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/json_output.hpp"
#include "config/config.hpp"
#include "io/log/csv_export.hpp"
#include "io/log/throw_log.hpp"
#include "runtime/replay/tracking_replay.hpp"

namespace dartcatch::cli {
namespace {

namespace fs = std::filesystem;

struct ExportOptions {
  std::string file;
  bool csv = false;
  std::string out;
  bool force = false;
};

struct ReplayOptions {
  std::string file;
  std::vector<std::string> sets;
  std::string json;
  bool force = false;
};

void run_export(const ExportOptions& o) {
  if (!o.csv) {
    std::cerr << "export: choose a format (--csv)\n";
    throw CLI::RuntimeError(1);
  }
  const io::ThrowLog log = io::read_throw_log(o.file);
  const fs::path out = o.out.empty() ? fs::path(o.file).parent_path() : fs::path(o.out);
  const std::vector<fs::path> files = io::export_csv(log, out.empty() ? "." : out, o.force);
  for (const fs::path& f : files) std::cout << f.string() << "\n";
}

std::string seconds(bool has, double t, double t0) {
  if (!has) return "—";
  char b[32];
  std::snprintf(b, sizeof b, "%.4f s", t - t0);
  return b;
}

std::string point(bool has, const Vec2& p) {
  if (!has) return "—";
  char b[64];
  std::snprintf(b, sizeof b, "(%+.5f, %+.5f) m", p.x(), p.y());
  return b;
}

/// A number of the replay's JSON: every digit (a bit-exact replay prints 0 differences).
Json exact(double v) { return json_number(v, 17); }

Json summary_json(const replay::ReplaySummary& s) {
  auto opt = [](bool has, Json v) { return has ? std::move(v) : Json(nullptr); };
  auto vec = [](std::initializer_list<double> v) {
    Json a = Json::array();
    for (const double x : v) a.push_back(exact(x));
    return a;
  };
  Json j;
  j["detection_time"] = opt(s.detected, exact(s.detection_time));
  j["first_valid_prediction_time"] = opt(s.first_valid, exact(s.first_valid_time));
  j["impact_event_time"] = opt(s.impact_event, exact(s.impact_event_time));
  j["lead_prediction_time"] = opt(s.has_lead_prediction, exact(s.lead_prediction_time));
  j["lead_prediction"] =
      opt(s.has_lead_prediction, vec({s.lead_prediction.x(), s.lead_prediction.y()}));
  j["final_prediction"] =
      opt(s.has_final_prediction, vec({s.final_prediction.x(), s.final_prediction.y()}));
  j["final_set_point"] =
      opt(s.has_final_set_point,
          vec({s.final_set_point.x(), s.final_set_point.y(), s.final_set_point.z()}));
  return j;
}

/// `replay --json`: the two runs' summaries and their differences.
Json replay_json(const replay::ReplayResult& r, const io::ThrowLog& log) {
  const replay::ReplaySummary& a = r.original;
  const replay::ReplaySummary& b = r.replayed;
  auto diff = [](bool x, bool y, Json v) { return x && y ? std::move(v) : Json(nullptr); };
  Json d;
  d["detection_time"] = diff(a.detected, b.detected, exact(b.detection_time - a.detection_time));
  d["first_valid_prediction_time"] =
      diff(a.first_valid, b.first_valid, exact(b.first_valid_time - a.first_valid_time));
  d["lead_prediction"] = diff(a.has_lead_prediction, b.has_lead_prediction,
                              exact((b.lead_prediction - a.lead_prediction).norm()));
  d["final_prediction"] = diff(a.has_final_prediction, b.has_final_prediction,
                               exact((b.final_prediction - a.final_prediction).norm()));
  const bool sp = a.has_final_set_point && b.has_final_set_point;
  d["final_set_point"] =
      diff(sp, true, exact((b.final_set_point - a.final_set_point).head<2>().norm()));
  d["final_set_point_angle"] = diff(sp, true, exact(b.final_set_point.z() - a.final_set_point.z()));
  d["max_set_point"] = exact(r.max_set_point_difference);
  d["max_set_point_angle"] = exact(r.max_set_point_angle_difference);
  d["validity_differences"] = r.validity_differences;
  Json j;
  j["file"] = log.path.string();
  j["throw_index"] = log.header.index;
  j["target"] = log.target_name;
  j["frames"] = r.frames.size();
  // What the tracker started from (a turn's later darts: the darts already in the board).
  j["start"] = log.has_start
                   ? Json{{"turn", log.start.turn != 0}, {"stuck_darts", log.start.stuck_darts}}
                   : Json(nullptr);
  j["impact_reference_time"] = exact(r.impact_reference_time);
  j["lead_time"] = exact(r.lead_time);
  j["original"] = summary_json(a);
  j["replayed"] = summary_json(b);
  j["difference"] = std::move(d);
  j["identical"] = r.identical;
  j["first_difference"] = r.first_difference;
  return j;
}

void run_replay(const ReplayOptions& o) {
  const io::ThrowLog log = io::read_throw_log(o.file);
  io::ConfigTexts texts = log.config;
  for (const std::string& s : o.sets) config::apply_override(texts, s);
  const config::LoggedConfig logged = config::load_logged_config(texts, o.file + ":/config/");
  if (!logged.completed.empty()) std::cerr << "replay: " << o.file << ": " << logged.note() << '\n';
  const config::Config& config = logged.config;
  const replay::ReplayResult r =
      replay::replay_tracking(log, config, config.recorder.replay_lead_time);
  if (!o.json.empty()) {
    const Json j = replay_json(r, log);
    if (o.json == "-") {
      (void)print_json_line(std::cout, j);
    } else {
      if (fs::exists(o.json) && !o.force) {
        std::cerr << "replay: " << o.json << " exists (use --force to overwrite)\n";
        throw CLI::RuntimeError(1);
      }
      std::ofstream file(o.json);
      (void)print_json_line(file, j);
    }
    return;
  }
  const double t0 = log.header.start_time;
  std::printf("%s: throw %u, target %s, %zu frames, %zu override(s); times from the throw start\n",
              o.file.c_str(), log.header.index, log.target_name.c_str(), r.frames.size(),
              o.sets.size());
  if (log.has_start && (log.start.turn != 0 || log.start.stuck_darts > 0)) {
    std::printf("started %s, %d dart(s) in the board\n",
                log.start.turn != 0 ? "in a turn" : "outside a turn", log.start.stuck_darts);
  }
  std::printf("%-34s %-26s %-26s\n", "", "original", "replayed");
  auto row = [](const char* what, const std::string& a, const std::string& b) {
    std::printf("%-34s %-26s %-26s\n", what, a.c_str(), b.c_str());
  };
  row("throw detected", seconds(r.original.detected, r.original.detection_time, t0),
      seconds(r.replayed.detected, r.replayed.detection_time, t0));
  row("first valid prediction", seconds(r.original.first_valid, r.original.first_valid_time, t0),
      seconds(r.replayed.first_valid, r.replayed.first_valid_time, t0));
  char lead[64];
  std::snprintf(lead, sizeof lead, "prediction %.0f ms before impact", 1e3 * r.lead_time);
  row(lead, point(r.original.has_lead_prediction, r.original.lead_prediction),
      point(r.replayed.has_lead_prediction, r.replayed.lead_prediction));
  row("final prediction", point(r.original.has_final_prediction, r.original.final_prediction),
      point(r.replayed.has_final_prediction, r.replayed.final_prediction));
  auto sp = [](bool has, const Pose& p) {
    if (!has) return std::string("—");
    char b[80];
    std::snprintf(b, sizeof b, "(%+.5f, %+.5f, %+.4f)", p.x(), p.y(), p.z());
    return std::string(b);
  };
  row("final set-point [m, m, rad]", sp(r.original.has_final_set_point, r.original.final_set_point),
      sp(r.replayed.has_final_set_point, r.replayed.final_set_point));
  std::printf("max |Δ set-point|: %.6g m, %.6g rad; frames with different validity: %d\n",
              r.max_set_point_difference, r.max_set_point_angle_difference, r.validity_differences);
  std::printf("%s\n", r.identical ? "identical to the original run (bit for bit)"
                                  : ("differs from " + r.first_difference).c_str());
}

}  // namespace

void register_log_commands(CLI::App& app, const GlobalOptions& /*global*/) {
  auto eo = std::make_shared<ExportOptions>();
  CLI::App* ex = app.add_subcommand("export", "export a throw log (HDF5) for other tools");
  ex->add_option("FILE", eo->file, "throw log, e.g. logs/throw_0007.h5")->required();
  ex->add_flag("--csv", eo->csv, "CSV files for PlotJuggler: _cycles, _frames, _events");
  ex->add_option("--out", eo->out, "output folder (default: the log's folder)");
  ex->add_flag("--force", eo->force, "overwrite existing CSV files");
  ex->callback([eo] { run_export(*eo); });

  auto ro = std::make_shared<ReplayOptions>();
  CLI::App* re = app.add_subcommand(
      "replay", "re-run tracking and planning on a throw log's raw frames and compare");
  re->add_option("FILE", ro->file, "throw log")->required();
  re->add_option("--set", ro->sets, "override <file>.<key>=<value>, e.g. motion.limits.v_max=2")
      ->take_all();
  re->add_option("--json", ro->json, "write the result as JSON to PATH ('-' = stdout)");
  re->add_flag("--force", ro->force, "overwrite the --json file");
  re->callback([ro] { run_replay(*ro); });
}

}  // namespace dartcatch::cli

// `dartcatch-cli envelope --out DIR`: the catch envelope (issue 16). Sweeps the flight time of a
// thrower profile — its fixed-flight variant (sim::with_flight_time: the release speed solved so
// that the estimator's model flies the given time, the profile's aim, height and spin spread
// unchanged) — for a few targets, runs each point as `simulate` does (runtime::run_monte_carlo,
// lockstep, seeded) and writes the hit rate against the flight time: a markdown table on
// stdout, DIR/envelope.csv and DIR/envelope.png. Per target it names the shortest flight caught
// at ≥ 99 % and the limit that binds there, from the time budget of the throws: detection
// (release → first detection), prediction (→ first valid prediction, and its error), motion
// (the shaped set-point still short of x_set at the impact) and settling (the board away from
// its set-point at the impact). Columns and the classification of a miss in docs/benchmarks.md
// "Catch envelope".

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/engine_setup.hpp"
#include "config/config.hpp"
#include "report/plot.hpp"
#include "runtime/monte_carlo.hpp"
#include "sim/throw_sampling.hpp"

namespace dartcatch::cli {

namespace {

constexpr double kCaughtRate = 0.99;  ///< "caught" in the envelope's sense
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Why a throw missed: the first stage of the catch that did not make it before the impact.
enum class MissCause : std::uint8_t { kDetection, kPrediction, kMotion, kSettling, kCount };
constexpr std::array<const char*, 4> kCauseNames{"detection", "prediction", "motion", "settling"};

/// One point of the sweep: a target at a flight time.
struct EnvelopePoint {
  std::string target;
  double flight = 0.0;           ///< requested flight time (estimator's model) [s]
  double speed = 0.0;            ///< release speed at the centre of the release spread [m/s]
  runtime::MonteCarloSummary s;  ///< simulate's summary of the point
  double flight_min = 0.0, flight_max = 0.0;    ///< measured (true dart) flight times [s]
  double margin_median = 0.0, margin_p5 = 0.0;  ///< impact − move end [s]
  std::array<int, 4> misses{};                  ///< by MissCause
};

/// The stage that made the miss: no detection or no valid prediction before the impact; else
/// the largest of the miss's three parts at the impact (CatchLoop's ThrowReport) — the last
/// prediction's error (the move went to the wrong place), the set-point's lag behind x_set (the
/// move still under way: motion) and the board's distance from the set-point (settling:
/// vibration, tracking lag). A dart that missed the board face has no parts: motion if the
/// set-point was still moving less than one control cycle `cycle` [s] before the impact.
MissCause miss_cause(const runtime::ThrowReport& t, double cycle) {
  const double impact = std::isfinite(t.impact) ? t.impact : t.outcome.impact_time;
  if (!(t.detection < impact)) return MissCause::kDetection;
  if (!(t.first_prediction < impact)) return MissCause::kPrediction;
  if (!t.impacted) return impact - t.settled < cycle ? MissCause::kMotion : MissCause::kSettling;
  const double prediction = std::isfinite(t.prediction_error_final) ? t.prediction_error_final : 0;
  if (prediction >= t.setpoint_lag && prediction >= t.tracking_error) return MissCause::kPrediction;
  return t.setpoint_lag >= t.tracking_error ? MissCause::kMotion : MissCause::kSettling;
}

EnvelopePoint summarise_point(const std::string& target, double flight, double speed,
                              const std::vector<runtime::ThrowReport>& reports, double cycle) {
  EnvelopePoint p{target, flight, speed, runtime::summarise(reports)};
  std::vector<double> flights, margins;
  for (const runtime::ThrowReport& t : reports) {
    if (std::isfinite(t.impact)) {
      flights.push_back(t.impact);
      margins.push_back(t.impact - t.settled);
    }
    if (!t.hit) ++p.misses[static_cast<std::size_t>(miss_cause(t, cycle))];
  }
  p.flight_min = flights.empty() ? kNaN : *std::min_element(flights.begin(), flights.end());
  p.flight_max = flights.empty() ? kNaN : *std::max_element(flights.begin(), flights.end());
  p.margin_median = runtime::percentile(margins, 0.5);
  p.margin_p5 = runtime::percentile(margins, 0.05);
  return p;
}

/// The release speed for `flight` at the centre of the profile's release spread, after checking
/// that the thrower can produce the flight from every corner of it (z, y); "" or the reason.
std::string flight_speed(const config::Config& cfg, const sim::ThrowerParams& tp, double flight,
                         double* speed) {
  const model::DartModel model(cfg.dart);
  const double z_p = cfg.board.surface_z;
  sim::ThrowSample s;
  s.position = {0.0, 0.0, 0.5 * (tp.release_z[0] + tp.release_z[1])};
  *speed = sim::speed_for_flight(model, s, z_p, flight);
  for (double z : {tp.release_z[0], tp.release_z[1]}) {
    for (double y : {-tp.release_y, tp.release_y}) {
      s.position = {0.0, y, z};
      if (!std::isfinite(sim::speed_for_flight(model, s, z_p, flight)) || !std::isfinite(*speed)) {
        char m[160];
        std::snprintf(m, sizeof m,
                      "the thrower cannot produce a %.3f s flight (released at z = %.2f m, y = "
                      "%+.2f m: no speed up to 30 m/s reaches the board in that time)",
                      flight, z, y);
        return m;
      }
    }
  }
  return "";
}

/// The shortest flight from which on every longer swept flight of `pts` (one target, sorted by
/// flight) is caught at ≥ 99 %; the index, or −1 if the longest is not.
int frontier(const std::vector<const EnvelopePoint*>& pts) {
  int k = -1;
  for (int i = static_cast<int>(pts.size()) - 1; i >= 0; --i) {
    if (pts[static_cast<std::size_t>(i)]->s.hit_rate < kCaughtRate) break;
    k = i;
  }
  return k;
}

std::string ms(double v) {
  char b[32];
  std::snprintf(b, sizeof b, std::isfinite(v) ? "%.1f" : "–", v * 1e3);
  return b;
}

std::string misses_text(const EnvelopePoint& p) {
  std::string t;
  for (std::size_t c = 0; c < kCauseNames.size(); ++c) {
    if (p.misses[c] > 0) {
      t += (t.empty() ? "" : ", ") + std::to_string(p.misses[c]) + " " + kCauseNames[c];
    }
  }
  return t.empty() ? "none" : t;
}

/// The limit that binds at the frontier of one target, with its evidence: the dominant cause of
/// the misses at the next shorter flight (where the rate falls below 99 %), else at the frontier.
std::string binding_limit(const std::vector<const EnvelopePoint*>& pts, int k) {
  if (k < 0) return "no swept flight is caught at ≥ 99 %";
  const EnvelopePoint* at = pts[static_cast<std::size_t>(k)];
  const EnvelopePoint* below = k > 0 ? pts[static_cast<std::size_t>(k - 1)] : nullptr;
  const EnvelopePoint* evid = below != nullptr ? below : at;
  const auto top = std::max_element(evid->misses.begin(), evid->misses.end());
  char b[512];
  const std::string budget = "detection " + ms(at->s.detection_median) + " ms, first prediction " +
                             ms(at->s.first_prediction_median) + " ms, move end " +
                             ms(at->s.settled_median) + " ms, impact " + ms(at->s.impact_median) +
                             " ms (medians at " + ms(at->flight) + " ms), motion margin p5 " +
                             ms(at->margin_p5) + " ms";
  if (*top == 0) {
    std::snprintf(b, sizeof b, "none within the sweep (no miss%s); %s",
                  below != nullptr ? " below" : ", shortest swept flight", budget.c_str());
    return b;
  }
  const auto cause = static_cast<std::size_t>(top - evid->misses.begin());
  std::snprintf(b, sizeof b, "%s: at %s ms %d/%d caught, misses %s; %s", kCauseNames[cause],
                ms(evid->flight).c_str(), evid->s.hits, evid->s.throws, misses_text(*evid).c_str(),
                budget.c_str());
  return b;
}

/// The points of `target`, sorted by flight.
std::vector<const EnvelopePoint*> of_target(const std::vector<EnvelopePoint>& all,
                                            const std::string& target) {
  std::vector<const EnvelopePoint*> v;
  for (const EnvelopePoint& p : all) {
    if (p.target == target) v.push_back(&p);
  }
  std::sort(v.begin(), v.end(), [](auto* a, auto* b) { return a->flight < b->flight; });
  return v;
}

void write_csv(const std::filesystem::path& path, const std::vector<EnvelopePoint>& pts) {
  std::ofstream f(path);
  f << "target,flight_s,release_speed_mps,throws,hits,hit_rate,flight_min_s,flight_max_s,"
       "detection_ms,first_prediction_ms,move_end_ms,impact_ms,motion_margin_median_ms,"
       "motion_margin_p5_ms,prediction_error_final_p95_mm,positioning_error_p95_mm,"
       "miss_detection,miss_prediction,miss_motion,miss_settling,faults,slack_cycles\n";
  char b[512];
  for (const EnvelopePoint& p : pts) {
    const runtime::MonteCarloSummary& s = p.s;
    std::snprintf(b, sizeof b,
                  "%s,%.3f,%.3f,%d,%d,%.4f,%.4f,%.4f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.3f,%.3f,%d,%d,"
                  "%d,%d,%d,%ld\n",
                  p.target.c_str(), p.flight, p.speed, s.throws, s.hits, s.hit_rate, p.flight_min,
                  p.flight_max, s.detection_median * 1e3, s.first_prediction_median * 1e3,
                  s.settled_median * 1e3, s.impact_median * 1e3, p.margin_median * 1e3,
                  p.margin_p5 * 1e3, s.prediction_final_p95 * 1e3, s.positioning_p95 * 1e3,
                  p.misses[0], p.misses[1], p.misses[2], p.misses[3], s.faults, s.slack_cycles);
    f << b;
  }
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

void write_png(const std::filesystem::path& path, const std::vector<EnvelopePoint>& pts,
               const std::vector<std::string>& targets, const std::string& profile) {
  report::LinePlot rate{"Catch envelope, profile " + profile + " at fixed flight times",
                        "flight time [s]",
                        "hit rate [%]",
                        {}};
  for (const std::string& t : targets) {
    report::Series s{t, {}, {}, "", false, false};
    for (const EnvelopePoint* p : of_target(pts, t)) {
      s.x.push_back(p->flight);
      s.y.push_back(100.0 * p->s.hit_rate);
    }
    rate.series.push_back(std::move(s));
  }
  const auto sweep = of_target(pts, targets.front());
  const double lo = sweep.front()->flight, hi = sweep.back()->flight;
  rate.series.push_back({"99 %", {lo, hi}, {99.0, 99.0}, "#808080", false, true});
  report::LinePlot budget{"Time budget at " + targets.front() + " (medians)",
                          "flight time [s]",
                          "after release [ms]",
                          {}};
  const std::array<std::pair<const char*, double runtime::MonteCarloSummary::*>, 4> stages{
      {{"detection", &runtime::MonteCarloSummary::detection_median},
       {"first valid prediction", &runtime::MonteCarloSummary::first_prediction_median},
       {"move end (set-point at rest)", &runtime::MonteCarloSummary::settled_median},
       {"impact", &runtime::MonteCarloSummary::impact_median}}};
  for (const auto& [name, field] : stages) {
    report::Series s{name, {}, {}, "", false, false};
    for (const EnvelopePoint* p : sweep) {
      s.x.push_back(p->flight);
      s.y.push_back(1e3 * (p->s.*field));
    }
    budget.series.push_back(std::move(s));
  }
  report::save_plots(path.string(), {rate, budget}, 2);
}

void print_table(const std::vector<EnvelopePoint>& pts, const std::vector<std::string>& targets,
                 const std::string& profile, int throws, std::uint64_t seed, double wall) {
  std::printf(
      "Catch envelope: profile %s at fixed flight times, %d throws per point, seed %llu "
      "(%.0f s wall)\n\n",
      profile.c_str(), throws, static_cast<unsigned long long>(seed), wall);
  std::printf(
      "| target | flight [s] | speed [m/s] | hits | rate | detection [ms] | first "
      "prediction [ms] | move end [ms] | impact [ms] | margin p5 [ms] | positioning p95 "
      "[mm] | misses | slack |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& t : targets) {
    for (const EnvelopePoint* p : of_target(pts, t)) {
      const runtime::MonteCarloSummary& s = p->s;
      std::printf(
          "| %s | %.3f | %.2f | %d/%d | %.1f %% | %s | %s | %s | %s | %s | %.2f | %s | "
          "%ld |\n",
          t.c_str(), p->flight, p->speed, s.hits, s.throws, 100.0 * s.hit_rate,
          ms(s.detection_median).c_str(), ms(s.first_prediction_median).c_str(),
          ms(s.settled_median).c_str(), ms(s.impact_median).c_str(), ms(p->margin_p5).c_str(),
          s.positioning_p95 * 1e3, misses_text(*p).c_str(), s.slack_cycles);
    }
  }
  std::printf("\n| target | shortest flight caught at ≥ 99 %% | binding limit |\n|---|---|---|\n");
  for (const std::string& t : targets) {
    const auto v = of_target(pts, t);
    const int k = frontier(v);
    char f[32] = "–";
    if (k >= 0) std::snprintf(f, sizeof f, "%.3f s", v[static_cast<std::size_t>(k)]->flight);
    std::printf("| %s | %s | %s |\n", t.c_str(), f, binding_limit(v, k).c_str());
  }
}

/// Comma-separated list.
std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

void register_envelope_commands(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::string out;
    int throws = 200;
    std::uint64_t seed = 1;
    std::string profile = "pro";
    std::string targets = "T20,D20,BULL,D3";
    std::vector<double> flights{0.18, 0.20, 0.22, 0.25, 0.30, 0.35, 0.45};
    int threads = 0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "envelope",
      "The catch envelope: hit rate against flight time (fixed-flight variants of a thrower "
      "profile) for a few targets, with the shortest flight caught at >= 99 % and the limit "
      "that binds there; a markdown table on stdout, DIR/envelope.csv and DIR/envelope.png");
  cmd->add_option("--out", opt->out, "folder for envelope.csv and envelope.png")->required();
  cmd->add_option("--throws", opt->throws, "throws per point (> 0)")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "seed of every point's run")->capture_default_str();
  cmd->add_option("--profile", opt->profile,
                  "thrower profile whose aim, height and spin spread the throws keep")
      ->capture_default_str();
  cmd->add_option("--targets", opt->targets, "comma-separated target areas")->capture_default_str();
  cmd->add_option("--flights", opt->flights, "flight times to sweep [s]")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--threads", opt->threads, "worker threads (0: one per core)")
      ->capture_default_str();
  cmd->callback([opt, &global] {
    auto fail = [](const std::string& m) {
      std::cerr << "envelope: " << m << '\n';
      throw CLI::RuntimeError(2);
    };
    if (opt->throws <= 0)
      fail("--throws must be positive (got " + std::to_string(opt->throws) + ")");
    if (opt->flights.empty()) fail("--flights needs at least one flight time");
    config::Config cfg = config::load_config(global.config_dir);
    const std::vector<std::string> targets = split(opt->targets);
    if (targets.empty()) fail("--targets needs at least one target");
    std::vector<model::TargetArea> areas;
    std::string error;
    for (const std::string& t : targets) {
      const std::optional<model::TargetArea> a = target_and_profile(t, opt->profile, cfg, &error);
      if (!a) fail(error);
      areas.push_back(*a);
    }
    const sim::ThrowerProfile base = *cfg.thrower_sim.find(opt->profile);
    std::vector<double> speeds;
    for (double f : opt->flights) {
      if (!(f > cfg.runtime.watchdog.camera_timeout) || !(f < 3.0)) {
        fail("--flights: " + std::to_string(f) + " s is outside (watchdog.camera_timeout, 3 s)");
      }
      double v = 0.0;
      if (std::string e = flight_speed(cfg, base.throws, f, &v); !e.empty()) fail(e);
      speeds.push_back(v);
      cfg.thrower_sim.profiles.push_back(sim::with_flight_time(base, f));
    }
    std::error_code ec;
    std::filesystem::create_directories(opt->out, ec);
    if (ec) fail("--out " + opt->out + ": " + ec.message());

    const auto t0 = std::chrono::steady_clock::now();
    const std::function<void(int, int)> progress = terminal_progress();
    std::vector<EnvelopePoint> points;
    for (std::size_t i = 0; i < areas.size(); ++i) {
      for (std::size_t j = 0; j < opt->flights.size(); ++j) {
        runtime::MonteCarloOptions mo;
        mo.throws = opt->throws;
        mo.target = areas[i];
        mo.seed = opt->seed;
        mo.profile = sim::with_flight_time(base, opt->flights[j]).name;
        mo.threads = opt->threads;
        std::fprintf(stderr, "envelope: %s at %.3f s\n", targets[i].c_str(), opt->flights[j]);
        points.push_back(summarise_point(model::to_string(areas[i]), opt->flights[j], speeds[j],
                                         runtime::run_monte_carlo(cfg, mo, progress),
                                         cfg.controller.sample_time));
      }
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::vector<std::string> names;
    for (const model::TargetArea& a : areas) names.push_back(model::to_string(a));
    const std::filesystem::path dir(opt->out);
    try {
      write_csv(dir / "envelope.csv", points);
      write_png(dir / "envelope.png", points, names, opt->profile);
    } catch (const std::runtime_error& e) {
      fail(e.what());
    }
    print_table(points, names, opt->profile, opt->throws, opt->seed, wall);
  });
}

}  // namespace dartcatch::cli

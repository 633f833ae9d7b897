#pragma once
// Many simulated throws in lockstep, in parallel over the cores (`dartcatch-cli simulate`,
// docs/benchmarks.md "Closed loop"). Each throw runs on a fresh CatchLoop and throw i always
// gets the seed throw_seed(seed, i), so the results do not depend on the number of threads.
// Offline: allocates, throws std::invalid_argument on bad options.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "runtime/catch_loop.hpp"

namespace dartcatch::runtime {

struct MonteCarloOptions {
  int throws = 100;
  model::TargetArea target{model::Ring::kTriple, 20};
  std::uint64_t seed = 1;
  std::string profile = "amateur";
  sim::PlantKind plant = sim::PlantKind::kElastic;
  sim::World world;  ///< the simulated world (sim/world.hpp; nominal: the configuration)
  int threads = 0;   ///< 0: one per hardware thread
  /// Darts per turn (1…3): `throws` darts in turns of this many (CatchLoop::run_turn; the last
  /// turn may be shorter); dart i of the run is dart i mod n of turn i / n and gets
  /// throw_seed(seed, i). 1: every throw on its own (run_throw), as before turns existed.
  int darts_per_turn = 1;
  /// Records every throw (throw_<i>.h5 + session.csv); the run is then single-threaded, since a
  /// recorder's rings have one producer. nullptr: no logs.
  io::FlightRecorder* recorder = nullptr;
};

/// Seed of throw `index` of a run with `seed` (SplitMix64 of the pair).
[[nodiscard]] std::uint64_t throw_seed(std::uint64_t seed, int index);

/// Runs the throws; `progress(done, total)` is called from worker threads (serialised) after
/// each throw if given. Reports are in throw order.
[[nodiscard]] std::vector<ThrowReport> run_monte_carlo(
    const config::Config& config, const MonteCarloOptions& options,
    const std::function<void(int, int)>& progress = {});

/// Percentile q ∈ [0, 1] of the finite values (linear interpolation); NaN if there are none.
[[nodiscard]] double percentile(std::vector<double> values, double q);

struct MonteCarloSummary {
  int throws = 0;
  int hits = 0;
  int impacted = 0;
  int faults = 0;
  double hit_rate = 0.0;
  double miss_median = 0.0, miss_p95 = 0.0, miss_max = 0.0;                      ///< [m]
  double prediction_150_median = 0.0, prediction_150_p95 = 0.0;                  ///< [m]
  double prediction_final_median = 0.0, prediction_final_p95 = 0.0;              ///< [m]
  double prediction_final_robot_median = 0.0, prediction_final_robot_p95 = 0.0;  ///< [m]
  double positioning_median = 0.0, positioning_p95 = 0.0;                        ///< [m]
  double positioning_robot_median = 0.0, positioning_robot_p95 = 0.0;            ///< [m]
  /// What the cameras saw after the impact (ThrowReport::seen_impact_board): its error against
  /// the truth [m], and the session's systematic offsets with their standard errors [m]
  /// (engine_api.hpp SessionOffset): landing = seen − target − aim offset, prediction = seen −
  /// predicted; the throws with a seen impact.
  double seen_error_median = 0.0, seen_error_p95 = 0.0;
  Vec2 landing_offset = Vec2::Zero(), landing_offset_se = Vec2::Zero();
  Vec2 prediction_offset = Vec2::Zero(), prediction_offset_se = Vec2::Zero();
  int seen_throws = 0;
  double detection_median = 0.0, detection_p95 = 0.0;                ///< [s]
  double first_prediction_median = 0.0, first_prediction_p95 = 0.0;  ///< [s]
  double settled_median = 0.0, settled_p95 = 0.0;                    ///< [s]
  double impact_median = 0.0, impact_p95 = 0.0;                      ///< [s]
  double latency_p50 = 0.0, latency_p99 = 0.0, latency_max = 0.0;    ///< [s]
  long force_fallbacks = 0;
  long slack_cycles = 0;
  double min_planned_force = 0.0;  ///< smallest planned cable force of all throws [N]
  double min_plant_force = 0.0;    ///< smallest force the plant's cables carried [N]
  int settled_after_impact = 0;    ///< throws whose board was still moving at the impact
  long updates_rejected = 0;       ///< EKF updates rejected by ekf.max_nis, all throws
  int throws_with_rejections = 0;  ///< throws with at least one
  long filter_restarts = 0;        ///< airborne filter restarts, all throws
  /// Turns (MonteCarloOptions::darts_per_turn): how many, the hit rate of the first, second, …
  /// dart of a turn, and the darts whose body met a stuck dart's.
  int darts_per_turn = 1;
  int turns = 0;
  std::vector<double> hit_rate_by_dart;
  std::vector<int> throws_by_dart;
  int dart_collisions = 0;
  int blocked_before_throw = 0;  ///< darts the engine said before the throw it could not clear
  int plan_blocked = 0;          ///< darts whose last plan found no free point in the area
};

/// `darts_per_turn`: as the run's options (for the per-dart rates and the turn count).
[[nodiscard]] MonteCarloSummary summarise(const std::vector<ThrowReport>& reports,
                                          int darts_per_turn = 1);

}  // namespace dartcatch::runtime

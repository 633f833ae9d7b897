#include "runtime/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "runtime/seen_impact.hpp"

namespace dartcatch::runtime {

std::uint64_t throw_seed(std::uint64_t seed, int index) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(index) + 1u;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::vector<ThrowReport> run_monte_carlo(const config::Config& config, const MonteCarloOptions& o,
                                         const std::function<void(int, int)>& progress) {
  if (o.throws <= 0) throw std::invalid_argument("the number of throws must be positive");
  if (!model::is_target(o.target)) throw std::invalid_argument("not one of the 82 target areas");
  if (o.darts_per_turn < 1 || o.darts_per_turn > 3) {
    throw std::invalid_argument("darts per turn must lie in 1…3");
  }
  const int per_turn = o.darts_per_turn;
  const int jobs = (o.throws + per_turn - 1) / per_turn;  // turns (single throws for 1)
  int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = o.recorder != nullptr ? 1 : std::clamp(threads, 1, jobs);
  // Every throw runs on a freshly built loop (≈ 1 ms): warm-started solvers and filters then
  // carry nothing from one throw to the next, so throw i is the same whatever thread ran it.
  // One loop is built here first so that bad options (an unknown profile) fail on this thread.
  const CatchLoopOptions lo{o.plant, o.profile, o.seed, o.world};
  (void)CatchLoop(config, lo);

  std::vector<ThrowReport> reports(static_cast<std::size_t>(o.throws));
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    try {
      for (int i = next++; i < jobs; i = next++) {
        CatchLoop loop(config, lo);
        loop.set_recorder(o.recorder);
        if (per_turn == 1) {
          reports[static_cast<std::size_t>(i)] = loop.run_throw(o.target, throw_seed(o.seed, i), i);
        } else {
          const int first = i * per_turn;
          std::vector<std::uint64_t> seeds;
          for (int k = first; k < std::min(o.throws, first + per_turn); ++k) {
            seeds.push_back(throw_seed(o.seed, k));
          }
          std::vector<ThrowReport> turn = loop.run_turn(o.target, seeds, first);
          for (std::size_t k = 0; k < turn.size(); ++k) {
            reports[static_cast<std::size_t>(first) + k] = std::move(turn[k]);
          }
        }
        // Lockstep runs ≈ 40× faster than real time: let the logger catch up between throws.
        if (o.recorder != nullptr) (void)o.recorder->wait_idle(30.0);
        const int d = ++done;
        if (progress) {
          const std::lock_guard lock(progress_mutex);
          progress(std::min(o.throws, d * per_turn), o.throws);
        }
      }
    } catch (...) {
      const std::lock_guard lock(error_mutex);
      if (!error) error = std::current_exception();
      next = jobs;
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return reports;
}

double percentile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

MonteCarloSummary summarise(const std::vector<ThrowReport>& reports, int darts_per_turn) {
  MonteCarloSummary s;
  s.darts_per_turn = std::max(1, darts_per_turn);
  s.hit_rate_by_dart.assign(static_cast<std::size_t>(s.darts_per_turn), 0.0);
  s.throws_by_dart.assign(static_cast<std::size_t>(s.darts_per_turn), 0);
  std::vector<int> hits_by_dart(static_cast<std::size_t>(s.darts_per_turn), 0);
  for (const ThrowReport& r : reports) {
    const auto k = static_cast<std::size_t>(std::clamp(r.dart_in_turn, 0, s.darts_per_turn - 1));
    ++s.throws_by_dart[k];
    hits_by_dart[k] += r.hit ? 1 : 0;
    s.turns += r.dart_in_turn == 0 ? 1 : 0;
    s.dart_collisions += r.collided ? 1 : 0;
    s.blocked_before_throw += r.blocked_before_throw ? 1 : 0;
    s.plan_blocked += r.plan_blocked ? 1 : 0;
  }
  for (std::size_t k = 0; k < hits_by_dart.size(); ++k) {
    s.hit_rate_by_dart[k] =
        s.throws_by_dart[k] > 0 ? static_cast<double>(hits_by_dart[k]) / s.throws_by_dart[k] : 0.0;
  }
  s.throws = static_cast<int>(reports.size());
  s.min_planned_force = s.min_plant_force =
      reports.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  std::vector<double> miss, p150, pfin, pfin_robot, pos, pos_robot, det, first, settled, impact,
      latency;
  for (const ThrowReport& r : reports) {
    s.hits += r.hit ? 1 : 0;
    s.impacted += r.impacted ? 1 : 0;
    s.faults += r.fault != FaultReason::kNone ? 1 : 0;
    miss.push_back(r.miss_distance);
    p150.push_back(r.prediction_error_150ms);
    pfin.push_back(r.prediction_error_final);
    pfin_robot.push_back(r.prediction_error_final_robot);
    pos.push_back(r.positioning_error);
    pos_robot.push_back(r.positioning_error_robot);
    det.push_back(r.detection);
    first.push_back(r.first_prediction);
    settled.push_back(r.settled);
    impact.push_back(r.impact);
    if (std::isfinite(r.settled) && std::isfinite(r.impact) && r.settled > r.impact) {
      ++s.settled_after_impact;
    }
    latency.insert(latency.end(), r.latency.begin(), r.latency.end());
    s.force_fallbacks += r.force_fallbacks;
    s.slack_cycles += r.slack_cycles;
    s.min_planned_force = std::min(s.min_planned_force, r.min_planned_force);
    s.min_plant_force = std::min(s.min_plant_force, r.min_plant_force);
    s.updates_rejected += r.updates_rejected;
    s.throws_with_rejections += r.updates_rejected > 0 ? 1 : 0;
    s.filter_restarts += r.filter_restarts;
  }
  s.hit_rate = s.throws > 0 ? static_cast<double>(s.hits) / s.throws : 0.0;
  s.miss_median = percentile(miss, 0.5);
  s.miss_p95 = percentile(miss, 0.95);
  s.miss_max = percentile(miss, 1.0);
  s.prediction_150_median = percentile(p150, 0.5);
  s.prediction_150_p95 = percentile(p150, 0.95);
  s.prediction_final_median = percentile(pfin, 0.5);
  s.prediction_final_p95 = percentile(pfin, 0.95);
  s.prediction_final_robot_median = percentile(pfin_robot, 0.5);
  s.prediction_final_robot_p95 = percentile(pfin_robot, 0.95);
  s.positioning_median = percentile(pos, 0.5);
  s.positioning_p95 = percentile(pos, 0.95);
  s.positioning_robot_median = percentile(pos_robot, 0.5);
  s.positioning_robot_p95 = percentile(pos_robot, 0.95);
  std::vector<double> seen;
  OffsetEstimate landing, prediction;
  for (const ThrowReport& r : reports) {
    seen.push_back(r.seen_impact_error);
    landing.add(r.seen_minus_target - r.aim_offset);
    prediction.add(r.seen_minus_predicted);
  }
  s.seen_error_median = percentile(seen, 0.5);
  s.seen_error_p95 = percentile(seen, 0.95);
  s.seen_throws = landing.count();
  s.landing_offset = landing.mean();
  s.landing_offset_se = landing.standard_error();
  s.prediction_offset = prediction.mean();
  s.prediction_offset_se = prediction.standard_error();
  s.detection_median = percentile(det, 0.5);
  s.detection_p95 = percentile(det, 0.95);
  s.first_prediction_median = percentile(first, 0.5);
  s.first_prediction_p95 = percentile(first, 0.95);
  s.settled_median = percentile(settled, 0.5);
  s.settled_p95 = percentile(settled, 0.95);
  s.impact_median = percentile(impact, 0.5);
  s.impact_p95 = percentile(impact, 0.95);
  s.latency_p50 = percentile(latency, 0.5);
  s.latency_p99 = percentile(latency, 0.99);
  s.latency_max = percentile(latency, 1.0);
  return s;
}

}  // namespace dartcatch::runtime

#pragma once
// Runs seeded synthetic throws through the Tracker and collects the numbers of the
// "Flight prediction accuracy" table (docs/benchmarks.md).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sim/synthetic_throw.hpp"
#include "support/test_config.hpp"
#include "tracking/tracker.hpp"

namespace dartcatch::tracking::accuracy {

using sim::SyntheticThrow;  // the world generator (engine/sim)
using sim::ThrowGenerator;

inline constexpr std::array<double, 4> kHorizons{0.200, 0.150, 0.100, 0.050};  // [s] before impact
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct ThrowResult {
  std::uint64_t seed = 0;
  double flight_time = kNaN;        ///< [s]
  double detection_delay = kNaN;    ///< arrival of the detecting frame − release [s]
  double first_valid_delay = kNaN;  ///< arrival of the first valid prediction − detection [s]
  double first_valid_lead = kNaN;   ///< impact − arrival of the first valid prediction [s]
  double first_valid_error = kNaN;  ///< [m]
  std::array<double, 4> error{kNaN, kNaN, kNaN, kNaN};  ///< at kHorizons [m]
  bool impact_event = false;
};

inline std::unique_ptr<Tracker> make_tracker(const config::Config& c) {
  return std::make_unique<Tracker>(c.observer, c.dart, c.board, c.robot, c.impact, c.rotation);
}

inline ThrowResult run_throw(const ThrowGenerator& gen, Tracker& tracker, std::uint64_t seed) {
  const SyntheticThrow th = gen.generate(seed);
  tracker.reset();
  ThrowResult r;
  r.seed = seed;
  r.flight_time = th.impact_time - th.release_time;
  const model::TargetArea t20{model::Ring::kTriple, 20};
  TrackerOutput out;
  double t_detect = kNaN;
  bool have_valid = false;
  Vec2 last_valid = Vec2::Zero();
  std::array<bool, 4> done{};
  for (const CameraFrame& f : th.frames) {
    const double arrival = 1e-9 * static_cast<double>(f.arrival_time_ns);
    // Before this frame's output is known: record the prediction standing at each horizon.
    for (std::size_t h = 0; h < kHorizons.size(); ++h) {
      if (!done[h] && arrival > th.impact_time - kHorizons[h]) {
        done[h] = true;
        if (have_valid) r.error[h] = (last_valid - th.impact_point).norm();
      }
    }
    (void)tracker.step(f, t20, out);
    if (out.has(kEventThrowDetected) && std::isnan(t_detect)) {
      t_detect = arrival;
      r.detection_delay = arrival - th.release_time;
    }
    if (out.impact_valid) {
      if (!have_valid) {
        r.first_valid_delay = arrival - t_detect;
        r.first_valid_lead = th.impact_time - arrival;
        r.first_valid_error = (out.impact.new_impact - th.impact_point).norm();
      }
      have_valid = true;
      last_valid = out.impact.new_impact;
    }
    if (out.has(kEventImpact)) r.impact_event = true;
  }
  return r;
}

struct Stat {
  double median = kNaN, p95 = kNaN, max = kNaN;
  int n = 0;
};

inline Stat stat(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  Stat s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto q = [&](double p) {
    const double idx = p * static_cast<double>(v.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(idx));
    const auto hi = std::min(v.size() - 1, lo + 1);
    return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  s.median = q(0.5);
  s.p95 = q(0.95);
  s.max = v.back();
  return s;
}

struct Summary {
  int throws = 0;
  Stat detection_delay, first_valid_delay, first_valid_lead, first_valid_error;
  std::array<Stat, 4> error;
  Stat flight_time;
  int impact_events = 0;
};

inline Summary summarise(const std::vector<ThrowResult>& rs) {
  Summary s;
  s.throws = static_cast<int>(rs.size());
  auto col = [&](auto f) {
    std::vector<double> v;
    for (const auto& r : rs) v.push_back(f(r));
    return stat(v);
  };
  s.detection_delay = col([](const ThrowResult& r) { return r.detection_delay; });
  s.first_valid_delay = col([](const ThrowResult& r) { return r.first_valid_delay; });
  s.first_valid_lead = col([](const ThrowResult& r) { return r.first_valid_lead; });
  s.first_valid_error = col([](const ThrowResult& r) { return r.first_valid_error; });
  s.flight_time = col([](const ThrowResult& r) { return r.flight_time; });
  for (std::size_t h = 0; h < 4; ++h)
    s.error[h] = col([h](const ThrowResult& r) { return r.error[h]; });
  for (const auto& r : rs) s.impact_events += r.impact_event ? 1 : 0;
  return s;
}

inline std::string table(const Summary& s) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%d synthetic throws, flight time median %.0f ms (max %.0f ms)\n",
                s.throws, 1e3 * s.flight_time.median, 1e3 * s.flight_time.max);
  out += buf;
  out += "| quantity | n | median | p95 | max |\n|---|---|---|---|---|\n";
  auto row = [&](const char* name, const Stat& st, double scale, const char* unit) {
    std::snprintf(buf, sizeof buf, "| %s | %d | %.2f %s | %.2f %s | %.2f %s |\n", name, st.n,
                  scale * st.median, unit, scale * st.p95, unit, scale * st.max, unit);
    out += buf;
  };
  row("throw detection delay after release", s.detection_delay, 1e3, "ms");
  row("first valid prediction after detection", s.first_valid_delay, 1e3, "ms");
  row("first valid prediction before impact", s.first_valid_lead, 1e3, "ms");
  row("impact error at first valid prediction", s.first_valid_error, 1e3, "mm");
  const char* names[4] = {"impact error 200 ms before impact", "impact error 150 ms before impact",
                          "impact error 100 ms before impact", "impact error 50 ms before impact"};
  for (std::size_t h = 0; h < 4; ++h) row(names[h], s.error[h], 1e3, "mm");
  std::snprintf(buf, sizeof buf, "impact event reported in %d of %d throws\n", s.impact_events,
                s.throws);
  out += buf;
  return out;
}

}  // namespace dartcatch::tracking::accuracy

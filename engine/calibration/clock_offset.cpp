#include "calibration/clock_offset.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "calibration/board_sighting.hpp"

namespace dartcatch::calibration {
namespace {

/// ŷ and ŷ' at t from the cycle samples (ascending); false outside.
bool fk_at(const std::vector<PoseSample>& fk, double t, double& y, double& dy) {
  if (fk.size() < 2 || t < fk.front().time || t >= fk.back().time) return false;
  // The samples of the last cycle at or before t and the next: a robot's cycles are not evenly
  // spaced (late and skipped ones), so the index is searched, not computed from one period.
  const auto next = std::upper_bound(fk.begin(), fk.end(), t,
                                     [](double v, const PoseSample& s) { return v < s.time; });
  if (next == fk.begin() || next == fk.end()) return false;
  const PoseSample& a = *(next - 1);
  const PoseSample& b = *next;
  const double w = (t - a.time) / (b.time - a.time);
  y = a.pose.y() + w * (b.pose.y() - a.pose.y());
  dy = (b.pose.y() - a.pose.y()) / (b.time - a.time);
  return true;
}

}  // namespace

Recording record_clock_test_moves(CommissioningRig& rig, const config::Config& config,
                                  const ClockOffsetOptions& o) {
  rig.enable();
  rig.clear_recording();
  const Pose home = config.runtime.home;
  for (int k = 0; k < o.cycles; ++k) {
    (void)rig.move_to(home + Pose(0.0, o.distance, 0.0), true, 0.1);
    (void)rig.move_to(home - Pose(0.0, o.distance, 0.0), true, 0.1);
  }
  (void)rig.move_to(home, true, 0.2);
  rig.finish();
  return rig.recording();
}

ClockOffsetResult identify_clock_offset(const config::Config& config, const Recording& rec,
                                        const ClockOffsetOptions& o) {
  ClockOffsetResult r;
  if (rec.fk.size() < 2) {
    r.message = "no encoder record";
    return r;
  }
  const BoardSightings seen =
      sight_board(config, rec, rec.fk.front().time + o.max_offset,
                  rec.fk.back().time - o.max_offset, config.camera.registration);
  r.message = board_visibility_problem(seen, o.min_seen);
  if (!r.message.empty()) return r;
  r.frames = static_cast<int>(seen.valid.size());
  // The sum of squares at τ, with the best constant c.
  auto cost = [&](double tau, double* speed2) {
    double sum = 0.0, sum2 = 0.0, s2 = 0.0;
    int n = 0;
    for (const BoardSighting& s : seen.valid) {
      double y = 0.0, dy = 0.0;
      if (!fk_at(rec.fk, s.time - tau, y, dy)) continue;
      const double e = s.pose.planar.y() - y;
      sum += e;
      sum2 += e * e;
      s2 += dy * dy;
      ++n;
    }
    if (speed2 != nullptr) *speed2 = n > 0 ? s2 / n : 0.0;
    return n > 0 ? (sum2 - sum * sum / n) / n : std::numeric_limits<double>::infinity();
  };
  double speed2 = 0.0;
  r.rms_at_zero = std::sqrt(cost(0.0, &speed2));
  r.speed_rms = std::sqrt(speed2);
  if (r.speed_rms < o.min_speed) {
    std::ostringstream os;
    os.precision(3);
    os << "the test moves did not move the board: RMS speed " << r.speed_rms << " m/s, at least "
       << o.min_speed << " m/s needed";
    r.message = os.str();
    return r;
  }
  const double step = 1e-4;
  const int n = static_cast<int>(std::lround(o.max_offset / step));
  int best = -n;
  double best_cost = std::numeric_limits<double>::infinity();
  r.scan_offset.reserve(static_cast<std::size_t>(2 * n + 1));
  r.scan_rms.reserve(static_cast<std::size_t>(2 * n + 1));
  for (int k = -n; k <= n; ++k) {
    const double c = cost(k * step, nullptr);
    r.scan_offset.push_back(k * step);
    r.scan_rms.push_back(std::sqrt(c));
    if (c < best_cost) {
      best_cost = c;
      best = k;
    }
  }
  if (best == -n || best == n) {
    std::ostringstream os;
    os << "the clock offset lies beyond the search range ±" << 1e3 * o.max_offset << " ms";
    r.message = os.str();
    return r;
  }
  const double cm = cost((best - 1) * step, nullptr), c0 = best_cost,
               cp = cost((best + 1) * step, nullptr);
  const double den = cm - 2.0 * c0 + cp;
  const double shift = den > 0.0 ? 0.5 * (cm - cp) / den : 0.0;
  r.offset = (best + shift) * step;
  r.rms = std::sqrt(cost(r.offset, &speed2));
  // Gauss–Newton: var(τ) = σ̂² / Σ ŷ'² (σ̂² the residual variance, N frames).
  r.offset_ci95 = 1.96 * r.rms / std::sqrt(speed2 * r.frames);
  r.ok = true;
  return r;
}

}  // namespace dartcatch::calibration

#include "runtime/replay/motion_replay.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>

#include "runtime/catch_loop.hpp"
#include "runtime/catch_stages.hpp"
#include "runtime/log_samples.hpp"
#include "runtime/sim_world.hpp"

namespace dartcatch::replay {

using runtime::CatchLoopOptions;
using runtime::CatchState;
using runtime::CommandResult;
using runtime::ControlRecord;
using runtime::OperatorCommand;
using runtime::SettleDetector;
using runtime::TrackingMessage;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::int64_t to_ns(double t) { return std::llround(t * 1e9); }

Pose pose_of(const io::Array3& a) { return Pose(a[0], a[1], a[2]); }

/// The logged board pose of a cycle: the simulator's truth if the log has it, else x̂.
Pose logged_pose(const io::CycleSample& c) {
  return pose_of(c.has_truth != 0 ? c.true_pose : c.measured_pose);
}

/// The lockstep catch core of one run (CatchLoop) driven by the log's tracking messages instead
/// of its tracker (the thrower is never started: its profile is the simulator's default).
struct Rig {
  Rig(const config::Config& config, const io::ThrowLog& log, sim::PlantKind plant)
      : loop(config, CatchLoopOptions{plant, CatchLoopOptions{}.profile, log.header.seed, {}}) {}
  /// One cycle at time t with the newest message.
  const ControlRecord& step(double t, const TrackingMessage& msg) { return loop.step_with(t, msg); }
  /// Enables the drives as CatchLoop::reset_ready does; cycle k at base + k·T_s. Returns the
  /// number of cycles until kReady.
  long enable(double base, long limit) {
    // On the log's clock: the enable is timed from `base`, not from 0 (a log whose episode began
    // later than the enable timeout was refused: "the drives did not reach operation enabled").
    loop.control().supervisor().set_clock(base);
    (void)loop.command(OperatorCommand::kEnable);
    const TrackingMessage none;
    const double dt = loop.world().sample_time();
    for (long k = 0; k < limit; ++k) {
      (void)step(base + static_cast<double>(k) * dt, none);
      if (supervisor().state() == CatchState::kReady) return k + 1;
      if (supervisor().state() == CatchState::kFault) break;
    }
    throw std::invalid_argument(
        std::string("motion re-run: the simulated drives did not enable: ") +
        supervisor().reason());
  }
  [[nodiscard]] const runtime::CatchSupervisor& supervisor() { return loop.control().supervisor(); }
  [[nodiscard]] sim::RobotPlant& plant() { return loop.world().plant(); }

  runtime::CatchLoop loop;
};

struct CycleTrace {
  std::vector<double> time;
  std::vector<Pose> pose;  ///< at the start of each cycle (as the log's true_pose)
};

MotionImpact impact_at(const model::Dartboard& board, const model::TargetArea& target,
                       const Pose& pose, const Vec2& world_point) {
  MotionImpact m;
  m.valid = true;
  m.pose = pose;
  m.board = model::world_to_board(pose, world_point);
  m.area = board.area_at(m.board);
  m.hit = m.area == target;
  m.miss_distance = (m.board - board.target_position(target)).norm();
  return m;
}

struct RunInputs {
  const io::ThrowLog& log;
  const replay::ReplayResult& replay;
  bool use_rerun;
  double impact_time;  ///< NaN: none known
};

MotionRun run_once(const config::Config& config, const RunInputs& in,
                   const MotionReplayOptions& options, CycleTrace& trace) {
  const io::ThrowLog& log = in.log;
  const double dt = config.controller.sample_time;
  const double t0 = log.cycles.front().time;
  const double t_end = log.cycles.back().time;
  const long n_cycles = std::lround((t_end - t0) / dt) + 1;
  const long enable_limit =
      static_cast<long>(std::ceil((2.0 * config.runtime.watchdog.enable_timeout + 1.0) / dt));

  // Pass 1 finds how long enabling takes, so that pass 2 ends it at the log's t₀.
  long n_enable = 0;
  {
    Rig probe(config, log, options.plant);
    n_enable = probe.enable(0.0, enable_limit);
  }
  Rig rig(config, log, options.plant);
  const double base = t0 - static_cast<double>(n_enable) * dt;
  (void)rig.enable(base, n_enable + 1);
  const CommandResult armed = rig.loop.command(OperatorCommand::kArm, log.header.target);
  if (!armed.ok()) {
    throw std::invalid_argument(std::string("motion re-run: arm refused: ") + armed.message);
  }

  const int decimation = std::max(
      1, static_cast<int>(std::ceil(1.0 / (dt * std::max(options.max_sample_rate, 1e-9)) - 1e-9)));
  MotionRun run;
  run.samples.reserve(static_cast<std::size_t>(n_cycles / decimation + 1));
  trace.time.assign(static_cast<std::size_t>(n_cycles), 0.0);
  trace.pose.assign(static_cast<std::size_t>(n_cycles), Pose::Zero());
  SettleDetector settle(config.runtime, static_cast<std::size_t>(n_cycles));
  bool caught = false, impact_done = false;
  TrackingMessage msg;
  std::size_t next_frame = 0;
  for (long k = 0; k < n_cycles; ++k) {
    const double t = base + static_cast<double>(n_enable + k) * dt;
    while (next_frame < log.frames.size() && log.frames[next_frame].arrival_time_ns <= to_ns(t)) {
      // The message the tracking stage sent after this frame: the same TrackingMessage::take,
      // from the logged row (the original run) or the re-run tracker's row.
      const io::FrameSample& row =
          in.use_rerun ? in.replay.replayed_rows[next_frame] : log.frames[next_frame];
      const tracking::TrackerOutput out = runtime::tracker_output(row);
      msg.take(tracking::status_of(out), out);
      ++next_frame;
    }
    const Pose pose = rig.plant().pose();
    const CableVector force = rig.plant().cable_force();
    const ControlRecord& rec = rig.step(t, msg);
    trace.time[static_cast<std::size_t>(k)] = t;
    trace.pose[static_cast<std::size_t>(k)] = pose;
    if (!impact_done && std::isfinite(in.impact_time) && t >= in.impact_time) {
      impact_done = true;
      run.impact.pose = pose;  // completed by the caller (impact point, area)
      run.impact.valid = true;
    }
    if (rec.state == CatchState::kCatching && !impact_done) {
      caught = true;
      settle.add(t, rec.shaped.position);
    }
    if (rec.state == CatchState::kCatching && !run.had_set_point && msg.set_point_valid) {
      run.had_set_point = true;
      run.first_set_point_time = t;
    }
    if (rec.state == CatchState::kFault && !run.faulted) {
      run.faulted = true;
      run.fault = rig.supervisor().reason();
    }
    if (k % decimation == 0 || k + 1 == n_cycles) {
      MotionSample s;
      s.time = t;
      s.state = rec.state;
      s.target = rec.target;
      s.shaped = rec.shaped.position;
      s.pose = pose;
      s.estimate = rec.control.pose;
      s.force = force;
      run.samples.push_back(s);
    }
  }
  run.settled_time = caught ? settle.settled_time() : kNaN;
  return run;
}

/// Max ‖Δ(x, y)‖ and |Δφ| between a run's trace and the log's cycles at the same times.
std::pair<double, double> max_difference(const CycleTrace& a, const io::ThrowLog& log, double dt) {
  double dp = 0.0, da = 0.0;
  if (a.time.empty()) return {dp, da};
  const double t0 = a.time.front();
  for (const io::CycleSample& c : log.cycles) {
    const long k = std::lround((c.time - t0) / dt);
    if (k < 0 || k >= static_cast<long>(a.pose.size())) continue;
    const Pose d = a.pose[static_cast<std::size_t>(k)] - logged_pose(c);
    dp = std::max(dp, d.head<2>().norm());
    da = std::max(da, std::abs(d.z()));
  }
  return {dp, da};
}

}  // namespace

const char* to_string(ImpactSource s) {
  switch (s) {
    case ImpactSource::kNone:
      return "none";
    case ImpactSource::kSimulationTruth:
      return "simulation truth";
    case ImpactSource::kLoggedEstimate:
      return "logged impact estimate";
    case ImpactSource::kLoggedPrediction:
      return "logged prediction";
  }
  return "?";
}

MotionReplayResult rerun_motion(const io::ThrowLog& log, const config::Config& config,
                                const replay::ReplayResult& replay,
                                const MotionReplayOptions& options) {
  if (log.cycles.empty()) throw std::invalid_argument("motion re-run: the log has no cycles");
  if (replay.frames.size() != log.frames.size()) {
    throw std::invalid_argument("motion re-run: the tracking replay is not of this log (" +
                                std::to_string(replay.frames.size()) + " frames, the log " +
                                std::to_string(log.frames.size()) + ")");
  }
  // The original run uses the configuration the log was made with (its own texts).
  const config::Config logged_config =
      log.config.empty() ? config : config::load_logged_config(log.config, "log: ").config;
  const model::Dartboard board(config.board);
  const model::TargetArea& target = log.header.target;
  const double dt = logged_config.controller.sample_time;

  MotionReplayResult r;
  // Where and when the dart met the board.
  const bool outcome_impact = log.has_outcome && log.outcome.has_impact != 0;
  r.impact_time = kNaN;
  if (outcome_impact) {
    r.impact_time = log.outcome.impact_time;
  } else if (replay.original.impact_event) {
    r.impact_time = replay.original.impact_event_time;
  } else {
    // No impact logged: the time the last valid prediction of the recorded run gave.
    for (std::size_t i = replay.frames.size(); i-- > 0;) {
      const replay::ReplayFrameRun& f = replay.frames[i].original;
      if (f.impact_valid) {
        r.impact_time =
            1e-9 * static_cast<double>(log.frames[i].capture_time_ns) + f.time_to_impact;
        break;
      }
    }
  }
  // The recorded board pose at that time: the first logged cycle at or after it.
  std::optional<Pose> recorded_pose;
  r.recorded_truth = log.cycles.front().has_truth != 0;
  if (std::isfinite(r.impact_time)) {
    for (const io::CycleSample& c : log.cycles) {
      if (c.time >= r.impact_time) {
        recorded_pose = logged_pose(c);
        break;
      }
    }
    if (!recorded_pose) recorded_pose = logged_pose(log.cycles.back());
  }
  if (outcome_impact && recorded_pose) {
    r.impact_source =
        log.outcome.truth != 0 ? ImpactSource::kSimulationTruth : ImpactSource::kLoggedEstimate;
    const Vec2 b(log.outcome.impact_board[0], log.outcome.impact_board[1]);
    r.impact_world = model::board_to_world(*recorded_pose, b);
  } else if (replay.original.has_final_prediction && recorded_pose) {
    r.impact_source = ImpactSource::kLoggedPrediction;
    r.impact_world = replay.original.final_prediction;
  } else {
    r.impact_time = kNaN;
  }
  const bool have_impact = r.impact_source != ImpactSource::kNone;
  if (have_impact) r.recorded = impact_at(board, target, *recorded_pose, r.impact_world);
  r.recorded_settled_time = kNaN;
  for (const io::EventSample& e : log.events) {
    if (e.kind == static_cast<std::uint8_t>(io::EventKind::kBoardSettled)) {
      r.recorded_settled_time = e.time;
    }
  }

  CycleTrace original_trace, rerun_trace;
  r.original =
      run_once(logged_config, {log, replay, false, r.impact_time}, options, original_trace);
  r.rerun = run_once(config, {log, replay, true, r.impact_time}, options, rerun_trace);
  if (have_impact) {
    r.original.impact = impact_at(board, target, r.original.impact.pose, r.impact_world);
    r.rerun.impact = impact_at(board, target, r.rerun.impact.pose, r.impact_world);
  } else {
    r.original.impact = r.rerun.impact = MotionImpact{};
  }

  std::tie(r.original_max_position_error, r.original_max_angle_error) =
      max_difference(original_trace, log, dt);
  const std::size_t n = std::min(original_trace.pose.size(), rerun_trace.pose.size());
  for (std::size_t k = 0; k < n; ++k) {
    const Pose d = rerun_trace.pose[k] - original_trace.pose[k];
    r.rerun_max_position_change = std::max(r.rerun_max_position_change, d.head<2>().norm());
    r.rerun_max_angle_change = std::max(r.rerun_max_angle_change, std::abs(d.z()));
  }
  r.settle_delay = r.rerun.settled_time - r.original.settled_time;  // NaN propagates

  if (!r.rerun.had_set_point) {
    r.note = r.original.had_set_point
                 ? "the re-run made no valid set-point: the board stayed at home"
                 : "no valid set-point in the log nor in the re-run: the board stayed at home";
  }
  if (!have_impact) {
    r.note += std::string(r.note.empty() ? "" : "; ") +
              "no impact known (no outcome, no valid prediction): no area";
  }
  if (r.rerun.faulted) {
    r.note += std::string(r.note.empty() ? "" : "; ") + "the re-run faulted: " + r.rerun.fault;
  }
  if (log.has_start && log.start.turn != 0) {
    // Not modelled (header): the board's turn and the darts in the board.
    r.note += std::string(r.note.empty() ? "" : "; ") +
              "a dart of a turn: the re-run starts at home, not turned as the board waited for "
              "it, and without the darts in the board";
  }
  return r;
}

}  // namespace dartcatch::replay

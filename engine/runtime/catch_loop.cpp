#include "runtime/catch_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

namespace dartcatch::runtime {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double since_release(double t, double release) { return t < 0.0 ? kNaN : t - release; }

}  // namespace

CatchLoop::CatchLoop(const config::Config& config, const CatchLoopOptions& options)
    : world_(config, options.plant, options.profile, options.seed, options.world),
      tracking_(config),
      control_(config),
      profile_(options.profile),
      board_(config.board),
      turn_(config.thrower_sim.turn),
      board_params_(config.board),
      aim_offset_(config.rotation.aim_offset),
      episodes_(config.board, config.runtime, nullptr),
      rerun_board_estimator_(config.observer.board, config.board) {
  reset(options.seed);
}

void CatchLoop::reset(std::uint64_t seed) {
  world_.reset(control_.home(), seed);
  tracking_.reset();
  control_.reset(world_.feedback(), CatchState::kDisabled);
  link_lost_ = false;
  rerun_board_estimator_.reset();
  rerun_board_ = SeenBoard{};
}

void CatchLoop::reset_ready(std::uint64_t seed) {
  reset(seed);
  (void)command(OperatorCommand::kEnable);
  const double limit = time() + 2.0 * control_.supervisor().params().watchdog.enable_timeout + 1.0;
  while (control_.supervisor().state() != CatchState::kReady) {
    (void)step();
    if (control_.supervisor().state() == CatchState::kFault || time() > limit) {
      throw std::runtime_error(std::string("the simulated drives did not enable: ") +
                               control_.supervisor().reason());
    }
  }
}

CommandResult CatchLoop::command(OperatorCommand c, const model::TargetArea& target) {
  const char* why = "";
  CommandResult r;
  r.kind = control_.command(c, target, &why);
  r.message = why;
  return r;
}

const ControlRecord& CatchLoop::step() {
  const double t = world_.time();
  const double t0 = thread_cpu_seconds();
  frame_this_cycle_ = false;
  while (const CameraFrame* f = world_.next_arrived_frame()) {
    (void)tracking_.process(*f, control_.request());
    if (tracking_.output().has(tracking::kEventUpdateRejected)) ++updates_rejected_;
    if (tracking_.output().has(tracking::kEventFilterRestarted)) ++filter_restarts_;
    frame_this_cycle_ = true;
    frame_arrival_ns_ = f->arrival_time_ns;
    if (recorder_ != nullptr && frame_rows_ < kFrameRows) {
      // Kept for the episode recorder, after the control step (as the real-time engine drains
      // them); the world does not move in between, so their truth is the frame's.
      runtime::fill_frame_sample(*f, tracking_.output(), frame_row_[frame_rows_]);
      if (tracking_.reset_applied()) {
        const TrackingStage::Start& st = tracking_.start();
        runtime::fill_throw_start(st.turn, st.stuck, st.stuck_darts, frame_start_);
        frame_start_row_ = frame_rows_;
      }
      frame_reset_[frame_rows_++] = control_.request().reset_count;
    }
  }
  const ControlRecord& rec =
      control_.step(t, world_.feedback(), !link_lost_, tracking_.message(), 0);
  last_compute_ = thread_cpu_seconds() - t0;
  if (recorder_ != nullptr) record_cycle(rec);
  if (!link_lost_) {
    world_.advance(rec.rx);
  } else {
    // The bus is down: the drives get no new process data (their watchdog counts) and the
    // master no feedback. The drives keep running on the last data they received.
    world_.advance_without_data();
  }
  return rec;
}

const ControlRecord& CatchLoop::step_with(double t, const TrackingMessage& tracking) {
  // The board the re-run's cameras see (the log's frames show the original run's board).
  while (const CameraFrame* f = world_.next_arrived_frame()) {
    rerun_board_.take(rerun_board_estimator_.step(*f, control_.request().board_prior));
  }
  rerun_message_ = tracking;
  rerun_message_.board = rerun_board_;
  const ControlRecord& rec = control_.step(t, world_.feedback(), !link_lost_, rerun_message_, 0);
  if (!link_lost_) {
    world_.advance(rec.rx);
  } else {
    world_.advance_without_data();
  }
  return rec;
}

void CatchLoop::record_cycle(const ControlRecord& rec) {
  const EpisodeSource source{episode_index_, profile_.c_str(), episode_seed_, true};
  const bool closing = episodes_.on_cycle(rec, control_, tracking_.message(), &world_, source);
  for (std::size_t i = 0; i < frame_rows_; ++i) {
    episodes_.on_frame(frame_row_[i], frame_reset_[i], rec.time, &world_,
                       i == frame_start_row_ ? &frame_start_ : nullptr);
  }
  frame_rows_ = 0;
  frame_start_row_ = kFrameRows;
  if (closing) close_episode(rec);
}

void CatchLoop::close_episode(const ControlRecord& rec) {
  const sim::ThrowOutcome& t = world_.thrower().outcome();
  const EpisodeOutcome o{true, t.impacted, t.area, t.impact_board, t.impact_time, t.release_time};
  episodes_.close(rec, control_, &o, &world_);
}

void CatchLoop::set_recorder(io::FlightRecorder* recorder) {
  recorder_ = recorder;
  episodes_ = EpisodeRecorder(board_params_, control_.supervisor().params(), recorder);
}

ThrowReport CatchLoop::run_throw(const model::TargetArea& target, std::uint64_t seed, int index,
                                 double timeout) {
  reset_ready(seed);
  return throw_dart(target, seed, index, 0.0, timeout);
}

std::vector<ThrowReport> CatchLoop::run_turn(const model::TargetArea& target,
                                             const std::vector<std::uint64_t>& seeds,
                                             int first_index, double timeout) {
  std::vector<ThrowReport> reports;
  if (seeds.empty()) return reports;
  reset_ready(seeds.front());
  control_.set_turn(seeds.size() > 1);
  std::mt19937_64 rhythm(seeds.front() ^ 0x7475726e73ull);  // the player's rhythm: its own stream
  std::uniform_real_distribution<double> interval(turn_.interval_min, turn_.interval_max);
  double start = 0.0;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    if (k > 0) {
      // The board returns home; the operator arms again once it is ready.
      const double limit = std::max(start, time()) + timeout;
      while (control_.supervisor().state() != CatchState::kReady && time() < limit &&
             control_.supervisor().state() != CatchState::kFault) {
        (void)step();
      }
      if (control_.supervisor().state() != CatchState::kReady) {
        reset_ready(seeds[k]);
        control_.set_turn(true);
      }
      while (time() + 0.02 < start) (void)step();
    }
    const int stuck =
        world_.stuck_darts() +
        (world_.thrower().phase() == sim::ThrowPhase::kStuck && world_.dart_visible() ? 1 : 0);
    reports.push_back(
        throw_dart(target, seeds[k], first_index + static_cast<int>(k), start, timeout));
    ThrowReport& r = reports.back();
    r.dart_in_turn = static_cast<int>(k);
    r.stuck_darts = k > 0 ? stuck : 0;
    start = r.start_time + interval(rhythm);
  }
  world_.pull_darts();
  control_.set_turn(false);
  return reports;
}

ThrowReport CatchLoop::throw_dart(const model::TargetArea& target, std::uint64_t seed, int index,
                                  double start, double timeout) {
  ThrowReport r;
  r.index = index;
  r.seed = seed;
  r.target = target;
  r.profile = profile_;
  const CommandResult armed = command(OperatorCommand::kArm, target);
  if (!armed.ok()) throw std::invalid_argument(armed.message);
  const double t_start = std::max(time() + 0.02, start);
  r.start_time = t_start;
  const std::uint32_t detected_before = tracking_.message().throws_detected;
  world_.start_throw(seed, t_start, target);
  episode_index_ = index;  // the throw file's header (the episode opens in the next step)
  episode_seed_ = seed;

  struct Prediction {
    double capture;
    Vec2 point;
  };
  std::vector<Prediction> predictions;
  predictions.reserve(512);
  // Shaped set-point while catching, up to the impact (16,384 cycles: 2 s).
  SettleDetector settle(control_.supervisor().params(), 16384);
  r.latency.reserve(256);
  bool stuck = false;
  updates_rejected_ = filter_restarts_ = 0;
  Pose true_at_impact = Pose::Zero(), plan_at_impact = Pose::Constant(kNaN);
  Pose shaped_at_impact = Pose::Constant(kNaN);
  Pose offset_at_impact = Pose::Zero();
  double move_start = kNaN;
  Pose move_from = Pose::Constant(kNaN);
  CatchState previous = control_.supervisor().state();
  double min_planned = std::numeric_limits<double>::infinity(), min_plant = min_planned;
  while (time() < t_start + timeout) {
    const ControlRecord& rec = step();
    const CatchState s = rec.state;
    const TrackingMessage& msg = tracking_.message();
    if (frame_this_cycle_ && s == CatchState::kCatching && msg.impact_valid) {
      predictions.push_back({1e-9 * static_cast<double>(msg.capture_ns), msg.predicted_impact});
      if (msg.set_point_valid) {
        r.latency.push_back(rec.time - 1e-9 * static_cast<double>(frame_arrival_ns_) +
                            last_compute_);
      }
    }
    if (s == CatchState::kCatching && !stuck) settle.add(rec.time, rec.shaped.position);
    if (s == CatchState::kCatching && std::isnan(move_start)) {
      move_start = rec.time;
      move_from = rec.shaped.position;
    }
    if (rec.status == control::ControlStatus::kFallback) ++r.force_fallbacks;
    if ((world_.plant().cable_force().array() <= 0.0).any()) ++r.slack_cycles;
    min_planned = std::min(min_planned, rec.control.cable_force.minCoeff());
    min_plant = std::min(min_plant, world_.plant().cable_force().minCoeff());
    const tracking::TrackerOutput& out = tracking_.output();
    if (msg.throws_detected == detected_before && frame_this_cycle_) {
      r.blocked_before_throw = out.target_blocked;
    }
    if (frame_this_cycle_ && out.has(tracking::kEventThrowDetected)) {
      r.stuck_darts_seen = out.stuck_darts;
    }
    if (frame_this_cycle_ && s == CatchState::kCatching && out.set_point_valid) {
      r.planned_target_point = out.plan.target_point;
      r.plan_blocked = out.plan.blocked;
      r.plan_gap = out.plan.gap;
    }
    if (!stuck && world_.thrower().phase() == sim::ThrowPhase::kStuck) {
      stuck = true;
      true_at_impact = world_.board_pose();
      plan_at_impact = rec.target;
      shaped_at_impact = rec.shaped.position;
      offset_at_impact = rec.outer_offset;
      r.frame_displacement = world_.plant().frame_displacement();
      r.impact_angle = std::asin(
          std::clamp(model::DartModel::axis(world_.thrower().true_state()).y(), -1.0, 1.0));
      r.updates_rejected = updates_rejected_;  // the flight's, not the stopped dart's
      r.filter_restarts = filter_restarts_;
    }
    if (s == CatchState::kFault) break;
    if (previous == CatchState::kHold && s == CatchState::kReturning) break;
    if (world_.thrower().phase() == sim::ThrowPhase::kMissedBoard && s != CatchState::kCatching &&
        s != CatchState::kHold) {
      break;
    }
    previous = s;
  }

  if (!stuck) {
    r.updates_rejected = updates_rejected_;
    r.filter_restarts = filter_restarts_;
  }
  r.collided = world_.collided();
  r.min_planned_force = min_planned;
  r.min_plant_force = min_plant;
  r.outcome = world_.thrower().outcome();
  r.impacted = r.outcome.impacted;
  r.hit = r.impacted && r.outcome.area == target;
  r.miss_distance = r.impacted ? r.outcome.miss_distance : kNaN;
  const double release = r.outcome.release_time;
  const ThrowTiming& tm = control_.supervisor().timing();
  r.detection = since_release(tm.detected, release);
  r.first_prediction = since_release(tm.first_prediction, release);
  // Board at rest: from then on up to the impact, the shaped set-point stays within the
  // tolerances of its value at the impact.
  r.settled = settle.settled_time() - release;
  r.impact = r.impacted ? r.outcome.impact_time - release : kNaN;
  r.move_start = move_start - release;
  r.move_from = move_from;
  r.move_to = plan_at_impact;
  r.prediction_error_150ms = r.prediction_error_final = r.prediction_error_final_robot = kNaN;
  r.positioning_error = r.setpoint_lag = r.tracking_error = kNaN;
  r.outer_loop_offset = offset_at_impact;
  // What the cameras saw after the impact (seen_impact.hpp), the control stage's bookkeeping.
  const SeenImpact& seen_impact = control_.seen_impact();
  r.seen_frames = seen_impact.seen_frames();
  r.seen_impact_board = seen_impact.seen();
  r.predicted_impact_board = seen_impact.predicted();
  r.seen_minus_predicted = r.seen_impact_board - r.predicted_impact_board;
  r.seen_minus_target = r.seen_impact_board - board_.target_position(target);
  r.aim_offset = aim_offset_;
  r.seen_impact_error = r.impacted && r.seen_frames > 0
                            ? (r.seen_impact_board - r.outcome.impact_board).norm()
                            : kNaN;
  r.positioning_error_robot = kNaN;
  if (r.impacted) {
    // The frame in which the engine predicts and plans: the cameras' (the robot frame unless
    // the world has an extrinsic offset), taken through camera.yaml's extrinsic (identity
    // unless calibrated) as TrackingStage takes every frame.
    const sim::CameraWorldEffects& fx = world_.truth().camera.world;
    const CameraRegistration& reg = tracking_.registration();
    auto seen = [&fx, &reg](const Vec3& p) -> Vec2 {
      Vec3 c = p;
      if (fx.extrinsic) c = fx.robot_to_camera * (p - fx.camera_origin);
      if (!reg.identity()) c = rotation_from_vector(reg.rotation) * c + reg.translation;
      return c.head<2>();
    };
    const Vec2 tip = seen(r.outcome.tip_world);
    for (const Prediction& p : predictions) {
      if (p.capture <= r.outcome.impact_time - 0.150)
        r.prediction_error_150ms = (p.point - tip).norm();
      if (p.capture <= r.outcome.impact_time) {
        r.prediction_error_final = (p.point - tip).norm();
        r.prediction_error_final_robot = (p.point - r.outcome.tip_world.head<2>()).norm();
      }
    }
    const Vec2 b = board_.target_position(target);
    const Vec2 planned = model::board_to_world(plan_at_impact, b);
    const Vec2 shaped = model::board_to_world(shaped_at_impact, b);
    const Vec2 board_robot = model::board_to_world(true_at_impact, b);
    const Vec2 board = seen(Vec3(board_robot.x(), board_robot.y(), world_.truth().board.surface_z));
    r.positioning_error = (planned - board).norm();
    r.positioning_error_robot = (planned - board_robot).norm();
    r.setpoint_lag = (planned - shaped).norm();
    r.tracking_error = (shaped - board).norm();
  }
  // A throw that ended while the board still waited (missed board, timeout): its file now.
  if (recorder_ != nullptr && episodes_.open()) close_episode(control_.record());
  r.final_state = control_.supervisor().state();
  r.fault = control_.supervisor().fault();
  r.fault_text = control_.supervisor().reason();
  return r;
}

}  // namespace dartcatch::runtime

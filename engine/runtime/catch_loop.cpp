#include "runtime/catch_loop.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dartcatch::runtime {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Vec2 board_to_world(const Pose& pose, const Vec2& b) {
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  return Vec2(pose.x() + c * b.x() - s * b.y(), pose.y() + s * b.x() + c * b.y());
}

double since_release(double t, double release) { return t < 0.0 ? kNaN : t - release; }

}  // namespace

CatchLoop::CatchLoop(const io::Config& config, const CatchLoopOptions& options)
    : world_(config, options.plant, options.profile, options.seed),
      tracking_(config),
      control_(config),
      profile_(options.profile),
      board_(config.board) {
  reset(options.seed);
}

void CatchLoop::reset(std::uint64_t seed) {
  world_.reset(control_.home(), seed);
  tracking_.reset();
  control_.reset(world_.feedback(), CatchState::kDisabled);
  link_lost_ = false;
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
  while (const tracking::CameraFrame* f = world_.next_arrived_frame()) {
    (void)tracking_.process(*f, control_.request());
    frame_this_cycle_ = true;
    frame_arrival_ns_ = f->arrival_time_ns;
  }
  const ControlRecord& rec =
      control_.step(t, world_.feedback(), !link_lost_, tracking_.message(), 0);
  last_compute_ = thread_cpu_seconds() - t0;
  if (!link_lost_) {
    world_.advance(rec.rx);
  } else {
    // The bus is down: the drives get no new process data (their watchdog counts) and the
    // master no feedback. The drives keep running on the last data they received.
    world_.advance_without_data();
  }
  return rec;
}

ThrowReport CatchLoop::run_throw(const model::TargetArea& target, std::uint64_t seed, int index,
                                 double timeout) {
  ThrowReport r;
  r.index = index;
  r.seed = seed;
  r.target = target;
  r.profile = profile_;
  reset_ready(seed);
  const CommandResult armed = command(OperatorCommand::kArm, target);
  if (!armed.ok()) throw std::invalid_argument(armed.message);
  const double t_start = time() + 0.02;
  world_.start_throw(seed, t_start, target);

  struct Prediction {
    double capture;
    Vec2 point;
  };
  std::vector<Prediction> predictions;
  predictions.reserve(512);
  struct Sample {
    double t;
    Pose x_d;
  };
  std::vector<Sample> shaped;  // shaped set-point while catching, up to the impact
  shaped.reserve(8192);
  r.latency.reserve(256);
  bool stuck = false;
  Pose true_at_impact = Pose::Zero(), plan_at_impact = Pose::Zero();
  CatchState previous = control_.supervisor().state();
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
    if (s == CatchState::kCatching && !stuck) shaped.push_back({rec.time, rec.shaped.position});
    if (rec.status == control::ControlStatus::kFallback) ++r.force_fallbacks;
    if ((world_.plant().cable_force().array() <= 0.0).any()) ++r.slack_cycles;
    if (!stuck && world_.thrower().phase() == sim::ThrowPhase::kStuck) {
      stuck = true;
      true_at_impact = world_.plant().pose();
      plan_at_impact = rec.target;
      r.frame_displacement = world_.plant().frame_displacement();
    }
    if (s == CatchState::kFault) break;
    if (previous == CatchState::kHold && s == CatchState::kReturning) break;
    if (world_.thrower().phase() == sim::ThrowPhase::kMissedBoard && s != CatchState::kCatching &&
        s != CatchState::kHold) {
      break;
    }
    previous = s;
  }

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
  r.settled = kNaN;
  if (!shaped.empty()) {
    const CatchParams& cp = control_.supervisor().params();
    const Pose last = shaped.back().x_d;
    double settled = shaped.front().t;
    for (const Sample& q : shaped) {
      if ((q.x_d.head<2>() - last.head<2>()).norm() > cp.settle_tolerance ||
          std::abs(q.x_d.z() - last.z()) > cp.settle_angle_tolerance) {
        settled = q.t;
      }
    }
    r.settled = settled - release;
  }
  r.impact = r.impacted ? r.outcome.impact_time - release : kNaN;
  r.prediction_error_150ms = r.prediction_error_final = kNaN;
  r.positioning_error = kNaN;
  if (r.impacted) {
    const Vec2 tip = r.outcome.tip_world.head<2>();
    for (const Prediction& p : predictions) {
      if (p.capture <= r.outcome.impact_time - 0.150) r.prediction_error_150ms = (p.point - tip).norm();
      if (p.capture <= r.outcome.impact_time) r.prediction_error_final = (p.point - tip).norm();
    }
    const Vec2 b = board_.target_position(target);
    r.positioning_error =
        (board_to_world(plan_at_impact, b) - board_to_world(true_at_impact, b)).norm();
  }
  r.final_state = control_.supervisor().state();
  r.fault = control_.supervisor().fault();
  r.fault_text = control_.supervisor().reason();
  return r;
}

}  // namespace dartcatch::runtime

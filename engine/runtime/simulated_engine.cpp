// The embedded simulator behind the Engine interface (engine_api.hpp), paced by the clock:
//
//   control thread (PeriodicThread, 8 kHz, realtime.yaml `control`):
//     operator commands (SPSC ring) → state machine; simulated world (drives, plant, thrower,
//     cameras) one cycle; arrived camera frames → frame ring; newest tracking message (mailbox)
//     → control stage → process data; snapshots (mailbox) and telemetry (SPSC ring) out.
//   tracking thread (PeriodicThread polling the frame ring every 250 µs, realtime.yaml
//     `tracking`): tracking stage per frame → tracking message (mailbox).
//
// Nothing in the control cycle allocates, locks or blocks: commands arrive through a ring whose
// producer side (the front end) is serialised by a mutex, and their results go back through
// atomics. Changes that must allocate (tuning, thrower profile) are applied in a safe state by
// pausing the control thread: in the embedded simulator the world advances on that thread, so
// simulated time simply pauses with it (a real robot's engine would swap pre-built objects
// instead; docs/runtime.md).

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <thread>

#include "runtime/catch_stages.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/rt/executor.hpp"
#include "runtime/rt/latency_histogram.hpp"
#include "runtime/rt/mailbox.hpp"
#include "runtime/rt/spsc_ring.hpp"
#include "runtime/sim_world.hpp"

namespace dartcatch::runtime {

namespace {

std::int64_t monotonic_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

enum class CommandKind : std::uint8_t {
  kOperator,  ///< an OperatorCommand
  kThrowNow,
  kAutoThrow,
};

struct Command {
  std::uint64_t id = 0;
  CommandKind kind = CommandKind::kOperator;
  OperatorCommand op = OperatorCommand::kEnable;
  model::TargetArea target;
  bool flag = false;
  double value = 0.0;
};

/// A camera frame with the wall-clock time it was handed to the tracking thread.
struct TimedFrame {
  tracking::CameraFrame frame;
  std::int64_t handed_ns = 0;
};

struct TimedMessage {
  TrackingMessage msg;
  std::int64_t handed_ns = 0;  ///< of the frame behind msg
};

class SimulatedEngine final : public Engine {
 public:
  SimulatedEngine(const io::Config& config, const SimulatedEngineOptions& options)
      : config_(config),
        options_(options),
        world_(config_, sim::PlantKind::kElastic, options.profile, options.seed),
        tracking_(config_),
        control_(config_),
        control_thread_(control_params(config_)),
        tracking_thread_(tracking_params(config_)),
        profile_(options.profile),
        auto_throw_(options.auto_throw),
        auto_period_(options.auto_throw_period),
        throw_seed_(options.seed),
        path_model_(config_.dart),
        board_(config_.board) {
    const double rate = 1.0 / config_.controller.sample_time;
    telemetry_every_ = std::max(1L, std::lround(rate / config_.runtime.telemetry_rate));
    snapshot_every_ = std::max(1L, std::lround(rate / config_.runtime.snapshot_rate));
    reset_world();
  }

  ~SimulatedEngine() override { stop(); }

  [[nodiscard]] EngineInfo info() const override {
    return {true, "embedded simulator", options_.log_folder};
  }
  [[nodiscard]] io::RecorderHealth recorder_health() const override { return {}; }

  void start() override {
    const std::lock_guard lock(lifecycle_);
    if (control_thread_.running()) return;
    service_stop_ = false;
    service_ = std::thread([this] {  // applies queued tuning once a safe state is reached
      while (!service_stop_.load()) {
        (void)apply_pending_if_safe();
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    });
    tracking_thread_.start([this](const CycleTiming&) { tracking_cycle(); });
    control_thread_.start([this](const CycleTiming& t) { control_cycle(t); });
    if (options_.auto_enable && !enabled_once_) {
      enabled_once_ = true;
      (void)submit({.kind = CommandKind::kOperator, .op = OperatorCommand::kEnable});
    }
  }

  void stop() override {
    service_stop_ = true;
    if (service_.joinable()) service_.join();
    const std::lock_guard lock(lifecycle_);
    control_thread_.stop();
    tracking_thread_.stop();
  }

  [[nodiscard]] Snapshot snapshot() const override {
    const std::lock_guard lock(reader_);
    std::uint64_t seq = 0;
    (void)snapshots_.read(last_snapshot_, seq);
    return last_snapshot_;
  }

  std::size_t drain_telemetry(std::span<TelemetrySample> out) override {
    const std::lock_guard lock(reader_);
    std::size_t n = 0;
    while (n < out.size() && telemetry_.pop(out[n])) ++n;
    return n;
  }

  CommandResult enable() override { return op(OperatorCommand::kEnable); }
  CommandResult disable() override { return op(OperatorCommand::kDisable); }
  CommandResult arm(const model::TargetArea& target) override {
    return submit({.kind = CommandKind::kOperator, .op = OperatorCommand::kArm, .target = target});
  }
  CommandResult disarm() override { return op(OperatorCommand::kDisarm); }
  CommandResult emergency_stop() override { return op(OperatorCommand::kEmergencyStop); }
  CommandResult reset_fault() override { return op(OperatorCommand::kResetFault); }
  CommandResult throw_now() override { return submit({.kind = CommandKind::kThrowNow}); }
  CommandResult set_auto_throw(bool on, double period) override {
    if (on && !(period >= 1.0 && period <= 60.0)) {
      return {CommandResult::Kind::kRefused, "auto throw: the period must lie in [1, 60] s"};
    }
    return submit({.kind = CommandKind::kAutoThrow, .flag = on, .value = period});
  }

  CommandResult set_profile(const std::string& profile) override {
    if (config_.thrower_sim.find(profile) == nullptr) {
      std::string names;
      for (const std::string& n : profiles()) names += (names.empty() ? "" : ", ") + n;
      return {CommandResult::Kind::kRefused, "unknown profile '" + profile + "': one of " + names};
    }
    return paused([&] {
      world_.set_profile(profile);
      profile_ = profile;
    });
  }

  [[nodiscard]] std::vector<std::string> profiles() const override {
    return sim::SimulatedThrower::profile_names(config_.thrower_sim);
  }

  CommandResult apply_tuning(const io::Config& c) override {
    // Validate by building the parts (throws with the field's name and range).
    try {
      motion::TrajectoryGenerator otg(c.motion);
      motion::InputShaper shaper(c.shaper);
      tracking::Tracker tracker(c.observer, c.dart, c.board, c.robot, c.impact, c.rotation);
    } catch (const std::exception& e) {
      return {CommandResult::Kind::kRefused, e.what()};
    }
    {
      const std::lock_guard lock(pending_mutex_);
      pending_ = c;
      has_pending_ = true;
      params_pending_.store(true);
    }
    return apply_pending_if_safe()
               ? CommandResult{CommandResult::Kind::kAccepted, ""}
               : CommandResult{CommandResult::Kind::kQueued,
                               "pending: applied when the system is in a safe state (ready, "
                               "disabled or fault)"};
  }

  [[nodiscard]] io::Config config() const override {
    const std::lock_guard lock(pending_mutex_);
    return config_;
  }

 private:
  static PeriodicThreadParams control_params(const io::Config& c) {
    PeriodicThreadParams p;
    p.period_ns = std::llround(c.controller.sample_time * 1e9);
    p.policy = c.realtime.overrun_policy;
    p.rt = c.realtime.control.request("dc-control", c.realtime.lock_memory,
                                      c.realtime.prefault_heap_bytes);
    return p;
  }
  static PeriodicThreadParams tracking_params(const io::Config& c) {
    PeriodicThreadParams p;
    p.period_ns = 250'000;  // polls the frame ring at 4 kHz: ≤ 250 µs added latency
    p.policy = OverrunPolicy::kSkip;
    p.rt = c.realtime.tracking.request("dc-tracking", false, 0);
    return p;
  }

  void reset_world() {
    world_.reset(control_.home(), options_.seed);
    tracking_.reset();
    control_.reset(world_.feedback(), CatchState::kDisabled);
  }

  CommandResult op(OperatorCommand c) {
    return submit({.kind = CommandKind::kOperator, .op = c});
  }

  /// Queues a command for the control thread and waits (≤ 0.2 s) for its result.
  CommandResult submit(Command c) {
    std::unique_lock lock(producer_);
    c.id = ++next_id_;
    if (!commands_.push(c)) return {CommandResult::Kind::kRefused, "command queue full"};
    if (!control_thread_.running()) {
      return {CommandResult::Kind::kQueued, "the engine is not running: applied at start"};
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
    while (result_id_.load(std::memory_order_acquire) < c.id) {
      if (std::chrono::steady_clock::now() > deadline) {
        return {CommandResult::Kind::kQueued, "no answer from the control thread yet"};
      }
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
    return {static_cast<CommandResult::Kind>(result_kind_.load()), result_text_.load()};
  }

  /// Runs `f` with the control thread paused, only in a safe state (simulated time pauses).
  template <class F>
  CommandResult paused(F&& f) {
    const std::lock_guard lock(lifecycle_);
    const CatchState s = static_cast<CatchState>(state_.load());
    if (!is_safe_state(s)) {
      return {CommandResult::Kind::kRefused,
              std::string("only in a safe state (ready, disabled, fault), not ") + to_string(s)};
    }
    const bool was_running = control_thread_.running();
    control_thread_.stop();
    tracking_thread_.stop();
    f();
    if (was_running) {
      tracking_thread_.start([this](const CycleTiming&) { tracking_cycle(); });
      control_thread_.start([this](const CycleTiming& t) { control_cycle(t); });
    }
    return {CommandResult::Kind::kAccepted, ""};
  }

  bool apply_pending_if_safe() {
    if (!params_pending_.load()) return false;
    if (!is_safe_state(static_cast<CatchState>(state_.load()))) return false;
    const CommandResult r = paused([&] {
      const std::lock_guard lock(pending_mutex_);
      if (!has_pending_) return;
      config_.motion = pending_.motion;
      config_.shaper = pending_.shaper;
      config_.rotation = pending_.rotation;
      config_.observer = pending_.observer;
      control_.reconfigure(config_);
      tracking_.reconfigure(config_);
      has_pending_ = false;
      params_pending_.store(false);
    });
    return r.ok();
  }

  // ---- control thread --------------------------------------------------------------------

  void post(std::uint64_t id, CommandResult::Kind kind, const char* text) {
    result_kind_.store(static_cast<std::uint8_t>(kind));
    result_text_.store(text);
    result_id_.store(id, std::memory_order_release);
  }

  void handle(const Command& c) {
    const double t = world_.time();
    switch (c.kind) {
      case CommandKind::kOperator: {
        const char* why = "";
        const CommandResult::Kind k = control_.command(c.op, c.target, &why);
        post(c.id, k, why);
        return;
      }
      case CommandKind::kThrowNow: {
        const CatchState s = control_.supervisor().state();
        if (world_.dart_visible() && world_.thrower().phase() != sim::ThrowPhase::kStuck &&
            world_.thrower().phase() != sim::ThrowPhase::kMissedBoard) {
          post(c.id, CommandResult::Kind::kRefused, "throw: the player is already throwing");
          return;
        }
        if (s != CatchState::kArmed && s != CatchState::kReady) {
          post(c.id, CommandResult::Kind::kRefused, "throw: only when ready or armed");
          return;
        }
        start_throw(t);
        post(c.id, CommandResult::Kind::kAccepted, "");
        return;
      }
      case CommandKind::kAutoThrow:
        auto_throw_ = c.flag;
        if (c.flag) auto_period_ = c.value;
        last_throw_end_ = t;
        post(c.id, CommandResult::Kind::kAccepted, "");
        return;
    }
  }

  void start_throw(double t) {
    throw_target_ = control_.supervisor().target_set() ? control_.supervisor().target()
                                                      : model::TargetArea{model::Ring::kTriple, 20};
    world_.start_throw(++throw_seed_, t + 0.02, throw_target_);
    throw_counted_ = false;
  }

  void control_cycle(const CycleTiming& timing) {
    const double t = world_.time();
    Command c;
    while (commands_.pop(c)) handle(c);

    // Cameras: frames that arrived by now go to the tracking thread.
    while (const tracking::CameraFrame* f = world_.next_arrived_frame()) {
      last_frame_ = *f;
      TimedFrame& slot = frame_slot_;
      slot.frame = *f;
      slot.handed_ns = monotonic_ns();
      (void)frames_.push(slot);
      ++frames_seen_;
      camera_latency_ = 1e-9 * static_cast<double>(f->arrival_time_ns - f->capture_time_ns);
    }
    tracking_out_.write(control_.request());
    std::uint64_t seq = 0;
    const bool fresh = tracking_in_.read(latest_, seq) && seq != last_seq_;
    last_seq_ = seq;

    const PeriodicStats st = control_thread_.stats();
    const ControlRecord& rec = control_.step(t, world_.feedback(), true, latest_.msg,
                                             static_cast<int>(st.consecutive_overruns));
    world_.advance(rec.rx);
    if (fresh && latest_.handed_ns > 0) {
      latency_.record(monotonic_ns() - latest_.handed_ns);  // frame handed → torque sent
    }
    state_.store(static_cast<std::uint8_t>(rec.state));

    // Throw bookkeeping (simulation truth).
    const sim::ThrowPhase phase = world_.thrower().phase();
    if (!throw_counted_ && world_.dart_visible() &&
        (phase == sim::ThrowPhase::kStuck || phase == sim::ThrowPhase::kMissedBoard) &&
        rec.state != CatchState::kCatching && rec.state != CatchState::kHold) {
      throw_counted_ = true;
      finish_throw();
      last_throw_end_ = t;
    }
    if (throw_counted_ && world_.dart_visible() && t - last_throw_end_ > 1.0) {
      world_.remove_dart();  // the player pulls the dart
    }
    if (auto_throw_ && !world_.dart_visible() && rec.state == CatchState::kReady &&
        last_target_set_) {
      (void)control_.command(OperatorCommand::kArm, last_target_, &ignored_);
    }
    if (control_.supervisor().target_set()) {
      last_target_ = control_.supervisor().target();
      last_target_set_ = true;
    }
    if (auto_throw_ && !world_.dart_visible() && rec.state == CatchState::kArmed &&
        t - last_throw_end_ > auto_period_) {
      start_throw(t);
    }

    // Telemetry and snapshots.
    ++cycle_;
    rate_window_.cycles++;
    if (cycle_ % telemetry_every_ == 0) publish_telemetry(rec);
    if (cycle_ % snapshot_every_ == 0) publish_snapshot(rec, timing);
  }

  void finish_throw() {
    const sim::ThrowOutcome& o = world_.thrower().outcome();
    const ThrowTiming& tm = control_.supervisor().timing();
    ThrowResult& r = result_;
    r.valid = true;
    r.index = ++throws_;
    r.target = throw_target_;
    r.area = o.impacted ? o.area : model::TargetArea{model::Ring::kOffBoard, 0};
    r.miss_distance = o.miss_distance;
    r.impact_board = o.impact_board;
    const double release = o.release_time;
    auto rel = [release](double t) { return t < 0.0 ? std::nan("") : t - release; };
    r.release_to_detection = rel(tm.detected);
    r.release_to_first_prediction = rel(tm.first_prediction);
    r.release_to_settled = std::nan("");
    r.release_to_impact = o.impacted ? o.impact_time - release : std::nan("");
    if (o.impacted && o.area == throw_target_) ++hits_;
  }

  void publish_telemetry(const ControlRecord& rec) {
    TelemetrySample s;
    s.time = rec.time;
    s.state = rec.state;
    s.setpoint = rec.shaped.position;
    s.pose = rec.control.pose;
    s.error = rec.control.error;
    s.cable_force = rec.control.cable_force;
    s.motor_torque = rec.control.torque;
    s.frame_displacement = world_.plant().frame_displacement();
    s.impact_valid = latest_.msg.impact_valid && latest_.msg.dart_airborne;
    s.predicted_impact = latest_.msg.predicted_impact;
    (void)telemetry_.push(s);
  }

  void publish_snapshot(const ControlRecord& rec, const CycleTiming& timing) {
    Snapshot& s = snapshots_.begin_write();
    const CatchSupervisor& sup = control_.supervisor();
    s.time = rec.time;
    s.state = rec.state;
    s.fault = sup.fault();
    s.controller_reason = static_cast<std::uint8_t>(control_.controller().fault());
    std::strncpy(s.reason.data(), sup.reason(), s.reason.size() - 1);
    s.target_set = sup.target_set();
    s.target = sup.target();
    s.home = control_.home();
    s.board_setpoint = rec.target;
    s.board_otg_setpoint = rec.otg.position;
    s.board_shaped_setpoint = rec.shaped.position;
    s.board_pose = rec.control.pose;
    s.board_true = world_.plant().pose();
    s.has_truth = true;
    s.cable_force = rec.control.cable_force;
    s.plant_force = world_.plant().cable_force();
    s.motor_torque = rec.control.torque;
    s.force_min = config_.controller.forces.tau_min;
    s.force_max = config_.controller.forces.tau_max;
    s.frame_displacement = world_.plant().frame_displacement();

    const TrackingMessage& m = latest_.msg;
    s.raw_marker_count = std::min(last_frame_.count, kSnapshotMarkers);
    for (int i = 0; i < s.raw_marker_count; ++i) {
      s.raw_markers[static_cast<std::size_t>(i)] = last_frame_.markers[static_cast<std::size_t>(i)].position;
    }
    s.dart_tracked = m.status != tracking::TrackerStatus::kNoDart;
    s.dart_airborne = m.dart_airborne;
    s.dart_markers = m.dart_markers;
    s.true_dart_visible = world_.dart_visible() && world_.thrower().phase() != sim::ThrowPhase::kIdle;
    if (s.true_dart_visible) s.true_dart_markers = world_.thrower().markers();
    s.impact_valid = m.impact_valid && m.dart_airborne;
    s.predicted_impact = m.predicted_impact;
    s.predicted_time_to_impact = m.time_to_impact;
    s.path_count = 0;
    if (s.dart_tracked && m.dart_airborne) fill_path(m.state, s);
    const Vec2 b = sup.target_set() ? board_.target_position(sup.target()) : Vec2::Zero();
    const Pose& x = s.board_true;
    const double cphi = std::cos(x.z()), sphi = std::sin(x.z());
    s.target_world = Vec3(x.x() + cphi * b.x() - sphi * b.y(), x.y() + sphi * b.x() + cphi * b.y(),
                          config_.board.surface_z);
    s.last_throw = result_;
    s.throws = throws_;
    s.hits = hits_;
    const std::int64_t now = timing.wake_ns;
    if (rate_window_.start_ns == 0) rate_window_ = {now, 0, frames_seen_};
    if (now - rate_window_.start_ns > 500'000'000) {
      const double dt = 1e-9 * static_cast<double>(now - rate_window_.start_ns);
      control_rate_ = static_cast<double>(rate_window_.cycles) / dt;
      camera_rate_ = static_cast<double>(frames_seen_ - rate_window_.frames) / dt;
      rate_window_ = {now, 0, frames_seen_};
    }
    s.control_rate = control_rate_;
    s.overruns = static_cast<std::uint64_t>(control_thread_.stats().overruns);
    s.camera_rate = camera_rate_;
    s.camera_latency = camera_latency_;
    for (int i = 0; i < cia402::kAxes; ++i) {
      s.statusword[static_cast<std::size_t>(i)] = control_.drives().statusword(i);
    }
    if (cycle_ % (snapshot_every_ * 30) == 0) {  // ≈ 4 Hz: the percentiles scan 1,024 bins
      latency_.snapshot(hist_);
      latency_p50_ = 1e-9 * static_cast<double>(hist_.p50());
      latency_p99_ = 1e-9 * static_cast<double>(hist_.p99());
      latency_max_ = 1e-9 * static_cast<double>(hist_.max_ns);
      control_thread_.wake_latency().snapshot(hist_);
      wake_p99_ = 1e-9 * static_cast<double>(hist_.p99());
    }
    s.latency_p50 = latency_p50_;
    s.latency_p99 = latency_p99_;
    s.latency_max = latency_max_;
    s.wake_latency_p99 = wake_p99_;
    s.control_cycles = static_cast<std::uint64_t>(control_thread_.stats().cycles);
    s.params_pending = params_pending_.load();
    s.auto_throw = auto_throw_;
    snapshots_.commit();
  }

  /// The estimated flight path ahead: the estimator's airborne model, Euler steps of 10 ms.
  void fill_path(const model::DartState& z0, Snapshot& s) const {
    const model::DartModel& model = path_model_;
    model::DartState z = z0;
    for (int i = 0; i < kSnapshotPathPoints; ++i) {
      s.predicted_path[static_cast<std::size_t>(i)] = z.head<3>();
      s.path_count = i + 1;
      if (z.z() < config_.board.surface_z) break;
      z += 0.01 * model.derivative(z, model::FlightStage::kAirborne);
    }
  }

  // ---- tracking thread -------------------------------------------------------------------

  void tracking_cycle() {
    TrackingRequest req;
    std::uint64_t seq = 0;
    (void)tracking_out_.read(req, seq);
    TimedFrame f;
    while (frames_.pop(f)) {
      TimedMessage& out = tracking_in_.begin_write();
      out.msg = tracking_.process(f.frame, req);
      out.handed_ns = f.handed_ns;
      tracking_in_.commit();
    }
  }

  io::Config config_;
  SimulatedEngineOptions options_;
  SimWorld world_;
  TrackingStage tracking_;
  ControlStage control_;
  PeriodicThread control_thread_;
  PeriodicThread tracking_thread_;
  std::string profile_;

  // Front end → control.
  std::mutex producer_;
  std::uint64_t next_id_ = 0;
  SpscRing<Command, 64> commands_;
  std::atomic<std::uint64_t> result_id_{0};
  std::atomic<std::uint8_t> result_kind_{0};
  std::atomic<const char*> result_text_{""};
  std::mutex lifecycle_;
  std::thread service_;
  std::atomic<bool> service_stop_{false};
  bool enabled_once_ = false;
  mutable std::mutex pending_mutex_;
  io::Config pending_;
  bool has_pending_ = false;
  std::atomic<bool> params_pending_{false};
  std::atomic<std::uint8_t> state_{0};

  // Control ↔ tracking.
  SpscRing<TimedFrame, 32> frames_;
  TimedFrame frame_slot_;
  Mailbox<TrackingRequest> tracking_out_;
  Mailbox<TimedMessage> tracking_in_;
  TimedMessage latest_;
  std::uint64_t last_seq_ = 0;
  tracking::CameraFrame last_frame_;

  // Control → front end.
  mutable std::mutex reader_;
  mutable Mailbox<Snapshot> snapshots_;
  mutable Snapshot last_snapshot_;
  SpscRing<TelemetrySample, 4096> telemetry_;
  long cycle_ = 0;
  long telemetry_every_ = 8;
  long snapshot_every_ = 66;

  // Throws.
  bool auto_throw_;
  double auto_period_;
  std::uint64_t throw_seed_;
  double last_throw_end_ = 0.0;
  bool throw_counted_ = true;
  model::TargetArea throw_target_;
  model::TargetArea last_target_;
  bool last_target_set_ = false;
  const char* ignored_ = "";
  ThrowResult result_;
  int throws_ = 0, hits_ = 0;

  // Health.
  struct RateWindow {
    std::int64_t start_ns = 0;
    long cycles = 0;
    std::uint64_t frames = 0;
  } rate_window_;
  std::uint64_t frames_seen_ = 0;
  double control_rate_ = 0.0, camera_rate_ = 0.0, camera_latency_ = 0.0;
  LatencyHistogram latency_;
  HistogramSnapshot hist_;
  double latency_p50_ = 0.0, latency_p99_ = 0.0, latency_max_ = 0.0, wake_p99_ = 0.0;
  model::DartModel path_model_;
  model::Dartboard board_;
};

}  // namespace

std::unique_ptr<Engine> make_simulated_engine(const io::Config& config,
                                              const SimulatedEngineOptions& options) {
  return std::make_unique<SimulatedEngine>(config, options);
}

}  // namespace dartcatch::runtime

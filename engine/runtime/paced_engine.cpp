// The clock-paced engine (paced_engine.hpp): threads, commands, tuning, throw episodes, the
// flight recorder, snapshots and telemetry — the same for the embedded simulator and a robot.

#include "runtime/paced_engine.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "runtime/episode_recorder.hpp"
#include "runtime/rt/executor.hpp"
#include "runtime/rt/latency_histogram.hpp"
#include "runtime/rt/mailbox.hpp"
#include "runtime/rt/periodic_clock.hpp"
#include "runtime/rt/spsc_ring.hpp"

namespace dartcatch::runtime {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

enum class CommandKind : std::uint8_t {
  kOperator,  ///< an OperatorCommand
  kThrowNow,
  kAutoThrow,
};

struct Command {
  std::uint64_t id = 0;
  CommandKind kind = CommandKind::kOperator;
  OperatorCommand op = OperatorCommand::kEnable;
  model::TargetArea target{};
  bool flag = false;
  double value = 0.0;
};

/// A frame the tracking thread processed, for the recorder and the snapshot's markers.
struct ProcessedFrame {
  io::FrameSample sample;
  std::uint32_t reset_count = 0;  ///< TrackingRequest::reset_count it was processed under
};

/// A tracking result with the wall-clock time its frame reached the engine.
struct TimedMessage {
  TrackingMessage msg;
  std::int64_t handed_ns = 0;
};

}  // namespace

void fill_predicted_path(const model::DartModel& model, const model::DartState& z0,
                         double surface_z, Snapshot& s) {
  model::DartState z = z0;
  s.path_count = 0;
  for (int i = 0; i < kSnapshotPathPoints; ++i) {
    s.predicted_path[static_cast<std::size_t>(i)] = z.head<3>();
    s.path_count = i + 1;
    if (z.z() < surface_z) break;
    z += 0.01 * model.derivative(z, model::FlightStage::kAirborne);
  }
}

namespace {

class PacedEngine final : public Engine {
 public:
  PacedEngine(const config::Config& config, std::unique_ptr<PacedBackend> backend,
              const PacedEngineOptions& options)
      : config_(config),
        texts_(options.config_texts),
        options_(options),
        backend_(std::move(backend)),
        info_(backend_->info()),
        tracking_(config_),
        control_(config_),
        control_thread_(control_params(config_)),
        tracking_thread_(tracking_params(config_)),
        auto_throw_(options.auto_throw),
        auto_period_(options.auto_throw_period),
        board_(config_.board),
        path_model_(config_.dart),
        operator_timeout_ns_(std::llround(config_.runtime.watchdog.operator_timeout * 1e9)) {
    const double rate = 1.0 / config_.controller.sample_time;
    telemetry_every_ = std::max(1L, std::lround(rate / config_.runtime.telemetry_rate));
    snapshot_every_ = std::max(1L, std::lround(rate / config_.runtime.snapshot_rate));
    if (!options.log_folder.empty()) {
      io::RecorderParams rp = config_.recorder;
      rp.folder = options.log_folder;
      recorder_ = std::make_unique<io::FlightRecorder>(
          rp, io::RecorderContext{texts_, io::software_version()});
    }
    episodes_.emplace(config_.board, config_.runtime, recorder_.get());
    info_.log_folder = options.log_folder;
    backend_->set_frame_wake(&tracking_thread_);
    backend_->reset(control_.home());
    bool fresh = false, link = false;
    control_.reset(backend_->feedback(fresh, link), CatchState::kDisabled);
  }

  ~PacedEngine() override {
    stop();
    for (std::atomic<PreparedTuning*>* slot : {&tuning_slot_, &tracker_slot_, &applied_slot_}) {
      delete slot->exchange(nullptr);
    }
  }

  [[nodiscard]] EngineInfo info() const override { return info_; }
  [[nodiscard]] io::RecorderHealth recorder_health() const override {
    return recorder_ ? recorder_->health() : io::RecorderHealth{};
  }

  void start() override {
    const std::lock_guard lock(lifecycle_);
    if (control_thread_.running()) return;
    service_stop_ = false;
    service_ = std::thread([this] {  // frees what the real-time threads handed back
      while (!service_stop_.load()) {
        collect_applied_tuning();
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    });
    heartbeat();  // the front end's grace period starts now
    start_threads();
    if (options_.auto_enable && !enabled_once_) {
      enabled_once_ = true;
      (void)submit({.kind = CommandKind::kOperator, .op = OperatorCommand::kEnable});
    }
  }

  void stop() override {
    const std::lock_guard lock(lifecycle_);
    if (control_thread_.running()) {
      // The category-1 stop first (catch_supervisor.hpp): the control thread decelerates the
      // board and disables the drives; bounded by stop.max_time (+ margin for a loaded machine).
      shutdown_request_.store(true, std::memory_order_release);
      const auto deadline = std::chrono::steady_clock::now() +
                            std::chrono::duration<double>(config_.runtime.stop.max_time + 1.0);
      while (static_cast<CatchState>(state_.load()) != CatchState::kDisabled &&
             std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    service_stop_ = true;
    if (service_.joinable()) service_.join();
    collect_applied_tuning();
    const bool was_running = control_thread_.running();
    control_thread_.stop();
    tracking_thread_.stop();
    if (was_running) {  // the state it stopped in (drives off), for a front end that asks now
      CycleTiming now;
      now.wake_ns = monotonic_ns();
      publish_snapshot(control_.record(), now);
    }
    backend_->stop();
    episodes_->abandon(backend_->time());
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
  CommandResult emergency_stop() override {
    estop_request_.store(true, std::memory_order_release);  // the control cycle's first read
    return {CommandResult::Kind::kAccepted, ""};
  }
  void heartbeat() override { heartbeat_ns_.store(monotonic_ns(), std::memory_order_relaxed); }
  CommandResult reset_fault() override { return op(OperatorCommand::kResetFault); }
  CommandResult throw_now() override {
    if (!info_.simulated) return no_player();
    return submit({.kind = CommandKind::kThrowNow});
  }
  CommandResult set_auto_throw(bool on, double period) override {
    if (!info_.simulated) return no_player();
    if (on && !(period >= 1.0 && period <= 60.0)) {
      return {CommandResult::Kind::kRefused, "auto throw: the period must lie in [1, 60] s"};
    }
    return submit({.kind = CommandKind::kAutoThrow, .flag = on, .value = period});
  }

  CommandResult set_profile(const std::string& profile) override {
    if (!info_.simulated) return no_player();
    const std::vector<std::string> names = profiles();
    if (std::find(names.begin(), names.end(), profile) == names.end()) {
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      return {CommandResult::Kind::kRefused, "unknown profile '" + profile + "': one of " + list};
    }
    CommandResult inner;
    const CommandResult r = paused([&] { inner = backend_->set_profile(profile); });
    return r.ok() ? inner : r;
  }

  [[nodiscard]] std::vector<std::string> profiles() const override { return backend_->profiles(); }

  CommandResult apply_tuning(const config::LoadedConfig& tuned) override {
    // Validated and built here, off the real-time threads (throws with the field's name and
    // range); handed over through tuning_slot_ (docs/runtime.md "Live tuning").
    std::unique_ptr<PreparedTuning> p;
    try {
      p = prepare_tuning(config(), tuned.config);
    } catch (const std::exception& e) {
      return {CommandResult::Kind::kRefused, e.what()};
    }
    {
      const std::lock_guard lock(pending_mutex_);
      pending_texts_ = tuned.texts;
      // A set the control thread has not taken yet is replaced (the newest wins).
      delete tuning_slot_.exchange(p.release(), std::memory_order_acq_rel);
      params_pending_.store(true);
    }
    {
      const std::lock_guard lock(lifecycle_);
      if (!control_thread_.running()) {  // nothing runs: hand it over on this thread
        if (PreparedTuning* q = tuning_slot_.exchange(nullptr, std::memory_order_acq_rel)) {
          control_.apply_tuning(*q);
          tracking_.apply_tuning(*q);
          applied_slot_.store(q, std::memory_order_release);
        }
        collect_applied_tuning();
        return {CommandResult::Kind::kAccepted, ""};
      }
    }
    // In a safe state the threads take it over within a few cycles.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
    while (is_safe_state(static_cast<CatchState>(state_.load())) &&
           std::chrono::steady_clock::now() < deadline) {
      if (!params_pending_.load()) return {CommandResult::Kind::kAccepted, ""};
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (!params_pending_.load()) return {CommandResult::Kind::kAccepted, ""};
    return {CommandResult::Kind::kQueued,
            "pending: applied when the system is in a safe state (ready, disabled or fault)"};
  }

  [[nodiscard]] config::Config config() const override {
    const std::lock_guard lock(pending_mutex_);
    return config_;
  }

  [[nodiscard]] io::ConfigTexts config_texts() const override {
    const std::lock_guard lock(pending_mutex_);
    return texts_;
  }

 private:
  static CommandResult no_player() {
    return {CommandResult::Kind::kRefused, "no simulated player: this engine drives a robot"};
  }

  static PeriodicThreadParams control_params(const config::Config& c) {
    PeriodicThreadParams p;
    p.period_ns = std::llround(c.controller.sample_time * 1e9);
    p.policy = c.realtime.overrun_policy;
    p.rt = c.realtime.control.request("dc-control", c.realtime.lock_memory,
                                      c.realtime.prefault_heap_bytes);
    return p;
  }
  static EventThreadParams tracking_params(const config::Config& c) {
    EventThreadParams p;
    // Woken by every frame the backend hands over; the timeout only bounds how long a tuning
    // handover (tracker_slot_) waits when no frames come.
    p.timeout_ns = 5'000'000;
    p.rt = c.realtime.tracking.request("dc-tracking", false, 0);
    return p;
  }

  void start_threads() {
    backend_->start();
    tracking_thread_.start([this](const EventWake&) { tracking_cycle(); });
    control_thread_.start([this](const CycleTiming& t) { control_cycle(t); });
  }

  CommandResult op(OperatorCommand c) { return submit({.kind = CommandKind::kOperator, .op = c}); }

  /// Queues a command for the control thread and waits (≤ 0.2 s) for its result.
  CommandResult submit(Command c) {
    heartbeat();  // a command is a sign of life of the front end too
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

  /// Runs `f` with both threads paused, only in a safe state (simulated time pauses too).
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
      tracking_thread_.start([this](const EventWake&) { tracking_cycle(); });
      control_thread_.start([this](const CycleTiming& t) { control_cycle(t); });
    }
    return {CommandResult::Kind::kAccepted, ""};
  }

  /// Service thread (and stop()): the tuning the real-time threads took over is in force —
  /// the configuration and the throw logs' texts follow, and what it replaced is freed here.
  void collect_applied_tuning() {
    PreparedTuning* done = applied_slot_.load(std::memory_order_acquire);
    if (done == nullptr) return;
    {
      const std::lock_guard lock(pending_mutex_);
      // Only the tuned parts: the control thread reads other parts of config_.
      config_.motion = done->config.motion;
      config_.shaper = done->config.shaper;
      config_.rotation = done->config.rotation;
      config_.observer = done->config.observer;
      if (!pending_texts_.empty()) {  // later throw files carry the files it came from
        texts_ = pending_texts_;
        if (recorder_) recorder_->set_context(io::RecorderContext{texts_, io::software_version()});
      }
      if (tuning_slot_.load() == nullptr) params_pending_.store(false);
    }
    applied_slot_.store(nullptr, std::memory_order_release);  // the next handover may begin
    delete done;  // the replaced tracker and shaper filter
  }

  /// Control thread: takes over a prepared tuning at a cycle boundary in a safe state (no
  /// motion planned); the tracking thread swaps the tracker next. Wait-free.
  void take_tuning() {
    if (tuning_slot_.load(std::memory_order_relaxed) == nullptr || handover_in_flight() ||
        has_deferred_) {
      return;
    }
    if (!is_safe_state(control_.supervisor().state())) return;
    PreparedTuning* p = tuning_slot_.exchange(nullptr, std::memory_order_acq_rel);
    if (p == nullptr) return;
    control_.apply_tuning(*p);
    tracker_slot_.store(p, std::memory_order_release);
  }
  [[nodiscard]] bool handover_in_flight() const {
    return tracker_slot_.load(std::memory_order_acquire) != nullptr ||
           applied_slot_.load(std::memory_order_acquire) != nullptr;
  }

  // ---- control thread --------------------------------------------------------------------

  void post(std::uint64_t id, CommandResult::Kind kind, const char* text) {
    result_kind_.store(static_cast<std::uint8_t>(kind));
    result_text_.store(text);
    result_id_.store(id, std::memory_order_release);
  }

  void handle(const Command& c, double t) {
    switch (c.kind) {
      case CommandKind::kOperator: {
        const char* why = "";
        const CommandResult::Kind k = control_.command(c.op, c.target, &why);
        // The new state before the answer: a front end that acts on "accepted" (e.g. tuning
        // right after arm) must already see it.
        state_.store(static_cast<std::uint8_t>(control_.supervisor().state()));
        post(c.id, k, why);
        return;
      }
      case CommandKind::kThrowNow: {
        const char* why = "";
        const CommandResult::Kind k =
            backend_->throw_now(control_.supervisor().state(), aim(), &why);
        post(c.id, k, why);
        return;
      }
      case CommandKind::kAutoThrow:
        auto_throw_ = c.flag;
        if (c.flag) auto_period_ = c.value;
        player_idle_since_ = t;
        post(c.id, CommandResult::Kind::kAccepted, "");
        return;
    }
  }

  /// Where the simulated player aims: the armed target (T20 when none is chosen).
  [[nodiscard]] model::TargetArea aim() const {
    const CatchSupervisor& sup = control_.supervisor();
    return sup.target_set() ? sup.target() : model::TargetArea{model::Ring::kTriple, 20};
  }

  void control_cycle(const CycleTiming& timing) {
    const double t = backend_->time();
    // The stop requests first: wait-free flags, independent of the command ring.
    if (estop_request_.load(std::memory_order_acquire) && estop_request_.exchange(false)) {
      (void)control_.command(OperatorCommand::kEmergencyStop, {}, &ignored_);
    }
    if (shutdown_request_.load(std::memory_order_acquire) && shutdown_request_.exchange(false)) {
      (void)control_.command(OperatorCommand::kShutdown, {}, &ignored_);
    }
    take_tuning();
    // An arm waits while a tuning handover is in flight, so that its throw file and tracker
    // belong to the parameters in force (commands after it wait too: their order is kept).
    for (;;) {
      if (has_deferred_) {
        if (handover_in_flight()) break;
        has_deferred_ = false;
        handle(deferred_, t);
        continue;
      }
      Command c;
      if (!commands_.pop(c)) break;
      if (c.kind == CommandKind::kOperator && c.op == OperatorCommand::kArm &&
          handover_in_flight()) {
        deferred_ = c;
        has_deferred_ = true;
        break;
      }
      handle(c, t);
    }
    const bool operator_silent =
        timing.wake_ns - heartbeat_ns_.load(std::memory_order_relaxed) > operator_timeout_ns_;

    bool fresh = false;
    const cia402::TxArray& tx = backend_->feedback(fresh, drive_link_ok_);
    tracking_out_.write(control_.request());
    std::uint64_t seq = 0;
    const bool new_message = tracking_in_.read(latest_, seq) && seq != last_seq_;
    last_seq_ = seq;
    const PeriodicStats st = control_thread_.stats();
    const ControlRecord& rec = control_.step(
        t, tx, fresh, latest_.msg, static_cast<int>(st.consecutive_overruns), operator_silent);
    backend_->command(rec.rx);
    if (new_message && latest_.handed_ns > 0) {
      latency_.record(monotonic_ns() - latest_.handed_ns);  // frame handed → torque sent
    }
    state_.store(static_cast<std::uint8_t>(rec.state));

    // The throw file (episode_recorder.hpp), then the frames the tracking thread processed:
    // the snapshot's markers and the recorder.
    const EpisodeSource source{-1, backend_->profile(), options_.seed, info_.simulated};
    const bool closing = episodes_->on_cycle(rec, control_, latest_.msg, &truth_, source);
    while (frames_.pop(processed_)) {
      const io::FrameSample& f = processed_.sample;
      ++frames_seen_;
      camera_latency_ = 1e-9 * static_cast<double>(f.arrival_time_ns - f.capture_time_ns);
      last_markers_ = std::min(f.marker_count, kSnapshotMarkers);
      for (int i = 0; i < last_markers_; ++i) {
        const auto& p = f.marker_position[static_cast<std::size_t>(i)];
        raw_markers_[static_cast<std::size_t>(i)] = Vec3(p[0], p[1], p[2]);
      }
      episodes_->on_frame(processed_.sample, processed_.reset_count, rec.time, &truth_);
    }
    const PlayerStatus player = backend_->after_cycle(rec);
    if (player.throw_finished) finish_simulated_throw();
    if (closing) end_episode(rec);
    auto_throw(rec, player, t);

    ++cycle_;
    rate_window_.cycles++;
    if (cycle_ % telemetry_every_ == 0) publish_telemetry(rec);
    if (cycle_ % snapshot_every_ == 0) publish_snapshot(rec, timing);
  }

  /// The episode is over: a robot's result is estimated, then the file is closed.
  void end_episode(const ControlRecord& rec) {
    const BackendOutcome b = backend_->outcome();
    if (!b.known && episodes_->impact_seen()) estimate_result();
    const EpisodeOutcome o{b.known,        b.impacted,    b.area,
                           b.impact_board, b.impact_time, b.release_time};
    episodes_->close(rec, control_, &o, &truth_);
  }

  /// A robot: the throw's result from the last prediction and the board pose at the impact.
  void estimate_result() {
    ThrowResult& r = result_;
    r = ThrowResult{};
    r.valid = true;
    r.truth = false;
    r.index = ++throws_;
    r.target = episodes_->target();
    r.impact_board = episodes_->estimated_impact_board();
    r.area = board_.area_at(r.impact_board);
    r.miss_distance = (r.impact_board - board_.target_position(r.target)).norm();
    r.release_to_detection = r.release_to_first_prediction = r.release_to_impact = kNaN;
    r.release_to_settled = kNaN;  // the release time is unknown on a robot
    if (r.area == r.target) ++hits_;
  }

  /// The simulated player's throw is over: the result from the simulator's ground truth.
  void finish_simulated_throw() {
    const BackendOutcome o = backend_->outcome();
    const ThrowTiming& tm = control_.supervisor().timing();
    ThrowResult& r = result_;
    r = ThrowResult{};
    r.valid = true;
    r.truth = true;
    r.index = ++throws_;
    r.target = o.target;
    r.area = o.impacted ? o.area : model::TargetArea{model::Ring::kOffBoard, 0};
    r.impact_board = o.impact_board;
    r.miss_distance =
        o.impacted ? (o.impact_board - board_.target_position(o.target)).norm() : kNaN;
    const double release = o.release_time;
    auto rel = [release](double t) { return t < 0.0 ? kNaN : t - release; };
    const bool caught = o.armed;  // the board tried: the timings belong to this throw
    r.release_to_detection = caught ? rel(tm.detected) : kNaN;
    r.release_to_first_prediction = caught ? rel(tm.first_prediction) : kNaN;
    const double settled =
        caught ? episodes_->settled_time(o.impacted ? o.impact_time
                                                    : std::numeric_limits<double>::infinity())
               : kNaN;
    r.release_to_settled = std::isfinite(settled) ? settled - release : kNaN;
    r.release_to_impact = o.impacted ? o.impact_time - release : kNaN;
    if (o.impacted && o.area == o.target) ++hits_;
  }

  void auto_throw(const ControlRecord& rec, const PlayerStatus& player, double t) {
    if (!info_.simulated) return;
    if (!player.idle) player_idle_since_ = t;
    if (!auto_throw_ || !player.idle) return;
    if (rec.state == CatchState::kReady && last_target_set_) {
      (void)control_.command(OperatorCommand::kArm, last_target_, &ignored_);
    }
    if (control_.supervisor().target_set()) {
      last_target_ = control_.supervisor().target();
      last_target_set_ = true;
    }
    if (rec.state == CatchState::kArmed && t - player_idle_since_ > auto_period_) {
      (void)backend_->throw_now(rec.state, aim(), &ignored_);
    }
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
    s.frame_displacement = backend_->frame_displacement();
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
    std::snprintf(s.reason.data(), s.reason.size(), "%s", sup.reason());
    s.stop_phase = rec.state == CatchState::kFault ? sup.stop_phase() : StopPhase::kNone;
    s.target_set = sup.target_set();
    s.target = sup.target();
    s.home = control_.home();
    s.board_setpoint = rec.target;
    s.board_otg_setpoint = rec.otg.position;
    s.board_shaped_setpoint = rec.shaped.position;
    s.board_pose = rec.control.pose;
    s.board_true = rec.control.pose;
    s.has_truth = false;
    s.cable_force = rec.control.cable_force;
    s.plant_force = rec.control.cable_force;
    s.motor_torque = rec.control.torque;
    s.force_min = config_.controller.forces.tau_min;
    s.force_max = config_.controller.forces.tau_max;
    s.frame_displacement = 0.0;
    s.true_dart_visible = false;
    backend_->fill_truth(s);

    const TrackingMessage& m = latest_.msg;
    s.raw_marker_count = last_markers_;
    std::copy_n(raw_markers_.begin(), last_markers_, s.raw_markers.begin());
    s.dart_tracked = m.status != tracking::TrackerStatus::kNoDart;
    s.dart_airborne = m.dart_airborne;
    s.dart_markers = m.dart_markers;
    s.impact_valid = m.impact_valid && m.dart_airborne;
    s.predicted_impact = m.predicted_impact;
    s.predicted_time_to_impact = m.time_to_impact;
    s.path_count = 0;
    if (s.dart_tracked && m.dart_airborne) {
      fill_predicted_path(path_model_, m.state, config_.board.surface_z, s);
    }
    const Vec2 target = sup.target_set() ? board_.target_position(sup.target()) : Vec2::Zero();
    const Vec2 w = model::board_to_world(s.board_true, target);
    s.target_world = Vec3(w.x(), w.y(), config_.board.surface_z);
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
    s.drive_link_ok = drive_link_ok_;
    s.camera_link_ok = backend_->camera_link_ok();
    s.frames_unlogged = frames_dropped_.load(std::memory_order_relaxed);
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

  // ---- tracking thread -------------------------------------------------------------------

  void tracking_cycle() {
    if (PreparedTuning* p = tracker_slot_.exchange(nullptr, std::memory_order_acq_rel)) {
      tracking_.apply_tuning(*p);  // at a frame boundary, in a safe state (take_tuning)
      applied_slot_.store(p, std::memory_order_release);
    }
    TrackingRequest req;
    std::uint64_t seq = 0;
    (void)tracking_out_.read(req, seq);
    std::int64_t handed = 0;
    while (backend_->poll_frame(frame_, handed)) {
      TimedMessage& out = tracking_in_.begin_write();
      out.msg = tracking_.process(frame_, req);
      out.handed_ns = handed;
      tracking_in_.commit();
      runtime::fill_frame_sample(frame_, tracking_.output(), frame_out_.sample);
      frame_out_.reset_count = req.reset_count;
      if (!frames_.push(frame_out_)) frames_dropped_.fetch_add(1, std::memory_order_relaxed);
    }
  }

  config::Config config_;
  io::ConfigTexts texts_;
  PacedEngineOptions options_;
  std::unique_ptr<PacedBackend> backend_;
  EngineInfo info_;
  TrackingStage tracking_;
  ControlStage control_;
  PeriodicThread control_thread_;
  EventThread tracking_thread_;  ///< woken by the backend's frames (set_frame_wake)
  std::unique_ptr<io::FlightRecorder> recorder_;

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
  io::ConfigTexts pending_texts_;  ///< the files of the newest tuning (pending_mutex_)
  std::atomic<bool> params_pending_{false};
  // Tuning handover, each slot owned by one side at a time: front end → control thread →
  // tracking thread → service thread (frees it). Wait-free on the real-time threads.
  std::atomic<PreparedTuning*> tuning_slot_{nullptr};
  std::atomic<PreparedTuning*> tracker_slot_{nullptr};
  std::atomic<PreparedTuning*> applied_slot_{nullptr};
  Command deferred_;  ///< control thread: an arm waiting for a handover to finish
  bool has_deferred_ = false;
  // Stop requests and the operator's heartbeat: atomics read by the control cycle.
  std::atomic<bool> estop_request_{false};
  std::atomic<bool> shutdown_request_{false};
  std::atomic<std::int64_t> heartbeat_ns_{0};
  std::atomic<std::uint8_t> state_{0};

  // Control ↔ tracking.
  CameraFrame frame_;                             ///< tracking thread
  ProcessedFrame frame_out_;                      ///< tracking thread
  SpscRing<ProcessedFrame, 128> frames_;          ///< tracking → control (0.35 s of frames)
  std::atomic<std::uint64_t> frames_dropped_{0};  ///< tracking thread: ring full
  ProcessedFrame processed_;                      ///< control thread
  Mailbox<TrackingRequest> tracking_out_;
  Mailbox<TimedMessage> tracking_in_;
  TimedMessage latest_;
  std::uint64_t last_seq_ = 0;
  int last_markers_ = 0;
  std::array<Vec3, kSnapshotMarkers> raw_markers_{};

  // Control → front end.
  mutable std::mutex reader_;
  mutable Mailbox<Snapshot> snapshots_;
  mutable Snapshot last_snapshot_;
  SpscRing<TelemetrySample, 4096> telemetry_;
  long cycle_ = 0;
  long telemetry_every_ = 8;
  long snapshot_every_ = 66;

  // Throws and episodes.
  /// The backend's simulation truth for the throw files (nothing on a robot).
  struct BackendTruth final : TruthSource {
    explicit BackendTruth(const PacedBackend& b) : backend(b) {}
    void fill_truth(io::CycleSample& c) const override { backend.fill_truth(c); }
    void fill_truth(io::FrameSample& f) const override { backend.fill_truth(f); }
    const PacedBackend& backend;
  };
  BackendTruth truth_{*backend_};
  std::optional<EpisodeRecorder> episodes_;  ///< after recorder_ (it may hold a pointer to it)
  bool auto_throw_;
  double auto_period_;
  double player_idle_since_ = 0.0;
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
  bool drive_link_ok_ = true;
  double control_rate_ = 0.0, camera_rate_ = 0.0, camera_latency_ = 0.0;
  LatencyHistogram latency_;
  HistogramSnapshot hist_;
  double latency_p50_ = 0.0, latency_p99_ = 0.0, latency_max_ = 0.0, wake_p99_ = 0.0;
  model::Dartboard board_;
  model::DartModel path_model_;
  std::int64_t operator_timeout_ns_;
};

}  // namespace

PacedBackend::PacedBackend(EngineHardware parts) : hw_(std::move(parts)) {
  if (!hw_.clock || !hw_.drives || !hw_.cameras) {
    throw std::invalid_argument("engine hardware: a clock, drives and cameras are required");
  }
  info_.simulated = hw_.simulated;
  info_.description = hw_.simulated
                          ? std::string("embedded simulator")
                          : "robot: " + hw_.cameras->describe() + ", " + hw_.drives->describe();
}

void PacedBackend::start() {
  if (active_) return;
  hw_.drives->activate();
  hw_.cameras->activate();
  active_ = true;
}

void PacedBackend::stop() {
  if (!active_) return;
  hw_.cameras->deactivate();
  hw_.drives->deactivate();
  active_ = false;
}

CommandResult::Kind PacedBackend::throw_now(CatchState state, const model::TargetArea& aim,
                                            const char** why) {
  if (!hw_.player) {
    *why = "no simulated player: this engine drives a robot (a person throws)";
    return CommandResult::Kind::kRefused;
  }
  return hw_.player->throw_now(state, aim, why);
}

CommandResult PacedBackend::set_profile(const std::string& profile) {
  if (!hw_.player) {
    return {CommandResult::Kind::kRefused, "no simulated player: this engine drives a robot"};
  }
  return hw_.player->set_profile(profile);
}

std::unique_ptr<Engine> make_paced_engine(const config::Config& config, EngineHardware hardware,
                                          const PacedEngineOptions& options) {
  return std::make_unique<PacedEngine>(config, std::make_unique<PacedBackend>(std::move(hardware)),
                                       options);
}

}  // namespace dartcatch::runtime

// The clock-paced engine (paced_engine.hpp): threads, commands, tuning, throw episodes, the
// flight recorder, snapshots and telemetry — the same for the embedded simulator and a robot.

#include "runtime/paced_engine.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "common/session_log.hpp"
#include "runtime/command_channel.hpp"
#include "runtime/engine_health.hpp"
#include "runtime/episode_recorder.hpp"
#include "runtime/paced_backend.hpp"
#include "runtime/rt/executor.hpp"
#include "runtime/rt/mailbox.hpp"
#include "runtime/rt/periodic_clock.hpp"
#include "runtime/rt/spsc_ring.hpp"
#include "runtime/snapshot_fill.hpp"
#include "runtime/throw_score.hpp"
#include "runtime/tuning_handover.hpp"

namespace dartcatch::runtime {

namespace {

/// A frame the tracking thread processed, for the recorder and the snapshot's markers.
struct ProcessedFrame {
  io::FrameSample sample;
  std::uint32_t reset_count = 0;  ///< TrackingRequest::reset_count it was processed under
  bool reset_applied = false;     ///< its processing applied that reset: `start` holds the …
  io::ThrowStart start;           ///< … tracker's start (the throw log's /start)
};

/// A tracking result with the wall-clock time its frame reached the engine.
struct TimedMessage {
  TrackingMessage msg;
  std::int64_t handed_ns = 0;
};

class PacedEngine final : public Engine {
 public:
  PacedEngine(const config::Config& config, std::unique_ptr<PacedBackend> backend,
              const PacedEngineOptions& options)
      : config_(config),
        options_(options),
        backend_(std::move(backend)),
        info_(backend_->info()),
        tracking_(config_),
        control_(config_),
        control_thread_(control_params(config_)),
        tracking_thread_(tracking_params(config_)),
        tuning_(config_, options.config_texts),
        auto_throw_(options.auto_throw),
        auto_period_(options.auto_throw_period),
        score_(config_.board),
        board_(config_.board),
        path_model_(config_.dart),
        operator_timeout_ns_(std::llround(config_.runtime.watchdog.operator_timeout * 1e9)) {
    score_.set_aim_offset(config_.rotation.aim_offset);
    const double rate = 1.0 / config_.controller.sample_time;
    telemetry_every_ = std::max(1L, std::lround(rate / config_.runtime.telemetry_rate));
    snapshot_every_ = std::max(1L, std::lround(rate / config_.runtime.snapshot_rate));
    if (!options.log_folder.empty()) {
      io::RecorderParams rp = config_.recorder;
      rp.folder = options.log_folder;
      recorder_ = std::make_unique<io::FlightRecorder>(
          rp, io::RecorderContext{options.config_texts, io::software_version()});
    }
    episodes_.emplace(config_.board, config_.runtime, recorder_.get());
    info_.log_folder = options.log_folder;
    backend_->set_frame_wake(&tracking_thread_);
    backend_->reset(control_.home());
    bool fresh = false, link = false;
    // A robot's drives have not answered yet (fresh false): the homing waits for their first
    // feedback (ControlStage::step); the embedded simulator's is there at once.
    const cia402::TxArray& tx = backend_->feedback(fresh, link);
    control_.reset(tx, CatchState::kDisabled, fresh);
    control_.set_turn(backend_->darts_per_turn() > 1);  // --darts-per-turn: the planner's turn
  }

  ~PacedEngine() override { stop(); }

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
      (void)submit({.kind = EngineCommand::Kind::kOperator, .op = OperatorCommand::kEnable});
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
      publish_snapshot(control_.record(), monotonic_ns());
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
    return submit(
        {.kind = EngineCommand::Kind::kOperator, .op = OperatorCommand::kArm, .target = target});
  }
  CommandResult disarm() override { return op(OperatorCommand::kDisarm); }
  CommandResult emergency_stop() override {
    estop_request_.store(true, std::memory_order_release);  // the control cycle's first read
    return {CommandResult::Kind::kAccepted, ""};
  }
  void heartbeat() override { heartbeat_ns_.store(monotonic_ns(), std::memory_order_relaxed); }
  CommandResult reset_fault() override { return op(OperatorCommand::kResetFault); }
  CommandResult set_stay_armed(bool on) override {
    return submit({.kind = EngineCommand::Kind::kStayArmed, .flag = on});
  }
  CommandResult throw_now() override {
    if (!info_.simulated) return no_player();
    return submit({.kind = EngineCommand::Kind::kThrowNow});
  }
  CommandResult set_darts_per_turn(int n) override {
    if (!info_.simulated) return no_player();
    if (n < 1 || n > 3) {
      return {CommandResult::Kind::kRefused,
              "darts per turn: 1, 2 or 3 (got " + std::to_string(n) + ")"};
    }
    return submit({.kind = EngineCommand::Kind::kDartsPerTurn, .value = double(n)});
  }
  CommandResult pull_darts() override { return submit({.kind = EngineCommand::Kind::kPullDarts}); }
  CommandResult set_auto_throw(bool on, double period) override {
    if (!info_.simulated) return no_player();
    if (on && !(period >= 1.0 && period <= 60.0)) {
      return {CommandResult::Kind::kRefused, "auto throw: the period must lie in [1, 60] s"};
    }
    return submit({.kind = EngineCommand::Kind::kAutoThrow, .flag = on, .value = period});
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
    // range); handed over through tuning_ (tuning_handover.hpp, docs/runtime.md "Live tuning").
    std::unique_ptr<PreparedTuning> p;
    try {
      p = prepare_tuning(tuning_.config(), tuned.config);
    } catch (const std::exception& e) {
      return {CommandResult::Kind::kRefused, e.what()};
    }
    tuning_.offer(std::move(p), tuned.texts);
    {
      const std::lock_guard lock(lifecycle_);
      if (!control_thread_.running()) {  // nothing runs: hand it over on this thread
        if (PreparedTuning* q = tuning_.take(true)) {
          control_.apply_tuning(*q);
          tracking_.apply_tuning(*q);
          tuning_.applied(q);
        }
        collect_applied_tuning();
        return {CommandResult::Kind::kAccepted, ""};
      }
    }
    // In a safe state the threads take it over within a few cycles.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
    while (is_safe_state(static_cast<CatchState>(state_.load())) &&
           std::chrono::steady_clock::now() < deadline) {
      if (!tuning_.pending()) return {CommandResult::Kind::kAccepted, ""};
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (!tuning_.pending()) return {CommandResult::Kind::kAccepted, ""};
    return {CommandResult::Kind::kQueued,
            "pending: applied when the system is in a safe state (ready, disabled or fault)"};
  }

  [[nodiscard]] config::Config config() const override { return tuning_.config(); }
  [[nodiscard]] io::ConfigTexts config_texts() const override { return tuning_.texts(); }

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
    // handover (tuning_.for_tracker) waits when no frames come.
    p.timeout_ns = 5'000'000;
    p.rt = c.realtime.tracking.request("dc-tracking", false, 0);
    return p;
  }

  /// Starts (or, after a pause, restarts) both threads and logs their real-time grants.
  void start_threads() {
    backend_->start();
    tracking_thread_.start([this](const EventWake&) { tracking_cycle(); });
    control_thread_.start([this](const CycleTiming& t) { control_cycle(t); });
    for (const RtReport* r : {&control_thread_.rt_report(), &tracking_thread_.rt_report()}) {
      if (r->all_granted()) {
        spdlog::debug("{}", r->summary());
      } else {
        spdlog::warn("not every real-time grant: {}", r->summary());
      }
    }
  }

  CommandResult op(OperatorCommand c) {
    return submit({.kind = EngineCommand::Kind::kOperator, .op = c});
  }

  /// Queues a command for the control thread and waits (≤ 0.2 s) for its result.
  CommandResult submit(EngineCommand c) {
    heartbeat();  // a command is a sign of life of the front end too
    return commands_.submit(c, control_thread_.running());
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
    if (was_running) start_threads();  // the backend is active already: start() is a no-op
    return {CommandResult::Kind::kAccepted, ""};
  }

  /// Service thread (and stop()): the tuning the real-time threads took over is put in force;
  /// later throw files carry the files it came from.
  void collect_applied_tuning() {
    if (tuning_.collect() && recorder_) {
      recorder_->set_context(io::RecorderContext{tuning_.texts(), io::software_version()});
    }
  }

  /// Control thread: takes over an offered tuning at a cycle boundary in a safe state (no
  /// motion planned); the tracking thread swaps the tracker next. Wait-free.
  void take_tuning() {
    const bool allowed = !has_deferred_ && is_safe_state(control_.supervisor().state());
    if (PreparedTuning* p = tuning_.take(allowed)) {
      control_.apply_tuning(*p);
      score_.set_aim_offset(p->config.rotation.aim_offset);
      tuning_.to_tracker(p);
    }
  }

  // ---- control thread --------------------------------------------------------------------

  void handle(const EngineCommand& c, double t) {
    switch (c.kind) {
      case EngineCommand::Kind::kOperator: {
        const char* why = "";
        const CommandResult::Kind k = control_.command(c.op, c.target, &why);
        // The new state before the answer: a front end that acts on "accepted" (e.g. tuning
        // right after arm) must already see it.
        state_.store(static_cast<std::uint8_t>(control_.supervisor().state()));
        commands_.answer(c.id, k, why);
        return;
      }
      case EngineCommand::Kind::kThrowNow: {
        const char* why = "";
        const CommandResult::Kind k =
            backend_->throw_now(control_.supervisor().state(), aim(), &why);
        commands_.answer(c.id, k, why);
        return;
      }
      case EngineCommand::Kind::kStayArmed:
        control_.supervisor().set_stay_armed(c.flag);
        commands_.answer(c.id, CommandResult::Kind::kAccepted, "");
        return;
      case EngineCommand::Kind::kDartsPerTurn:
        backend_->set_darts_per_turn(static_cast<int>(c.value));
        control_.set_turn(c.value > 1.0);  // the planner plans the turn (TrackingRequest::turn)
        commands_.answer(c.id, CommandResult::Kind::kAccepted, "");
        return;
      case EngineCommand::Kind::kPullDarts: {
        const char* why = "";
        const CommandResult::Kind k = backend_->pull_darts(&why);  // sets why: before answer()
        commands_.answer(c.id, k, why);
        return;
      }
      case EngineCommand::Kind::kAutoThrow:
        auto_throw_ = c.flag;
        if (c.flag) auto_period_ = c.value;
        player_idle_since_ = t;
        commands_.answer(c.id, CommandResult::Kind::kAccepted, "");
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
        if (tuning_.in_flight()) break;
        has_deferred_ = false;
        handle(deferred_, t);
        continue;
      }
      EngineCommand c;
      if (!commands_.pop(c)) break;
      if (c.kind == EngineCommand::Kind::kOperator && c.op == OperatorCommand::kArm &&
          tuning_.in_flight()) {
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
      health_.on_torque(latest_.handed_ns, monotonic_ns());  // frame handed → torque sent
    }
    state_.store(static_cast<std::uint8_t>(rec.state));

    // The throw file (episode_recorder.hpp), then the frames the tracking thread processed:
    // the snapshot's markers and the recorder.
    const EpisodeSource source{-1, backend_->profile(), options_.seed, info_.simulated};
    const bool closing = episodes_->on_cycle(rec, control_, latest_.msg, &truth_, source);
    while (frames_.pop(processed_)) {
      health_.on_frame(processed_.sample);
      episodes_->on_frame(processed_.sample, processed_.reset_count, rec.time, &truth_,
                          processed_.reset_applied ? &processed_.start : nullptr);
    }
    const PlayerStatus player = backend_->after_cycle(rec);
    if (player.throw_finished) finish_simulated_throw();
    if (closing) end_episode(rec);
    auto_throw(rec, player, t);

    ++cycle_;
    health_.on_cycle();
    if (cycle_ % telemetry_every_ == 0) publish_telemetry(rec);
    if (cycle_ % snapshot_every_ == 0) publish_snapshot(rec, timing.wake_ns);
  }

  /// The episode is over: a robot's result is estimated, then the file is closed.
  void end_episode(const ControlRecord& rec) {
    const BackendOutcome b = backend_->outcome();
    if (!b.known && episodes_->impact_seen()) {
      score_.score_estimate(episodes_->target(), episodes_->estimated_impact_board(),
                            control_.seen_impact());
    }
    const EpisodeOutcome o{b.known,        b.impacted,    b.area,
                           b.impact_board, b.impact_time, b.release_time};
    episodes_->close(rec, control_, &o, &truth_);
  }

  /// The simulated player's throw is over: the result from the simulator's ground truth.
  void finish_simulated_throw() {
    const BackendOutcome o = backend_->outcome();
    const double settled = episodes_->settled_time(
        o.impacted ? o.impact_time : std::numeric_limits<double>::infinity());
    score_.score_truth(o, control_.supervisor().timing(), settled, control_.seen_impact());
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

  void publish_snapshot(const ControlRecord& rec, std::int64_t now_ns) {
    Snapshot& s = snapshots_.begin_write();
    fill_control(rec, control_, config_, s);
    backend_->fill_truth(s);
    fill_tracking(latest_.msg, path_model_, config_.board.surface_z, s);
    const CatchSupervisor& sup = control_.supervisor();
    const Vec2 target = sup.target_set() ? board_.target_position(sup.target()) : Vec2::Zero();
    const Vec2 w = model::board_to_world(s.board_true, target);
    s.target_world = Vec3(w.x(), w.y(), config_.board.surface_z);
    s.last_throw = score_.last();
    s.throws = score_.throws();
    s.hits = score_.hits();
    s.session_offset = score_.session_offset();
    health_.fill(s, now_ns, control_thread_, cycle_ % (snapshot_every_ * 30) == 0);  // ≈ 4 Hz
    s.drive_link_ok = drive_link_ok_;
    s.camera_link_ok = backend_->camera_link_ok();
    s.camera_frames_dropped = backend_->camera_frames_dropped();
    s.frames_unlogged = frames_dropped_.load(std::memory_order_relaxed);
    s.params_pending = tuning_.pending();
    s.auto_throw = auto_throw_;
    s.stay_armed = control_.supervisor().stay_armed();
    s.darts_per_turn = backend_->darts_per_turn();
    snapshots_.commit();
  }

  // ---- tracking thread -------------------------------------------------------------------

  void tracking_cycle() {
    if (PreparedTuning* p = tuning_.for_tracker()) {
      tracking_.apply_tuning(*p);  // at a frame boundary, in a safe state (take_tuning)
      tuning_.applied(p);
    }
    // The control thread's request with each frame: a tracker behind its cameras finds a frame
    // waiting whenever it finishes one, and once kept one request for 5 s (the arm's tracker
    // reset never reached it). At most kFramesPerWake frames per call, so that the thread sees
    // a stop between calls; frames left over wait for the next frame's wake (at once if one came
    // meanwhile) or the thread's 5 ms timeout.
    std::int64_t handed = 0;
    for (int n = 0; n < kFramesPerWake && backend_->poll_frame(frame_, handed); ++n) {
      (void)tracking_out_.read(request_, request_seq_);
      TimedMessage& out = tracking_in_.begin_write();
      out.msg = tracking_.process(frame_, request_);
      out.handed_ns = handed;
      tracking_in_.commit();
      runtime::fill_frame_sample(frame_, tracking_.output(), frame_out_.sample);
      frame_out_.reset_count = request_.reset_count;
      frame_out_.reset_applied = tracking_.reset_applied();
      if (frame_out_.reset_applied) {
        const TrackingStage::Start& st = tracking_.start();
        runtime::fill_throw_start(st.turn, st.stuck, st.stuck_darts, frame_out_.start);
      }
      if (!frames_.push(frame_out_)) frames_dropped_.fetch_add(1, std::memory_order_relaxed);
    }
  }

  const config::Config config_;  ///< as started; the tuned parts in force: tuning_.config()
  PacedEngineOptions options_;
  std::unique_ptr<PacedBackend> backend_;
  EngineInfo info_;
  TrackingStage tracking_;
  ControlStage control_;
  PeriodicThread control_thread_;
  EventThread tracking_thread_;  ///< woken by the backend's frames (set_frame_wake)
  std::unique_ptr<io::FlightRecorder> recorder_;

  // Front end → control.
  CommandChannel commands_;
  std::mutex lifecycle_;
  std::thread service_;
  std::atomic<bool> service_stop_{false};
  bool enabled_once_ = false;
  TuningHandover tuning_;
  EngineCommand deferred_;  ///< control thread: an arm waiting for a handover to finish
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
  TrackingRequest request_;                 ///< tracking thread: the newest request it read
  std::uint64_t request_seq_ = 0;           ///< … and its sequence number
  static constexpr int kFramesPerWake = 8;  ///< ≈ 22 ms of frames at 360 Hz
  Mailbox<TimedMessage> tracking_in_;
  TimedMessage latest_;
  std::uint64_t last_seq_ = 0;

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
  ThrowScore score_;

  // Health.
  EngineHealth health_;
  bool drive_link_ok_ = true;
  model::Dartboard board_;
  model::DartModel path_model_;
  std::int64_t operator_timeout_ns_;
};

}  // namespace

std::unique_ptr<Engine> make_paced_engine(const config::Config& config, EngineHardware hardware,
                                          const PacedEngineOptions& options) {
  return std::make_unique<PacedEngine>(config, std::make_unique<PacedBackend>(std::move(hardware)),
                                       options);
}

}  // namespace dartcatch::runtime

#include "calibration/commissioning_rig.hpp"

#include <pthread.h>
#include <sched.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "runtime/hardware.hpp"
#include "runtime/rt/bootstrap.hpp"
#include "runtime/rt/periodic_clock.hpp"
#include "runtime/sim_world.hpp"

namespace dartcatch::calibration {

namespace {

/// The simulated robot: one SimWorld cycle per begin/end, as fast as it computes.
class SimulatedLink final : public RigLink {
 public:
  SimulatedLink(const config::Config& config, const sim::World& world, std::uint64_t seed)
      : world_(config, sim::PlantKind::kElastic, "amateur", seed, world) {}
  [[nodiscard]] const cia402::TxArray& begin_cycle(bool& link_ok) override {
    link_ok = true;
    return world_.feedback();
  }
  void end_cycle(const cia402::RxArray& rx) override { world_.advance(rx); }
  [[nodiscard]] bool next_frame(CameraFrame& out) override {
    const CameraFrame* f = world_.next_arrived_frame();
    if (f == nullptr) return false;
    out = *f;
    return true;
  }
  [[nodiscard]] double time() const override { return world_.time(); }
  [[nodiscard]] bool robot() const override { return false; }
  [[nodiscard]] std::string describe() const override {
    return "simulated world " + world_.world_name();
  }

 private:
  runtime::SimWorld world_;
};

/// A robot over its sockets, the cycle on absolute deadlines of T_s (kSkip: a late cycle is not
/// caught up, as the engine's control thread).
class RobotLink final : public RigLink {
 public:
  RobotLink(const config::Config& config, const runtime::RobotEngineOptions& options)
      : hw_(runtime::make_robot_hardware(config, options)),
        clock_(std::llround(config.controller.sample_time * 1e9), runtime::OverrunPolicy::kSkip) {
    // The control thread's priority for the cycles (not its CPU: this is the caller's thread,
    // given back its own scheduling when the rig ends), and its memory locked and prefaulted as
    // the engine's control thread has it (realtime.yaml lock_memory, prefault_heap,
    // control.prefault_stack): no page of the process is paged out and read back in a cycle.
    (void)pthread_getschedparam(pthread_self(), &policy_, &param_);
    runtime::RtRequest rt;
    rt.fifo_priority = config.realtime.control.fifo_priority;
    rt.timer_slack_ns = config.realtime.control.timer_slack_ns;
    rt.lock_memory = config.realtime.lock_memory;
    rt.prefault_heap_bytes = config.realtime.prefault_heap_bytes;
    rt.prefault_stack_bytes = config.realtime.control.prefault_stack_bytes;
    const runtime::RtReport report = runtime::apply_rt_request(rt);
    if (!report.all_granted()) spdlog::warn("commissioning cycle: {}", report.summary());
    hw_.cameras->activate();
    hw_.drives->activate();
    clock_.start();
  }
  ~RobotLink() override {
    hw_.cameras->deactivate();
    hw_.drives->deactivate();
    (void)pthread_setschedparam(pthread_self(), policy_, &param_);
  }
  [[nodiscard]] const cia402::TxArray& begin_cycle(bool& link_ok) override {
    const runtime::CycleTiming t = clock_.wait();
    if (last_wake_ns_ > 0) {
      const std::int64_t gap = t.wake_ns - last_wake_ns_;
      if (gap > longest_gap_ns_) {
        longest_gap_ns_ = gap;
        longest_gap_at_ = hw_.clock->time();
      }
      // The longest gap of this second and of the one before: what a fault then followed.
      if (t.wake_ns - window_start_ns_ > 1'000'000'000) {
        previous_window_ = window_;
        window_ = {};
        window_start_ns_ = t.wake_ns;
      }
      if (gap > window_.gap_ns) window_ = {gap, hw_.clock->time()};
    }
    last_wake_ns_ = t.wake_ns;
    bool fresh = false;
    return hw_.drives->read(fresh, link_ok);
  }
  void end_cycle(const cia402::RxArray& rx) override {
    hw_.drives->write(rx);
    (void)clock_.complete();
  }
  [[nodiscard]] bool next_frame(CameraFrame& out) override {
    std::int64_t handed_ns = 0;
    return hw_.cameras->poll_frame(out, handed_ns);
  }
  [[nodiscard]] double time() const override { return hw_.clock->time(); }
  [[nodiscard]] bool robot() const override { return true; }
  [[nodiscard]] std::string describe() const override {
    return hw_.drives->describe() + ", " + hw_.cameras->describe();
  }
  [[nodiscard]] RigTiming timing() const override {
    const runtime::CycleTimer& t = clock_.timer();
    const Gap& recent = window_.gap_ns >= previous_window_.gap_ns ? window_ : previous_window_;
    return {t.cycles(),         t.overruns(),
            t.skipped_cycles(), 1e-9 * static_cast<double>(longest_gap_ns_),
            longest_gap_at_,    1e-9 * static_cast<double>(recent.gap_ns),
            recent.at};
  }

 private:
  std::int64_t last_wake_ns_ = 0;
  std::int64_t longest_gap_ns_ = 0;
  double longest_gap_at_ = 0.0;
  struct Gap {
    std::int64_t gap_ns = 0;
    double at = 0.0;
  };
  Gap window_, previous_window_;  ///< the longest gap of this second, of the one before
  std::int64_t window_start_ns_ = 0;
  runtime::EngineHardware hw_;
  runtime::PeriodicClock clock_;
  int policy_ = SCHED_OTHER;  ///< the caller's scheduling, restored at the end
  sched_param param_{};
};

}  // namespace

std::unique_ptr<RigLink> make_simulated_link(const config::Config& config, const sim::World& world,
                                             std::uint64_t seed) {
  return std::make_unique<SimulatedLink>(config, world, seed);
}

std::unique_ptr<RigLink> make_robot_link(const config::Config& config,
                                         const runtime::RobotEngineOptions& options) {
  return std::make_unique<RobotLink>(config, options);
}

CommissioningRig::CommissioningRig(const config::Config& config, const sim::World& world,
                                   std::uint64_t seed)
    : CommissioningRig(config, make_simulated_link(config, world, seed)) {}

CommissioningRig::CommissioningRig(const config::Config& config, std::unique_ptr<RigLink> link)
    : link_(std::move(link)),
      master_(config.drives.encoder_counts),
      chain_(config),
      home_(config.runtime.home),
      target_(config.runtime.home),
      camera_rate_(config.camera.rate),
      dt_(config.controller.sample_time) {
  if (link_->robot()) {
    // The drives' first answers (drives disabled, nothing energised), and a few of the cameras'
    // clock synchronisations: NatNet echoes every natnet.yaml echo_interval and the client maps
    // frame times through the best round trip so far (io/natnet/clock.hpp), arrival-based before
    // the first — the recording starts on a settled mapping. Then a minute of recording.
    // Its memory is touched before the first cycle: a page first touched in a cycle can stall
    // it for 100 ms (seen on this VM: memory compaction), and touching it all between two
    // cycles stalled them 70 ms (160 ms with a disk busy writing), past the watchdog of drives
    // that had answered.
    const auto cycles = static_cast<std::size_t>(60.0 / dt_);
    rec_.fk.resize(cycles);
    rec_.setpoint.resize(cycles);
    rec_.frames.resize(static_cast<std::size_t>(60.0 * camera_rate_));
    clear_recording();  // the memory is kept
    const double start = time();
    const double limit = start + 2.0 + 6.0 * config.natnet.echo_interval;
    const double synchronised = start + 6.0 * config.natnet.echo_interval;
    int answered = 0;
    while (answered < 10 || time() < synchronised) {
      bool ok = false;
      master_.feedback(link_->begin_cycle(ok));
      answered = ok ? answered + 1 : 0;
      cia402::RxArray rx{};
      master_.command(false, CableVector::Zero(), rx);
      link_->end_cycle(rx);
      while (link_->next_frame(frame_)) {
      }
      if (time() > limit) {
        throw std::runtime_error("the drives (" + link_->describe() +
                                 ") did not answer within 2 s");
      }
    }
  } else {
    bool ok = false;
    master_.feedback(link_->begin_cycle(ok));
  }
  // Homing as ControlStage::reset: at home, or where runtime.yaml's encoder reference puts it.
  home_reference_ = config.runtime.homing_motor_angles.value_or(master_.motor_angle());
  target_ = chain_.home(home_, config.runtime.homing_motor_angles, master_.motor_angle());
  out_.pose = target_;
}

CommissioningRig::~CommissioningRig() {
  if (!link_->robot()) return;
  try {
    disable();
  } catch (const std::exception&) {
    // The drives stop on their own watchdog when the master goes silent.
  }
}

void CommissioningRig::clear_recording() {
  rec_.fk.clear();
  rec_.setpoint.clear();
  rec_.frames.clear();
}

std::string CommissioningRig::fault_text() const {
  if (!link_ok_) return "the drives stopped answering (" + link_->describe() + ")";
  const int axis = master_.first_fault_axis();
  char text[128];
  std::snprintf(text, sizeof text, "drive %d faulted (statusword 0x%04x, error code 0x%04x)",
                axis + 1, static_cast<unsigned>(master_.statusword(axis < 0 ? 0 : axis)),
                static_cast<unsigned>(error_code_));
  return text;
}

CommissioningRig::Trouble CommissioningRig::cycle(const Pose& target, bool shaped, bool enable) {
  const double t = link_->time();
  bool link_ok = true;
  const cia402::TxArray& tx = link_->begin_cycle(link_ok);
  master_.feedback(tx);
  link_ok_ = link_ok;
  // A bus past its timeout is a stall: the controller must not go on with stale encoders (the
  // set-point moves on, the error and the wrench grow until no force distribution is left).
  const bool drive_fault = master_.any_fault() || !link_ok;
  if (master_.any_fault()) {
    error_code_ = tx[static_cast<std::size_t>(master_.first_fault_axis())].error_code;
  }
  if (drive_fault) {
    // The faulted drives hold the board on their brakes: the set-point rests where it stands.
    chain_.rest_at(out_.pose);
  } else {
    if (!shaped) chain_.bypass_shaper();
    (void)chain_.plan(target, shaped);
  }
  const control::ControlStatus status =
      chain_.control({master_.motor_angle(), master_.motor_velocity()}, out_);
  const bool controller_trouble =
      status == control::ControlStatus::kFault || out_.mode != control::ControlMode::kTracking;
  if (controller_trouble && !link_->robot()) return Trouble::kController;
  const bool drive = enable && !drive_fault && !controller_trouble;
  cia402::RxArray rx{};
  master_.command(drive, drive ? out_.torque : CableVector::Zero(), rx);
  rec_.fk.push_back({t, out_.pose});
  rec_.setpoint.push_back({t, out_.setpoint.position});
  link_->end_cycle(rx);
  while (link_->next_frame(frame_)) rec_.frames.push_back(frame_);
  // A drive that faulted is the cause of what the controller then finds (a winch without torque
  // leaves no feasible force distribution): it is reported first.
  if (drive_fault && enable) return Trouble::kDriveFault;
  return controller_trouble ? Trouble::kController : Trouble::kNone;
}

void CommissioningRig::recover_or_throw(Trouble t) {
  if (t == Trouble::kController) {
    throw std::runtime_error("the controller stopped the test move (" +
                             std::string(control::to_string(out_.reason)) + ")");
  }
  const std::string what = fault_text();
  // Only a stall of the process data is recovered: a drive that faulted for what it saw itself
  // (excess torque, over-speed) stops the step, as it stops the engine.
  const bool stall = !link_ok_ || error_code_ == cia402::kErrorCommunication;
  if (!link_->robot() || !stall || recoveries_ >= kMaxRecoveries) {
    throw std::runtime_error(what + "; the step stopped" +
                             (link_->robot() && stall ? " after " + std::to_string(recoveries_) +
                                                            " recoveries from stalls"
                                                      : std::string()));
  }
  ++recoveries_;
  const RigTiming timing = link_->timing();
  std::fprintf(stderr,
               "calibrate: %s at t = %.3f s (this side: %.1f ms between two cycles until t = "
               "%.3f s, %.1f ms the longest, until t = %.3f s; %lld overruns in %lld cycles): "
               "resetting the fault and running the move again (recovery %d of %d)\n",
               what.c_str(), time(), 1e3 * timing.recent_gap, timing.recent_gap_at,
               1e3 * timing.longest_gap, timing.longest_gap_at,
               static_cast<long long>(timing.overruns), static_cast<long long>(timing.cycles),
               recoveries_, kMaxRecoveries);
  // Drives disabled, the fault reset (again every 20 ms), until every drive has answered for
  // 10 ms that it is disabled and without a fault — a stall shorter than the drives' watchdog
  // leaves them enabled, and the commands queued meanwhile reach them late: the homing below
  // must see the board standing on its brakes. The set-point stays where the brakes hold the
  // board (not on the interrupted move's target: the drives are off).
  const double limit = time() + 2.0;
  double next_reset = time();
  int quiet = 0;
  while (quiet * dt_ < 0.01) {
    if (master_.any_fault() && time() >= next_reset) {
      master_.request_fault_reset();
      next_reset = time() + 0.02;
    }
    (void)cycle(out_.pose, true, false);
    bool disabled = link_ok_ && !master_.any_fault();
    for (int i = 0; i < cia402::kAxes && disabled; ++i) {
      const cia402::State s = master_.state(i);
      disabled = s == cia402::State::kSwitchOnDisabled || s == cia402::State::kReadyToSwitchOn;
    }
    quiet = disabled ? quiet + 1 : 0;
    if (time() > limit) throw std::runtime_error(fault_text() + ": the fault reset failed");
  }
  // Homing again where the brakes hold the board (the encoders kept counting: the same offsets),
  // enabled holding it there; the caller then runs the interrupted move again from its start.
  target_ = out_.pose;
  chain_.controller().calibrate(target_, master_.motor_angle());
  chain_.rest_at(target_);
  enable(0.2);
}

void CommissioningRig::enable(double settle) {
  const double limit = time() + 2.0;
  double next_reset = time();
  while (!master_.all_enabled()) {
    // A robot's drives may hold a fault from a master before this one (its watchdog, a session
    // takeover): reset it, again every 20 ms until the drives report it gone.
    if (link_->robot() && master_.any_fault() && time() >= next_reset) {
      master_.request_fault_reset();
      next_reset = time() + 0.02;
    }
    const Trouble t = cycle(target_, true, true);
    if (t == Trouble::kController) recover_or_throw(t);
    if (t == Trouble::kDriveFault && !link_->robot()) recover_or_throw(t);
    if (time() > limit) {
      throw std::runtime_error(master_.any_fault() ? fault_text() + ": the drives did not enable"
                                                   : "the drives did not enable");
    }
  }
  hold(settle);
}

void CommissioningRig::disable() {
  // Until no drive reports "operation enabled" — at most 0.5 s: a robot whose bus went silent
  // keeps reporting its last state (its drives stop on their own watchdog).
  const double limit = time() + 0.5;
  const auto any_enabled = [this] {
    for (int i = 0; i < cia402::kAxes; ++i) {
      if (master_.state(i) == cia402::State::kOperationEnabled) return true;
    }
    return false;
  };
  do {
    (void)cycle(target_, true, false);
  } while (any_enabled() && time() < limit);
}

void CommissioningRig::finish() {
  if (!link_->robot()) return;
  (void)move_to(home_, true, 0.2);
  disable();
}

void CommissioningRig::hold(double seconds) {
  for (;;) {
    const double end = time() + seconds;
    bool interrupted = false;
    while (time() < end && !interrupted) {
      const Trouble t = cycle(target_, true, true);
      if (t != Trouble::kNone) {
        recover_or_throw(t);
        interrupted = true;
      }
    }
    if (!interrupted) return;
  }
}

double CommissioningRig::move_to(const Pose& target, bool shaped, double hold_seconds) {
  const Pose start = target_;
  // Runs towards `x` until the set-point rests; false if a recovered fault interrupted it.
  const auto run_to = [this](const Pose& x, bool shape) {
    target_ = x;
    const double limit = time() + 30.0;
    do {
      const Trouble t = cycle(target_, shape, true);
      if (t != Trouble::kNone) {
        recover_or_throw(t);
        return false;
      }
      if (time() > limit) throw std::runtime_error("the test move did not come to rest in 30 s");
    } while (!chain_.step().at_rest);
    return true;
  };
  for (;;) {
    if (run_to(target, shaped)) {
      const double rest = time();
      const int before = recoveries_;
      hold(hold_seconds);
      if (recoveries_ == before) return rest;
    }
    // Interrupted and recovered: from the move's start again, so that it runs as commanded.
    while (!run_to(start, true)) {
    }
  }
}

}  // namespace dartcatch::calibration

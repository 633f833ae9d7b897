// The embedded simulator behind the Engine interface: a PacedBackend over SimWorld (plant,
// drives, thrower, cameras), advanced one control cycle per call of command() on the control
// thread — simulated time is the control thread's cycle count, so pausing the thread pauses
// the world. Camera frames that arrived in a cycle go to the tracking thread through an SPSC
// ring, stamped with the wall-clock time they were handed over (the engine's latency), and wake
// it at once (frame_handed: wait-free).

#include <ctime>

#include "runtime/paced_engine.hpp"
#include "runtime/rt/spsc_ring.hpp"
#include "runtime/sim_world.hpp"

namespace dartcatch::runtime {

namespace {

std::int64_t monotonic_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

/// The simulated player pulls the dart out of the board this long after it landed [s].
constexpr double kPullDelay = 1.0;

/// A camera frame with the wall-clock time it was handed to the tracking thread.
struct TimedFrame {
  CameraFrame frame;
  std::int64_t handed_ns = 0;
};

class SimulatedBackend final : public PacedBackend {
 public:
  SimulatedBackend(const config::Config& config, const SimulatedEngineOptions& options)
      : config_(config),
        world_(config, sim::PlantKind::kElastic, options.profile, options.seed),
        seed_(options.seed),
        throw_seed_(options.seed),
        profile_(options.profile) {}

  [[nodiscard]] EngineInfo info() const override { return {true, "embedded simulator", {}}; }
  [[nodiscard]] double time() const override { return world_.time(); }

  [[nodiscard]] const cia402::TxArray& feedback(bool& fresh, bool& link_ok) override {
    fresh = link_ok = true;
    return world_.feedback();
  }

  void command(const cia402::RxArray& rx) override {
    world_.advance(rx);
    bool handed = false;
    while (const CameraFrame* f = world_.next_arrived_frame()) {
      slot_.frame = *f;
      slot_.handed_ns = monotonic_ns();
      handed = frames_.push(slot_) || handed;
    }
    if (handed) frame_handed();
  }

  [[nodiscard]] bool poll_frame(CameraFrame& out, std::int64_t& handed_ns) override {
    if (!frames_.pop(popped_)) return false;
    out = popped_.frame;
    handed_ns = popped_.handed_ns;
    return true;
  }
  [[nodiscard]] bool camera_link_ok() const override { return true; }

  void fill_truth(Snapshot& s) const override {
    s.board_true = world_.plant().pose();
    s.has_truth = true;
    s.plant_force = world_.plant().cable_force();
    s.frame_displacement = world_.plant().frame_displacement();
    s.true_dart_visible =
        world_.dart_visible() && world_.thrower().phase() != sim::ThrowPhase::kIdle;
    if (s.true_dart_visible) s.true_dart_markers = world_.thrower().markers();
  }
  void fill_truth(io::CycleSample& c) const override { world_.fill_truth(c); }
  void fill_truth(io::FrameSample& f) const override { world_.fill_truth(f); }
  [[nodiscard]] double frame_displacement() const override {
    return world_.plant().frame_displacement();
  }

  CommandResult::Kind throw_now(CatchState state, const model::TargetArea& aim,
                                const char** why) override {
    if (!idle()) {
      *why = "throw: the player is already throwing (or the dart is still in the board)";
      return CommandResult::Kind::kRefused;
    }
    if (state != CatchState::kArmed && state != CatchState::kReady) {
      *why = "throw: only when ready or armed";
      return CommandResult::Kind::kRefused;
    }
    armed_throw_ = state == CatchState::kArmed;
    target_ = aim;
    world_.start_throw(++throw_seed_, world_.time() + 0.02, target_);
    in_progress_ = true;
    *why = "";
    return CommandResult::Kind::kAccepted;
  }

  PlayerStatus after_cycle(const ControlRecord& rec) override {
    PlayerStatus p;
    const double t = world_.time();
    const sim::ThrowPhase phase = world_.thrower().phase();
    const bool landed = phase == sim::ThrowPhase::kStuck || phase == sim::ThrowPhase::kMissedBoard;
    // Over once the dart has landed and the board no longer follows it.
    if (in_progress_ && world_.dart_visible() && landed && rec.state != CatchState::kCatching &&
        rec.state != CatchState::kHold) {
      in_progress_ = false;
      landed_at_ = t;
      p.throw_finished = true;
    }
    if (!in_progress_ && world_.dart_visible() && t - landed_at_ > kPullDelay) {
      world_.remove_dart();
    }
    p.idle = idle();
    return p;
  }

  [[nodiscard]] BackendOutcome outcome() const override {
    const sim::ThrowOutcome& o = world_.thrower().outcome();
    BackendOutcome b;
    b.known = true;
    b.armed = armed_throw_;
    b.target = target_;
    b.impacted = o.impacted;
    b.area = o.area;
    b.impact_board = o.impact_board;
    b.impact_time = o.impact_time;
    b.release_time = o.release_time;
    return b;
  }

  CommandResult set_profile(const std::string& profile) override {
    try {
      world_.set_profile(profile);
    } catch (const std::invalid_argument& e) {
      return {CommandResult::Kind::kRefused, e.what()};
    }
    profile_ = profile;
    return {};
  }
  [[nodiscard]] std::vector<std::string> profiles() const override {
    return sim::SimulatedThrower::profile_names(config_.thrower_sim);
  }
  void reset(const Pose& home) override { world_.reset(home, seed_); }
  [[nodiscard]] const char* profile() const override { return profile_.c_str(); }

 private:
  [[nodiscard]] bool idle() const { return !in_progress_ && !world_.dart_visible(); }

  config::Config config_;
  SimWorld world_;
  std::uint64_t seed_;
  std::uint64_t throw_seed_;
  std::string profile_;
  SpscRing<TimedFrame, 32> frames_;  ///< control → tracking
  TimedFrame slot_;                  ///< control thread
  TimedFrame popped_;                ///< tracking thread
  bool in_progress_ = false;
  bool armed_throw_ = false;
  double landed_at_ = 0.0;
  model::TargetArea target_{model::Ring::kTriple, 20};
};

}  // namespace

std::unique_ptr<Engine> make_simulated_engine(const config::Config& config,
                                              const SimulatedEngineOptions& options) {
  PacedEngineOptions o;
  o.seed = options.seed;
  o.auto_enable = options.auto_enable;
  o.auto_throw = options.auto_throw;
  o.auto_throw_period = options.auto_throw_period;
  o.log_folder = options.log_folder;
  o.config_texts = options.config_texts;
  return make_paced_engine(config, std::make_unique<SimulatedBackend>(config, options), o);
}

}  // namespace dartcatch::runtime

// The embedded simulator's parts (hardware.hpp) over one SimWorld (plant, drives, thrower,
// cameras): the drives (drives.yaml bus.backend: in_process) through sim::InProcessDriveBus,
// the world advanced one control cycle per write on the control thread — simulated time is the
// control thread's cycle count, so pausing the thread pauses the world; the cameras
// (camera.source: simulated), whose frames that arrived in a cycle go to the tracking thread
// through an SPSC ring, stamped with the wall-clock time they were handed over (the engine's
// latency), and wake it at once (frame_handed: wait-free); the simulated player; the truth.

#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/clock.hpp"
#include "runtime/paced_engine.hpp"
#include "runtime/rt/spsc_ring.hpp"
#include "runtime/sim_world.hpp"
#include "sim/in_process_drive_bus.hpp"

namespace dartcatch::runtime {

namespace {

/// The simulated player pulls the darts out of the board this long after the turn's last one
/// landed [s].
constexpr double kPullDelay = 1.0;

/// A camera frame with the wall-clock time it was handed to the tracking thread.
struct TimedFrame {
  CameraFrame frame;
  std::int64_t handed_ns = 0;
};

/// The simulated world the parts share: time, drives, plant, cameras, the thrower.
struct World {
  World(const config::Config& config, const std::string& profile, std::uint64_t seed,
        const sim::World& world)
      : sim(config, sim::PlantKind::kElastic, profile, seed, world) {}
  SimWorld sim;
};

/// camera.source: simulated — the world's cameras. Frames that arrived in a control cycle are
/// collected on the control thread (SimulatedDrives::write advances the world) and handed to
/// the tracking thread through an SPSC ring, which it wakes.
class SimulatedCameras final : public CameraSource {
 public:
  explicit SimulatedCameras(std::shared_ptr<World> world) : world_(std::move(world)) {}
  [[nodiscard]] std::string describe() const override {
    return "simulated cameras, world " + world_->sim.world_name();
  }

  /// Control thread, after the world advanced a cycle. Real-time safe.
  void collect() {
    bool handed = false;
    while (const CameraFrame* f = world_->sim.next_arrived_frame()) {
      slot_.frame = *f;
      slot_.handed_ns = monotonic_ns();
      if (frames_.push(slot_)) {
        handed = true;
      } else {
        ring_dropped_.store(ring_dropped_.load(std::memory_order_relaxed) + 1,
                            std::memory_order_relaxed);  // one writer: the control thread
      }
    }
    in_flight_dropped_.store(world_->sim.frames_dropped(), std::memory_order_relaxed);
    if (handed) frame_handed();
  }

  [[nodiscard]] bool poll_frame(CameraFrame& out, std::int64_t& handed_ns) override {
    if (!frames_.pop(popped_)) return false;
    out = popped_.frame;
    handed_ns = popped_.handed_ns;
    return true;
  }
  [[nodiscard]] bool link_ok() const override { return true; }
  [[nodiscard]] std::uint64_t frames_dropped() const override {
    return ring_dropped_.load(std::memory_order_relaxed) +
           in_flight_dropped_.load(std::memory_order_relaxed);
  }

 private:
  std::shared_ptr<World> world_;
  SpscRing<TimedFrame, 32> frames_;                  ///< control → tracking
  TimedFrame slot_;                                  ///< control thread
  TimedFrame popped_;                                ///< tracking thread
  std::atomic<std::uint64_t> ring_dropped_{0};       ///< control thread: ring full
  std::atomic<std::uint64_t> in_flight_dropped_{0};  ///< control thread: the world's count
};

/// drives.yaml bus.backend: in_process — the world's CiA 402 drives through
/// sim::InProcessDriveBus; each write is one control cycle of the world (simulated time is the
/// control thread's cycle count: pausing the thread pauses the world).
class SimulatedDrives final : public DriveInterface {
 public:
  SimulatedDrives(std::shared_ptr<World> world, SimulatedCameras& cameras)
      : world_(std::move(world)), cameras_(cameras), bus_(world_->sim.drive_set()) {}
  [[nodiscard]] std::string describe() const override { return "simulated drives (in process)"; }

  [[nodiscard]] const cia402::TxArray& read(bool& fresh, bool& link_ok) override {
    fresh = link_ok = true;
    return world_->sim.feedback();
  }
  void write(const cia402::RxArray& rx) override {
    (void)bus_.exchange(rx, sent_);  // the commands reach the drives (always kOk)
    world_->sim.advance_without_data();
    cameras_.collect();
  }

 private:
  std::shared_ptr<World> world_;
  SimulatedCameras& cameras_;
  sim::InProcessDriveBus bus_;
  cia402::TxArray sent_{};  ///< the exchange's feedback (read() gives the advanced world's)
};

class SimulatedClock final : public EngineClock {
 public:
  explicit SimulatedClock(std::shared_ptr<World> world) : world_(std::move(world)) {}
  [[nodiscard]] double time() const override { return world_->sim.time(); }

 private:
  std::shared_ptr<World> world_;
};

class WorldTruth final : public SimulationTruth {
 public:
  WorldTruth(std::shared_ptr<World> world, std::uint64_t seed)
      : world_(std::move(world)), seed_(seed) {}
  void fill_truth(Snapshot& s) const override {
    const SimWorld& w = world_->sim;
    s.board_true = w.plant().pose();
    s.has_truth = true;
    s.plant_force = w.plant().cable_force();
    s.frame_displacement = w.plant().frame_displacement();
    s.true_dart_visible = w.dart_visible() && w.thrower().phase() != sim::ThrowPhase::kIdle;
    if (s.true_dart_visible) s.true_dart_markers = w.thrower().markers();
  }
  void fill_truth(io::CycleSample& c) const override { world_->sim.fill_truth(c); }
  void fill_truth(io::FrameSample& f) const override { world_->sim.fill_truth(f); }
  [[nodiscard]] double frame_displacement() const override {
    return world_->sim.plant().frame_displacement();
  }
  void reset(const Pose& home) override { world_->sim.reset(home, seed_); }

 private:
  std::shared_ptr<World> world_;
  std::uint64_t seed_;
};

class Player final : public SimulatedPlayer {
 public:
  Player(std::shared_ptr<World> world, const config::Config& config,
         const SimulatedEngineOptions& options)
      : world_(std::move(world)),
        profile_names_(sim::SimulatedThrower::profile_names(config.thrower_sim)),
        throw_seed_(options.seed),
        profile_(options.profile) {
    if (options.darts_per_turn < 1 || options.darts_per_turn > SimWorld::max_stuck_darts()) {
      throw std::invalid_argument("darts per turn: 1, 2 or 3 (got " +
                                  std::to_string(options.darts_per_turn) + ")");
    }
    darts_per_turn_ = options.darts_per_turn;
  }

  CommandResult::Kind throw_now(CatchState state, const model::TargetArea& aim,
                                const char** why) override {
    if (in_progress_) {
      *why = "throw: the player is already throwing";
      return CommandResult::Kind::kRefused;
    }
    if (!idle()) {
      *why = "throw: the turn's darts are still in the board (the player pulls them)";
      return CommandResult::Kind::kRefused;
    }
    if (state != CatchState::kArmed && state != CatchState::kReady) {
      *why = "throw: only when ready or armed";
      return CommandResult::Kind::kRefused;
    }
    SimWorld& w = world_->sim;
    armed_throw_ = state == CatchState::kArmed;
    target_ = aim;
    // A dart of this turn still in the board stays there (SimWorld::start_throw).
    if (w.dart_visible() && w.thrower().phase() != sim::ThrowPhase::kStuck) w.remove_dart();
    w.start_throw(++throw_seed_, w.time() + 0.02, target_);
    in_progress_ = true;
    ++thrown_;
    *why = "";
    return CommandResult::Kind::kAccepted;
  }

  PlayerStatus after_cycle(const ControlRecord& rec) override {
    SimWorld& w = world_->sim;
    PlayerStatus p;
    const double t = w.time();
    const sim::ThrowPhase phase = w.thrower().phase();
    const bool landed = phase == sim::ThrowPhase::kStuck || phase == sim::ThrowPhase::kMissedBoard;
    // Over once the dart has landed and the board no longer follows it.
    if (in_progress_ && w.dart_visible() && landed && rec.state != CatchState::kCatching &&
        rec.state != CatchState::kHold) {
      in_progress_ = false;
      landed_at_ = t;
      p.throw_finished = true;
    }
    // The turn's last dart landed: the player pulls them all; a dart that fell off the board
    // is picked up.
    if (!in_progress_ && t - landed_at_ > kPullDelay) {
      if (thrown_ >= darts_per_turn_) {
        if (w.dart_visible() || w.stuck_darts() > 0) w.pull_darts();
        thrown_ = 0;
      } else if (w.dart_visible() && phase != sim::ThrowPhase::kStuck) {
        w.remove_dart();
      }
    }
    p.idle = idle();
    return p;
  }

  void set_darts_per_turn(int n) override { darts_per_turn_ = n; }
  [[nodiscard]] int darts_per_turn() const override { return darts_per_turn_; }

  CommandResult::Kind pull_darts(const char** why) override {
    if (in_progress_) {
      *why = "pull: a throw is under way (a dart in the hand, in the air or just landed)";
      return CommandResult::Kind::kRefused;
    }
    world_->sim.pull_darts();
    thrown_ = 0;
    *why = "";
    return CommandResult::Kind::kAccepted;
  }

  [[nodiscard]] BackendOutcome outcome() const override {
    const sim::ThrowOutcome& o = world_->sim.thrower().outcome();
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
      world_->sim.set_profile(profile);
    } catch (const std::invalid_argument& e) {
      return {CommandResult::Kind::kRefused, e.what()};
    }
    profile_ = profile;
    return {};
  }
  [[nodiscard]] std::vector<std::string> profiles() const override { return profile_names_; }
  [[nodiscard]] const char* profile() const override { return profile_.c_str(); }

 private:
  /// Ready for the next dart: none in the hand or the air, and the turn not yet thrown.
  [[nodiscard]] bool idle() const { return !in_progress_ && thrown_ < darts_per_turn_; }

  std::shared_ptr<World> world_;
  std::vector<std::string> profile_names_;
  std::uint64_t throw_seed_;
  std::string profile_;
  bool in_progress_ = false;
  bool armed_throw_ = false;
  double landed_at_ = 0.0;
  int darts_per_turn_ = 1;  ///< the darts of a turn (Engine::set_darts_per_turn)
  int thrown_ = 0;          ///< darts thrown in this turn (in the board or fallen)
  model::TargetArea target_{model::Ring::kTriple, 20};
};

}  // namespace

EngineHardware make_simulated_hardware(const config::Config& config,
                                       const SimulatedEngineOptions& options) {
  // An unknown world or a bad world file: ConfigError naming it (before anything starts).
  auto world = std::make_shared<World>(config, options.profile, options.seed,
                                       sim::load_world(options.world));
  auto cameras = std::make_unique<SimulatedCameras>(world);
  EngineHardware hw;
  hw.simulated = true;
  hw.drives = std::make_unique<SimulatedDrives>(world, *cameras);
  hw.cameras = std::move(cameras);
  hw.clock = std::make_unique<SimulatedClock>(world);
  hw.truth = std::make_unique<WorldTruth>(world, options.seed);
  hw.player = std::make_unique<Player>(world, config, options);
  return hw;
}

}  // namespace dartcatch::runtime

// The embedded simulator behind the Engine interface, paced by the clock (real threads): what
// the operator application relies on. Pass/fail never depends on timing jitter: waits are
// generous and only the outcome is checked.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "common/cia402.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/hardware.hpp"
#include "runtime/paced_engine.hpp"
#include "runtime/replay/tracking_replay.hpp"
#include "support/alloc_counter.hpp"
#include "support/engine_wait.hpp"
#include "support/test_config.hpp"

namespace dartcatch::runtime {
namespace {

const model::TargetArea kT20{model::Ring::kTriple, 20};

using test::wait_for;

/// The shipped configuration for a test on a shared machine: no memory locking or SCHED_FIFO,
/// no overrun watchdog (under sanitizers a cycle can take longer than 125 µs; the watchdog
/// itself is tested in CatchSupervisor.ConsecutiveOverrunsRaiseAFault), and a camera watchdog
/// of 1 s instead of 0.1 s (a starved tracking thread at normal priority fell 100 ms behind
/// once on a loaded VM; CatchLoop.SilentCamerasWhileArmedRaiseAFault tests the watchdog).
config::Config test_config() { return test::for_shared_machine(test::shipped_config()); }

SimulatedEngineOptions quiet_options() {
  SimulatedEngineOptions o;
  o.seed = 5;
  return o;
}

TEST(SimulatedEngine, ArmThrowAndCatch) {
  auto e = make_simulated_engine(test_config(), quiet_options());
  e->start();
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.state == CatchState::kReady; }, 30.0))
      << to_string(e->snapshot().state) << " " << e->snapshot().reason.data();
  EXPECT_FALSE(e->throw_now().kind == CommandResult::Kind::kRefused);  // ready: a throw anyway
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.throws == 1; }, 60.0));
  EXPECT_TRUE(e->arm(kT20).ok());
  EXPECT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.state == CatchState::kArmed; }, 3.0));
  // The dart of the first throw is pulled 1 s (simulated) after it landed; then the next throw.
  // While it was still in the board the armed tracker may have followed it (tracking) and
  // returns to armed lost_dart_timeout after it is gone: wait for that (slow under TSan).
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return !s.true_dart_visible; }, 30.0));
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.state == CatchState::kArmed; }, 30.0))
      << to_string(e->snapshot().state);
  const CommandResult thrown = e->throw_now();
  EXPECT_TRUE(thrown.ok()) << thrown.message;
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.throws == 2; }, 60.0))
      << "state " << to_string(e->snapshot().state) << " (" << e->snapshot().reason.data()
      << "), throws " << e->snapshot().throws << ", dart visible "
      << e->snapshot().true_dart_visible;
  const Snapshot s = e->snapshot();
  EXPECT_EQ(s.last_throw.target, kT20);
  EXPECT_TRUE(s.last_throw.area == kT20) << model::to_string(s.last_throw.area) << " miss "
                                         << s.last_throw.miss_distance * 1e3 << " mm";
  EXPECT_GT(s.control_rate, 1000.0);
  EXPECT_GT(s.camera_rate, 100.0);
  TelemetrySample buf[512];
  EXPECT_GT(e->drain_telemetry(buf), 0u);
  e->stop();
}

// Issue 19 item 3: the darts of a turn stay in the board — the tracker holds them, the player
// pulls them 1 s after the turn's last dart, or at once on pull_darts().
TEST(SimulatedEngine, TheDartsOfATurnStayInTheBoardUntilThePlayerPullsThem) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("dartcatch_engine_turn_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  SimulatedEngineOptions o = quiet_options();
  o.darts_per_turn = 2;
  o.log_folder = dir.string();
  o.config_texts = config::load_config_with_texts().texts;
  auto e = make_simulated_engine(test_config(), o);
  e->start();
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.state == CatchState::kReady; }, 30.0));
  EXPECT_EQ(e->snapshot().darts_per_turn, 2);
  EXPECT_FALSE(e->set_darts_per_turn(0).ok());
  EXPECT_FALSE(e->set_darts_per_turn(4).ok());
  ASSERT_TRUE(e->set_stay_armed(true).ok());
  ASSERT_TRUE(e->arm(kT20).ok());
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.state == CatchState::kArmed; }, 3.0));

  ASSERT_TRUE(e->throw_now().ok());
  const CommandResult early = e->pull_darts();  // the dart is in the player's hand
  EXPECT_EQ(early.kind, CommandResult::Kind::kRefused);
  EXPECT_NE(early.message.find("under way"), std::string::npos) << early.message;
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.throws == 1 && s.stuck_darts == 1; }, 60.0))
      << "throws " << e->snapshot().throws << ", stuck " << e->snapshot().stuck_darts;
  // The first dart of a turn of two is not pulled after 1 s: 1.5 s later it is still there.
  const double landed = e->snapshot().time;
  ASSERT_TRUE(wait_for(
      *e, [landed](const Snapshot& s) { return s.time > landed + 1.5; }, 30.0));
  Snapshot s = e->snapshot();
  EXPECT_TRUE(s.true_dart_visible);
  EXPECT_EQ(s.stuck_darts, 1);
  EXPECT_LT(s.stuck[0].tip.head<2>().norm(), 0.17);  // on the board face (board coordinates)

  // The turn's second dart, armed again by stay-armed; then the player pulls both.
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& x) { return x.state == CatchState::kArmed; }, 30.0));
  ASSERT_TRUE(e->throw_now().ok());
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& x) { return x.throws == 2; }, 60.0));
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& x) { return !x.true_dart_visible && x.stuck_darts == 0; }, 30.0))
      << "stuck " << e->snapshot().stuck_darts;

  // A turn of three, cut short by the operator's pull.
  ASSERT_TRUE(e->set_darts_per_turn(3).ok());
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& x) { return x.state == CatchState::kArmed; }, 30.0));
  ASSERT_TRUE(e->throw_now().ok());
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& x) { return x.throws == 3 && x.stuck_darts == 1; }, 60.0));
  const CommandResult pulled = e->pull_darts();
  EXPECT_TRUE(pulled.ok()) << pulled.message;
  EXPECT_TRUE(wait_for(
      *e, [](const Snapshot& x) { return !x.true_dart_visible && x.stuck_darts == 0; }, 30.0));
  e->stop();
  e.reset();  // flushes the recorder

  // Each armed episode's log starts where the tracking thread's tracker did — in a turn, the
  // darts before it in the board — and replays bit for bit.
  int with_a_dart_in_the_board = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".h5") continue;
    const io::ThrowLog log = io::read_throw_log(entry.path());
    ASSERT_TRUE(log.has_start) << entry.path();
    EXPECT_EQ(log.start.turn, 1) << entry.path();
    if (log.start.stuck_darts > 0) ++with_a_dart_in_the_board;
    const config::Config logged = config::load_config_from_texts(log.config, "log: ");
    const replay::ReplayResult r = replay::replay_tracking(log, logged, 0.150);
    EXPECT_TRUE(r.identical) << entry.path() << ": " << r.first_difference;
  }
  EXPECT_GE(with_a_dart_in_the_board, 1) << "the second dart's episode";
  std::filesystem::remove_all(dir);
}

/// The simulated cameras before a tracker that is always behind them: poll_frame waits for the
/// next frame (up to 0.2 s) instead of answering "none", so a frame is waiting whenever the
/// tracking thread finishes one — as under a sanitizer with several darts in view on a loaded
/// machine, without depending on how loaded this one is.
class BehindTheCameras final : public CameraSource {
 public:
  explicit BehindTheCameras(std::unique_ptr<CameraSource> inner) : inner_(std::move(inner)) {}
  void configure() override { inner_->configure(); }
  void activate() override { inner_->activate(); }
  void deactivate() override { inner_->deactivate(); }
  [[nodiscard]] std::string describe() const override { return inner_->describe(); }
  [[nodiscard]] bool poll_frame(CameraFrame& out, std::int64_t& handed_ns) override {
    for (int ms = 0; ms < 200; ++ms) {
      if (inner_->poll_frame(out, handed_ns)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }
  [[nodiscard]] bool link_ok() const override { return inner_->link_ok(); }
  [[nodiscard]] std::uint64_t frames_dropped() const override { return inner_->frames_dropped(); }

 private:
  std::unique_ptr<CameraSource> inner_;
};

// The tracking thread takes the control thread's request (here: the arm's tracker reset) with
// each frame. It once read it once per wake and then took frames while any waited: behind its
// cameras it kept a request of seconds before (5 s in that run), the arm's reset never reached the
// tracker, and the episode's log had neither its start nor a frame (seen under ASan in a turn of
// darts).
TEST(SimulatedEngine, ATrackerBehindItsCamerasStillTakesTheArmsReset) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("dartcatch_engine_slow_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  EngineHardware hw = make_simulated_hardware(test_config(), quiet_options());
  hw.cameras = std::make_unique<BehindTheCameras>(std::move(hw.cameras));
  PacedEngineOptions o;
  o.seed = 5;
  o.log_folder = dir.string();
  o.config_texts = config::load_config_with_texts().texts;
  auto e = make_paced_engine(test_config(), std::move(hw), o);
  e->start();
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.state == CatchState::kReady; }, 30.0));
  ASSERT_TRUE(e->arm(kT20).ok());
  const double armed = e->snapshot().time;
  ASSERT_TRUE(wait_for(
      *e, [armed](const Snapshot& s) { return s.time > armed + 0.5; }, 30.0));
  ASSERT_TRUE(e->disarm().ok());
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.state == CatchState::kReady; }, 30.0));
  e->stop();
  e.reset();  // flushes the recorder

  const io::ThrowLog log = io::read_throw_log(dir / "throw_0001.h5");
  EXPECT_TRUE(log.has_start) << "the frame that applied the arm's reset is in the log";
  ASSERT_FALSE(log.frames.empty());
  EXPECT_NE(log.frames.front().events & tracking::kEventTrackerReset, 0u);
  std::filesystem::remove_all(dir);
}

TEST(SimulatedEngine, TuningIsValidatedAndWaitsForASafeState) {
  auto e = make_simulated_engine(test_config(), quiet_options());
  e->start();
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.state == CatchState::kReady; }, 30.0));
  config::LoadedConfig bad{e->config(), {}};
  bad.config.motion.limits.v_max = -1.0;
  const CommandResult r = e->apply_tuning(bad);
  EXPECT_EQ(r.kind, CommandResult::Kind::kRefused);
  EXPECT_NE(r.message.find("v_max"), std::string::npos) << r.message;
  config::LoadedConfig slower{e->config(), {{"motion.yaml", "# v_max 1.5\n"}}};
  slower.config.motion.limits.v_max = 1.5;
  EXPECT_EQ(e->apply_tuning(slower).kind, CommandResult::Kind::kAccepted);
  EXPECT_EQ(e->config().motion.limits.v_max, 1.5);
  EXPECT_EQ(e->config_texts(), slower.texts);  // what later logs and a next engine carry
  ASSERT_TRUE(e->arm(kT20).ok());
  slower.config.motion.limits.v_max = 1.2;
  slower.texts["motion.yaml"] = "# v_max 1.2\n";
  EXPECT_EQ(e->apply_tuning(slower).kind, CommandResult::Kind::kQueued);
  EXPECT_EQ(e->config_texts().at("motion.yaml"), "# v_max 1.5\n");  // queued: not yet
  EXPECT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.params_pending; }, 1.0));
  ASSERT_TRUE(e->disarm().ok());
  EXPECT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return !s.params_pending; }, 3.0));
  EXPECT_EQ(e->config().motion.limits.v_max, 1.2);
  EXPECT_EQ(e->config_texts(), slower.texts);
  EXPECT_EQ(e->set_profile("nobody").kind, CommandResult::Kind::kRefused);
  EXPECT_TRUE(e->set_profile("fast").ok());
  EXPECT_TRUE(e->emergency_stop().ok());
  EXPECT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.fault == FaultReason::kEmergencyStop; }, 2.0));
  e->stop();
}

bool any_drive_enabled(const Snapshot& s) {
  return std::any_of(s.statusword.begin(), s.statusword.end(), [](std::uint16_t sw) {
    return cia402::state_of(sw) == cia402::State::kOperationEnabled;
  });
}

bool all_drives_off(const Snapshot& s) {
  return std::all_of(s.statusword.begin(), s.statusword.end(), [](std::uint16_t sw) {
    return cia402::state_of(sw) == cia402::State::kSwitchOnDisabled;
  });
}

// The issue-14 repro: Disable (drives SOD), then the emergency stop showed the drives OE.
TEST(SimulatedEngine, AnEmergencyStopAfterDisableNeverEnablesTheDrives) {
  auto e = make_simulated_engine(test_config(), quiet_options());
  e->start();
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.state == CatchState::kReady; }, 30.0));
  ASSERT_TRUE(e->disable().ok());
  ASSERT_TRUE(wait_for(*e, all_drives_off, 5.0));
  EXPECT_TRUE(e->emergency_stop().ok());
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.state == CatchState::kFault; }, 5.0));
  // For a while after it (1 s of snapshots at ≈ 120 Hz): never a drive in operation enabled.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (std::chrono::steady_clock::now() < end) {
    e->heartbeat();
    const Snapshot s = e->snapshot();
    ASSERT_FALSE(any_drive_enabled(s)) << "t = " << s.time;
    ASSERT_EQ(s.state, CatchState::kFault);
    ASSERT_EQ(s.stop_phase, StopPhase::kDrivesOff);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(e->snapshot().fault, FaultReason::kEmergencyStop);
  e->stop();
}

// No heartbeat from the front end while armed: a category-1 stop (a hung window must not leave
// an armed robot running); at rest in ready the engine waits for it.
TEST(SimulatedEngine, AHungFrontEndStopsAnArmedRobot) {
  config::Config cfg = test_config();
  cfg.runtime.watchdog.operator_timeout = 0.3;
  auto e = make_simulated_engine(cfg, quiet_options());
  e->start();
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.state == CatchState::kReady; }, 30.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // silent, but at rest: no fault
  EXPECT_EQ(e->snapshot().state, CatchState::kReady) << e->snapshot().reason.data();
  e->heartbeat();
  ASSERT_TRUE(e->arm(kT20).ok());
  // The front end hangs: no heartbeat from here on (snapshot() is not one).
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (e->snapshot().state != CatchState::kFault && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const Snapshot s = e->snapshot();
  EXPECT_EQ(s.state, CatchState::kFault);
  EXPECT_EQ(s.fault, FaultReason::kOperatorHeartbeat) << s.reason.data();
  EXPECT_NE(std::string(s.reason.data()).find("heartbeat"), std::string::npos);
  e->stop();
}

// Engine::stop() brings an armed robot to the category-1 stop and disables the drives before the
// threads end; the last snapshot says so.
TEST(SimulatedEngine, StopBringsTheRobotToRestAndDisablesTheDrives) {
  auto e = make_simulated_engine(test_config(), quiet_options());
  e->start();
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.state == CatchState::kReady; }, 30.0));
  ASSERT_TRUE(e->arm(kT20).ok());
  ASSERT_TRUE(wait_for(*e, any_drive_enabled, 5.0));
  e->stop();
  const Snapshot s = e->snapshot();
  EXPECT_EQ(s.state, CatchState::kDisabled) << to_string(s.state) << " " << s.reason.data();
  EXPECT_EQ(s.fault, FaultReason::kNone);
  EXPECT_TRUE(all_drives_off(s));
  e->stop();  // idempotent
}

// The real-time engine feeds the flight recorder: one file per armed episode (arm → back home)
// with cycles, frames and the key events; its frames replay bit for bit through the tracker
// (the episode starts with a reset tracker) with the configuration written into the file.
TEST(SimulatedEngine, RecordsTheArmedThrowAndTheLogReplaysBitExact) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("dartcatch_engine_log_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  SimulatedEngineOptions o = quiet_options();
  o.log_folder = dir.string();
  o.config_texts = config::load_config_with_texts().texts;
  Snapshot done;
  {
    auto e = make_simulated_engine(test_config(), o);
    EXPECT_EQ(e->info().log_folder, dir);
    EXPECT_TRUE(e->info().simulated);
    e->start();
    ASSERT_TRUE(wait_for(
        *e, [](const Snapshot& s) { return s.state == CatchState::kReady; }, 30.0));
    // A throw while not armed first: the tracker has a history (tracks, ids) before the episode.
    ASSERT_TRUE(e->throw_now().ok());
    ASSERT_TRUE(wait_for(
        *e, [](const Snapshot& s) { return s.throws == 1; }, 60.0));
    EXPECT_FALSE(e->snapshot().last_throw.armed);  // the window says "not armed, uncaught"
    ASSERT_TRUE(wait_for(
        *e, [](const Snapshot& s) { return !s.true_dart_visible; }, 30.0));
    ASSERT_TRUE(e->arm(kT20).ok());
    ASSERT_TRUE(wait_for(
        *e, [](const Snapshot& s) { return s.state == CatchState::kArmed; }, 3.0));
    const CommandResult thrown = e->throw_now();
    ASSERT_TRUE(thrown.ok()) << thrown.message;
    ASSERT_TRUE(wait_for(
        *e, [](const Snapshot& s) { return s.throws == 2; }, 60.0));
    ASSERT_TRUE(wait_for(
        *e, [](const Snapshot& s) { return s.state == CatchState::kReady; }, 30.0))
        << to_string(e->snapshot().state) << ": " << e->snapshot().reason.data();
    done = e->snapshot();
    EXPECT_TRUE(done.last_throw.armed);
    // Armed and disarmed without a throw: that file must not carry the last throw's outcome.
    ASSERT_TRUE(e->arm(kT20).ok());
    ASSERT_TRUE(wait_for(
        *e, [](const Snapshot& s) { return s.state == CatchState::kArmed; }, 3.0));
    ASSERT_TRUE(e->disarm().ok());
    ASSERT_TRUE(wait_for(
        *e, [](const Snapshot& s) { return s.state == CatchState::kReady; }, 30.0));
    EXPECT_EQ(e->recorder_health().state, io::RecorderState::kOk) << e->recorder_health().message;
  }  // the engine's destructor flushes the recorder

  const io::ThrowLog empty = io::read_throw_log(dir / "throw_0002.h5");
  ASSERT_TRUE(empty.has_outcome);
  EXPECT_EQ(empty.outcome.has_impact, 0);
  EXPECT_EQ(empty.outcome.release_time, 0.0) << "the previous throw's outcome";

  const io::ThrowLog log = io::read_throw_log(dir / "throw_0001.h5");
  EXPECT_EQ(log.header.target, kT20);
  EXPECT_EQ(log.header.simulated, 1);
  ASSERT_TRUE(log.has_outcome);
  EXPECT_EQ(log.outcome.truth, 1);
  EXPECT_TRUE(log.outcome.area == done.last_throw.area) << log.area_name;
  EXPECT_NEAR(log.outcome.miss_distance, done.last_throw.miss_distance, 1e-12);
  EXPECT_GT(log.cycles.size(), 2000u);  // ≥ 0.25 s at 8 kHz
  EXPECT_GT(log.frames.size(), 90u);    // ≥ 0.25 s at 360 Hz
  EXPECT_EQ(log.cycles_dropped + log.frames_dropped + log.events_dropped, 0u);
  // Frames the control thread never received (tracking → control ring full) are not in the log.
  EXPECT_EQ(done.frames_unlogged, 0u) << "the control thread fell behind the tracking thread";
  for (io::EventKind k : {io::EventKind::kThrowDetected, io::EventKind::kFirstValidPrediction,
                          io::EventKind::kBoardSettled, io::EventKind::kImpact}) {
    EXPECT_TRUE(std::any_of(log.events.begin(), log.events.end(),
                            [k](const io::EventSample& ev) { return ev.kind == std::uint8_t(k); }))
        << "missing event " << io::to_string(k)
        << " (camera frames lost before the tracker: " << done.camera_frames_dropped
        << ", control overruns: " << done.overruns
        << "; a starved machine loses the flight's frames)";
  }
  EXPECT_TRUE(std::isfinite(done.last_throw.release_to_settled));
  const config::Config logged = config::load_config_from_texts(log.config, "log: ");
  const replay::ReplayResult r = replay::replay_tracking(log, logged, 0.150);
  EXPECT_TRUE(r.identical) << r.first_difference;
  std::filesystem::remove_all(dir);
}

// The engine's own threads (control at 8 kHz, tracking, the idle service thread) allocate
// nothing while a throw is tracked, caught and the board returns home: every allocation of the
// process in that window is the test thread's own (it only sleeps).
TEST(SimulatedEngine, ItsThreadsAllocateNothingDuringACatch) {
  auto e = make_simulated_engine(test_config(), quiet_options());
  e->start();
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.state == CatchState::kReady; }, 30.0));
  ASSERT_TRUE(e->arm(kT20).ok());
  ASSERT_TRUE(wait_for(
      *e, [](const Snapshot& s) { return s.state == CatchState::kArmed; }, 3.0));
  ASSERT_TRUE(e->throw_now().ok());
  const std::size_t process0 = test::process_allocation_count();
  const std::size_t mine0 = test::allocation_count();
  // Until the throw is over and the board is home again (wait_for allocates nothing; the
  // sanitizer builds run slower than real time, hence the generous limit).
  const bool done = wait_for(
      *e, [](const Snapshot& s) { return s.throws >= 1 && s.state == CatchState::kReady; }, 60.0);
  const std::size_t engine =
      (test::process_allocation_count() - process0) - (test::allocation_count() - mine0);
  EXPECT_TRUE(done) << "the window should cover a whole throw: " << to_string(e->snapshot().state);
  EXPECT_EQ(engine, 0u);
  e->stop();
}

// The configuration picks the hardware (drives.yaml bus.backend, runtime.yaml camera.source),
// not the factory: as shipped the embedded simulator; udp + natnet a robot (here: no camera
// server answers, so building it fails with the reason); a mix is refused naming both keys.
TEST(EngineComposition, TheConfigurationPicksTheHardware) {
  EngineOptions o;
  o.seed = 5;
  {
    auto e = make_engine(test_config(), o);
    EXPECT_TRUE(e->info().simulated);
    EXPECT_EQ(e->info().description, "embedded simulator (simulated cameras, world nominal)");
    EXPECT_FALSE(e->profiles().empty());
  }
  config::Config mixed = test_config();
  mixed.drive_bus.backend = io::DriveBusBackend::kUdp;
  try {
    (void)make_engine(mixed, o);
    ADD_FAILURE() << "udp drives with simulated cameras were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bus.backend: udp"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("camera.source: simulated"), std::string::npos)
        << e.what();
  }
  mixed = test_config();
  mixed.runtime.camera_source = CameraSourceKind::kNatNet;
  EXPECT_THROW((void)make_engine(mixed, o), std::invalid_argument);

  config::Config robot = test_config();
  robot.drive_bus.backend = io::DriveBusBackend::kUdp;
  robot.drive_bus.local_port = 0;  // ephemeral: nothing else on this machine is disturbed
  robot.runtime.camera_source = CameraSourceKind::kNatNet;
  robot.natnet.connect_timeout = 0.2;
  o.camera_server = "127.0.0.1:1";  // nobody answers
  try {
    (void)make_engine(robot, o);
    ADD_FAILURE() << "a robot engine was built without a camera server";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no NatNet camera server answered"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dartcatch::runtime

// The robot engine (make_robot_engine) against dartcatch-sim over real sockets — exactly as it
// would run against a robot: camera frames over NatNet, drive process data over the UDP drive
// bus, nothing shared in memory. The simulator throws at T20 every few seconds and prints each
// throw's ground truth; the engine enables the drives, is armed, catches, and reports its own
// estimate of where the dart landed.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "common/cia402.hpp"
#include "runtime/engine_api.hpp"
#include "support/test_config.hpp"

namespace dartcatch {
namespace {

using runtime::CatchState;
using runtime::Snapshot;
using runtime::ThrowResult;

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  ///< the drive-bus stalls of a sanitized build trip watchdogs
#else
constexpr bool kSanitized = false;
#endif

/// The shipped configuration with the engine's threads unpinned (dartcatch-sim, SCHED_FIFO
/// too, must not share their core), no overrun watchdog (its own test is
/// CatchSupervisor.ConsecutiveOverrunsRaiseAFault), an ephemeral local drive-bus port and a
/// generous NatNet handshake. The engine keeps SCHED_FIFO where it is granted (root, as in CI):
/// two processes exchanging data every 125 µs over loopback on a loaded 2-core VM need it, or
/// a 10 ms stall trips the drives' watchdog — as it would on a robot.
config::Config test_config() {
  config::Config cfg = test::shipped_config();
  cfg.realtime.control.cpu = -1;
  cfg.realtime.tracking.cpu = -1;
  cfg.runtime.watchdog.max_consecutive_overruns = 100000;
  cfg.drive_bus.local_port = 0;
  cfg.natnet.connect_timeout = 5.0;
  return cfg;
}

/// What the engine saw and did while the dart was tracked (the snapshots the test took every
/// 5 ms), for a throw it did not catch: the prediction, the board's set-point and pose, the
/// camera stream and the control cycle — enough to tell a late or wrong prediction from a
/// board that did not follow.
std::string flight_table(const std::vector<Snapshot>& flight, const Snapshot& end) {
  std::string out =
      "  t [s]  state     impact ok  x_p y_p [mm]  t_imp [s]  set-point x y [mm] phi [mrad]  "
      "pose x y [mm] phi [mrad]  cam [Hz] lat [ms]  overruns\n";
  // From 0.1 s before the first prediction (the dart is tracked in the hand before; every row
  // without one) to 0.05 s into the hold, one row per snapshot the engine published (≈ 120 Hz).
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const auto predicted =
      std::find_if(flight.begin(), flight.end(), [](const Snapshot& f) { return f.impact_valid; });
  const auto held = std::find_if(flight.begin(), flight.end(),
                                 [](const Snapshot& f) { return f.state == CatchState::kHold; });
  const double from = predicted == flight.end() ? -kInf : predicted->time - 0.1;
  const double until = held == flight.end() ? kInf : held->time + 0.05;
  char row[260];
  double last_time = -kInf;
  for (const Snapshot& f : flight) {
    if (f.time < from || f.time > until || f.time == last_time) continue;
    last_time = f.time;
    std::snprintf(row, sizeof row,
                  "%7.3f  %-9s %d  %7.1f %7.1f  %6.3f  %7.1f %7.1f %7.1f  %7.1f %7.1f %7.1f  "
                  "%5.0f %6.1f  %llu\n",
                  f.time, runtime::to_string(f.state), f.impact_valid ? 1 : 0,
                  f.predicted_impact.x() * 1e3, f.predicted_impact.y() * 1e3,
                  f.predicted_time_to_impact, f.board_setpoint.x() * 1e3,
                  f.board_setpoint.y() * 1e3, f.board_setpoint.z() * 1e3, f.board_pose.x() * 1e3,
                  f.board_pose.y() * 1e3, f.board_pose.z() * 1e3, f.camera_rate,
                  f.camera_latency * 1e3, static_cast<unsigned long long>(f.overruns));
    out += row;
  }
  const ThrowResult& r = end.last_throw;
  std::snprintf(row, sizeof row,
                "predicted on the board (%.1f, %.1f) mm, seen (%.1f, %.1f) mm over %d frames; "
                "frames dropped %llu, engine latency p99 %.2f ms max %.2f ms, wake p99 %.3f ms, "
                "control %.0f Hz\n",
                r.predicted_impact_board.x() * 1e3, r.predicted_impact_board.y() * 1e3,
                r.seen_impact_board.x() * 1e3, r.seen_impact_board.y() * 1e3, r.seen_frames,
                static_cast<unsigned long long>(end.camera_frames_dropped), end.latency_p99 * 1e3,
                end.latency_max * 1e3, end.wake_latency_p99 * 1e3, end.control_rate);
  return out + row;
}

TEST(RobotEngine, CatchesTheSimulatorsThrowsOverNatNetAndTheDriveBus) {
  // A catch needs both processes in real time: under ThreadSanitizer the camera watchdog trips
  // on every try (seen twice in a fresh-clone TSan stage); the release stage runs it.
  if (kSanitized) GTEST_SKIP() << "needs real-time speed in both processes";
  test::Child sim(test::realtime_sim_args(
      {"--throw-every", "4", "--target", "T20", "--seed", "3", "--duration", "120"}));
  ASSERT_TRUE(sim.started());
  const test::SimPorts ports = test::read_ports(sim);
  ASSERT_TRUE(ports.ok()) << ports.banner;
  const int drive_port = ports.drives;
  const int natnet_port = ports.natnet;

  runtime::RobotEngineOptions o;
  o.camera_server = "127.0.0.1:" + std::to_string(natnet_port);
  o.drive_peer = "127.0.0.1:" + std::to_string(drive_port);
  o.auto_enable = true;
  auto e = runtime::make_robot_engine(test_config(), o);
  EXPECT_FALSE(e->info().simulated);
  EXPECT_NE(e->info().description.find(std::to_string(natnet_port)), std::string::npos)
      << e->info().description;
  EXPECT_EQ(e->throw_now().kind, runtime::CommandResult::Kind::kRefused);  // a person throws
  EXPECT_EQ(e->set_profile("fast").kind, runtime::CommandResult::Kind::kRefused);
  e->start();
  // As an operator would: arm when ready, reset a fault and go on. Two processes exchanging
  // data every 125 µs on a loaded 2-core VM can stall past a watchdog (10 ms without drive
  // data, 100 ms without a camera frame): such faults are printed, not failures — the test
  // asks that the robot engine, over real sockets, catches a throw within a minute.
  const model::TargetArea t20{model::Ring::kTriple, 20};
  std::vector<std::string> faults;
  std::vector<Snapshot> flight;  // every 5 ms while the dart is tracked: printed on a miss
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  CatchState last = CatchState::kDisabled;
  while (e->snapshot().throws < 1 && std::chrono::steady_clock::now() < end) {
    const Snapshot now = e->snapshot();
    if (now.state == CatchState::kFault && last != CatchState::kFault) {
      faults.push_back(now.reason.data());
      (void)e->reset_fault();  // → disabled once the stop is complete
    }
    if (now.state == CatchState::kDisabled && !faults.empty()) (void)e->enable();
    if (now.state == CatchState::kReady) (void)e->arm(t20);
    e->heartbeat();
    last = now.state;
    const bool in_flight = now.state == CatchState::kTracking ||
                           now.state == CatchState::kCatching || now.state == CatchState::kHold;
    if (in_flight && flight.size() < 2000) flight.push_back(now);
    std::this_thread::sleep_for(std::chrono::milliseconds(in_flight ? 5 : 20));
  }
  for (const std::string& f : faults) std::printf("fault on the way (reset): %s\n", f.c_str());
  ASSERT_GE(e->snapshot().throws, 1) << runtime::to_string(e->snapshot().state) << ": "
                                     << e->snapshot().reason.data() << "\nsimulator:\n"
                                     << sim.read_until("\x01", 0.1);
  const Snapshot s = e->snapshot();
  EXPECT_FALSE(s.last_throw.truth);
  EXPECT_TRUE(s.last_throw.area == t20)
      << model::to_string(s.last_throw.area) << ", " << s.last_throw.miss_distance * 1e3 << " mm\n"
      << flight_table(flight, s);
  EXPECT_LT(s.last_throw.miss_distance, 0.004);
  EXPECT_TRUE(s.drive_link_ok);
  EXPECT_TRUE(s.camera_link_ok);
  EXPECT_GT(s.camera_rate, 300.0);    // 360 Hz from the virtual cameras
  EXPECT_GT(s.control_rate, 4000.0);  // 8 kHz nominal; a loaded 2-core VM skips cycles
  EXPECT_FALSE(s.has_truth);
  e->stop();
  // The simulator's ground truth agrees: a throw landed in T20.
  const std::string out = sim.read_until("landed in T20", 5.0);
  EXPECT_NE(out.find("landed in T20"), std::string::npos) << out;
  EXPECT_EQ(sim.wait(SIGTERM, 10.0), 0) << out;
}

/// dartcatch-sim with no throws, and the robot engine on it, enabled and ready (faults of a
/// loaded machine on the way reset as an operator would, and printed).
struct RobotOnSim {
  test::Child sim{
      test::realtime_sim_args({"--throw-every", "0", "--seed", "4", "--duration", "120"})};
  std::unique_ptr<runtime::Engine> engine;

  bool start() {
    if (!sim.started()) return false;
    const std::string banner = sim.read_until("(command)", 20.0);
    runtime::RobotEngineOptions o;
    o.camera_server = "127.0.0.1:" + std::to_string(test::natnet_port_from_banner(banner));
    o.drive_peer = "127.0.0.1:" + std::to_string(test::port_from_banner(banner));
    o.auto_enable = true;
    engine = runtime::make_robot_engine(test_config(), o);
    engine->start();
    return wait_ready(30.0);
  }
  bool wait_ready(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      engine->heartbeat();
      const Snapshot s = engine->snapshot();
      if (s.state == CatchState::kReady) return true;
      if (s.state == CatchState::kFault) {
        std::printf("fault on the way (reset): %s\n", s.reason.data());
        (void)engine->reset_fault();
      }
      if (s.state == CatchState::kDisabled) (void)engine->enable();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
};

// Engine stop against a running simulator: the category-1 stop, then the drives disabled by
// command — not left enabled until the simulator's drive watchdog faults them (0x8130).
TEST(RobotEngine, StoppingDisablesTheSimulatorsDrivesByCommand) {
  RobotOnSim r;
  ASSERT_TRUE(r.start()) << runtime::to_string(r.engine->snapshot().state) << ": "
                         << r.engine->snapshot().reason.data();
  ASSERT_TRUE(r.engine->arm({model::Ring::kTriple, 20}).ok());
  r.engine->stop();
  const Snapshot s = r.engine->snapshot();
  EXPECT_EQ(s.state, CatchState::kDisabled) << s.reason.data();
  // The simulator keeps running without an engine for a while: its drives must stay disabled.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(r.sim.wait(SIGTERM, 10.0), 0);
  const std::string out = r.sim.read_until("\x01", 0.5);
  // Its summary: each drive switch-on disabled without a fault — disabled by the engine's
  // command, not by its own watchdog (which would show "fault communication").
  for (int axis = 1; axis <= 6; ++axis) {
    const std::string line = "axis " + std::to_string(axis) + ": switch on disabled, fault none";
    EXPECT_NE(out.find(line), std::string::npos) << line << "\n" << out;
  }
}

// Live tuning against a robot: 20 tunings applied in ready and 20 queued while armed. The
// control thread never stops (its cycle counter, which a restarted thread starts at 0, never
// goes back), no drive watchdog trips (the drives stay enabled, no fault), and the values in
// force afterwards are the last ones. The cycle-gap bound itself is a timing property of the
// machine: the control thread's wake-latency p99 is printed, not asserted.
TEST(RobotEngine, TuningsNeverPauseTheControlCycle) {
  RobotOnSim r;
  ASSERT_TRUE(r.start()) << r.engine->snapshot().reason.data();
  runtime::Engine& e = *r.engine;
  std::uint64_t cycles = e.snapshot().control_cycles;
  const auto check_running = [&] {
    e.heartbeat();
    const Snapshot s = e.snapshot();
    EXPECT_GE(s.control_cycles, cycles) << "the control thread restarted";
    cycles = s.control_cycles;
    if (kSanitized) {  // two sanitized processes over loopback stall past 5 ms: print, not fail
      if (s.state == CatchState::kFault)
        std::printf("fault (sanitizer build): %s\n", s.reason.data());
      return;
    }
    EXPECT_NE(s.state, CatchState::kFault) << s.reason.data();
    for (std::uint16_t sw : s.statusword) {
      EXPECT_EQ(cia402::state_of(sw), cia402::State::kOperationEnabled) << std::hex << sw;
    }
  };
  config::LoadedConfig tuned{e.config(), {}};
  for (int i = 0; i < 20; ++i) {
    tuned.config.motion.limits.v_max = 1.0 + 0.05 * i;
    const runtime::CommandResult res = e.apply_tuning(tuned);
    EXPECT_EQ(res.kind, runtime::CommandResult::Kind::kAccepted) << res.message;
    check_running();
  }
  EXPECT_DOUBLE_EQ(e.config().motion.limits.v_max, 1.95);
  if (kSanitized) {  // a stall fault while armed would make the tuning "accepted", not queued
    e.stop();
    GTEST_SKIP() << "the armed half needs a link without sanitizer stalls (release builds run it)";
  }
  ASSERT_TRUE(e.arm({model::Ring::kTriple, 20}).ok());
  for (int i = 0; i < 20; ++i) {
    tuned.config.motion.limits.v_max = 2.0 - 0.03 * i;
    EXPECT_EQ(e.apply_tuning(tuned).kind, runtime::CommandResult::Kind::kQueued);
    check_running();
  }
  // Armed for a while with the tunings queued (snapshots at 120 Hz show it).
  const auto armed_until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  bool pending_seen = false;
  while (std::chrono::steady_clock::now() < armed_until) {
    check_running();
    pending_seen = pending_seen || e.snapshot().params_pending;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(pending_seen);
  EXPECT_DOUBLE_EQ(e.config().motion.limits.v_max, 1.95);  // queued: not yet in force
  ASSERT_TRUE(e.disarm().ok());
  const double last = 2.0 - 0.03 * 19;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (e.config().motion.limits.v_max != last && std::chrono::steady_clock::now() < end) {
    check_running();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_DOUBLE_EQ(e.config().motion.limits.v_max, last);
  check_running();
  std::printf("control thread wake latency p99 %.0f µs, %llu cycles\n",
              e.snapshot().wake_latency_p99 * 1e6,
              static_cast<unsigned long long>(e.snapshot().control_cycles));
  e.stop();
}

TEST(RobotEngine, NoCameraServerIsAClearError) {
  config::Config cfg = test_config();
  cfg.natnet.connect_timeout = 0.3;
  runtime::RobotEngineOptions o;
  o.camera_server = "127.0.0.1:9";  // discard port: nobody answers
  o.drive_peer = "127.0.0.1:9";
  try {
    (void)runtime::make_robot_engine(cfg, o);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("127.0.0.1:9"), std::string::npos) << err.what();
  }
  o.camera_server = "camera.local";
  EXPECT_THROW((void)runtime::make_robot_engine(cfg, o), std::invalid_argument);
  o.camera_server = "127.0.0.1:70000";
  EXPECT_THROW((void)runtime::make_robot_engine(cfg, o), std::invalid_argument);
}

}  // namespace
}  // namespace dartcatch

// The robot engine (make_robot_engine) against dartcatch-sim over real sockets — exactly as it
// would run against a robot: camera frames over NatNet, drive process data over the UDP drive
// bus, nothing shared in memory. The simulator throws at T20 every few seconds and prints each
// throw's ground truth; the engine enables the drives, is armed, catches, and reports its own
// estimate of where the dart landed.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "runtime/engine_api.hpp"
#include "support/test_config.hpp"

namespace dartcatch {
namespace {

using runtime::CatchState;
using runtime::Snapshot;

/// The shipped configuration with the engine's threads unpinned (dartcatch-sim, SCHED_FIFO
/// too, must not share their core), no overrun watchdog (its own test is
/// CatchSupervisor.ConsecutiveOverrunsRaiseAFault), an ephemeral local drive-bus port and a
/// generous NatNet handshake. The engine keeps SCHED_FIFO where it is granted (root, as in CI):
/// two processes exchanging data every 125 µs over loopback on a loaded 2-core VM need it, or
/// a 10 ms stall trips the drives' watchdog — as it would on a robot.
io::Config test_config() {
  io::Config cfg = test::shipped_config();
  cfg.realtime.control.cpu = -1;
  cfg.realtime.tracking.cpu = -1;
  cfg.runtime.watchdog.max_consecutive_overruns = 100000;
  cfg.drive_bus.local_port = 0;
  cfg.natnet.connect_timeout = 5.0;
  return cfg;
}

TEST(RobotEngine, CatchesTheSimulatorsThrowsOverNatNetAndTheDriveBus) {
  test::Child sim({"--pace", "realtime", "--drive-port", "0", "--engine-port", "0",
                   "--natnet-port", "0", "--throw-every", "4", "--target", "T20", "--seed", "3",
                   "--duration", "120"});
  ASSERT_TRUE(sim.started());
  const std::string banner = sim.read_until("(command)", 20.0);
  const int drive_port = test::port_from_banner(banner);
  const int natnet_port = test::natnet_port_from_banner(banner);
  ASSERT_GT(drive_port, 0) << banner;
  ASSERT_GT(natnet_port, 0) << banner;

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
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  CatchState last = CatchState::kDisabled;
  while (e->snapshot().throws < 1 && std::chrono::steady_clock::now() < end) {
    const Snapshot now = e->snapshot();
    if (now.state == CatchState::kFault && last != CatchState::kFault) {
      faults.push_back(now.reason.data());
      (void)e->reset_fault();
    }
    if (now.state == CatchState::kReady) (void)e->arm(t20);
    last = now.state;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (const std::string& f : faults) std::printf("fault on the way (reset): %s\n", f.c_str());
  ASSERT_GE(e->snapshot().throws, 1)
      << runtime::to_string(e->snapshot().state) << ": " << e->snapshot().reason.data()
      << "\nsimulator:\n" << sim.read_until("\x01", 0.1);
  const Snapshot s = e->snapshot();
  EXPECT_FALSE(s.last_throw.truth);
  EXPECT_TRUE(s.last_throw.area == t20) << model::to_string(s.last_throw.area) << ", "
                                        << s.last_throw.miss_distance * 1e3 << " mm";
  EXPECT_LT(s.last_throw.miss_distance, 0.004);
  EXPECT_TRUE(s.drive_link_ok);
  EXPECT_TRUE(s.camera_link_ok);
  EXPECT_GT(s.camera_rate, 300.0);     // 360 Hz from the virtual cameras
  EXPECT_GT(s.control_rate, 4000.0);  // 8 kHz nominal; a loaded 2-core VM skips cycles
  EXPECT_FALSE(s.has_truth);
  e->stop();
  // The simulator's ground truth agrees: a throw landed in T20.
  const std::string out = sim.read_until("landed in T20", 5.0);
  EXPECT_NE(out.find("landed in T20"), std::string::npos) << out;
  EXPECT_EQ(sim.wait(SIGTERM, 10.0), 0) << out;
}

TEST(RobotEngine, NoCameraServerIsAClearError) {
  io::Config cfg = test_config();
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

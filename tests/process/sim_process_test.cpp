// dartcatch-sim as a separate process (issue 5, "Modes and process"; issue 7, "Drive bus";
// issue 14, "Drive bus sessions"): the test starts it as a child, connects a UdpDriveBus over
// loopback, enables the six drives through the CiA 402 sequence, commands a constant
// pretension torque, reads the positions back, injects a fault on the simulator's standard
// input, restarts the engine side against the running simulator (with a stranger in between),
// and checks that bad command lines are refused with a clear message.

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "common/cia402.hpp"
#include "config/config.hpp"
#include "io/drive_bus/udp_drive_bus.hpp"
#include "io/drive_bus/wire.hpp"
#include "io/endpoint.hpp"
#include "io/natnet/client.hpp"
#include "support/test_config.hpp"

namespace dartcatch {
namespace {

using test::Child;
using test::natnet_port_from_banner;
using test::port_from_banner;

cia402::State state(const cia402::TxArray& tx, int i) {
  return cia402::state_of(tx[static_cast<std::size_t>(i)].statusword);
}

TEST(SimProcess, EnablesTheDrivesOverUdpAndHoldsAPretension) {
  Child sim({"--pace", "driven", "--drive-port", "0", "--engine-port", "0", "--stdin"});
  ASSERT_TRUE(sim.started());
  const std::string banner = sim.read_until("pace driven", 20.0);
  const int port = port_from_banner(banner);
  ASSERT_GT(port, 0) << banner;

  const config::Config& cfg = test::shipped_config();
  io::DriveBusParams p = cfg.drive_bus;
  p.backend = io::DriveBusBackend::kUdp;
  p.peer_port = static_cast<std::uint16_t>(port);
  p.local_port = 0;
  p.reply_wait = 1.0;  // lockstep over UDP: each command waits for its reply
  io::UdpDriveBus bus(p);

  cia402::RxArray rx{};
  cia402::TxArray tx{};
  const auto all = [&](std::uint16_t cw, double torque) {
    for (auto& r : rx) r = {cw, cia402::kModeCyclicSyncTorque, torque};
  };
  all(cia402::kDisableVoltage, 0.0);
  for (int k = 0; k < 4000 && state(tx, 5) != cia402::State::kSwitchOnDisabled; ++k) {
    ASSERT_EQ(bus.exchange(rx, tx), io::BusStatus::kOk) << "cycle " << k << "\n" << banner;
  }
  ASSERT_EQ(state(tx, 0), cia402::State::kSwitchOnDisabled);

  // CiA 402 enable sequence; T = −ν_w·τ_d is the motor torque of the desired pretension.
  const double pretension_torque = -cfg.robot.winch_ratio * cfg.controller.forces.tau_d;
  for (const std::uint16_t cw : {cia402::kShutdown, cia402::kSwitchOn, cia402::kEnableOperation}) {
    all(cw, pretension_torque);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(bus.exchange(rx, tx), io::BusStatus::kOk);
  }
  const cia402::TxArray enabled = tx;
  for (int k = 0; k < 800; ++k) ASSERT_EQ(bus.exchange(rx, tx), io::BusStatus::kOk);  // 0.1 s
  for (int i = 0; i < cia402::kAxes; ++i) {
    const auto& t = tx[static_cast<std::size_t>(i)];
    EXPECT_EQ(state(tx, i), cia402::State::kOperationEnabled) << "axis " << i + 1;
    EXPECT_EQ(t.mode_display, cia402::kModeCyclicSyncTorque);
    EXPECT_NEAR(t.torque, pretension_torque, 1e-6) << "axis " << i + 1;
    // Positions come back and stay within a few centimetres of cable of where they started.
    const double moved = cia402::counts_to_rad(
        t.position - enabled[static_cast<std::size_t>(i)].position, cfg.drives.encoder_counts);
    EXPECT_LT(std::abs(moved * cfg.robot.winch_ratio), 0.05) << "axis " << i + 1;
  }
  EXPECT_EQ(bus.stats().missing, 0u);
  EXPECT_EQ(bus.stats().malformed, 0u);
  EXPECT_EQ(bus.stats().foreign_host, 0u);
  EXPECT_EQ(bus.last_header().ack, bus.stats().sent);

  // A fault typed on the simulator's stdin reaches axis 3.
  sim.write_line("axis 3 overtorque");
  bool faulted = false;
  for (int k = 0; k < 20000 && !faulted; ++k) {
    ASSERT_EQ(bus.exchange(rx, tx), io::BusStatus::kOk);
    faulted = state(tx, 2) == cia402::State::kFault;
    if (k % 8 == 0) ::usleep(1000);  // the simulator reads stdin every 10 ms of wall time
  }
  EXPECT_TRUE(faulted) << sim.read_until("injected", 0.1);
  EXPECT_EQ(tx[2].error_code, 0x8311);
  EXPECT_EQ(state(tx, 1), cia402::State::kOperationEnabled) << "other axes unaffected";
  sim.write_line("axis 9 overtorque");  // refused with a message, the simulator keeps running
  EXPECT_NE(sim.read_until("is not a number in 1..6", 5.0).find("axis '9'"), std::string::npos);

  EXPECT_EQ(sim.wait(SIGTERM, 10.0), 0);
  const std::string out = sim.read_until("axis 6:", 1.0);
  EXPECT_NE(out.find("axis 3: fault, fault overtorque"), std::string::npos) << out;
}

/// The simulator's drive-bus parameters for an engine side on an ephemeral port.
io::DriveBusParams engine_side(int sim_port, double reply_wait) {
  io::DriveBusParams p = test::shipped_config().drive_bus;
  p.backend = io::DriveBusBackend::kUdp;
  p.peer_port = static_cast<std::uint16_t>(sim_port);
  p.local_port = 0;
  p.reply_wait = reply_wait;
  return p;
}

/// CiA 402 from "switch on disabled" (after a fault reset if `reset`) to "operation enabled"
/// with the pretension torque, in lockstep (reply_wait > 0).
void enable_all(io::UdpDriveBus& bus, cia402::TxArray& tx, bool reset) {
  const config::Config& cfg = test::shipped_config();
  const double pretension_torque = -cfg.robot.winch_ratio * cfg.controller.forces.tau_d;
  cia402::RxArray rx{};
  const auto all = [&](std::uint16_t cw, double torque) {
    for (auto& r : rx) r = {cw, cia402::kModeCyclicSyncTorque, torque};
  };
  if (reset) {
    all(cia402::kFaultReset, 0.0);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(bus.exchange(rx, tx), io::BusStatus::kOk);
  }
  all(cia402::kDisableVoltage, 0.0);
  for (int k = 0; k < 4000 && state(tx, 5) != cia402::State::kSwitchOnDisabled; ++k) {
    ASSERT_EQ(bus.exchange(rx, tx), io::BusStatus::kOk) << "cycle " << k;
  }
  for (const std::uint16_t cw : {cia402::kShutdown, cia402::kSwitchOn, cia402::kEnableOperation}) {
    all(cw, pretension_torque);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(bus.exchange(rx, tx), io::BusStatus::kOk);
  }
  for (int k = 0; k < 80; ++k) ASSERT_EQ(bus.exchange(rx, tx), io::BusStatus::kOk);
  for (int i = 0; i < cia402::kAxes; ++i) {
    EXPECT_EQ(state(tx, i), cia402::State::kOperationEnabled) << "axis " << i + 1;
  }
}

TEST(SimProcess, AnEngineRestartedAgainstARunningSimulatorIsAnsweredAgain) {
  // dartcatch-sim --engine-port 0 (any port of the engine host may open a session), driven.
  // Ephemeral NatNet port too: ctest runs tests in parallel, and the default 1510 may be taken.
  Child sim({"--pace", "driven", "--drive-port", "0", "--engine-port", "0", "--natnet-port", "0"});
  ASSERT_TRUE(sim.started());
  const std::string banner = sim.read_until("pace driven", 20.0);
  const int port = port_from_banner(banner);
  ASSERT_GT(port, 0) << banner;
  const io::DriveBusParams shipped = test::shipped_config().drive_bus;

  cia402::TxArray tx{};
  auto bus = std::make_unique<io::UdpDriveBus>(engine_side(port, 1.0));
  enable_all(*bus, tx, false);

  // A stranger on another port of the same host, numbered far ahead, with its own session id:
  // ignored while the session is live, no reply, and the session's next commands still count.
  io::UdpSocket stranger(io::parse_ipv4("127.0.0.1"), 0, "stranger");
  {
    io::BusHeader h;
    h.session = bus->session() + 1;
    h.sequence = bus->stats().sent + 1000;
    cia402::RxArray off{};  // "disable voltage" to all: would switch the drives off
    std::uint8_t buf[io::kCommandSize];
    ASSERT_EQ(io::encode_command(h, off, buf), io::kCommandSize);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    ASSERT_EQ(::sendto(stranger.fd(), buf, sizeof(buf), 0, reinterpret_cast<const sockaddr*>(&to),
                       sizeof(to)),
              static_cast<ssize_t>(sizeof(buf)));
  }
  cia402::RxArray hold{};
  for (auto& r : hold) r = {cia402::kEnableOperation, cia402::kModeCyclicSyncTorque, tx[0].torque};
  for (int k = 0; k < 40; ++k) ASSERT_EQ(bus->exchange(hold, tx), io::BusStatus::kOk) << k;
  for (int i = 0; i < cia402::kAxes; ++i) {
    EXPECT_EQ(state(tx, i), cia402::State::kOperationEnabled) << "axis " << i + 1;
  }
  EXPECT_EQ(bus->last_header().ack, bus->stats().sent) << "every command of the session answered";
  std::uint8_t junk[512];
  EXPECT_LT(::recv(stranger.fd(), junk, sizeof(junk), MSG_DONTWAIT), 0) << "no reply to it";

  // The engine side restarts: a new bus (new port, new session, sequence from 1), at once.
  const std::uint64_t old_session = bus->session();
  bus.reset();
  const auto silent_from = std::chrono::steady_clock::now();
  bus = std::make_unique<io::UdpDriveBus>(engine_side(port, 0.005));
  ASSERT_NE(bus->session(), old_session);
  const auto timed_out = silent_from + std::chrono::duration<double>(shipped.session_timeout);
  int after_timeout = 0;  // exchanges started after the old session's timeout
  bool answered = false;
  while (!answered && after_timeout < 50) {
    if (std::chrono::steady_clock::now() >= timed_out) ++after_timeout;
    answered = bus->exchange(hold, tx) == io::BusStatus::kOk;
  }
  ASSERT_TRUE(answered) << sim.read_until("\x01", 0.1);
  EXPECT_LE(after_timeout, 10) << "answered within 10 cycles after the old session's timeout";
  EXPECT_GE(after_timeout, 1) << "not before the old session's timeout";

  // The new master inherits no powered drive: all six report the communication fault (0x8130)
  // within the fault reaction time, with no torque, whatever it commands, until it resets.
  bool all_faulted = false;
  for (int k = 0; k < 100 && !all_faulted; ++k) {
    ASSERT_EQ(bus->exchange(hold, tx), io::BusStatus::kOk);
    all_faulted = true;
    for (int i = 0; i < cia402::kAxes; ++i) {
      all_faulted = all_faulted && state(tx, i) == cia402::State::kFault;
    }
  }
  ASSERT_TRUE(all_faulted);
  for (int k = 0; k < 40; ++k) ASSERT_EQ(bus->exchange(hold, tx), io::BusStatus::kOk);
  for (int i = 0; i < cia402::kAxes; ++i) {
    const auto& t = tx[static_cast<std::size_t>(i)];
    EXPECT_EQ(state(tx, i), cia402::State::kFault) << "axis " << i + 1;
    EXPECT_EQ(t.error_code, 0x8130) << "axis " << i + 1;
    EXPECT_EQ(t.torque, 0.0) << "axis " << i + 1;
  }
  enable_all(*bus, tx, true);  // the new master's fault reset, then the enable sequence

  EXPECT_EQ(sim.wait(SIGTERM, 10.0), 0);
  const std::string out = sim.read_until("axis 6:", 1.0);
  const std::string takeover =
      "drive bus session 2 from 127.0.0.1:" + std::to_string(bus->local_port()) +
      "; communication fault on axes 1,2,3,4,5,6";
  EXPECT_NE(out.find(takeover), std::string::npos) << out;
  EXPECT_NE(out.find(" 2 sessions, "), std::string::npos) << out;
  EXPECT_NE(out.find(" 0 jumps, 0 resyncs"), std::string::npos) << out;
  EXPECT_EQ(out.find(" 0 foreign session"), std::string::npos) << "the stranger is counted\n"
                                                               << out;
}

TEST(SimProcess, StreamsCameraFramesOverNatNet) {
  Child sim({"--pace", "realtime", "--drive-port", "0", "--natnet-port", "0", "--throw-every",
             "0.3", "--duration", "30"});
  ASSERT_TRUE(sim.started());
  const std::string banner = sim.read_until("(command)", 20.0);
  const int port = natnet_port_from_banner(banner);
  ASSERT_GT(port, 0) << banner;

  io::natnet::NatNetParams p = test::shipped_config().natnet;
  p.server_address = p.local_address = "127.0.0.1";
  p.command_port = static_cast<std::uint16_t>(port);
  p.data_port = 0;
  p.transport = io::natnet::Transport::kUnicast;
  p.connect_timeout = 5.0;
  io::natnet::NatNetClient client(p);
  ASSERT_EQ(client.connect(), io::natnet::ConnectStatus::kConnected) << banner;
  auto frame = std::make_unique<io::natnet::Frame>();
  io::natnet::FrameTime time;
  int frames = 0, with_markers = 0;
  std::int32_t last = -1;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((frames < 100 || with_markers < 5) && std::chrono::steady_clock::now() < end) {
    if (client.poll(std::chrono::milliseconds(50), *frame, time) !=
        io::natnet::PollStatus::kFrame) {
      continue;
    }
    ++frames;
    EXPECT_GT(frame->frame_number, last);
    last = frame->frame_number;
    if (frame->labeled_count >= 3) ++with_markers;  // the dart's three markers in view
  }
  EXPECT_GE(frames, 100) << "360 Hz frames expected";
  EXPECT_GE(with_markers, 5) << "a throw every 0.3 s should put the dart in view";
  EXPECT_EQ(client.stats().foreign_host, 0u);
  EXPECT_EQ(client.stats().decode.failures(), 0u);
  EXPECT_EQ(sim.wait(SIGTERM, 10.0), 0);
}

TEST(SimProcess, RefusesBadCommandLines) {
  const struct {
    std::vector<std::string> args;
    const char* expected;
  } bad[] = {
      {{"--inject", "axis 3 overtorque"}, "expected 'T:axis N FAULT'"},
      {{"--inject", "0.5:axis 3 overheat"}, "unknown fault 'overheat'"},
      {{"--profile", "nobody", "--duration", "0.01"}, "unknown thrower profile 'nobody'"},
      {{"--plant", "soft"}, "soft not in"},
      {{"--target", "T25"}, "--target 'T25'"},
      {{"--drive-port", "70000"}, "--drive-port"},
  };
  for (const auto& b : bad) {
    Child sim(b.args);
    ASSERT_TRUE(sim.started());
    const int code = sim.wait(0, 20.0);
    const std::string out = sim.read_until(b.expected, 1.0);
    EXPECT_NE(code, 0) << b.args[0] << " " << b.args[1];
    EXPECT_NE(out.find(b.expected), std::string::npos) << out;
  }
}

TEST(SimProcess, RefusesABusTimingTheSessionsCannotRelyOn) {
  // drives.yaml with bus.session_timeout shorter than the drives' watchdog (80 cycles = 10 ms),
  // or a sequence window shorter than the session timeout: a configuration error, exit 2.
  namespace fs = std::filesystem;
  const struct {
    const char* from;
    const char* to;
    const char* expected;
  } bad[] = {
      {"session_timeout: 0.05", "session_timeout: 0.005", "bus.session_timeout 0.005"},
      {"sequence_window: 4096", "sequence_window: 100", "bus.sequence_window 100"},
  };
  char tmpl[] = "/tmp/dartcatch-sim-config-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path dir = tmpl;
  fs::copy(config::default_config_dir(), dir, fs::copy_options::recursive);
  std::string drives;
  {
    std::ifstream in(dir / "drives.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    drives = ss.str();
  }
  for (const auto& b : bad) {
    std::string changed = drives;
    const std::size_t at = changed.find(b.from);
    ASSERT_NE(at, std::string::npos) << b.from;
    changed.replace(at, std::strlen(b.from), b.to);
    std::ofstream(dir / "drives.yaml") << changed;
    Child sim({"--config", dir.string(), "--pace", "driven", "--drive-port", "0", "--natnet-port",
               "0", "--duration", "0.01"});
    ASSERT_TRUE(sim.started());
    const int code = sim.wait(0, 20.0);
    const std::string out = sim.read_until(b.expected, 1.0);
    EXPECT_EQ(code, 2) << out;
    EXPECT_NE(out.find(b.expected), std::string::npos) << out;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dartcatch

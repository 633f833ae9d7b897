// dartcatch-sim: the simulated robot as a separate process (issue 5, "Modes and process").
//
// Runs the plant (elastic by default) behind six simulated CiA 402 drives and the thrower and
// cameras of runtime::SimWorld, and talks to the engine over loopback sockets only: the drives'
// process data over the UDP drive-bus protocol (docs/drive-bus.md, io::UdpDrivePeer), the
// camera frames as NatNet from a virtual Motive (io::natnet::NatNetServer, docs/natnet.md).
//
// Pacing: `--pace realtime` advances one control cycle per period on absolute deadlines
// (clock_nanosleep) and sends the drives' feedback every cycle; `--pace driven` advances one
// cycle per command datagram received, as fast as the engine sends them (the engine's
// UdpDriveBus with reply_wait > 0 then runs a deterministic lockstep over UDP).
// In both modes a command is answered with the feedback latched before the drives apply it.
//
// Faults: `--inject "T:axis N FAULT"` (repeatable) at simulated time T [s], and with `--stdin`
// the same commands without "T:" typed on standard input, plus "pull" (the player pulls the
// darts out of the board) and "quit".
//
// Darts in the board (issue 19): `--darts-per-turn N` (1–3, default 1) — the player's darts stay
// in the board for N throws; before the next turn's first throw he pulls them.
//
// Drive-bus sessions (docs/drive-bus.md, "Sessions"): the peer serves the first engine session
// it hears and ignores every other sender; a new session takes over only after the bound one was
// silent for bus.session_timeout. At a takeover every drive in "ready to switch on" or beyond
// gets the communication fault its watchdog gives a lost master (in realtime pace it already has
// it): the new master never inherits a powered drive and must reset the fault first.

#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/clock.hpp"
#include "common/config_node.hpp"
#include "common/session_log.hpp"
#include "config/config.hpp"
#include "io/drive_bus/udp_drive_bus.hpp"
#include "io/natnet/server.hpp"
#include "model/dartboard.hpp"
#include "runtime/rt/bootstrap.hpp"
#include "runtime/sim_world.hpp"
#include "sim/cia402_drive.hpp"
#include "sim/world.hpp"

namespace {

using namespace dartcatch;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

struct Options {
  std::string config_dir = config::default_config_dir().string();
  std::string plant = "elastic";
  int drive_port = -1;   ///< −1: drives.yaml bus.peer_port
  int engine_port = -1;  ///< −1: drives.yaml bus.local_port (0 = any port of the engine host)
  int natnet_port = -1;  ///< −1: natnet.yaml command_port
  std::string multicast;
  std::string profile = "amateur";
  std::string world = "nominal";
  std::uint64_t seed = 1;
  double throw_every = 0.0;
  int darts_per_turn = 1;
  std::string target = "T20";
  double duration = 0.0;
  std::string pace = "realtime";
  std::vector<std::string> inject;
  bool read_stdin = false;
  std::string log_level = "info";
  std::string log_dir;  ///< "": no session.log file
};

struct TimedFault {
  double time;
  sim::FaultCommand command;
  std::string text;
};

/// "T:axis N FAULT" → time and command; throws std::invalid_argument naming the problem.
TimedFault parse_timed_fault(const std::string& s) {
  const std::size_t colon = s.find(':');
  if (colon == std::string::npos) {
    throw std::invalid_argument("--inject '" + s +
                                "': expected 'T:axis N FAULT' (T = simulated time [s])");
  }
  const std::string t = s.substr(0, colon);
  std::size_t used = 0;
  double time = -1.0;
  try {
    time = std::stod(t, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != t.size() || !(time >= 0.0)) {
    throw std::invalid_argument("--inject '" + s + "': time '" + t +
                                "' is not a number of seconds >= 0");
  }
  return {time, sim::parse_fault_command(s.substr(colon + 1)), s.substr(colon + 1)};
}

/// Reads the complete lines waiting on stdin (non-blocking); false at end of input.
bool poll_stdin(std::string& pending, std::vector<std::string>& lines) {
  pollfd p{STDIN_FILENO, POLLIN, 0};
  while (::poll(&p, 1, 0) > 0 && (p.revents & (POLLIN | POLLHUP)) != 0) {
    char buf[256];
    const ssize_t n = ::read(STDIN_FILENO, buf, sizeof(buf));
    if (n <= 0) return false;
    pending.append(buf, static_cast<std::size_t>(n));
  }
  std::size_t nl;
  while ((nl = pending.find('\n')) != std::string::npos) {
    lines.push_back(pending.substr(0, nl));
    pending.erase(0, nl + 1);
  }
  return true;
}

/// The bus timing that session takeover relies on (docs/drive-bus.md, "Sessions"); throws
/// std::invalid_argument naming the keys.
void check_session_timing(const config::Config& config, double dt) {
  const io::DriveBusParams& b = config.drive_bus;
  const double watchdog = config.drives.watchdog_cycles * dt;
  if (b.session_timeout < watchdog) {
    throw std::invalid_argument(
        "drives.yaml: bus.session_timeout " + std::to_string(b.session_timeout) +
        " s is shorter than the drives' watchdog (drive.watchdog_cycles " +
        std::to_string(config.drives.watchdog_cycles) + " = " + std::to_string(watchdog) +
        " s): a stalled master would be replaced before its drives noticed");
  }
  if (static_cast<double>(b.sequence_window) * dt < b.session_timeout) {
    throw std::invalid_argument(
        "drives.yaml: bus.sequence_window " + std::to_string(b.sequence_window) +
        " cycles is shorter than bus.session_timeout " + std::to_string(b.session_timeout) +
        " s: a genuine gap within a live session would be dropped as a jump");
  }
}

/// At a session takeover: the communication fault of every drive its watchdog watches.
void fault_watched_drives(runtime::SimWorld& world, std::string& axes) {
  axes.clear();
  for (int i = 0; i < cia402::kAxes; ++i) {
    const cia402::State st = world.drives().drive(i).state();
    if (st == cia402::State::kReadyToSwitchOn || st == cia402::State::kSwitchedOn ||
        st == cia402::State::kOperationEnabled || st == cia402::State::kQuickStopActive) {
      world.inject({i, sim::Fault::kCommunication});
      axes += (axes.empty() ? "" : ",") + std::to_string(i + 1);
    }
  }
}

int run(const Options& opt) {
  const config::Config config = config::load_config(opt.config_dir);
  const sim::PlantKind plant =
      opt.plant == "rigid" ? sim::PlantKind::kRigid : sim::PlantKind::kElastic;
  const std::optional<model::TargetArea> target = model::parse_target(opt.target);
  if (!target) throw std::invalid_argument("--target '" + opt.target + "' is not a board area");
  std::vector<TimedFault> faults;
  for (const std::string& s : opt.inject) faults.push_back(parse_timed_fault(s));
  std::sort(faults.begin(), faults.end(),
            [](const TimedFault& a, const TimedFault& b) { return a.time < b.time; });

  runtime::SimWorld world(config, plant, opt.profile, opt.seed, sim::load_world(opt.world));
  check_session_timing(config, world.sample_time());
  io::DriveBusParams bus = config.drive_bus;
  if (opt.engine_port >= 0) bus.local_port = static_cast<std::uint16_t>(opt.engine_port);
  io::UdpDrivePeer peer(bus, opt.drive_port);
  const bool driven = opt.pace == "driven";
  io::natnet::NatNetServerParams natnet = config.natnet_server;
  if (opt.natnet_port >= 0) natnet.command_port = static_cast<std::uint16_t>(opt.natnet_port);
  if (!opt.multicast.empty()) {
    natnet.transport = io::natnet::Transport::kMulticast;
    natnet.multicast_group = opt.multicast;
  }
  io::natnet::NatNetServer server(natnet, config.natnet.coordinates);
  const auto sim_ns = [&world] {
    return static_cast<std::int64_t>(std::llround(world.time() * 1e9));
  };

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!driven) {
    // Paced by the clock: the engine's control-thread bootstrap (SCHED_FIFO, memory locking) but
    // not its CPU: the engine pins its control thread there, and both would share one core.
    runtime::RtRequest rq = config.realtime.control.request("dc-sim", config.realtime.lock_memory,
                                                            config.realtime.prefault_heap_bytes);
    rq.cpu = -1;
    spdlog::info("{}", runtime::apply_rt_request(rq).summary());
  }
  spdlog::info(
      "drives on udp {}:{}, engine {}:{} (one session at a time, takeover after {:g} s of "
      "silence), plant {}, world {}, pace {}",
      bus.peer_host, peer.port(), bus.local_host,
      bus.local_port == 0 ? std::string("any") : std::to_string(bus.local_port),
      bus.session_timeout, opt.plant, world.world_name(), opt.pace);
  spdlog::info("natnet on udp {}:{} (command), {}", natnet.address, server.command_port(),
               natnet.transport == io::natnet::Transport::kMulticast
                   ? "multicast " + natnet.multicast_group + ":" + std::to_string(natnet.data_port)
                   : std::string("unicast to connected clients"));

  const double dt = world.sample_time();
  const auto period_ns = static_cast<std::int64_t>(std::llround(dt * 1e9));
  cia402::RxArray rx{};
  std::size_t next_fault = 0;
  double next_throw = opt.throw_every > 0.0 ? opt.throw_every : -1.0;
  int thrown_in_turn = 0;  ///< darts thrown in this turn (--darts-per-turn)
  std::uint64_t throws = 0;
  std::uint64_t overruns = 0;
  std::string stdin_pending;
  std::vector<std::string> lines;
  bool stdin_open = opt.read_stdin;
  std::int64_t next_stdin_ns = 0;
  const std::int64_t start_ns = monotonic_ns();
  std::int64_t deadline = start_ns;
  sim::ThrowPhase last_phase = world.thrower().phase();
  std::uint64_t sessions = 0;
  std::string faulted_axes;
  // A new bus session: fault the watched drives before they act on its first command.
  const auto on_session = [&] {
    if (peer.stats().sessions == sessions) return;
    sessions = peer.stats().sessions;
    fault_watched_drives(world, faulted_axes);
    spdlog::info("t={:.4f} s: drive bus session {} from {}:{}{}{}", world.time(), sessions,
                 bus.local_host, peer.engine_port(),
                 faulted_axes.empty() ? "" : "; communication fault on axes ", faulted_axes);
  };

  while (!g_stop && (opt.duration <= 0.0 || world.time() < opt.duration - 1e-12)) {
    const double t = world.time();
    while (next_fault < faults.size() && faults[next_fault].time <= t + 1e-12) {
      world.inject(faults[next_fault].command);
      spdlog::info("t={:.4f} s: injected '{}'", t, faults[next_fault].text);
      ++next_fault;
    }
    if (stdin_open && monotonic_ns() >= next_stdin_ns) {
      next_stdin_ns = monotonic_ns() + 10000000;  // every 10 ms
      lines.clear();
      stdin_open = poll_stdin(stdin_pending, lines);
      for (const std::string& line : lines) {
        if (line == "quit") {
          g_stop = true;
          break;
        }
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        if (line == "pull") {
          const sim::ThrowPhase p = world.thrower().phase();
          if (world.dart_visible() &&
              (p == sim::ThrowPhase::kHandHeld || p == sim::ThrowPhase::kAirborne)) {
            spdlog::error("pull: a dart is in the player's hand or in the air");
            continue;
          }
          world.pull_darts();
          thrown_in_turn = 0;
          spdlog::info("t={:.4f} s: the player pulled the darts", t);
          continue;
        }
        try {
          world.inject(sim::parse_fault_command(line));
          spdlog::info("t={:.4f} s: injected '{}'", t, line);
        } catch (const std::invalid_argument& e) {
          spdlog::error("{}", e.what());
        }
      }
    }
    if (next_throw >= 0.0 && t >= next_throw) {
      // A dart of this turn that stuck stays in the board (SimWorld::start_throw); a new turn
      // begins with an empty board.
      if (thrown_in_turn == opt.darts_per_turn) {
        world.pull_darts();
        thrown_in_turn = 0;
      } else if (world.thrower().phase() != sim::ThrowPhase::kStuck) {
        world.remove_dart();
      }
      ++thrown_in_turn;
      world.start_throw(opt.seed + (++throws), t, *target);
      next_throw += opt.throw_every;
    }

    (void)server.poll_commands(sim_ns());  // connect handshake, echo, keep-alive
    if (driven) {
      if (!peer.receive(rx, 0.01)) continue;  // no command: no time passes
      on_session();
      (void)peer.send(world.feedback(), static_cast<std::uint64_t>(world.drives().cycles()));
      world.advance(rx);
    } else {
      const bool got = peer.receive(rx, 0.0);
      if (got) on_session();
      (void)peer.send(world.feedback(), static_cast<std::uint64_t>(world.drives().cycles()));
      if (got) {
        world.advance(rx);
      } else {
        world.advance_without_data();
      }
      deadline += period_ns;
      const std::int64_t now = monotonic_ns();
      if (now > deadline) {
        ++overruns;
        if (now - deadline > 100 * period_ns) deadline = now;  // far behind: do not catch up
      } else {
        sleep_until_ns(deadline);
      }
    }
    while (const CameraFrame* f = world.next_arrived_frame()) {
      (void)server.publish(*f, sim_ns());
    }
    // The ground truth of each throw, for the operator and the tests (the engine never sees it).
    const sim::ThrowPhase phase = world.thrower().phase();
    if (phase != last_phase &&
        (phase == sim::ThrowPhase::kStuck || phase == sim::ThrowPhase::kMissedBoard)) {
      const sim::ThrowOutcome& o = world.thrower().outcome();
      if (o.impacted) {
        spdlog::info("t={:.4f} s: throw {} landed in {}, {:.2f} mm from the {} target point",
                     world.time(), throws, model::to_string(o.area), o.miss_distance * 1e3,
                     model::to_string(*target));
      } else {
        spdlog::info("t={:.4f} s: throw {} missed the board", world.time(), throws);
      }
    }
    last_phase = phase;
  }

  const double wall = static_cast<double>(monotonic_ns() - start_ns) * 1e-9;
  const io::BusStats& s = peer.stats();
  spdlog::info(
      "{} cycles, {:.3f} s simulated in {:.3f} s ({:.1f}x real time), {} overruns; bus: {} "
      "received, {} accepted, {} sent, {} foreign, {} malformed, {} old, {} gaps, {} sessions, {} "
      "foreign session, {} jumps, {} resyncs; {} throws",
      world.drives().cycles(), world.time(), wall, wall > 0.0 ? world.time() / wall : 0.0, overruns,
      s.received, s.accepted, s.sent, s.foreign_host, s.malformed, s.old_sequence, s.sequence_gaps,
      s.sessions, s.foreign_session, s.sequence_jumps, s.resyncs, throws);
  spdlog::info(
      "natnet: {} frames published, {} clients, {} send errors; {} frames dropped in flight "
      "(camera latency beyond the simulator's queue)",
      server.stats().frames_published, server.client_count(), server.stats().send_errors,
      world.frames_dropped());
  for (int i = 0; i < cia402::kAxes; ++i) {
    const sim::Cia402Drive& d = world.drives().drive(i);
    spdlog::info("axis {}: {}, fault {}, torque {:.3f} N·m", i + 1, cia402::to_string(d.state()),
                 sim::to_string(d.fault()), d.torque());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dartcatch-sim: the simulated robot (plant, CiA 402 drives, cameras, thrower) as "
      "a separate process; see README.md and docs/drive-bus.md"};
  Options opt;
  app.add_option("--config", opt.config_dir, "configuration folder")->capture_default_str();
  app.add_option("--plant", opt.plant, "robot plant")
      ->check(CLI::IsMember({"elastic", "rigid"}))
      ->capture_default_str();
  app.add_option("--drive-port", opt.drive_port,
                 "UDP port of the drives (default drives.yaml bus.peer_port; 0 = ephemeral)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--engine-port", opt.engine_port,
                 "accept commands only from this UDP port of the engine host (default drives.yaml "
                 "bus.local_port; 0 = any port; either way one session at a time is answered)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--natnet-port", opt.natnet_port,
                 "NatNet command port (default natnet.yaml command_port; data port per "
                 "docs/natnet.md)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--multicast", opt.multicast, "stream NatNet frames to this multicast group")
      ->check(CLI::ValidIPV4);
  app.add_option("--profile", opt.profile, "thrower profile (thrower.yaml)")->capture_default_str();
  app.add_option("--seed", opt.seed, "random seed (cameras, throws)")->capture_default_str();
  app.add_option("--world", opt.world,
                 "simulated world: nominal, typical_lab, rough_lab (resources/worlds) or a world "
                 "file (docs/simulator.md \"Worlds\")")
      ->capture_default_str();
  app.add_option("--throw-every", opt.throw_every,
                 "start a throw every this many seconds (0 = never)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  app.add_option("--darts-per-turn", opt.darts_per_turn,
                 "the darts stay in the board for this many throws (1-3), then the player pulls "
                 "them before the next throw")
      ->check(CLI::Range(1, 3))
      ->capture_default_str();
  app.add_option("--target", opt.target, "board area the thrower aims at (e.g. T20, D16, BULL)")
      ->capture_default_str();
  app.add_option("--duration", opt.duration, "stop after this much simulated time [s] (0 = run)")
      ->check(CLI::Range(0.0, 1e7))
      ->capture_default_str();
  app.add_option("--pace", opt.pace, "realtime: one cycle per period; driven: one per command")
      ->check(CLI::IsMember({"realtime", "driven"}))
      ->capture_default_str();
  app.add_option("--inject", opt.inject,
                 "fault at a simulated time, 'T:axis N FAULT' (FAULT: "
                 "overtorque, overspeed, communication); repeatable");
  app.add_flag("--stdin", opt.read_stdin,
               "read fault commands 'axis N FAULT' (and 'quit') from standard input");
  app.add_option("--log-level", opt.log_level, "console level of the log (stderr)")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  app.add_option("--log", opt.log_dir, "also write the log to DIR/session.log (debug and up)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    (void)start_session_log("dartcatch-sim", opt.log_dir, parse_log_level(opt.log_level));
    return run(opt);
  } catch (const ConfigError& e) {
    spdlog::error("configuration error: {}", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("error: {}", e.what());
    return 1;
  }
}

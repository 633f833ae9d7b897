// A robot's parts (hardware.hpp, make_robot_hardware): the drives over the UDP drive bus
// (drives.yaml bus.backend: udp, docs/drive-bus.md) and the cameras from a NatNet client
// (runtime.yaml camera.source: natnet, docs/natnet.md) — dartcatch-sim, or Motive and a drive
// gateway. No simulated player, no simulation truth.
//
// Clocks: the engine's time is CLOCK_MONOTONIC since the engine was built; the NatNet client
// maps every frame's mid-exposure onto the same clock (echo-synchronised, io/natnet/clock.hpp),
// and the frames are shifted by the same epoch, so set-points and predictions share one time.
// The client waits for datagrams on its own receiver thread (woken by the socket, not polled);
// the frames reach the tracking thread through an SPSC ring and wake it (frame_handed). The drive
// bus is exchanged once per control cycle on the control thread: one non-blocking sendto and
// recvfrom.

#include <atomic>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>

#include "common/clock.hpp"
#include "common/session_log.hpp"
#include "io/drive_bus/udp_drive_bus.hpp"
#include "io/endpoint.hpp"
#include "io/natnet/client.hpp"
#include "runtime/paced_engine.hpp"
#include "runtime/rt/bootstrap.hpp"
#include "runtime/rt/spsc_ring.hpp"

namespace dartcatch::runtime {

namespace {

/// "IPv4[:PORT]" → address and port (kept if absent); throws std::invalid_argument naming `what`.
void parse_endpoint(const std::string& text, const char* what, std::string& host,
                    std::uint16_t& port) {
  try {
    io::Endpoint e = io::parse_endpoint(text, port);
    host = std::move(e.host);
    port = e.port;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(what) + ": " + e.what());
  }
}

/// CLOCK_MONOTONIC since the engine was built.
class MonotonicClock final : public EngineClock {
 public:
  MonotonicClock() : epoch_ns_(monotonic_ns()) {}
  [[nodiscard]] double time() const override {
    return 1e-9 * static_cast<double>(monotonic_ns() - epoch_ns_);
  }
  [[nodiscard]] std::int64_t epoch_ns() const { return epoch_ns_; }

 private:
  std::int64_t epoch_ns_;
};

/// drives.yaml bus.backend: udp — one non-blocking exchange per control cycle, at its end; the
/// next cycle reads what it brought.
class UdpDrives final : public DriveInterface {
 public:
  explicit UdpDrives(const io::DriveBusParams& params) : params_(params), bus_(params_) {}
  [[nodiscard]] std::string describe() const override {
    return "drives " + params_.peer_host + ":" + std::to_string(params_.peer_port);
  }
  [[nodiscard]] const cia402::TxArray& read(bool& fresh, bool& link_ok) override {
    fresh = status_ == io::BusStatus::kOk;
    link_ok = status_ != io::BusStatus::kTimeout;
    return tx_;
  }
  void write(const cia402::RxArray& rx) override { status_ = bus_.exchange(rx, tx_); }

 private:
  io::DriveBusParams params_;
  io::UdpDriveBus bus_;
  cia402::TxArray tx_{};
  io::BusStatus status_ = io::BusStatus::kTimeout;
};

/// camera.source: natnet — a NatNet client (Motive, dartcatch-sim). configure() does the
/// handshake; activate() starts the receiver thread, which converts each frame to the robot
/// frame and the engine clock, queues it and wakes the tracking thread.
class NatNetCameras final : public CameraSource {
 public:
  NatNetCameras(const io::natnet::NatNetParams& params, const RtRequest& rt, std::int64_t epoch_ns)
      : natnet_(params), epoch_ns_(epoch_ns), rt_(rt) {}
  ~NatNetCameras() override { deactivate(); }

  [[nodiscard]] std::string describe() const override {
    const io::natnet::NatNetParams& p = natnet_.params();
    return "cameras " + p.server_address + ":" + std::to_string(p.command_port) + " (" +
           (p.transport == io::natnet::Transport::kMulticast ? "multicast " + p.multicast_group
                                                             : std::string("unicast")) +
           ")";
  }

  void configure() override {
    if (natnet_.connect() != io::natnet::ConnectStatus::kConnected) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "no NatNet camera server answered at %s:%u within %.1f s (is Motive / "
                    "dartcatch-sim running and streaming?)",
                    natnet_.params().server_address.c_str(),
                    static_cast<unsigned>(natnet_.params().command_port),
                    natnet_.params().connect_timeout);
      throw std::runtime_error(text);
    }
  }
  void activate() override {
    if (receiver_.joinable()) return;
    stop_ = false;
    receiver_ = std::thread([this] { receive_loop(); });
  }
  void deactivate() override {
    stop_ = true;
    if (receiver_.joinable()) receiver_.join();
  }

  [[nodiscard]] bool poll_frame(CameraFrame& out, std::int64_t& handed_ns) override {
    if (!frames_.pop(out)) return false;
    handed_ns = out.arrival_time_ns + epoch_ns_;
    return true;
  }
  [[nodiscard]] bool link_ok() const override { return camera_ok_.load(); }
  [[nodiscard]] std::uint64_t frames_dropped() const override {
    return dropped_.load(std::memory_order_relaxed);
  }

 private:
  /// The receiver thread: blocks in the client's poll (≤ 20 ms, then the keep-alive and echo
  /// timers and the stop flag), converts each frame to the robot frame and the engine clock.
  void receive_loop() {
    const RtReport rt = apply_rt_request(rt_);
    if (rt.all_granted()) {
      spdlog::debug("NatNet receiver thread: {}", rt.summary());
    } else {
      spdlog::warn("NatNet receiver thread: not every real-time grant: {}", rt.summary());
    }
    auto frame = std::make_unique<io::natnet::Frame>();
    io::natnet::FrameTime t;
    const auto stream_timeout_ns = static_cast<std::int64_t>(natnet_.params().stream_timeout * 1e9);
    std::int64_t last_frame_ns = monotonic_ns();
    while (!stop_.load()) {
      const io::natnet::PollStatus s = natnet_.poll(std::chrono::milliseconds(20), *frame, t);
      const std::int64_t now = monotonic_ns();
      if (s == io::natnet::PollStatus::kFrame) {
        last_frame_ns = now;
        (void)io::natnet::to_camera_frame(*frame, t, natnet_.params().coordinates, slot_);
        slot_.capture_time_ns -= epoch_ns_;
        slot_.arrival_time_ns -= epoch_ns_;
        if (frames_.push(slot_)) {
          frame_handed();  // the tracking thread runs now, not at its next poll
        } else {
          dropped_.fetch_add(1, std::memory_order_relaxed);
        }
      } else if (s == io::natnet::PollStatus::kReconnectNeeded) {
        // The server changed its bitstream version mid-stream (docs/natnet.md): no frame is
        // believed until a fresh handshake. The stream counts as lost meanwhile, so an armed
        // engine stops on its camera watchdog; connect() blocks this thread only.
        camera_ok_.store(false);
        spdlog::warn("NatNet: the server changed its bitstream version mid-stream; reconnecting");
        (void)natnet_.connect();  // logs the outcome
        continue;
      }
      camera_ok_.store(now - last_frame_ns < stream_timeout_ns);
    }
  }

  io::natnet::NatNetClient natnet_;
  std::int64_t epoch_ns_;
  RtRequest rt_;
  SpscRing<CameraFrame, 64> frames_;       ///< receiver → tracking thread
  CameraFrame slot_;                       ///< receiver thread
  std::atomic<std::uint64_t> dropped_{0};  ///< receiver thread: ring full
  std::atomic<bool> camera_ok_{true};
  std::atomic<bool> stop_{false};
  std::thread receiver_;
};

io::natnet::NatNetParams natnet_params(const config::Config& c, const RobotEngineOptions& o) {
  io::natnet::NatNetParams p = c.natnet;
  if (!o.camera_server.empty()) {
    parse_endpoint(o.camera_server, "camera server", p.server_address, p.command_port);
    p.transport = io::natnet::Transport::kUnicast;
    if (!o.camera_multicast.empty()) {
      try {
        (void)io::parse_ipv4_multicast(o.camera_multicast);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("camera multicast group: ") + e.what());
      }
      p.transport = io::natnet::Transport::kMulticast;
      p.multicast_group = o.camera_multicast;
    } else {
      p.data_port = 0;  // unicast: the frames come back to the command socket's peer
    }
  }
  return p;
}

io::DriveBusParams udp_bus_params(const config::Config& c, const RobotEngineOptions& o) {
  io::DriveBusParams p = c.drive_bus;
  p.backend = io::DriveBusBackend::kUdp;
  p.reply_wait = 0.0;  // paced by the clock: never wait for the peer inside a cycle
  if (!o.drive_peer.empty()) parse_endpoint(o.drive_peer, "drive peer", p.peer_host, p.peer_port);
  return p;
}

}  // namespace

EngineHardware make_robot_hardware(const config::Config& config,
                                   const RobotEngineOptions& options) {
  // Parameters first (std::invalid_argument names a bad endpoint before a socket is opened).
  const io::natnet::NatNetParams np = natnet_params(config, options);
  const io::DriveBusParams bp = udp_bus_params(config, options);
  auto clock = std::make_unique<MonotonicClock>();
  EngineHardware hw;
  hw.simulated = false;
  hw.cameras = std::make_unique<NatNetCameras>(
      np, config.realtime.tracking.request("dc-cameras", false, 0), clock->epoch_ns());
  hw.drives = std::make_unique<UdpDrives>(bp);
  hw.clock = std::move(clock);
  hw.drives->configure();
  hw.cameras->configure();
  return hw;
}

}  // namespace dartcatch::runtime

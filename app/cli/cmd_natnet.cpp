// `dartcatch-cli natnet-dump --server HOST[:PORT] [--multicast GROUP] --frames N --json -`:
// connects to a NatNet server (Motive, or the simulator's virtual cameras) as a client and
// prints one JSON object per decoded frame (docs/natnet.md). Exit status: 0 all frames
// received, 2 bad arguments, 3 no server answered, 4 the stream stopped, 5 the server changed
// its bitstream version mid-stream (run again: a fresh connect), 1 other errors.

#include <arpa/inet.h>
#include <netdb.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "cli/commands.hpp"
#include "cli/json_output.hpp"
#include "config/config.hpp"
#include "io/endpoint.hpp"
#include "io/natnet/client.hpp"

namespace dartcatch::cli {
namespace {

using io::natnet::Frame;
using io::natnet::FrameTime;

struct DumpOptions {
  std::string server;
  std::string multicast;
  std::string local;
  std::string json = "-";
  int data_port = 0;
  int frames = 10;
  double timeout = 0;
};

[[noreturn]] void fail(int code, const std::string& message) {
  std::cerr << "natnet-dump: " << message << "\n";
  throw CLI::RuntimeError(code);
}

/// HOST[:PORT] → IPv4 text and port; HOST may be a name (resolved to IPv4 here).
void parse_server(const std::string& text, std::string& ip, std::uint16_t& port) {
  io::Endpoint e;
  try {
    e = io::split_host_port(text, port);
  } catch (const std::invalid_argument& x) {
    fail(2, std::string("--server: ") + x.what());
  }
  port = e.port;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  if (getaddrinfo(e.host.c_str(), nullptr, &hints, &res) != 0 || res == nullptr) {
    fail(2, "--server '" + text + "': '" + e.host + "' is not an IPv4 address or known host name");
  }
  char buf[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr, buf, sizeof(buf));
  freeaddrinfo(res);
  ip = buf;
}

/// 9 significant digits: a float's every digit, a time stamp to the nanosecond (NaN: null).
Json num(double v) { return json_number(v, 9); }

/// The same number in an error message.
std::string num_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

std::string version_text(io::natnet::Version v) {
  return std::to_string(v.major) + "." + std::to_string(v.minor);
}

void print_frame(std::ostream& out, const Frame& f, const FrameTime& t) {
  const auto& x = f.suffix;
  char tc[32];
  std::snprintf(tc, sizeof(tc), "%02u:%02u:%02u:%02u", (x.timecode >> 24) & 0xFFu,
                (x.timecode >> 16) & 0xFFu, (x.timecode >> 8) & 0xFFu, x.timecode & 0xFFu);
  Json j;
  j["frame"] = f.frame_number;
  j["bitstream"] = version_text(f.version);
  j["timestamp"] = num(x.timestamp);
  j["timecode"] = tc;
  j["params"] = x.params;
  j["ticks"] = {{"mid_exposure", x.mid_exposure_ticks},
                {"data_received", x.data_received_ticks},
                {"transmit", x.transmit_ticks}};
  if (f.version.at_least(4, 1)) {
    j["precision_timestamp"] = {{"seconds", x.precision_seconds},
                                {"fraction", x.precision_fraction}};
  }
  const auto& l = t.latency;
  j["latency_ms"] = {{"system", l.has_system ? num(1e3 * l.system) : Json(nullptr)},
                     {"software", num(1e3 * l.software)},
                     {"transit", l.has_transit ? num(1e3 * l.transit) : Json(nullptr)},
                     {"total", num(1e3 * l.total)}};
  j["capture_time_ns"] = t.capture_ns;
  j["arrival_time_ns"] = t.arrival_ns;
  j["clock_synchronised"] = t.synchronised;
  auto xyz = [](const auto& p) { return Json{num(p[0]), num(p[1]), num(p[2])}; };
  Json markers = Json::array();
  for (int i = 0; i < f.labeled_count; ++i) {
    const io::natnet::Marker& m = f.labeled_markers[static_cast<std::size_t>(i)];
    Json mj;
    mj["id"] = m.id;
    mj["model"] = m.model_id();
    mj["member"] = m.member_id();
    mj["position"] = xyz(m.position);
    mj["size"] = num(m.size);
    mj["residual"] = num(m.residual);
    mj["params"] = m.params;
    markers.push_back(std::move(mj));
  }
  j["markers"] = std::move(markers);
  Json legacy = Json::array();
  for (int i = 0; i < f.legacy_count; ++i) {
    legacy.push_back(xyz(f.legacy_markers[static_cast<std::size_t>(i)]));
  }
  j["legacy_markers"] = std::move(legacy);
  Json bodies = Json::array();
  for (int i = 0; i < f.rigid_body_count; ++i) {
    const auto& b = f.rigid_bodies[static_cast<std::size_t>(i)];
    Json bj;
    bj["id"] = b.id;
    bj["position"] = xyz(b.position);
    bj["rotation"] = {num(b.rotation[0]), num(b.rotation[1]), num(b.rotation[2]),
                      num(b.rotation[3])};
    bj["mean_error"] = num(b.mean_error);
    bj["params"] = b.params;
    bodies.push_back(std::move(bj));
  }
  j["rigid_bodies"] = std::move(bodies);
  print_json_line(out, j);
}

void print_stats(const io::natnet::ClientStats& s) {
  std::cerr << "natnet-dump: " << s.frames << " frames of " << s.datagrams << " datagrams";
  auto count = [](std::uint64_t n, const char* what) {
    if (n > 0) std::cerr << ", " << n << " " << what;
  };
  count(s.foreign_host, "from other hosts ignored");
  count(s.foreign_port, "from other ports of the server ignored");
  count(s.unsolicited_replies, "unsolicited replies ignored");
  count(s.not_connected, "frames while not connected");
  count(s.stale_frames, "stale");
  count(s.inconsistent_frames, "with frame number and time stamp disagreeing (dropped)");
  count(s.frame_restarts, "restarts of the server's frame numbers");
  count(s.missed_frames, "frame numbers missed");
  count(s.version_changes, "bitstream version changes refused");
  for (std::size_t i = 1; i < io::natnet::kDecodeStatusCount; ++i) {
    if (s.decode.count[i] > 0) {
      std::cerr << ", " << s.decode.count[i] << " dropped ("
                << io::natnet::to_string(static_cast<io::natnet::DecodeStatus>(i)) << ")";
    }
  }
  std::cerr << "\n";
}

void run_dump(const DumpOptions& opt, const GlobalOptions& global) {
  io::natnet::NatNetParams p = config::load_config(global.config_dir).natnet;
  parse_server(opt.server, p.server_address, p.command_port);
  if (!opt.multicast.empty()) {
    if (!io::is_ipv4_multicast(opt.multicast)) {
      fail(2, "--multicast '" + opt.multicast + "' is not an IPv4 multicast group (224.0.0.0/4)");
    }
    p.transport = io::natnet::Transport::kMulticast;
    p.multicast_group = opt.multicast;
  } else {
    p.transport = io::natnet::Transport::kUnicast;
  }
  if (!opt.local.empty()) {
    try {
      (void)io::parse_ipv4(opt.local);
    } catch (const std::invalid_argument& x) {
      fail(2, std::string("--local: ") + x.what());
    }
    p.local_address = opt.local;
  }
  if (opt.data_port > 0) p.data_port = static_cast<std::uint16_t>(opt.data_port);
  if (opt.timeout > 0) p.connect_timeout = opt.timeout;
  const double frame_timeout = opt.timeout > 0 ? opt.timeout : p.stream_timeout;

  std::ofstream file;
  std::ostream* out = &std::cout;
  if (opt.json != "-") {
    file.open(opt.json);
    if (!file) fail(1, "cannot write '" + opt.json + "'");
    out = &file;
  }

  std::unique_ptr<io::natnet::NatNetClient> client;
  try {
    client = std::make_unique<io::natnet::NatNetClient>(p);
  } catch (const std::runtime_error& e) {
    fail(1, e.what());
  }
  const std::string where = p.server_address + ":" + std::to_string(p.command_port);
  switch (client->connect()) {
    case io::natnet::ConnectStatus::kConnected:
      break;
    case io::natnet::ConnectStatus::kTimeout:
      fail(3, "no NatNet server answered at " + where + " within " + num_text(p.connect_timeout) +
                  " s (is Motive running with streaming enabled, is the address right, does a "
                  "firewall block UDP " +
                  std::to_string(p.command_port) + "/" + std::to_string(p.data_port) + "?)");
    case io::natnet::ConnectStatus::kSocketError:
      fail(1, "socket error while connecting to " + where + ": " +
                  std::strerror(client->stats().last_errno));
  }
  const auto& info = client->server_info();
  std::cerr << "natnet-dump: connected to " << info.name() << " "
            << static_cast<int>(info.application_version.major) << "."
            << static_cast<int>(info.application_version.minor) << " at " << where << ", bitstream "
            << version_text(client->bitstream()) << ", "
            << (p.transport == io::natnet::Transport::kMulticast ? "multicast " + p.multicast_group
                                                                 : std::string("unicast"))
            << "\n";

  auto frame = std::make_unique<Frame>();
  FrameTime t;
  const auto timeout = std::chrono::nanoseconds(static_cast<std::int64_t>(frame_timeout * 1e9));
  for (int n = 0; n < opt.frames;) {
    switch (client->poll(timeout, *frame, t)) {
      case io::natnet::PollStatus::kFrame:
        print_frame(*out, *frame, t);
        ++n;
        break;
      case io::natnet::PollStatus::kTimeout:
        print_stats(client->stats());
        fail(4, "no frame within " + num_text(frame_timeout) + " s after " + std::to_string(n) +
                    " of " + std::to_string(opt.frames) + " frames");
      case io::natnet::PollStatus::kSocketError:
        fail(1, std::string("socket error: ") + std::strerror(client->stats().last_errno));
      case io::natnet::PollStatus::kReconnectNeeded:
        print_stats(client->stats());
        fail(5, "the server changed its bitstream version mid-stream (was " +
                    version_text(client->bitstream()) + ") after " + std::to_string(n) +
                    " frames; run again to connect afresh");
    }
  }
  out->flush();
  print_stats(client->stats());
}

}  // namespace

void register_natnet_commands(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<DumpOptions>();
  CLI::App* cmd = app.add_subcommand(
      "natnet-dump",
      "Connect to a NatNet server (Motive) and print one JSON object per frame: frame number, "
      "timestamp, tick stamps, latency and every marker (id, position, size, residual, flags)");
  cmd->add_option("--server", opt->server, "server HOST[:PORT] (port default: natnet.yaml)")
      ->required();
  cmd->add_option("--multicast", opt->multicast,
                  "receive frames from this multicast GROUP (default: unicast)");
  cmd->add_option("--data-port", opt->data_port, "data port (default: natnet.yaml)")
      ->check(CLI::Range(1, 65535));
  cmd->add_option("--local", opt->local, "local interface IPv4 (default: natnet.yaml)");
  cmd->add_option("--frames", opt->frames, "number of frames to print")
      ->check(CLI::Range(1, 100'000'000))
      ->capture_default_str();
  cmd->add_option("--json", opt->json, "output file, '-' = stdout")->capture_default_str();
  cmd->add_option("--timeout", opt->timeout,
                  "connect and per-frame timeout [s] (default: natnet.yaml timeouts)")
      ->check(CLI::Range(0.01, 600.0));
  cmd->callback([opt, &global] { run_dump(*opt, global); });
}

}  // namespace dartcatch::cli

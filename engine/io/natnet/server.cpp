#include "io/natnet/server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string_view>

#include "io/natnet/codec.hpp"

namespace dartcatch::io::natnet {
namespace {

constexpr std::size_t kReplyBuffer = 512;

[[noreturn]] void throw_errno(const std::string& what) {
  throw std::runtime_error("NatNet server: " + what + ": " + std::strerror(errno));
}

std::uint32_t parse_ip(const std::string& s, const char* what) {
  in_addr a{};
  if (inet_pton(AF_INET, s.c_str(), &a) != 1) {
    throw std::runtime_error(std::string("NatNet server: ") + what + " '" + s +
                             "' is not an IPv4 address");
  }
  return a.s_addr;
}

int open_socket(std::uint32_t ip, std::uint16_t port, const char* what) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw_errno(std::string("cannot open the ") + what + " socket");
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = ip;
  sa.sin_port = htons(port);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof(sa)) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    char text[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &sa.sin_addr, text, sizeof(text));
    throw_errno(std::string("cannot bind the ") + what + " socket to " + text + ":" +
                std::to_string(port));
  }
  return fd;
}

std::uint16_t bound_port(int fd) {
  sockaddr_in sa{};
  socklen_t len = sizeof(sa);
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len) != 0) return 0;
  return ntohs(sa.sin_port);
}

Version parse_version_choice(const ConfigNode& node, std::string_view key) {
  const std::string v = node.choice(key, {"3.0", "3.1", "4.0", "4.1"});
  return Version{static_cast<std::uint8_t>(v[0] - '0'), static_cast<std::uint8_t>(v[2] - '0'), 0,
                 0};
}

/// "Bitstream,M.m" → version (false if not such a request or not supported).
bool parse_bitstream_request(std::string_view text, Version& v) {
  constexpr std::string_view kPrefix = "Bitstream,";
  if (text.substr(0, kPrefix.size()) != kPrefix) return false;
  text.remove_prefix(kPrefix.size());
  if (text.size() < 3 || text[0] < '0' || text[0] > '9' || text[1] != '.' || text[2] < '0' ||
      text[2] > '9') {
    return false;
  }
  v = Version{static_cast<std::uint8_t>(text[0] - '0'), static_cast<std::uint8_t>(text[2] - '0'), 0,
              0};
  return is_supported(v);
}

}  // namespace

NatNetServerParams parse_natnet_server_params(const ConfigNode& node) {
  NatNetServerParams p;
  p.address = node.text("address");
  in_addr a{};
  if (inet_pton(AF_INET, p.address.c_str(), &a) != 1) {
    throw node.error("address", "'" + p.address + "' is not an IPv4 address (a.b.c.d)");
  }
  p.command_port = static_cast<std::uint16_t>(node.integer("command_port", 0, 65535));
  p.transport = node.choice("transport", {"unicast", "multicast"}) == "unicast"
                    ? Transport::kUnicast
                    : Transport::kMulticast;
  p.multicast_group = node.text("multicast_group");
  if (inet_pton(AF_INET, p.multicast_group.c_str(), &a) != 1 || (ntohl(a.s_addr) >> 28) != 0xE) {
    throw node.error("multicast_group", "'" + p.multicast_group +
                                            "' is not a multicast address (224.0.0.0 … "
                                            "239.255.255.255)");
  }
  p.data_port = static_cast<std::uint16_t>(node.integer("data_port", 1, 65535));
  p.bitstream = parse_version_choice(node, "bitstream");
  p.allow_bitstream_change = node.boolean("allow_bitstream_change");
  p.clock_frequency =
      static_cast<std::uint64_t>(node.integer("clock_frequency", 1000, 10'000'000'000L));
  p.tick_offset_ns =
      static_cast<std::int64_t>(std::llround(1e9 * node.number("tick_offset", 0.0, 1e6, "s")));
  p.software_latency = node.number("software_latency", 0.0, 0.1, "s");
  p.client_timeout = node.number("client_timeout", 0.1, 3600.0, "s");
  p.marker_size = node.number("marker_size", 1e-4, 0.1, "m");
  node.reject_unknown_keys();
  return p;
}

NatNetServer::NatNetServer(const NatNetServerParams& params, const CoordinateMapping& mapping)
    : params_(params),
      mapping_(mapping),
      version_(params.bitstream),
      rx_(new std::uint8_t[kMaxDatagram + 1]),
      tx_(new std::uint8_t[kReplyBuffer]),
      frame_tx_(new std::uint8_t[kMaxDatagram]),
      scratch_(new Frame) {
  if (!is_supported(version_)) throw std::runtime_error("NatNet server: unsupported bitstream");
  if (!(params_.clock_frequency > 0)) throw std::runtime_error("NatNet server: clock_frequency 0");
  const std::uint32_t ip = parse_ip(params_.address, "address");
  group_ip_ = parse_ip(params_.multicast_group, "multicast group");
  command_fd_ = open_socket(ip, params_.command_port, "command");
  try {
    data_fd_ = open_socket(ip, 0, "data");
  } catch (...) {
    ::close(command_fd_);
    throw;
  }
  in_addr iface{};
  iface.s_addr = ip;
  (void)::setsockopt(data_fd_, IPPROTO_IP, IP_MULTICAST_IF, &iface, sizeof(iface));
  const unsigned char loop = 1;
  (void)::setsockopt(data_fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof(loop));
  command_port_ = bound_port(command_fd_);
  local_data_port_ = bound_port(data_fd_);
}

NatNetServer::~NatNetServer() {
  if (command_fd_ >= 0) ::close(command_fd_);
  if (data_fd_ >= 0) ::close(data_fd_);
}

std::uint64_t NatNetServer::ticks_at(std::int64_t ns) const {
  const long double t = static_cast<long double>(ns + params_.tick_offset_ns);
  if (t <= 0) return 0;
  return static_cast<std::uint64_t>(
      std::llround(t * static_cast<long double>(params_.clock_frequency) / 1e9L));
}

std::int64_t NatNetServer::ticks_to_ns(std::uint64_t ticks) const {
  return static_cast<std::int64_t>(
             std::llround(static_cast<long double>(ticks) * 1e9L /
                          static_cast<long double>(params_.clock_frequency))) -
         params_.tick_offset_ns;
}

int NatNetServer::client_count() const {
  int n = 0;
  for (const Client& c : clients_) n += c.used ? 1 : 0;
  return n;
}

void NatNetServer::client_address(int i, std::uint32_t* ip, std::uint16_t* port) const {
  int k = 0;
  for (const Client& c : clients_) {
    if (!c.used) continue;
    if (k++ == i) {
      *ip = c.ip;
      *port = ntohs(c.port);
      return;
    }
  }
  *ip = 0;
  *port = 0;
}

Version NatNetServer::client_version(int i) const {
  int k = 0;
  for (const Client& c : clients_) {
    if (c.used && k++ == i) return c.version;
  }
  return Version{};
}

NatNetServer::Client* NatNetServer::find(std::uint32_t ip, std::uint16_t port) {
  for (Client& c : clients_) {
    if (c.used && c.ip == ip && c.port == port) return &c;
  }
  return nullptr;
}

bool NatNetServer::send(int fd, std::uint32_t ip, std::uint16_t port, const std::uint8_t* data,
                        std::size_t n) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = ip;
  to.sin_port = port;
  const ssize_t sent =
      ::sendto(fd, data, n, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
  if (sent != static_cast<ssize_t>(n)) {
    ++stats_.send_errors;
    return false;
  }
  ++stats_.datagrams_sent;
  return true;
}

void NatNetServer::reply(std::uint32_t ip, std::uint16_t port, std::size_t n) {
  if (n > 0) (void)send(command_fd_, ip, port, tx_.get(), n);
}

int NatNetServer::poll_commands(std::int64_t now_ns, int budget) {
  int handled = 0;
  for (; handled < budget; ++handled) {
    sockaddr_in from{};
    socklen_t len = sizeof(from);
    const ssize_t n = ::recvfrom(command_fd_, rx_.get(), kMaxDatagram + 1, MSG_DONTWAIT,
                                 reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) break;  // EAGAIN: nothing pending (or an error: try again next call)
    ++stats_.datagrams;
    handle(static_cast<std::size_t>(n), from.sin_addr.s_addr, from.sin_port, now_ns);
  }
  const auto timeout = static_cast<std::int64_t>(params_.client_timeout * 1e9);
  for (Client& c : clients_) {
    if (c.used && now_ns - c.last_heard_ns > timeout) {
      c.used = false;
      ++stats_.clients_timed_out;
    }
  }
  return handled;
}

void NatNetServer::handle(std::size_t n, std::uint32_t ip, std::uint16_t port,
                          std::int64_t now_ns) {
  const std::span<const std::uint8_t> d(rx_.get(), n);
  const std::span<std::uint8_t> tx(tx_.get(), kReplyBuffer);
  Header h;
  std::span<const std::uint8_t> payload;
  if (decode_header(d, h, payload) != DecodeStatus::kOk) {
    ++stats_.malformed;
    return;
  }
  Client* client = find(ip, port);
  if (client != nullptr) client->last_heard_ns = now_ns;
  switch (h.id) {
    case MessageId::kConnect: {
      ++stats_.connects;
      if (!params_.answer_connect) return;
      ConnectRequest req;
      if (decode_connect(d, req) != DecodeStatus::kOk) {
        ++stats_.malformed;
        return;
      }
      if (client == nullptr) {
        for (Client& c : clients_) {
          if (!c.used) {
            c = Client{true, ip, port, version_, now_ns};
            client = &c;
            break;
          }
        }
      }
      if (client == nullptr) {
        ++stats_.clients_refused;
        return;
      }
      const Version asked{req.requested.major, req.requested.minor, 0, 0};
      if (params_.allow_bitstream_change && params_.use_connect_version && is_supported(asked)) {
        client->version = asked;
      }
      ServerInfo info;
      std::memcpy(info.application_name.data(), "Motive", 7);
      info.application_version = {3, 1, 0, 0};
      info.natnet_version = params_.transport == Transport::kMulticast ? version_ : client->version;
      info.clock_frequency = params_.clock_frequency;
      info.data_port = params_.data_port;
      info.multicast = params_.transport == Transport::kMulticast;
      std::memcpy(info.multicast_group.data(), &group_ip_, 4);
      reply(ip, port, encode_server_info(info, tx));
      return;
    }
    case MessageId::kKeepAlive:
      ++stats_.keepalives;
      return;
    case MessageId::kDisconnect:
      ++stats_.disconnects;
      if (client != nullptr) client->used = false;
      return;
    case MessageId::kEchoRequest: {
      std::uint64_t t = 0;
      if (decode_echo_request(d, t) != DecodeStatus::kOk) {
        ++stats_.malformed;
        return;
      }
      ++stats_.echoes;
      reply(ip, port, encode_echo_response({t, ticks_at(now_ns)}, tx));
      return;
    }
    case MessageId::kRequest: {
      ++stats_.requests;
      const auto* text = reinterpret_cast<const char*>(payload.data());
      const std::string_view request(text, strnlen(text, payload.size()));
      Version v;
      if (params_.allow_bitstream_change && parse_bitstream_request(request, v)) {
        if (params_.transport == Transport::kMulticast) {
          version_ = v;
        } else if (client != nullptr) {
          client->version = v;
        }
        char answer[32];
        std::snprintf(answer, sizeof(answer), "Bitstream,%d.%d", v.major, v.minor);
        reply(ip, port, encode_response_text(answer, tx));
      } else {
        reply(ip, port, encode_string_message(MessageId::kUnrecognizedRequest, "", tx));
      }
      return;
    }
    default:
      return;
  }
}

int NatNetServer::publish(const Frame& frame) {
  const std::span<std::uint8_t> out(frame_tx_.get(), kMaxDatagram);
  int sent = 0;
  if (params_.transport == Transport::kMulticast) {
    const std::size_t n = encode_frame(frame, version_, out);
    if (n == 0) {
      ++stats_.encode_errors;
      return 0;
    }
    sent += send(data_fd_, group_ip_, htons(params_.data_port), frame_tx_.get(), n) ? 1 : 0;
  } else {
    for (const Client& c : clients_) {
      if (!c.used) continue;
      const std::size_t n = encode_frame(frame, c.version, out);
      if (n == 0) {
        ++stats_.encode_errors;
        continue;
      }
      sent += send(command_fd_, c.ip, c.port, frame_tx_.get(), n) ? 1 : 0;
    }
  }
  if (sent > 0) ++stats_.frames_published;
  return sent;
}

void NatNetServer::to_natnet_frame(const CameraFrame& in, std::int64_t transmit_ns,
                                   Frame& f) const {
  f.clear();
  f.frame_number = static_cast<std::int32_t>(in.frame_number);
  const Matrix3 Rt = mapping_.rotation.transpose();
  const double inv_scale = 1.0 / mapping_.scale;
  f.labeled_count = std::min(in.count, kMaxLabeledMarkers);
  for (int i = 0; i < f.labeled_count; ++i) {
    const RawMarker& r = in.markers[static_cast<std::size_t>(i)];
    Marker& m = f.labeled_markers[static_cast<std::size_t>(i)];
    const Vec3 p = inv_scale * (Rt * (r.position - mapping_.offset));
    m.position = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
    m.id = r.has(kMarkerHasId) ? r.id : i + 1;  // point-cloud ids (model 0)
    m.size = static_cast<float>(inv_scale * (r.has(kMarkerHasSize) ? r.size : params_.marker_size));
    m.residual = static_cast<float>(r.has(kMarkerHasResidual) ? inv_scale * r.residual : 0.0);
    m.params = static_cast<std::int16_t>(kMarkerPointCloudSolved | kMarkerUnlabeled |
                                         (r.has(dartcatch::kMarkerOccluded) ? kMarkerOccluded : 0));
  }
  const std::int64_t capture = in.capture_time_ns;
  FrameSuffix& x = f.suffix;
  x.timestamp = 1e-9 * static_cast<double>(capture);
  x.mid_exposure_ticks = ticks_at(capture);
  x.transmit_ticks = ticks_at(transmit_ns);
  const auto software = static_cast<std::int64_t>(std::llround(params_.software_latency * 1e9));
  x.data_received_ticks = ticks_at(std::max(capture, transmit_ns - software));
  if (capture >= 0) {
    x.precision_seconds = static_cast<std::uint32_t>(capture / 1'000'000'000);
    const std::int64_t frac_ns = capture % 1'000'000'000;
    x.precision_fraction =
        static_cast<std::uint32_t>((static_cast<std::uint64_t>(frac_ns) << 32) / 1'000'000'000u);
  }
}

int NatNetServer::publish(const CameraFrame& frame, std::int64_t transmit_ns) {
  to_natnet_frame(frame, transmit_ns, *scratch_);
  return publish(*scratch_);
}

int NatNetServer::send_to_clients(std::span<const std::uint8_t> bytes) {
  int sent = 0;
  for (const Client& c : clients_) {
    if (c.used) sent += send(command_fd_, c.ip, c.port, bytes.data(), bytes.size()) ? 1 : 0;
  }
  return sent;
}

}  // namespace dartcatch::io::natnet

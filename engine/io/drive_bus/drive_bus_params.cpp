#include "io/drive_bus/drive_bus_params.hpp"

#include <stdexcept>

#include "io/endpoint.hpp"

namespace dartcatch::io {

DriveBusParams parse_drive_bus_params(const ConfigNode& node) {
  DriveBusParams p;
  p.backend = node.choice("backend", {"in_process", "udp"}) == "udp" ? DriveBusBackend::kUdp
                                                                     : DriveBusBackend::kInProcess;
  const auto host = [&](const char* key) {
    std::string s = node.text(key);
    try {
      (void)parse_ipv4(s);
    } catch (const std::invalid_argument& e) {
      throw node.error(key, e.what());
    }
    return s;
  };
  p.peer_host = host("peer_host");
  p.peer_port = static_cast<std::uint16_t>(node.integer("peer_port", 1, 65535));
  p.local_host = host("local_host");
  p.local_port = static_cast<std::uint16_t>(node.integer("local_port", 0, 65535));
  p.timeout_cycles = static_cast<int>(node.integer("timeout_cycles", 1, 100000));
  p.reply_wait = node.number("reply_wait", 0.0, 1.0, "s");
  p.session_timeout = node.number("session_timeout", 0.001, 10.0, "s");
  p.sequence_window = static_cast<std::uint32_t>(node.integer("sequence_window", 1, 1 << 30));
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::io

#include "io/endpoint.hpp"

#include <arpa/inet.h>

#include <charconv>
#include <stdexcept>

namespace dartcatch::io {
namespace {

std::string quoted(std::string_view s) {
  std::string q(1, '\'');  // appended, not operator+: GCC 12 warns falsely (-Wrestrict) there
  q.append(s);
  q += '\'';
  return q;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

}  // namespace

std::uint32_t parse_ipv4(std::string_view text) {
  in_addr a{};
  if (inet_pton(AF_INET, std::string(text).c_str(), &a) != 1) {  // glibc: exactly a.b.c.d
    std::string why = quoted(text) + " is not an IPv4 address (a.b.c.d, e.g. 127.0.0.1)";
    const bool letters = text.find_first_not_of("0123456789. ") != std::string_view::npos;
    if (letters) why += ": host names are not resolved, give the address";
    throw std::invalid_argument(why);
  }
  return a.s_addr;
}

std::uint32_t parse_ipv4_multicast(std::string_view text) {
  const std::uint32_t a = parse_ipv4(text);
  if ((ntohl(a) >> 28) != 0xEu) {
    throw std::invalid_argument(quoted(text) +
                                " is not an IPv4 multicast group (224.0.0.0 … 239.255.255.255)");
  }
  return a;
}

bool is_ipv4_multicast(std::string_view text) noexcept {
  try {
    (void)parse_ipv4_multicast(text);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

Endpoint split_host_port(std::string_view text, std::uint16_t default_port) {
  const std::string_view t = trimmed(text);
  if (t.empty()) {
    throw std::invalid_argument(
        "empty: give HOST or HOST:PORT (e.g. 127.0.0.1:" + std::to_string(default_port) + ")");
  }
  Endpoint e;
  std::string_view host = t;
  e.port = default_port;
  if (const std::size_t colon = t.rfind(':'); colon != std::string_view::npos) {
    host = t.substr(0, colon);
    const std::string_view p = t.substr(colon + 1);
    unsigned v = 0;
    const auto [end, ec] = std::from_chars(p.data(), p.data() + p.size(), v);
    if (p.empty() || ec != std::errc{} || end != p.data() + p.size() || v < 1 || v > 65535) {
      throw std::invalid_argument("port " + quoted(p) + " in " + quoted(t) + " is not in 1–65535");
    }
    e.port = static_cast<std::uint16_t>(v);
    if (host.empty()) throw std::invalid_argument(quoted(t) + ": the host before ':' is missing");
  }
  e.host = std::string(host);
  return e;
}

Endpoint parse_endpoint(std::string_view text, std::uint16_t default_port) {
  Endpoint e = split_host_port(text, default_port);
  (void)parse_ipv4(e.host);
  return e;
}

}  // namespace dartcatch::io

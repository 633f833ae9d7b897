#include "io/drive_bus/wire.hpp"

#include <cmath>

#include "io/natnet/byte_io.hpp"

namespace dartcatch::io {

using natnet::ByteReader;
using natnet::ByteWriter;

const char* to_string(WireStatus s) {
  switch (s) {
    case WireStatus::kOk:
      return "ok";
    case WireStatus::kWrongSize:
      return "wrong size";
    case WireStatus::kBadMagic:
      return "bad magic";
    case WireStatus::kBadVersion:
      return "unsupported version";
    case WireStatus::kBadKind:
      return "wrong kind";
    case WireStatus::kBadAxisCount:
      return "wrong axis count";
    case WireStatus::kBadValue:
      return "bad value";
  }
  return "?";
}

namespace {

void write_header(ByteWriter& w, BusKind kind, const BusHeader& h) {
  w.write<std::uint32_t>(kBusMagic);
  w.write<std::uint16_t>(kBusVersion);
  w.write<std::uint8_t>(static_cast<std::uint8_t>(kind));
  w.write<std::uint8_t>(cia402::kAxes);
  w.write<std::uint64_t>(h.session);
  w.write<std::uint32_t>(h.sequence);
  w.write<std::uint32_t>(h.ack);
  w.write<std::uint64_t>(h.cycle);
}

WireStatus read_header(ByteReader& r, std::size_t size, std::size_t expected, BusKind kind,
                       BusHeader& h) {
  if (size != expected) return WireStatus::kWrongSize;
  if (r.read<std::uint32_t>() != kBusMagic) return WireStatus::kBadMagic;
  if (r.read<std::uint16_t>() != kBusVersion) return WireStatus::kBadVersion;
  if (r.read<std::uint8_t>() != static_cast<std::uint8_t>(kind)) return WireStatus::kBadKind;
  if (r.read<std::uint8_t>() != cia402::kAxes) return WireStatus::kBadAxisCount;
  h.kind = kind;
  h.session = r.read<std::uint64_t>();
  if (h.session == 0) return WireStatus::kBadValue;  // no engine opens session 0
  h.sequence = r.read<std::uint32_t>();
  h.ack = r.read<std::uint32_t>();
  h.cycle = r.read<std::uint64_t>();
  return WireStatus::kOk;
}

}  // namespace

std::size_t encode_command(const BusHeader& header, const cia402::RxArray& rx,
                           std::span<std::uint8_t> out) {
  if (out.size() < kCommandSize) return 0;
  ByteWriter w(out);
  write_header(w, BusKind::kCommand, header);
  for (const cia402::RxPdo& p : rx) {
    w.write<std::uint16_t>(p.controlword);
    w.write<std::int8_t>(p.mode);
    w.write<std::uint8_t>(0);
    w.write<double>(p.target_torque);
  }
  return w.ok() ? w.size() : 0;
}

std::size_t encode_feedback(const BusHeader& header, const cia402::TxArray& tx,
                            std::span<std::uint8_t> out) {
  if (out.size() < kFeedbackSize) return 0;
  ByteWriter w(out);
  write_header(w, BusKind::kFeedback, header);
  for (const cia402::TxPdo& p : tx) {
    w.write<std::uint16_t>(p.statusword);
    w.write<std::int8_t>(p.mode_display);
    w.write<std::uint8_t>(0);
    w.write<std::int32_t>(p.position);
    w.write<double>(p.velocity);
    w.write<double>(p.torque);
    w.write<std::uint16_t>(p.error_code);
    w.write<std::uint16_t>(0);
  }
  return w.ok() ? w.size() : 0;
}

WireStatus decode_command(std::span<const std::uint8_t> in, BusHeader& header,
                          cia402::RxArray& rx) {
  ByteReader r(in);
  BusHeader h;
  if (const WireStatus s = read_header(r, in.size(), kCommandSize, BusKind::kCommand, h);
      s != WireStatus::kOk) {
    return s;
  }
  cia402::RxArray out{};
  for (cia402::RxPdo& p : out) {
    p.controlword = r.read<std::uint16_t>();
    p.mode = r.read<std::int8_t>();
    if (r.read<std::uint8_t>() != 0) return WireStatus::kBadValue;
    p.target_torque = r.read<double>();
    if (!std::isfinite(p.target_torque)) return WireStatus::kBadValue;
  }
  if (!r.ok()) return WireStatus::kWrongSize;
  header = h;
  rx = out;
  return WireStatus::kOk;
}

WireStatus decode_feedback(std::span<const std::uint8_t> in, BusHeader& header,
                           cia402::TxArray& tx) {
  ByteReader r(in);
  BusHeader h;
  if (const WireStatus s = read_header(r, in.size(), kFeedbackSize, BusKind::kFeedback, h);
      s != WireStatus::kOk) {
    return s;
  }
  cia402::TxArray out{};
  for (cia402::TxPdo& p : out) {
    p.statusword = r.read<std::uint16_t>();
    p.mode_display = r.read<std::int8_t>();
    if (r.read<std::uint8_t>() != 0) return WireStatus::kBadValue;
    p.position = r.read<std::int32_t>();
    p.velocity = r.read<double>();
    p.torque = r.read<double>();
    p.error_code = r.read<std::uint16_t>();
    if (r.read<std::uint16_t>() != 0) return WireStatus::kBadValue;
    if (!std::isfinite(p.velocity) || !std::isfinite(p.torque)) return WireStatus::kBadValue;
  }
  if (!r.ok()) return WireStatus::kWrongSize;
  header = h;
  tx = out;
  return WireStatus::kOk;
}

}  // namespace dartcatch::io

#pragma once
// Sample process data and wire headers for the drive bus tests (drive_bus_test.cpp: the wire
// codec, the in-process backend, the parameters; drive_bus_udp_test.cpp: the UDP backend and
// the simulator's end over loopback).

#include <cstdint>

#include "common/cia402.hpp"
#include "io/drive_bus/wire.hpp"

namespace dartcatch::io::bus_test {

using cia402::RxArray;
using cia402::TxArray;

inline RxArray sample_rx(int k) {
  RxArray rx{};
  for (int i = 0; i < cia402::kAxes; ++i) {
    rx[static_cast<std::size_t>(i)] = {static_cast<std::uint16_t>(0x000F + 16 * i),
                                       static_cast<std::int8_t>(10 - i), -1.25 * i + 0.001 * k};
  }
  return rx;
}

inline TxArray sample_tx(int k) {
  TxArray tx{};
  for (int i = 0; i < cia402::kAxes; ++i) {
    tx[static_cast<std::size_t>(i)] = {static_cast<std::uint16_t>(0x0237 + i),
                                       10,
                                       -100000 * i + k,
                                       0.5 * i - 3.0,
                                       0.01 * k - i,
                                       static_cast<std::uint16_t>(i == 3 ? 0x8311 : 0)};
  }
  return tx;
}

inline bool same(const RxArray& a, const RxArray& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].controlword != b[i].controlword || a[i].mode != b[i].mode ||
        a[i].target_torque != b[i].target_torque) {
      return false;
    }
  }
  return true;
}

inline bool same(const TxArray& a, const TxArray& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].statusword != b[i].statusword || a[i].mode_display != b[i].mode_display ||
        a[i].position != b[i].position || a[i].velocity != b[i].velocity ||
        a[i].torque != b[i].torque || a[i].error_code != b[i].error_code) {
      return false;
    }
  }
  return true;
}

inline BusHeader header(std::uint32_t sequence, std::uint32_t ack, std::uint64_t cycle,
                        std::uint64_t session = 0x0123456789ABCDEFull) {
  BusHeader h;
  h.session = session;
  h.sequence = sequence;
  h.ack = ack;
  h.cycle = cycle;
  return h;
}

}  // namespace dartcatch::io::bus_test

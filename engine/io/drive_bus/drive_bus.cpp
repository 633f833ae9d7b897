#include "io/drive_bus/drive_bus.hpp"

#include <stdexcept>

#include "io/drive_bus/udp_drive_bus.hpp"
#include "sim/cia402_drive.hpp"

namespace dartcatch::io {

const char* to_string(BusStatus s) {
  switch (s) {
    case BusStatus::kOk:
      return "ok";
    case BusStatus::kStale:
      return "stale";
    case BusStatus::kTimeout:
      return "timeout";
    case BusStatus::kSocketError:
      return "socket error";
  }
  return "?";
}

BusStatus InProcessDriveBus::exchange(const cia402::RxArray& rx, cia402::TxArray& tx) {
  ++stats_.cycles;
  ++stats_.sent;
  drives_.write(rx);
  tx = drives_.read();
  ++stats_.received;
  ++stats_.accepted;
  return BusStatus::kOk;
}

std::unique_ptr<DriveBus> make_drive_bus(const DriveBusParams& params, sim::DriveSet* drives) {
  if (params.backend == DriveBusBackend::kUdp) return std::make_unique<UdpDriveBus>(params);
  if (drives == nullptr) {
    throw std::invalid_argument("drive bus: the in_process backend needs simulated drives");
  }
  return std::make_unique<InProcessDriveBus>(*drives);
}

}  // namespace dartcatch::io

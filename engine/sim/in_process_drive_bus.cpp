#include "sim/in_process_drive_bus.hpp"

#include <stdexcept>

#include "io/drive_bus/udp_drive_bus.hpp"

namespace dartcatch::sim {

io::BusStatus InProcessDriveBus::exchange(const cia402::RxArray& rx, cia402::TxArray& tx) {
  ++stats_.cycles;
  ++stats_.sent;
  drives_.write(rx);
  tx = drives_.read();
  ++stats_.received;
  ++stats_.accepted;
  return io::BusStatus::kOk;
}

std::unique_ptr<io::DriveBus> make_drive_bus(const io::DriveBusParams& params, DriveSet* drives) {
  if (params.backend == io::DriveBusBackend::kUdp) return std::make_unique<io::UdpDriveBus>(params);
  if (drives == nullptr) {
    throw std::invalid_argument("drive bus: the in_process backend needs simulated drives");
  }
  return std::make_unique<InProcessDriveBus>(*drives);
}

}  // namespace dartcatch::sim

#pragma once
// The drive bus straight to simulated CiA 402 drives, in the same process (drives.yaml
// bus.backend: in_process), and the choice between it and the UDP bus.

#include <memory>

#include "io/drive_bus/drive_bus.hpp"
#include "sim/cia402_drive.hpp"

namespace dartcatch::sim {

/// Directly to simulated drives. It owns no time: the caller advances the drives and the plant
/// (`drives.advance(plant)`) after each exchange. Always kOk.
class InProcessDriveBus final : public io::DriveBus {
 public:
  explicit InProcessDriveBus(DriveSet& drives) : drives_(drives) {}
  [[nodiscard]] io::BusStatus exchange(const cia402::RxArray& rx, cia402::TxArray& tx) override;
  [[nodiscard]] const io::BusStats& stats() const override { return stats_; }

 private:
  DriveSet& drives_;
  io::BusStats stats_;
};

/// The backend of `params.backend`: in-process needs `drives` (else std::invalid_argument);
/// UDP opens its socket (std::runtime_error with the OS's reason).
[[nodiscard]] std::unique_ptr<io::DriveBus> make_drive_bus(const io::DriveBusParams& params,
                                                           DriveSet* drives);

}  // namespace dartcatch::sim

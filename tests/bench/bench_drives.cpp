// Cost of the simulated CiA 402 drives and of the UDP drive bus (docs/benchmarks.md
// "Drives and drive bus").
//
// BM_drive_set_step: one control cycle (125 µs) of six drives — state machine, 4 torque-loop
// ticks, encoder — against a plant that does nothing, i.e. the drives' own cost.
// BM_drive_set_step_elastic: the same with the full elastic plant (4 plant steps at 32 kHz).
// BM_udp_drive_exchange: one round trip over loopback in one thread: UdpDriveBus::exchange
// (sendto + recvfrom) → UdpDrivePeer::receive → UdpDrivePeer::send, whose reply the next
// iteration's exchange takes. Kernel UDP cost, no thread wake-up.

#include <benchmark/benchmark.h>

#include "bench/bench_util.hpp"
#include "config/config.hpp"
#include "io/drive_bus/udp_drive_bus.hpp"
#include "sim/cia402_drive.hpp"
#include "sim/elastic_plant.hpp"

namespace {

using namespace dartcatch;

const config::Config& config() {
  static const config::Config c = config::load_config();
  return c;
}

class NullPlant final : public sim::RobotPlant {
 public:
  void reset(const Pose&) override {}
  void advance(const CableVector& T, int steps) override { angle_ += 1e-6 * steps * T; }
  void set_brakes(std::uint8_t m) override { brakes_ = m; }
  std::uint8_t brakes() const override { return brakes_; }
  CableVector motor_angle() const override { return angle_; }
  CableVector motor_velocity() const override { return CableVector::Zero(); }
  Pose pose() const override { return Pose::Zero(); }
  Pose velocity() const override { return Pose::Zero(); }
  CableVector cable_force() const override { return CableVector::Zero(); }
  double frame_displacement() const override { return 0.0; }

 private:
  CableVector angle_ = CableVector::Zero();
  std::uint8_t brakes_ = 0;
};

cia402::RxArray all(std::uint16_t cw, double torque) {
  cia402::RxArray rx{};
  for (auto& r : rx) r = {cw, cia402::kModeCyclicSyncTorque, torque};
  return rx;
}

void enable(sim::DriveSet& drives, sim::RobotPlant& plant) {
  for (int i = 0; i < 100000 && drives.drive(0).state() == cia402::State::kNotReadyToSwitchOn;
       ++i) {
    drives.write(all(cia402::kDisableVoltage, 0.0));
    drives.advance(plant);
  }
  for (const std::uint16_t cw : {cia402::kShutdown, cia402::kSwitchOn, cia402::kEnableOperation}) {
    drives.write(all(cw, -1.0));
    drives.advance(plant);
  }
}

void run_drive_set(benchmark::State& state, sim::RobotPlant& plant) {
  const config::Config& c = config();
  sim::DriveSet drives(c.drives, 1.0 / c.controller.sample_time, c.simulator.plant_rate);
  drives.reset(plant);
  enable(drives, plant);
  const cia402::RxArray rx = all(cia402::kEnableOperation, -1.0);
  bench::TailRecorder tail;
  for (auto _ : state) {
    const auto t0 = bench::now();
    drives.write(rx);
    drives.advance(plant);
    benchmark::DoNotOptimize(drives.read()[0].position);
    tail.add(t0);
  }
  if (drives.drive(0).state() != cia402::State::kOperationEnabled) {
    state.SkipWithError("drives not enabled");
  }
  tail.report(state);
}

void BM_drive_set_step(benchmark::State& state) {
  NullPlant plant;
  run_drive_set(state, plant);
}
BENCHMARK(BM_drive_set_step);

void BM_drive_set_step_elastic(benchmark::State& state) {
  sim::ElasticPlant plant(config().robot, config().simulator);
  plant.reset(Pose::Zero());
  run_drive_set(state, plant);
}
BENCHMARK(BM_drive_set_step_elastic);

void BM_udp_drive_exchange(benchmark::State& state) {
  io::DriveBusParams p = config().drive_bus;
  p.backend = io::DriveBusBackend::kUdp;
  p.peer_host = p.local_host = "127.0.0.1";
  p.local_port = 0;
  p.reply_wait = 0.0;
  io::UdpDrivePeer peer(p, 0);
  p.peer_port = peer.port();
  io::UdpDriveBus bus(p);
  cia402::RxArray rx = all(cia402::kEnableOperation, -1.0);
  cia402::RxArray got{};
  cia402::TxArray tx{};
  bench::TailRecorder tail;
  std::uint64_t k = 0;
  for (auto _ : state) {
    const auto t0 = bench::now();
    (void)bus.exchange(rx, tx);
    (void)peer.receive(got, 0.01);
    (void)peer.send(tx, ++k);
    tail.add(t0);
  }
  const io::BusStats& s = bus.stats();
  if (s.accepted + 2 < s.cycles) state.SkipWithError("replies were lost");
  state.counters["lost"] = static_cast<double>(s.cycles - s.accepted);
  tail.report(state);
}
BENCHMARK(BM_udp_drive_exchange);

}  // namespace

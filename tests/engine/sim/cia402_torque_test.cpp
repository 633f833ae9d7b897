// Torque loop, limits, encoder and faults of the simulated CiA 402 drive, the drive
// parameters, and the DriveSet stepping with the plant (issue 5, "Drives").

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cia402_test_util.hpp"
#include "sim/elastic_plant.hpp"
#include "support/alloc_counter.hpp"

namespace dartcatch::sim {
namespace {

using cia402::State;
using test_util::cycle;
using test_util::drive_to;
using test_util::shipped_drive;

TEST(DriveParams, ShippedValuesFollowParametersMd) {
  const DriveParams p = shipped_drive();
  // PARAMETERS.md: peak motor torque 6 N·m, continuous 2 N·m (robot.yaml, one place).
  EXPECT_DOUBLE_EQ(p.peak_torque, 6.0);
  EXPECT_DOUBLE_EQ(p.continuous_torque, 2.0);
  EXPECT_EQ(p.peak_torque, dartcatch::test::shipped_config().robot.motor_peak_torque);
  EXPECT_DOUBLE_EQ(p.torque_loop_rate, 32000.0);  // servo torque loop 32 kHz
  EXPECT_GE(p.time_constant, 1e-4);               // brief: lag 0.1–0.2 ms
  EXPECT_LE(p.time_constant, 2e-4);
  EXPECT_EQ(p.encoder_counts, 1L << 17);
  EXPECT_DOUBLE_EQ(p.torque_limit(), 6.0);  // k_t·I_max = 8 N·m: the peak limits first
}

TEST(DriveParams, RefusesImpossibleValues) {
  const char* good = R"(
torque_loop_rate: 32000
time_constant: 1.5e-4
thermal_time_constant: 5.0
torque_constant: 0.8
max_current: 10.0
encoder_counts: 131072
velocity_filter_time: 2.5e-4
quick_stop_ramp: 200.0
boot_time: 0.01
fault_reaction_time: 1.0e-3
over_torque_time: 0.05
max_speed: 300.0
watchdog_cycles: 16
)";
  const model::RobotParams& robot = dartcatch::test::shipped_config().robot;
  EXPECT_NO_THROW((void)parse_drive_params(ConfigNode::from_string(good, "t"), robot, 8000, 32000));
  const struct {
    const char* key;
    const char* value;
    const char* expected;
  } bad[] = {
      {"time_constant", "-1e-4", "time_constant"},  {"time_constant", "0", "time_constant"},
      {"torque_constant", "0", "torque_constant"},  {"encoder_counts", "1", "encoder_counts"},
      {"encoder_counts", "1.5", "encoder_counts"},  {"torque_loop_rate", "12000", "whole multiple"},
      {"torque_loop_rate", "24000", "must divide"}, {"watchdog_cycles", "0", "watchdog_cycles"},
  };
  for (const auto& b : bad) {
    std::string yaml = good;
    const std::string key = std::string("\n") + b.key + ": ";
    const std::size_t at = yaml.find(key);
    ASSERT_NE(at, std::string::npos);
    const std::size_t end = yaml.find('\n', at + 1);
    yaml.replace(at, end - at, key + b.value);
    try {
      (void)parse_drive_params(ConfigNode::from_string(yaml, "drives.yaml"), robot, 8000, 32000);
      ADD_FAILURE() << b.key << " = " << b.value << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(b.expected), std::string::npos)
          << b.key << " = " << b.value << ": " << e.what();
    }
  }
  std::string unknown = std::string(good) + "time_constnat: 1\n";
  EXPECT_THROW((void)parse_drive_params(ConfigNode::from_string(unknown, "t"), robot, 8000, 32000),
               ConfigError);
}

TEST(Cia402Torque, FirstOrderLagReaches63PercentAtTheTimeConstant) {
  const DriveParams p = shipped_drive();
  Cia402Drive d(p);
  drive_to(d, State::kOperationEnabled);
  const double T = 3.0;
  d.command({cia402::kEnableOperation, cia402::kModeCyclicSyncTorque, T}, true);
  const double h = 1.0 / p.torque_loop_rate;
  double prev = 0.0;
  double crossing = -1.0;
  for (int k = 1; k <= 64; ++k) {
    const double y = d.tick();
    // Exact discretisation: y(kh) = T·(1 − e^(−kh/τ)).
    EXPECT_NEAR(y, T * (1.0 - std::exp(-k * h / p.time_constant)), 1e-12) << "tick " << k;
    if (crossing < 0.0 && y >= 0.632 * T) {
      crossing = (k - 1 + (0.632 * T - prev) / (y - prev)) * h;  // linear between the ticks
    }
    prev = y;
  }
  // 63.2 % at t = τ: the linear interpolation between samples errs by less than one tick.
  EXPECT_NEAR(crossing, p.time_constant, h) << "63 % reached at " << crossing << " s";
}

TEST(Cia402Torque, TorqueAndCurrentLimitsSaturateAndReportIt) {
  DriveParams p = shipped_drive();
  p.over_torque_time = 10.0;  // no over-torque fault during this test
  {
    Cia402Drive d(p);
    drive_to(d, State::kOperationEnabled);
    for (int i = 0; i < 100; ++i) cycle(d, cia402::kEnableOperation, -9.0);
    EXPECT_NEAR(d.torque(), -p.peak_torque, 1e-9);
    EXPECT_TRUE(d.limited());
    EXPECT_NE(d.feedback().statusword & cia402::kSwInternalLimit, 0);
    EXPECT_GT(d.limited_ticks(), 0);
    cycle(d, cia402::kEnableOperation, 1.0);
    EXPECT_EQ(d.feedback().statusword & cia402::kSwInternalLimit, 0);
  }
  {
    p.torque_constant = 0.4;  // k_t·I_max = 4 N·m < peak: the current limits
    Cia402Drive d(p);
    drive_to(d, State::kOperationEnabled);
    for (int i = 0; i < 100; ++i) cycle(d, cia402::kEnableOperation, 5.0);
    EXPECT_NEAR(d.torque(), 4.0, 1e-9);
    EXPECT_TRUE(d.limited());
  }
}

TEST(Cia402Torque, OverTorqueFaultsAfterTheConfiguredTime) {
  const DriveParams p = shipped_drive();
  Cia402Drive d(p);
  drive_to(d, State::kOperationEnabled);
  d.command({cia402::kEnableOperation, cia402::kModeCyclicSyncTorque, p.peak_torque + 0.5}, true);
  int ticks = 0;
  while (d.state() == State::kOperationEnabled && ticks < 10000000) {
    (void)d.tick();
    ++ticks;
  }
  EXPECT_EQ(d.fault(), Fault::kOverTorque);
  EXPECT_NEAR(ticks / p.torque_loop_rate, p.over_torque_time, 1.5 / p.torque_loop_rate);
  // Exactly at the peak: never a fault.
  Cia402Drive ok(p);
  drive_to(ok, State::kOperationEnabled);
  const long cycles = std::lround(2.0 * p.over_torque_time * 8000);
  for (long i = 0; i < cycles; ++i) cycle(ok, cia402::kEnableOperation, p.peak_torque);
  EXPECT_EQ(ok.state(), State::kOperationEnabled);
}

TEST(Cia402Torque, OverSpeedFaults) {
  const DriveParams p = shipped_drive();
  Cia402Drive d(p);
  drive_to(d, State::kOperationEnabled);
  const double h = 1.0 / p.torque_loop_rate;
  // Below the limit: fine.
  double angle = 0.0;
  d.command({cia402::kEnableOperation, cia402::kModeCyclicSyncTorque, 0.0}, true);
  for (int k = 0; k < 2000; ++k) {
    (void)d.tick();
    angle += 0.9 * p.max_speed * h;
    d.sample(angle);
  }
  EXPECT_EQ(d.state(), State::kOperationEnabled);
  EXPECT_NEAR(d.feedback().velocity, 0.9 * p.max_speed, 0.01 * p.max_speed);
  for (int k = 0; k < 2000 && d.state() == State::kOperationEnabled; ++k) {
    (void)d.tick();
    angle += 1.1 * p.max_speed * h;
    d.sample(angle);
  }
  EXPECT_EQ(d.fault(), Fault::kOverSpeed);
  EXPECT_EQ(d.feedback().error_code, 0x8400);
}

TEST(Cia402Encoder, QuantisesThePositionToCounts) {
  const DriveParams p = shipped_drive();
  const double q = 2.0 * std::numbers::pi / static_cast<double>(p.encoder_counts);
  Cia402Drive d(p);
  d.reset(0.0);
  for (const double angle : {0.0, 0.4 * q, 0.6 * q, -0.6 * q, 1.0, -12.345, 250.0}) {
    d.sample(angle);
    const std::int32_t counts = d.feedback().position;
    EXPECT_EQ(counts, static_cast<std::int32_t>(std::llround(angle / q))) << angle;
    const double read = cia402::counts_to_rad(counts, p.encoder_counts);
    EXPECT_LE(std::abs(read - angle), 0.5 * q + 1e-12) << angle;
  }
  d.sample(0.4 * q);
  EXPECT_EQ(d.feedback().position, 0) << "less than half a count reads as zero";
}

TEST(Cia402Encoder, VelocityEstimateFollowsTheQuantisedPosition) {
  const DriveParams p = shipped_drive();
  Cia402Drive d(p);
  d.reset(0.0);
  const double h = 1.0 / p.torque_loop_rate;
  const double speed = 37.0;  // [rad/s]
  const double q = 2.0 * std::numbers::pi / static_cast<double>(p.encoder_counts);
  double angle = 0.0;
  double worst = 0.0;
  for (int k = 0; k < 4000; ++k) {
    angle += speed * h;
    d.sample(angle);
    // After ten filter time constants only the quantisation noise remains: at most one count
    // per tick, attenuated by the filter.
    if (k * h > 10.0 * p.velocity_filter_time) {
      worst = std::max(worst, std::abs(d.feedback().velocity - speed));
    }
  }
  EXPECT_LT(worst, q / h);  // < one count per tick (1.5 rad/s raw)
  EXPECT_LT(worst, 0.5);    // [rad/s] with the shipped filter
  std::printf("velocity estimate at %.0f rad/s: worst error %.3f rad/s\n", speed, worst);
}

TEST(Cia402Torque, ThermalWarningAboveTheContinuousTorque) {
  DriveParams p = shipped_drive();
  p.thermal_time_constant = 0.05;
  Cia402Drive d(p);
  drive_to(d, State::kOperationEnabled);
  const double T = 3.0;  // > continuous 2 N·m
  int cycles = 0;
  while ((d.feedback().statusword & cia402::kSwWarning) == 0 && cycles < 100000) {
    cycle(d, cia402::kEnableOperation, T);
    ++cycles;
  }
  EXPECT_TRUE(d.thermal_warning());
  // Mean square T²(1 − e^(−t/τ_th)) reaches continuous² at t = τ_th·ln(T²/(T² − c²)).
  const double c = p.continuous_torque;
  const double expected = p.thermal_time_constant * std::log(T * T / (T * T - c * c));
  EXPECT_NEAR(cycles / 8000.0, expected, 0.002) << "lag and cycle granularity";
  EXPECT_EQ(d.state(), State::kOperationEnabled) << "a warning, not a fault";
  Cia402Drive cool(p);
  drive_to(cool, State::kOperationEnabled);
  for (int i = 0; i < 8000; ++i) cycle(cool, cia402::kEnableOperation, 0.99 * c);
  EXPECT_FALSE(cool.thermal_warning());
}

/// A plant that records what the drives apply: motor angles integrate a constant speed.
class RecordingPlant final : public RobotPlant {
 public:
  void reset(const Pose&) override {}
  void set_brakes(std::uint8_t mask) override { brakes_ = mask; }
  std::uint8_t brakes() const override { return brakes_; }
  void advance(const CableVector& T, int steps) override {
    last_torque = T;
    steps_total += steps;
    ++calls;
    angle += speed * steps / 32000.0;
  }
  CableVector motor_angle() const override { return CableVector::Constant(angle); }
  CableVector motor_velocity() const override { return CableVector::Constant(speed); }
  Pose pose() const override { return Pose::Zero(); }
  Pose velocity() const override { return Pose::Zero(); }
  CableVector cable_force() const override { return CableVector::Zero(); }
  double frame_displacement() const override { return 0.0; }

  CableVector last_torque = CableVector::Zero();
  long steps_total = 0;
  long calls = 0;
  double angle = 0.0;
  double speed = 0.0;
  std::uint8_t brakes_ = 0;
};

cia402::RxArray all(std::uint16_t cw, double torque) {
  cia402::RxArray rx{};
  for (auto& r : rx) r = {cw, cia402::kModeCyclicSyncTorque, torque};
  return rx;
}

void enable(DriveSet& drives, RobotPlant& plant, const cia402::RxArray& torques) {
  for (int i = 0; i < 10000 && drives.drive(0).state() == State::kNotReadyToSwitchOn; ++i) {
    drives.write(all(cia402::kDisableVoltage, 0.0));
    drives.advance(plant);
  }
  for (const std::uint16_t cw : {cia402::kShutdown, cia402::kSwitchOn, cia402::kEnableOperation}) {
    cia402::RxArray rx = torques;
    for (auto& r : rx) r.controlword = cw;
    drives.write(rx);
    drives.advance(plant);
  }
}

TEST(DriveSet, StepsThePlantAtTheTorqueLoopRate) {
  const config::Config& cfg = dartcatch::test::shipped_config();
  DriveSet drives(cfg.drives, 1.0 / cfg.controller.sample_time, cfg.simulator.plant_rate);
  EXPECT_EQ(drives.ticks_per_cycle(), 4);
  EXPECT_EQ(drives.plant_steps_per_tick(), 1);
  RecordingPlant plant;
  plant.speed = 10.0;
  drives.reset(plant);
  enable(drives, plant, all(0, 1.5));
  for (int i = 0; i < cia402::kAxes; ++i) {
    ASSERT_EQ(drives.drive(i).state(), State::kOperationEnabled) << i;
  }
  const long steps0 = plant.steps_total;
  for (int k = 0; k < 100; ++k) {
    drives.write(all(cia402::kEnableOperation, 1.5));
    drives.advance(plant);
  }
  EXPECT_EQ(plant.steps_total - steps0, 100 * 4);
  EXPECT_NEAR(plant.last_torque[3], 1.5, 1e-9);
  const cia402::TxPdo& tx = drives.read()[2];
  EXPECT_EQ(cia402::state_of(tx.statusword), State::kOperationEnabled);
  EXPECT_NEAR(tx.torque, 1.5, 1e-9);
  EXPECT_NEAR(cia402::counts_to_rad(tx.position, cfg.drives.encoder_counts), plant.angle,
              std::numbers::pi / static_cast<double>(cfg.drives.encoder_counts) + 1e-12);
  EXPECT_NEAR(tx.velocity, 10.0, 0.5);
  // Without new process data the drives fault after watchdog_cycles.
  for (long k = 0; k < cfg.drives.watchdog_cycles; ++k) drives.advance(plant);
  EXPECT_EQ(drives.drive(0).fault(), Fault::kCommunication);
  // Injection reaches the addressed axis only.
  DriveSet other(cfg.drives, 8000.0, cfg.simulator.plant_rate);
  other.reset(plant);
  other.inject(parse_fault_command("axis 4 overspeed"));
  EXPECT_EQ(other.drive(3).fault(), Fault::kOverSpeed);
  EXPECT_EQ(other.drive(2).fault(), Fault::kNone);
}

TEST(DriveSet, HoldsTheElasticPlantWithItsHoldingTorquesWithoutAllocating) {
  const config::Config& cfg = dartcatch::test::shipped_config();
  ElasticPlant plant(cfg.robot, cfg.simulator);
  const Pose home(0.0, 0.0, 0.0);
  plant.reset(home);
  DriveSet drives(cfg.drives, 1.0 / cfg.controller.sample_time, cfg.simulator.plant_rate);
  drives.reset(plant);
  cia402::RxArray hold{};
  for (int i = 0; i < cia402::kAxes; ++i) {
    hold[static_cast<std::size_t>(i)] = {cia402::kEnableOperation, cia402::kModeCyclicSyncTorque,
                                         plant.holding_torques()[i]};
  }
  // Boot (no torque yet: the EE sags on its cables until the drives are enabled).
  enable(drives, plant, hold);
  dartcatch::test::AllocationScope scope;
  for (int k = 0; k < 4000; ++k) {  // 0.5 s
    drives.write(hold);
    drives.advance(plant);
  }
  EXPECT_EQ(scope.count(), 0u);
  for (int i = 0; i < cia402::kAxes; ++i) {
    EXPECT_EQ(drives.drive(i).state(), State::kOperationEnabled);
    EXPECT_NEAR(drives.torque()[i], plant.holding_torques()[i], 1e-9);
  }
  // The boot sag is bounded and caught by friction; what matters here: the drives applied
  // the holding torques and the encoders read the plant's motor angles.
  const CableVector xi = plant.motor_angle();
  for (int i = 0; i < cia402::kAxes; ++i) {
    EXPECT_NEAR(cia402::counts_to_rad(drives.read()[static_cast<std::size_t>(i)].position,
                                      cfg.drives.encoder_counts),
                xi[i], std::numbers::pi / static_cast<double>(cfg.drives.encoder_counts) + 1e-12);
  }
}

}  // namespace
}  // namespace dartcatch::sim

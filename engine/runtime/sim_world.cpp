#include "runtime/sim_world.hpp"

#include <cmath>
#include <stdexcept>

namespace dartcatch::runtime {

namespace {
std::int64_t to_ns(double t) { return std::llround(t * 1e9); }
}  // namespace

sim::Truth make_truth(const config::Config& c, const sim::World& world) {
  return sim::make_truth({c.robot, c.simulator, c.drives, c.camera, c.dart, c.board}, world);
}

SimWorld::SimWorld(const config::Config& config, sim::PlantKind plant, std::string_view profile,
                   std::uint64_t seed, const sim::World& world)
    : truth_(make_truth(config, world)),
      world_name_(world.name),
      thrower_params_(config.thrower_sim),
      plant_(sim::make_plant(plant, truth_.robot, truth_.simulator)),
      thrower_(std::make_unique<sim::SimulatedThrower>(thrower_params_, truth_.dart, truth_.board,
                                                       profile)),
      cameras_(truth_.camera, seed),
      drives_(truth_.drives, 1.0 / config.controller.sample_time, truth_.simulator.plant_rate),
      dt_(config.controller.sample_time) {
  reset(config.runtime.home, seed);
}

void SimWorld::set_profile(std::string_view profile) {
  thrower_ =
      std::make_unique<sim::SimulatedThrower>(thrower_params_, truth_.dart, truth_.board, profile);
  dart_visible_ = false;
}

void SimWorld::reset(const Pose& home, std::uint64_t seed) {
  plant_->reset(home);
  plant_->set_brakes(0x3F);  // drives power up disabled: brakes on
  drives_.reset(*plant_);
  cameras_.reset(seed);
  cameras_silent_ = false;
  time_ = 0.0;
  cycle_ = 0;
  dart_visible_ = false;
  head_ = count_ = 0;
  frames_dropped_ = 0;
}

void SimWorld::start_throw(std::uint64_t seed, double t0, const model::TargetArea& target) {
  thrower_->start(seed, t0, target);
  dart_visible_ = true;
}

void SimWorld::expose_until(double t) {
  while (cameras_.next_exposure_time() <= t + 1e-12) {
    const double te = cameras_.next_exposure_time();
    const Pose board = board_pose();
    std::array<Vec3, 3> markers{};
    int n = 0;
    if (dart_visible_) {
      thrower_->advance(te, board);
      if (thrower_->phase() != sim::ThrowPhase::kIdle) {
        markers = thrower_->markers();
        n = 3;
      }
    }
    cameras_.set_board_pose(board);
    cameras_.set_hand(n > 0, thrower_->hand_position());
    if (count_ == kInFlight) {  // cannot happen with latencies ≤ kInFlight frame periods
      ++frames_dropped_;
      head_ = (head_ + 1) % kInFlight;
      --count_;
    }
    CameraFrame& f = in_flight_[static_cast<std::size_t>((head_ + count_) % kInFlight)];
    cameras_.capture(std::span<const Vec3>(markers.data(), static_cast<std::size_t>(n)), f);
    if (!cameras_silent_) ++count_;  // a silent stream: exposed, never delivered
  }
}

void SimWorld::advance(const cia402::RxArray& rx) {
  drives_.write(rx);
  advance_without_data();
}

void SimWorld::advance_without_data() {
  std::uint8_t brakes = 0;
  for (int i = 0; i < cia402::kAxes; ++i) {
    if (drives_.drive(i).state() != cia402::State::kOperationEnabled) {
      brakes |= static_cast<std::uint8_t>(1u << i);
    }
  }
  plant_->set_brakes(brakes);
  drives_.advance(*plant_);
  ++cycle_;
  time_ = static_cast<double>(cycle_) * dt_;
  expose_until(time_);
  if (dart_visible_) thrower_->advance(time_, board_pose());
}

const CameraFrame* SimWorld::next_arrived_frame() {
  if (count_ == 0) return nullptr;
  const CameraFrame& f = in_flight_[static_cast<std::size_t>(head_)];
  if (f.arrival_time_ns > to_ns(time_)) return nullptr;
  delivered_ = f;
  head_ = (head_ + 1) % kInFlight;
  --count_;
  return &delivered_;
}

void SimWorld::fill_truth(io::CycleSample& c) const {
  io::copy_to<3>(c.true_pose, plant_->pose());
  c.frame_displacement = plant_->frame_displacement();
  io::copy_to<6>(c.plant_force, plant_->cable_force());
  c.has_truth = 1;
}

void SimWorld::fill_truth(io::FrameSample& f) const {
  io::fill_frame_truth(thrower_->true_state(), static_cast<std::uint8_t>(thrower_->phase()), f);
}

}  // namespace dartcatch::runtime

#include "runtime/sim_world.hpp"

#include <algorithm>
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
      dt_(config.controller.sample_time),
      dart_model_(truth_.dart) {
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
  stuck_count_ = 0;
  plant_->set_payload(0.0);
  collided_ = false;
  collisions_ = 0;
}

Vec3 SimWorld::on_board(const Vec3& b) const {
  const Pose x = board_pose();
  const Vec2 w = model::board_to_world(x, b.head<2>());
  return Vec3(w.x(), w.y(), b.z());
}

model::DartPose SimWorld::stuck_pose(int i) const {
  const StuckDart& d = stuck_[static_cast<std::size_t>(i)];
  const double c = std::cos(board_pose().z()), s = std::sin(board_pose().z());
  const Vec3& a = d.pose.axis;
  return {on_board(d.pose.tip), Vec3(c * a.x() - s * a.y(), s * a.x() + c * a.y(), a.z())};
}

int SimWorld::visible_markers(std::array<Vec3, 3 * (1 + 3)>& out, std::uint32_t* hidden) const {
  int n = 0;
  if (dart_visible_ && thrower_->phase() != sim::ThrowPhase::kIdle) {
    const std::array<Vec3, 3> m = thrower_->markers();
    for (const Vec3& p : m) out[static_cast<std::size_t>(n++)] = p;
  }
  const int own = n;
  for (int i = 0; i < stuck_count_; ++i) {
    for (const Vec3& b : stuck_[static_cast<std::size_t>(i)].markers) {
      out[static_cast<std::size_t>(n++)] = on_board(b);
    }
  }
  *hidden = 0u;
  if (stuck_count_ == 0) return n;
  // Seen along −z (the cameras look at the board from the thrower's side): a marker within a
  // stuck dart's barrel or flights' radius of its axis, seen so, and nearer the board than the
  // body there, is hidden. A stuck dart does not hide its own markers.
  const model::DartBody& body = truth_.dart.body;
  const double shaft = body.length - body.flight_length;
  for (int k = 0; k < n; ++k) {
    const Vec3& p = out[static_cast<std::size_t>(k)];
    const int owner = k < own ? -1 : (k - own) / 3;
    for (int i = 0; i < stuck_count_ && ((*hidden >> k) & 1u) == 0u; ++i) {
      if (i == owner) continue;
      const model::DartPose d = stuck_pose(i);
      const double parts[2][3] = {{0.0, shaft, body.barrel_radius},
                                  {shaft, body.length, body.flight_radius}};
      for (const auto& part : parts) {
        const Vec3 a = d.tip + part[0] * d.axis, b = d.tip + part[1] * d.axis;
        const Vec2 ab = (b - a).head<2>();
        const double len2 = ab.squaredNorm();
        const double u =
            len2 > 1e-18 ? std::clamp((p - a).head<2>().dot(ab) / len2, 0.0, 1.0) : 0.0;
        const Vec3 q = a + u * (b - a);
        if ((p - q).head<2>().norm() < part[2] && p.z() < q.z()) {
          *hidden |= 1u << static_cast<unsigned>(k);
          break;
        }
      }
    }
  }
  return n;
}

void SimWorld::check_collision() {
  if (stuck_count_ == 0 || !dart_visible_ || thrower_->phase() != sim::ThrowPhase::kAirborne) {
    return;
  }
  const model::DartState z = thrower_->true_state();
  const model::DartPose flying{dart_model_.tip(z), model::DartModel::axis(z)};
  for (int i = 0; i < stuck_count_; ++i) {
    const model::Clearance c = model::clearance(flying, stuck_pose(i), truth_.dart.body);
    if (c.gap >= 0.0) continue;
    if (!collided_) ++collisions_;
    collided_ = true;
    thrower_->deflect(c.normal);
  }
}

void SimWorld::start_throw(std::uint64_t seed, double t0, const model::TargetArea& target) {
  if (dart_visible_ && thrower_->phase() == sim::ThrowPhase::kStuck) {
    // The last dart stays in the board: kept in board coordinates.
    if (stuck_count_ == kMaxStuckDarts) stuck_count_ = 0;  // a full board: the player pulls first
    StuckDart& d = stuck_[static_cast<std::size_t>(stuck_count_++)];
    const Pose x = board_pose();
    auto to_board = [&x](const Vec3& p) -> Vec3 {
      const Vec2 b = model::world_to_board(x, p.head<2>());
      return Vec3(b.x(), b.y(), p.z());
    };
    const std::array<Vec3, 3> m = thrower_->markers();
    for (std::size_t k = 0; k < 3; ++k) d.markers[k] = to_board(m[k]);
    const model::DartState z = thrower_->true_state();
    const Vec3 e = model::DartModel::axis(z);
    const double c = std::cos(x.z()), s = std::sin(x.z());
    d.pose.tip = to_board(dart_model_.tip(z));
    d.pose.axis = Vec3(c * e.x() + s * e.y(), -s * e.x() + c * e.y(), e.z());
  }
  plant_->set_payload(stuck_count_ * truth_.dart.body.mass);
  collided_ = false;
  thrower_->start(seed, t0, target);
  dart_visible_ = true;
}

void SimWorld::expose_until(double t) {
  while (cameras_.next_exposure_time() <= t + 1e-12) {
    const double te = cameras_.next_exposure_time();
    const Pose board = board_pose();
    if (dart_visible_) {
      thrower_->advance(te, board);
      check_collision();
    }
    std::array<Vec3, 3 * (1 + kMaxStuckDarts)> markers{};
    std::uint32_t hidden = 0u;
    const int n = visible_markers(markers, &hidden);
    cameras_.set_board_pose(board);
    cameras_.set_hand(dart_visible_ && thrower_->phase() != sim::ThrowPhase::kIdle,
                      thrower_->hand_position());
    if (count_ == kInFlight) {  // cannot happen with latencies ≤ kInFlight frame periods
      ++frames_dropped_;
      head_ = (head_ + 1) % kInFlight;
      --count_;
    }
    CameraFrame& f = in_flight_[static_cast<std::size_t>((head_ + count_) % kInFlight)];
    cameras_.capture(std::span<const Vec3>(markers.data(), static_cast<std::size_t>(n)), f, hidden);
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
  if (dart_visible_) {
    thrower_->advance(time_, board_pose());
    check_collision();
  }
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

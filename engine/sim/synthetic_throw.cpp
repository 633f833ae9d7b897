#include "sim/synthetic_throw.hpp"

#include <array>
#include <span>

#include "sim/camera_model.hpp"
#include "sim/throw_sampling.hpp"

namespace dartcatch::sim {

using model::DartState;
using model::FlightStage;

bool simulate_impact(const model::DartModel& model, const DartState& z0, double z_p, double dt,
                     double t_max, Vec2* impact, double* t_impact) {
  DartState hit;
  if (!fly_to_board(model, z0, z_p, dt, t_max, &hit, t_impact)) return false;
  *impact = model.tip(hit).head<2>();
  return true;
}

ThrowGenerator::ThrowGenerator(const model::DartModel& model, const CameraParams& camera,
                               const ThrowerParams& thrower, double board_z)
    : model_(model), camera_(camera), thrower_(thrower), board_z_(board_z) {}

SyntheticThrow ThrowGenerator::generate(std::uint64_t seed, const Vec3* extra_dart) const {
  ThrowRng rng(seed);
  const ThrowerParams& tp = thrower_;

  // --- release state, aimed at a point around the bull ----------------------------------------
  SyntheticThrow out;
  ThrowSample sample = sample_release(rng, tp);
  out.aim_point = sample.aim_point;
  const Aim aim = aim_sample(model_, tp, &sample, board_z_);
  out.elevation = aim.elevation;
  const DartState z_r = release_state(sample, aim.elevation, aim.azimuth);
  out.release_state = z_r;

  // --- timeline ----------------------------------------------------------------------------
  const double frame_dt = 1.0 / camera_.rate;
  const double t0 = 1000.0 + rng.uniform() * frame_dt;  // the monotonic clock does not start at 0
  const double t_hold = rng.uniform(tp.handheld_duration[0], tp.handheld_duration[1]);
  out.release_time = t0 + t_hold + tp.launch_duration;
  DartState z_hit;
  double t_fly = 0.0;
  constexpr double kTruthDt = 2.5e-4;
  if (!fly_to_board(model_, z_r, board_z_, kTruthDt, 3.0, &z_hit, &t_fly)) {
    t_fly = 3.0;
    z_hit = integrate_airborne(model_, z_r, t_fly, kTruthDt);
  }
  out.impact_time = out.release_time + t_fly;
  out.impact_point = model_.tip(z_hit).head<2>();

  HandMotion hand;
  hand.sample(rng, tp);
  hand.set_path(z_r, t_hold, tp.launch_duration);

  // --- frames ------------------------------------------------------------------------------
  const double t_end = out.impact_time + tp.after_impact;
  CameraModel cameras(camera_);
  DartState z_extra = DartState::Zero();
  if (extra_dart != nullptr) z_extra.head<3>() = *extra_dart;
  const model::MarkerVector y_extra = model_.markers(z_extra);

  DartState z_air = z_r;
  double t_air = out.release_time;
  std::int64_t frame_no = 0;
  std::array<Vec3, 6> shown;  // 3 markers of the thrown dart + 3 of the extra dart
  for (int i = 0; i < 3; ++i) shown[static_cast<std::size_t>(3 + i)] = y_extra.segment<3>(3 * i);
  for (double t = t0; t <= t_end; t = t0 + static_cast<double>(++frame_no) * frame_dt) {
    TruthSample truth{};
    truth.t = t;
    if (t < out.release_time) {
      truth.z = hand.state(t - t0);
      truth.stage = FlightStage::kHandHeld;
    } else if (t < out.impact_time) {
      z_air = integrate_airborne(model_, z_air, t - t_air, kTruthDt);
      t_air = t;
      truth.z = z_air;
      truth.stage = FlightStage::kAirborne;
    } else {
      truth.z = z_hit;
      truth.z.segment<3>(3).setZero();
      truth.z.tail<2>().setZero();
      truth.stage = FlightStage::kAirborne;
    }
    const model::MarkerVector y = model_.markers(truth.z);
    for (int i = 0; i < 3; ++i) shown[static_cast<std::size_t>(i)] = y.segment<3>(3 * i);
    CameraFrame f;
    cameras.corrupt(rng, t, std::span<const Vec3>(shown.data(), extra_dart != nullptr ? 6 : 3), {},
                    f);
    f.frame_number = frame_no;
    out.frames.push_back(f);
    out.truth.push_back(truth);
  }
  return out;
}

}  // namespace dartcatch::sim

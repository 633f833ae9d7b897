#include "sim/thrower.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace dartcatch::sim {
namespace {

using model::DartState;

/// Longest flight before a throw that never reaches the board is ended as a miss [s].
constexpr double kMaxFlight = 3.0;
/// Aiming accepted when the estimator's model lands this close to the aim point [m] …
constexpr double kAimTolerance = 1e-4;
/// … with a release direction below this elevation [rad] (60°: no lobs, no solver excursions).
constexpr double kMaxElevation = 60.0 * std::numbers::pi / 180.0;
/// Draws per throw before the last one is taken as it is.
constexpr int kMaxDraws = 8;

Matrix3 rot_z(double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  Matrix3 R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return R;
}

}  // namespace

const char* to_string(ThrowPhase p) {
  switch (p) {
    case ThrowPhase::kIdle:
      return "idle";
    case ThrowPhase::kHandHeld:
      return "hand-held";
    case ThrowPhase::kAirborne:
      return "airborne";
    case ThrowPhase::kStuck:
      return "stuck";
    case ThrowPhase::kMissedBoard:
      return "missed-board";
  }
  return "?";
}

std::vector<std::string> SimulatedThrower::profile_names(const ThrowerSimParams& params) {
  std::vector<std::string> names;
  names.reserve(params.profiles.size());
  for (const ThrowerProfile& p : params.profiles) names.push_back(p.name);
  return names;
}

namespace {

const ThrowerProfile& find_profile(const ThrowerSimParams& params, std::string_view name) {
  if (const ThrowerProfile* p = params.find(name)) return *p;
  std::string known;
  for (const ThrowerProfile& p : params.profiles) known += (known.empty() ? "" : ", ") + p.name;
  throw std::invalid_argument("unknown thrower profile '" + std::string(name) +
                              "' (known: " + known + ")");
}

}  // namespace

SimulatedThrower::SimulatedThrower(const ThrowerSimParams& params, const model::DartParams& dart,
                                   const model::BoardParams& board, std::string_view profile)
    : profile_(find_profile(params, profile)),
      true_(params.true_dart),
      nominal_(dart),
      true_model_(dart),
      board_(board),
      step_(1.0 / params.true_dart.integration_rate) {
  if (!(true_.integration_rate > 0.0) || !std::isfinite(true_.integration_rate)) {
    throw std::invalid_argument("thrower: true_dart.integration_rate must be > 0");
  }
}

void SimulatedThrower::start(std::uint64_t seed, double t0, const model::TargetArea& target) {
  const sim::ThrowerParams& tp = profile_.throws;
  rng_.seed(seed);
  const double z_p = board_.params().surface_z;
  double t_hold = 0.0, roll = 0.0;
  model::DartParams dp = nominal_.params();
  sim::ThrowSample sample;
  sim::Aim aim;
  DartState z_r = DartState::Zero();
  // A draw the aiming cannot solve (the estimator's model does not reach the aim point at that
  // speed and height: no release direction within kMaxElevation hits it) is drawn again; after
  // kMaxDraws the last one is thrown as it is (draw().aim_error tells).
  for (int attempt = 0; attempt < kMaxDraws; ++attempt) {
    sample = sim::sample_release(rng_, tp);
    sample.position.x() += profile_.release_x_offset;
    sample.omega2 += profile_.yaw_rate_mean;
    t_hold = rng_.uniform(tp.handheld_duration[0], tp.handheld_duration[1]);
    hand_.sample(rng_, tp);
    const double a = true_.aero_perturbation;
    dp = nominal_.params();
    dp.C_f *= 1.0 + rng_.symmetric(a);
    dp.C_d *= 1.0 + rng_.symmetric(a);
    dp.C_l *= 1.0 + rng_.symmetric(a);
    roll = profile_.roll_rate_mean + rng_.symmetric(profile_.roll_rate_spread);
    draw_ = ThrowDraw{};
    draw_.sample = sample;
    if (profile_.left_handed) {  // mirror in x: x, ẋ, ψ, ω₂ and the spin change sign
      sample.position.x() = -sample.position.x();
      sample.aim_point.x() = -sample.aim_point.x();
      sample.alpha_y = -sample.alpha_y;
      sample.omega2 = -sample.omega2;
      roll = -roll;
    }
    aim = sim::aim_sample(nominal_, tp, &sample, z_p);
    z_r = sim::release_state(sample, aim.elevation, aim.azimuth);
    DartState hit;
    double t_hit = 0.0;
    draw_.aim_error = sim::fly_to_board(nominal_, z_r, z_p, 2e-3, 3.0, &hit, &t_hit)
                          ? (nominal_.tip(hit).head<2>() - sample.aim_point).norm()
                          : std::numeric_limits<double>::infinity();
    draw_.redraws = attempt;
    if (draw_.aim_error < kAimTolerance && std::abs(aim.elevation) < kMaxElevation) break;
  }
  true_model_ = model::DartModel(dp);
  const double launch_x =
      profile_.left_handed ? -profile_.launch_x_offset : profile_.launch_x_offset;
  hand_.set_path(z_r, t_hold, tp.launch_duration, Vec3(launch_x, 0.0, 0.0), profile_.left_handed);

  draw_.release_state = z_r;
  draw_.elevation = aim.elevation;
  draw_.speed = sample.speed;
  draw_.aim_point = sample.aim_point;
  draw_.C_f = dp.C_f;
  draw_.C_d = dp.C_d;
  draw_.C_l = dp.C_l;
  draw_.roll_rate = roll;

  target_ = target;
  t0_ = t0;
  release_time_ = t0 + t_hold + tp.launch_duration;
  t_now_ = t0;
  grid_t0_ = release_time_;
  k_ = 0;
  s_.head<model::kDartStateDim>() = z_r;
  s_[model::kDartStateDim] = roll;
  next_valid_ = false;
  at_wall_ = false;
  z_now_ = hand_.state(0.0);
  outcome_ = ThrowOutcome{};
  outcome_.release_time = release_time_;
  phase_ = ThrowPhase::kHandHeld;
  last_pose_t_ = t0;
}

SimulatedThrower::TrueState SimulatedThrower::true_derivative(const TrueState& s) const {
  const DartState z = s.head<model::kDartStateDim>();
  const double p = s[model::kDartStateDim];
  TrueState d = TrueState::Zero();
  DartState f = true_model_.derivative(z, model::FlightStage::kAirborne);  // Eq. 6.21
  // Quadratic drag along the axis: a = −k_a (v·e)|v·e| e (docs/simulator.md).
  const Vec3 e = model::DartModel::axis(z);
  const double va = e.dot(z.segment<3>(model::kVelX));
  f.segment<3>(model::kVelX) -= true_.axial_drag * va * std::abs(va) * e;
  // Gyroscopic pitch–yaw coupling of the spin p (Eq. 6.17 with I_∥ p ≠ 0):
  // I_⊥ ω̇₁ = T₁ − I_∥ p ω₂, I_⊥ ω̇₂ = T₂ + I_∥ p ω₁.
  f[model::kOmega1] -= true_.inertia_ratio * p * z[model::kOmega2];
  f[model::kOmega2] += true_.inertia_ratio * p * z[model::kOmega1];
  d.head<model::kDartStateDim>() = f;
  return d;  // ṗ = 0: no roll torque
}

SimulatedThrower::TrueState SimulatedThrower::rk4(const TrueState& s, double h) const {
  const TrueState k1 = true_derivative(s);
  const TrueState k2 = true_derivative(s + 0.5 * h * k1);
  const TrueState k3 = true_derivative(s + 0.5 * h * k2);
  const TrueState k4 = true_derivative(s + h * k3);
  return s + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

double SimulatedThrower::tip_height(const TrueState& s) const {
  return nominal_.tip(s.head<model::kDartStateDim>()).z() - board_.params().surface_z;
}

bool SimulatedThrower::fly(double t, double level, double* t_cross, TrueState* s_cross) {
  auto height = [&](const TrueState& s) { return tip_height(s) + level; };
  while (true) {
    const double t_k = grid_t0_ + static_cast<double>(k_) * step_;
    if (!next_valid_) {
      next_ = rk4(s_, step_);
      next_valid_ = true;
    }
    const TrueState& next = next_;
    const double hn = height(next);
    if (!next.allFinite()) return false;
    if (hn <= 0.0) {
      const double h0 = height(s_);
      TrueState zs = s_;
      double h = 0.0;
      if (h0 > 0.0) {  // (always, after a step that ended above)
        h = sim::refine_crossing([&](double len) { return rk4(s_, len); }, height, step_, h0, hn,
                                 &zs);
      }
      if (t_k + h <= t) {
        *t_cross = t_k + h;
        *s_cross = zs;
        return true;
      }
    }
    if (t_k + step_ > t || static_cast<double>(k_) * step_ > kMaxFlight) break;
    s_ = next;
    next_valid_ = false;
    ++k_;
  }
  const double t_k = grid_t0_ + static_cast<double>(k_) * step_;
  const TrueState now = t > t_k ? rk4(s_, t - t_k) : s_;
  z_now_ = now.head<model::kDartStateDim>();
  return false;
}

void SimulatedThrower::hit_board(const TrueState& s, double t_cross, double t,
                                 const Pose& board_pose) {
  // Board pose at the crossing: linear between the previous advance() and this one.
  const double span = t - last_pose_t_;
  const double w = span > 0.0 ? std::clamp((t_cross - last_pose_t_) / span, 0.0, 1.0) : 1.0;
  const Pose pose = last_pose_ + w * (board_pose - last_pose_);
  const DartState z = s.head<model::kDartStateDim>();
  const Vec3 tip = nominal_.tip(z);
  const Vec2 b = model::world_to_board(pose, tip.head<2>());
  outcome_.impact_time = t_cross;
  outcome_.tip_world = tip;
  outcome_.impact_board = b;
  outcome_.area = board_.area_at(b);
  outcome_.miss_distance = (b - board_.target_position(target_)).norm();
  z_now_ = z;
  if (b.norm() <= board_.params().face_radius) {
    outcome_.impacted = true;
    phase_ = ThrowPhase::kStuck;
    z_impact_ = z;
    z_impact_.segment<3>(model::kVelX).setZero();
    z_impact_.tail<2>().setZero();
    impact_pose_ = pose;
    z_now_ = z_impact_;
  } else {
    phase_ = ThrowPhase::kMissedBoard;  // flies on to the wall
    s_ = s;
    k_ = 0;
    grid_t0_ = t_cross;  // the grid restarts at the crossing
    next_valid_ = false;
  }
}

void SimulatedThrower::advance(double t, const Pose& board_pose) {
  if (phase_ == ThrowPhase::kIdle || !(t >= t_now_)) return;
  double t_cross = 0.0;
  TrueState s_cross;
  if (phase_ == ThrowPhase::kHandHeld) {
    if (t < release_time_) {
      z_now_ = hand_.state(t - t0_);
    } else {
      phase_ = ThrowPhase::kAirborne;
    }
  }
  if (phase_ == ThrowPhase::kAirborne) {
    if (fly(t, 0.0, &t_cross, &s_cross)) {
      hit_board(s_cross, t_cross, t, board_pose);
    } else if (static_cast<double>(k_) * step_ > kMaxFlight) {
      phase_ = ThrowPhase::kMissedBoard;  // never arrived
      at_wall_ = true;
    }
  }
  if (phase_ == ThrowPhase::kMissedBoard && !at_wall_) {
    if (fly(t, true_.wall_depth, &t_cross, &s_cross)) {
      at_wall_ = true;
      z_now_ = s_cross.head<model::kDartStateDim>();
      z_now_.segment<3>(model::kVelX).setZero();
      z_now_.tail<2>().setZero();
    } else if (static_cast<double>(k_) * step_ > kMaxFlight) {
      at_wall_ = true;
    }
  }
  t_now_ = t;
  last_pose_ = board_pose;
  last_pose_t_ = t;
  pose_now_ = board_pose;
}

void SimulatedThrower::deflect(const Vec3& normal) {
  if (phase_ != ThrowPhase::kAirborne) return;
  Vec3 v = z_now_.segment<3>(model::kVelX);
  const double vn = v.dot(normal);
  if (!(vn < 0.0)) return;  // separating already
  v -= (1.0 + true_.collision_restitution) * vn * normal;
  z_now_.segment<3>(model::kVelX) = v;
  // The flight restarts from now: a new RK4 grid from t_now_ (as after the face crossing).
  const double spin = s_[model::kDartStateDim];
  s_.head<model::kDartStateDim>() = z_now_;
  s_[model::kDartStateDim] = spin;
  grid_t0_ = t_now_;
  k_ = 0;
  next_valid_ = false;
}

DartState SimulatedThrower::stuck_state(const Pose& pose) const {
  // The stuck dart moves with the board: rotated by Δφ about z and carried along.
  const Matrix3 R = rot_z(pose[2] - impact_pose_[2]);
  DartState z = z_impact_;
  Vec3 r = z_impact_.head<3>();
  r.head<2>() -= impact_pose_.head<2>();
  r = R * r;
  r.head<2>() += pose.head<2>();
  z.head<3>() = r;
  const Vec3 e = R * model::DartModel::axis(z_impact_);  // e_zD = (sψ cϑ, −sϑ, cψ cϑ)
  z[model::kPitch] = -std::asin(std::clamp(e.y(), -1.0, 1.0));
  z[model::kYaw] = std::atan2(e.x(), e.z());
  return z;
}

DartState SimulatedThrower::true_state() const {
  return phase_ == ThrowPhase::kStuck ? stuck_state(pose_now_) : z_now_;
}

std::array<Vec3, 3> SimulatedThrower::markers() const {
  const model::MarkerVector y = nominal_.markers(true_state());
  return {Vec3(y.segment<3>(0)), Vec3(y.segment<3>(3)), Vec3(y.segment<3>(6))};
}

}  // namespace dartcatch::sim

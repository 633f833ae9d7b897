#include "tracking/rotation_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace dartcatch::tracking {
namespace {

/// Unit vector of polar angle φ (counter-clockwise from 12 o'clock): [−sin φ, cos φ].
Vec2 direction(double phi) { return Vec2(-std::sin(phi), std::cos(phi)); }

/// The world's "up" in the coordinates of a board turned by φ: where a nose-down dart's flights
/// lean from its tip.
Vec2 lean(double phi) { return Vec2(std::sin(phi), std::cos(phi)); }

constexpr int kMaxPoints = 64;
constexpr int kRotations = 9;  ///< rotations tried across [−phi_max, phi_max], Eq. 6.49a's added
constexpr double kSpreadCap = 0.05;   ///< in a turn, gaps beyond this count no more [m]
constexpr double kEdgeGapCap = 0.01;  ///< … and for a dart placed at its edge [m]
/// A turn's dart before the last goes to where its flights lean, and away from where the last
/// one's will lean by this much of it (turn_preference).
constexpr double kLastLeanWeight = 0.5;
using Points = std::array<Vec2, kMaxPoints>;

/// A grid of points inside `area`, `margin` inside its edges (board coordinates).
int area_points(const model::Dartboard& board, const model::TargetArea& area, double margin,
                Points& out) {
  const auto [r1, r2] = board.ring_radii(area.ring);
  int n = 0;
  if (area.ring == model::Ring::kBull) {
    const double r = std::max(0.0, r2 - margin);
    out[static_cast<std::size_t>(n++)] = Vec2::Zero();
    for (const double f : {0.5, 1.0}) {
      for (int k = 0; k < 8; ++k) {
        out[static_cast<std::size_t>(n++)] = f * r * direction(k * std::numbers::pi / 4.0);
      }
    }
    return n;
  }
  const double lo = r1 + margin, hi = std::max(lo, r2 - margin);
  if (area.ring == model::Ring::kOuterBull) {
    for (const double f : {0.0, 1.0}) {
      for (int k = 0; k < 16; ++k) {
        out[static_cast<std::size_t>(n++)] =
            (lo + f * (hi - lo)) * direction(k * std::numbers::pi / 8.0);
      }
    }
    return n;
  }
  const int radial = hi - lo > 0.02 ? 5 : 3;
  const double centre = board.segment_angle(area.number);
  for (int i = 0; i < radial; ++i) {
    const double r = lo + (hi - lo) * i / (radial - 1);
    const double half = std::max(0.0, std::numbers::pi / model::kNumSegments - margin / r);
    for (int k = 0; k < 7; ++k) {
      out[static_cast<std::size_t>(n++)] = r * direction(centre + half * (k - 3) / 3.0);
    }
  }
  return n;
}

}  // namespace

RotationPlannerParams parse_rotation_planner_params(const ConfigNode& node) {
  RotationPlannerParams p{};
  p.k_phi = node.number("k_phi", 0.0, 1.0, "1");
  p.r_min = node.number("r_min", 0.0, 0.5, "m");
  p.phi_max = node.number("phi_max", 0.0, 3.2, "rad");
  p.phi_reach = node.has("phi_reach") ? node.number("phi_reach", 0.0, 3.2, "rad") : p.phi_max;
  p.turn_phi = node.has("turn_phi") ? node.number("turn_phi", 0.0, 3.2, "rad") : p.phi_max;
  if (p.phi_reach < p.phi_max) {
    throw node.error("phi_reach", std::to_string(p.phi_reach) + " rad is below phi_max (" +
                                      std::to_string(p.phi_max) +
                                      " rad): the reach extends the rotation, it cannot narrow it");
  }
  p.radius_margin = node.number("radius_margin", 0.0, 0.1, "m");
  // Optional: configurations (and throw logs) from before the seen impact have none.
  p.aim_offset =
      node.has("aim_offset") ? Vec2(node.vector<2>("aim_offset", -0.01, 0.01, "m")) : Vec2::Zero();
  const ConfigNode c = node.child("clearance");
  p.clearance.margin = c.number("margin", 0.0, 0.05, "m");
  p.clearance.edge_margin = c.number("edge_margin", 0.0, 0.01, "m");
  p.clearance.arrival_pitch = c.number("arrival_pitch", 0.0, 1.2, "rad");
  p.clearance.rotation_cost = c.number("rotation_cost", 0.0, 10.0, "m/rad");
  p.clearance.commit_time = c.has("commit_time") ? c.number("commit_time", 0.0, 1.0, "s") : 0.0;
  c.reject_unknown_keys();
  node.reject_unknown_keys();
  return p;
}

double turn_wait_phi(const RotationPlannerParams& params, double workspace_phi, int stuck_darts) {
  const double phi = std::min(params.turn_phi, workspace_phi);
  if (stuck_darts <= 0) return phi;
  return stuck_darts == 1 ? -phi : 0.0;
}

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kRotationClipped:
      return "rotation clipped (target still hit)";
    case PlanStatus::kTranslationClipped:
      return "translation clipped (target missed)";
    case PlanStatus::kInvalidInput:
      return "invalid input";
    case PlanStatus::kRotationExtended:
      return "rotation beyond phi_max to reach (target still hit)";
  }
  return "?";
}

RotationPlanner::RotationPlanner(const RotationPlannerParams& params,
                                 const model::BoardParams& board, const model::RobotParams& robot,
                                 const model::DartBody& body)
    : params_(params),
      board_(board),
      workspace_radius_(std::max(0.0, robot.workspace_radius - params.radius_margin)),
      workspace_phi_(std::min(robot.workspace_phi, params.phi_max)),
      reach_phi_(std::max(workspace_phi_, std::min(robot.workspace_phi, params.phi_reach))),
      robot_phi_(robot.workspace_phi),
      body_(body) {}

void RotationPlanner::reach(const Vec2& rp, const model::TargetPoint& t, double limit,
                            double& phi_set, Vec2& r_set, PlanStatus& status) const {
  // ‖r_set(φ)‖² = ‖r̂_p‖² + r_t² − 2 ‖r̂_p‖ r_t cos(φ + φ_t − φ_i) (Eq. 6.50), φ_i the impact's
  // polar angle: shortest at φ* = φ_i − φ_t, within the radius R for |φ − φ*| ≤ Δ,
  // cos Δ = (‖r̂_p‖² + r_t² − R²) / (2 ‖r̂_p‖ r_t). Of that interval, the φ nearest φ_set
  // (a hair inside R), limited to ±reach_phi_.
  const double d = rp.norm();
  if (d <= 0.0) return;
  const double R = workspace_radius_ * (1.0 - 1e-9);
  const double star = std::remainder(std::atan2(-rp.x(), rp.y()) - t.phi, 2.0 * std::numbers::pi);
  const double c = (d * d + t.r * t.r - R * R) / (2.0 * d * t.r);
  const double half = c >= 1.0 ? 0.0 : std::acos(std::max(-1.0, c));
  const double off = std::remainder(phi_set - star, 2.0 * std::numbers::pi);
  const double phi = std::clamp(star + std::clamp(off, -half, half), -limit, limit);
  const Vec2 r = rp - t.r * direction(phi + t.phi);
  if (r.norm() >= r_set.norm()) return;  // no nearer than the plan within phi_max
  phi_set = phi;
  r_set = r;
  status = PlanStatus::kRotationExtended;
}

Vec2 RotationPlanner::turn_preference(double phi) const {
  return lean(phi) -
         kLastLeanWeight * lean(turn_wait_phi(params_, robot_phi_, kMaxPlanStuckDarts - 1));
}

double RotationPlanner::gap_at(const PlanInput& in, const Vec3& axis, const Vec3& velocity,
                               const Vec2& b, double phi) const {
  // The incoming dart in board coordinates: its tip on b in the face, its axis turned by −φ.
  const double c = std::cos(phi), s = std::sin(phi);
  model::DartPose incoming;
  incoming.tip = Vec3(b.x(), b.y(), 0.0);
  incoming.axis = Vec3(c * axis.x() + s * axis.y(), -s * axis.x() + c * axis.y(), axis.z());
  const double speed = velocity.norm();
  const Vec3 back = speed > 1e-9 ? Vec3(-velocity / speed) : incoming.axis;
  const Vec3 back_b(c * back.x() + s * back.y(), -s * back.x() + c * back.y(), back.z());
  double gap = std::numeric_limits<double>::infinity();
  for (int i = 0; i < in.stuck_count; ++i) {
    gap = std::min(gap, model::clearance(incoming, in.stuck[static_cast<std::size_t>(i)], body_,
                                         body_.length, back_b)
                            .gap);
  }
  return gap;
}

RotationPlanner::Choice RotationPlanner::choose(const PlanInput& in, const Vec3& axis,
                                                const Vec3& velocity, double phi_nominal,
                                                double centre, bool use_last) const {
  const ClearanceParams& cp = params_.clearance;
  const Vec2 target = board_.target_position(in.target);
  const Vec2& rp = in.predicted_impact;
  // ±phi_max around `centre` (0, or a turn's waiting rotation), within the rotations allowed.
  const double limit =
      turn_ ? std::max(workspace_phi_, std::min(robot_phi_, params_.turn_phi)) : workspace_phi_;
  const double lo = std::max(centre - workspace_phi_, -limit);
  const double hi = std::min(centre + workspace_phi_, limit);
  std::array<double, kRotations + 1> rotations{};
  for (int k = 0; k < kRotations; ++k) {
    rotations[static_cast<std::size_t>(k)] = lo + (hi - lo) * k / (kRotations - 1);
  }
  rotations[kRotations] = phi_nominal;
  // In a turn: a dart before the last at its edge (turn_preference), the last one with the
  // widest gap (safest against the prediction's error); else the nearest plan.
  const bool edge = turn_ && in.stuck_count < kMaxPlanStuckDarts - 1;
  const double spread = turn_ ? 1.0 : 0.0;
  auto cost = [&](const Vec2& b, double phi, bool inside, double gap) {
    const double rotation = cp.rotation_cost * std::abs(phi - phi_nominal);
    if (edge) {
      return (inside ? 0.0 : 1.0) + rotation - (b - target).dot(turn_preference(phi)) -
             std::min(gap, kEdgeGapCap);
    }
    return (inside ? 0.0 : 1.0) + (b - target).norm() + rotation -
           spread * std::min(gap, kSpreadCap);
  };
  Choice best, widest;
  double best_cost = std::numeric_limits<double>::infinity();
  widest.gap = -std::numeric_limits<double>::infinity();
  auto consider = [&](const Vec2& b, double phi, bool inside) {
    const Vec2 r_set = rp - model::board_to_world(Pose(0.0, 0.0, phi), b);
    if (r_set.norm() > workspace_radius_) return;
    const double gap = gap_at(in, axis, velocity, b, phi);
    if (inside && gap > widest.gap) widest = {b, phi, r_set, gap, true, true};
    if (gap < cp.margin) return;
    const double c = cost(b, phi, inside, gap);
    if (c < best_cost) {
      best_cost = c;
      best = {b, phi, r_set, gap, inside, true};
    }
  };
  Points points;
  const int n = area_points(board_, in.target, cp.edge_margin, points);
  for (int i = 0; i < n; ++i) {
    for (const double phi : rotations) consider(points[static_cast<std::size_t>(i)], phi, true);
  }
  if (!best.found) {  // no free point in the area: the free points around it
    const double face = board_.params().face_radius;
    for (int ring = 1; ring <= 5; ++ring) {
      for (int k = 0; k < 12; ++k) {
        const Vec2 b = target + 0.008 * ring * direction(k * std::numbers::pi / 6.0);
        if (b.norm() > face || board_.area_at(b) == in.target) continue;
        for (const double phi : rotations) consider(b, phi, false);
      }
    }
  }
  if (use_last && have_choice_) {
    const bool inside = board_.area_at(last_point_) == in.target;
    const Vec2 r_set = rp - model::board_to_world(Pose(0.0, 0.0, last_phi_), last_point_);
    const double gap = gap_at(in, axis, velocity, last_point_, last_phi_);
    // Kept while it stays free: a catch's move is not sent elsewhere by a small change in the
    // prediction; within commit_time of the impact while it clears at all (a late move would
    // not be finished at the impact).
    const bool late = in.time_to_impact < cp.commit_time;
    const bool keep = late ? gap >= 0.0 : best.found && inside >= best.inside && gap >= cp.margin;
    if (keep && r_set.norm() <= workspace_radius_) {
      best = {last_point_, last_phi_, r_set, gap, inside, true};
    }
  }
  return best.found ? best : widest;
}

bool RotationPlanner::area_free(const PlanInput& in) const {
  if (!model::is_target(in.target)) return false;
  if (in.stuck_count <= 0) return true;
  // The board where it waits (home, or a turn's waiting rotation), the target point on the impact.
  const double wait = wait_phi();
  PlanInput home = in;
  home.predicted_impact =
      model::board_to_world(Pose(0.0, 0.0, wait), board_.target_position(in.target));
  const double pitch = params_.clearance.arrival_pitch;
  const Vec3 axis(0.0, std::sin(pitch), std::cos(pitch));  // nose-down: the flights above the tip
  const Choice c = choose(home, axis, -axis, wait, wait, false);
  return c.found && c.inside && c.gap >= params_.clearance.margin;
}

PlanStatus RotationPlanner::plan(const PlanInput& in, PlanOutput& out) {
  const Vec2& rp = in.predicted_impact;
  if (!rp.allFinite() || !model::is_target(in.target)) return PlanStatus::kInvalidInput;

  // Eq. 6.49b: the polar angle of the impact, held while the impact is near the origin.
  if (rp.squaredNorm() > params_.r_min * params_.r_min) phi_p_ = std::atan2(-rp.x(), rp.y());

  model::TargetPoint t = board_.target_point(in.target);
  if (!params_.aim_offset.isZero()) {
    const Vec2 b = t.r * direction(t.phi) + params_.aim_offset;
    t.r = b.norm();
    t.phi = std::atan2(-b.x(), b.y());
  }
  const bool centre =
      in.target.ring == model::Ring::kBull || in.target.ring == model::Ring::kOuterBull;
  // Eq. 6.49a (difference wrapped, see header); bulls: pure translation. In a turn the board
  // keeps the rotation it waited at (turn_wait_phi).
  const double wait = wait_phi();
  double phi_set = turn_ ? wait
                   : centre
                       ? 0.0
                       : params_.k_phi * std::remainder(phi_p_ - t.phi, 2.0 * std::numbers::pi);
  PlanStatus status = PlanStatus::kOk;
  if (!turn_ && std::abs(phi_set) > workspace_phi_) {
    phi_set = std::clamp(phi_set, -workspace_phi_, workspace_phi_);
    status = PlanStatus::kRotationClipped;
  }
  // Eq. 6.50
  Vec2 r_set = rp - t.r * direction(phi_set + t.phi);
  const double reach_limit = turn_ ? std::max(reach_phi_, std::abs(wait)) : reach_phi_;
  if (r_set.norm() > workspace_radius_ && reach_limit > workspace_phi_ && t.r > 0.0) {
    reach(rp, t, reach_limit, phi_set, r_set, status);
  }
  const double norm = r_set.norm();
  if (norm > workspace_radius_) {
    r_set *= workspace_radius_ / norm;
    status = PlanStatus::kTranslationClipped;
  }
  out.target_point = board_.target_position(in.target);
  out.blocked = false;
  out.gap = std::numeric_limits<double>::infinity();
  if (turn_ && in.stuck_count == 0) {
    // The first dart of a turn: the board at its waiting rotation, the point at the area's edge
    // its flights lean towards — the rest of the area stays free.
    const double phi = wait;
    const Vec2 towards = turn_preference(phi);
    Points points;
    const int n = area_points(board_, in.target, params_.clearance.edge_margin, points);
    Vec2 best = out.target_point;
    for (int i = 0; i < n; ++i) {
      const Vec2& b = points[static_cast<std::size_t>(i)];
      if ((b - out.target_point).dot(towards) > (best - out.target_point).dot(towards) + 1e-9) {
        best = b;
      }
    }
    const Vec2 r = rp - model::board_to_world(Pose(0.0, 0.0, phi), best);
    if (r.norm() <= workspace_radius_) {
      phi_set = phi;
      r_set = r;
      out.target_point = best;
      status = PlanStatus::kOk;
    }
  }
  if (in.stuck_count > 0 && in.incoming_axis.allFinite()) {
    const Choice c = choose(in, in.incoming_axis, in.incoming_velocity, phi_set, wait, true);
    if (c.found) {
      phi_set = c.phi;
      r_set = c.r_set;
      out.target_point = c.point;
      out.gap = c.gap;
      out.blocked = !(c.inside && c.gap >= params_.clearance.margin);
      status = !turn_ && std::abs(phi_set) >= workspace_phi_ ? PlanStatus::kRotationClipped
                                                             : PlanStatus::kOk;
      have_choice_ = true;
      last_point_ = c.point;
      last_phi_ = c.phi;
    }
  }
  out.new_set_point = Pose(r_set.x(), r_set.y(), phi_set);
  out.phi_p = phi_p_;
  out.clipped = status != PlanStatus::kOk;
  return status;
}

}  // namespace dartcatch::tracking

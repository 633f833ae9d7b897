#include "tracking/rotation_planner.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dartcatch::tracking {
namespace {

/// Unit vector of polar angle φ (counter-clockwise from 12 o'clock): [−sin φ, cos φ].
Vec2 direction(double phi) { return Vec2(-std::sin(phi), std::cos(phi)); }

}  // namespace

RotationPlannerParams parse_rotation_planner_params(const ConfigNode& node) {
  RotationPlannerParams p{};
  p.k_phi = node.number("k_phi", 0.0, 1.0, "1");
  p.r_min = node.number("r_min", 0.0, 0.5, "m");
  p.phi_max = node.number("phi_max", 0.0, 3.2, "rad");
  p.radius_margin = node.number("radius_margin", 0.0, 0.1, "m");
  // Optional: configurations (and throw logs) from before the seen impact have none.
  p.aim_offset =
      node.has("aim_offset") ? Vec2(node.vector<2>("aim_offset", -0.01, 0.01, "m")) : Vec2::Zero();
  node.reject_unknown_keys();
  return p;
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
  }
  return "?";
}

RotationPlanner::RotationPlanner(const RotationPlannerParams& params,
                                 const model::BoardParams& board, const model::RobotParams& robot)
    : params_(params),
      board_(board),
      workspace_radius_(std::max(0.0, robot.workspace_radius - params.radius_margin)),
      workspace_phi_(std::min(robot.workspace_phi, params.phi_max)) {}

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
  // Eq. 6.49a (difference wrapped, see header); bulls: pure translation.
  double phi_set =
      centre ? 0.0 : params_.k_phi * std::remainder(phi_p_ - t.phi, 2.0 * std::numbers::pi);
  PlanStatus status = PlanStatus::kOk;
  if (std::abs(phi_set) > workspace_phi_) {
    phi_set = std::clamp(phi_set, -workspace_phi_, workspace_phi_);
    status = PlanStatus::kRotationClipped;
  }
  // Eq. 6.50
  Vec2 r_set = rp - t.r * direction(phi_set + t.phi);
  const double norm = r_set.norm();
  if (norm > workspace_radius_) {
    r_set *= workspace_radius_ / norm;
    status = PlanStatus::kTranslationClipped;
  }
  out.new_set_point = Pose(r_set.x(), r_set.y(), phi_set);
  out.phi_p = phi_p_;
  out.clipped = status != PlanStatus::kOk;
  return status;
}

}  // namespace dartcatch::tracking

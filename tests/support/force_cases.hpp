#pragma once
// Seeded random instances of the cable force distribution problem (thesis Eq. 3.2) for the force
// tests and benchmarks: a realisable pose of the shipped robot, a wrench and τ_d.

#include <random>
#include <sstream>
#include <string>

#include "common/types.hpp"
#include "control/force_distribution.hpp"
#include "model/cable_robot.hpp"
#include "support/test_config.hpp"

namespace dartcatch::test {

struct ForceCase {
  Pose x = Pose::Zero();
  Jacobian J = Jacobian::Zero();
  Wrench f_d = Wrench::Zero();
  control::CableForceBounds bounds;
};

inline const model::CableRobot& shipped_robot() {
  static const model::CableRobot r(shipped_config().robot);
  return r;
}

/// Pose uniform in the configured workspace disk and |φ| ≤ phi_max (re-drawn until the inverse
/// kinematics succeeds); force uniform in a disk of radius force_max around gravity, |M_z| ≤
/// moment_max; τ_d uniform in [τ_min, τ_max] (the same for all cables with probability ½).
/// With per_cable = true the limits differ per cable (τ_min ∈ [5, 30], τ_max ∈ [200, 320] N).
inline ForceCase random_force_case(std::mt19937& rng, double force_max = 350.0,
                                   double moment_max = 40.0, bool per_cable = false) {
  const auto& cfg = shipped_config();
  const auto& robot = shipped_robot();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  ForceCase c;
  const double R = cfg.robot.workspace_radius;
  const double phi_max = std::min(cfg.robot.workspace_phi, 1.0);
  CableVector q;
  do {
    Vec2 p;
    do p = Vec2(u(rng), u(rng)) * R;
    while (p.norm() > R);
    c.x = Pose(p.x(), p.y(), u(rng) * phi_max);
  } while (robot.inverse_kinematics(c.x, q, &c.J) != model::PoseStatus::kOk);
  Vec2 f;
  do f = Vec2(u(rng), u(rng)) * force_max;
  while (f.norm() > force_max);
  c.f_d = robot.gravity_wrench() + Wrench(f.x(), f.y(), u(rng) * moment_max);
  const auto& l = cfg.controller.forces;
  c.bounds = control::CableForceBounds::uniform(l);
  if (per_cable) {
    for (int i = 0; i < kNumCables; ++i) {
      c.bounds.tau_min[i] = 5.0 + 25.0 * u01(rng);
      c.bounds.tau_max[i] = 200.0 + 120.0 * u01(rng);
    }
  }
  if (u01(rng) < 0.5) {
    c.bounds.tau_d.setConstant(l.tau_min + (l.tau_max - l.tau_min) * u01(rng));
  } else {
    for (int i = 0; i < kNumCables; ++i) {
      c.bounds.tau_d[i] =
          c.bounds.tau_min[i] + (c.bounds.tau_max[i] - c.bounds.tau_min[i]) * u01(rng);
    }
  }
  return c;
}

/// The case in full precision, for failure messages.
inline std::string describe(const ForceCase& c) {
  std::ostringstream s;
  s.precision(17);
  s << "x = [" << c.x.transpose() << "], f_d = [" << c.f_d.transpose() << "], tau_min = ["
    << c.bounds.tau_min.transpose() << "], tau_max = [" << c.bounds.tau_max.transpose()
    << "], tau_d = [" << c.bounds.tau_d.transpose() << "]";
  return s.str();
}

}  // namespace dartcatch::test

#pragma once
// Shared helpers of the OTG tests: default parameters from the shipped motion.yaml and a
// recorder that runs the generator and keeps every sample.

#include <string>
#include <vector>

#include "control/controller_params.hpp"
#include "motion/trajectory_generator.hpp"

namespace dartcatch::motion::testing {

/// The shipped motion.yaml with the controller's sample time from controller.yaml (read
/// directly rather than through config::load_config so that these tests only depend on the two
/// files they use).
inline const MotionParams& shipped_motion() {
  static const MotionParams p = [] {
    const std::string dir = std::string(DARTCATCH_SOURCE_DIR) + "/resources/config/";
    const auto controller =
        control::parse_controller_params(ConfigNode::load_file(dir + "controller.yaml"));
    return parse_motion_params(ConfigNode::load_file(dir + "motion.yaml"), controller.sample_time);
  }();
  return p;
}

inline MotionParams shipped_motion(JerkFilterType type) {
  MotionParams p = shipped_motion();
  p.filter.type = type;
  return p;
}

struct Sample {
  TrajectoryPoint out;
  TrajectoryPoint unfiltered;
  Pose target;
  OtgStatus status;
  OtgCase translation_case;
};

/// Steps `otg` towards `target` (switching to `target2` at step `switch_at` if ≥ 0) until it
/// reports kFinished or `max_steps` pass; returns every sample.
inline std::vector<Sample> run(TrajectoryGenerator& otg, const Pose& target, int max_steps,
                               const Pose& target2 = Pose::Zero(), int switch_at = -1) {
  std::vector<Sample> s;
  s.reserve(static_cast<std::size_t>(max_steps));
  for (int k = 0; k < max_steps; ++k) {
    const Pose t = (switch_at >= 0 && k >= switch_at) ? target2 : target;
    TrajectoryPoint out;
    const OtgStatus st = otg.step(t, out);
    s.push_back({out, otg.unfiltered(), t, st, otg.translation_case()});
    if (st == OtgStatus::kFinished) break;
  }
  return s;
}

/// Index of the first sample from which on the status is kFinished, or -1.
inline int finish_index(const std::vector<Sample>& s) {
  return !s.empty() && s.back().status == OtgStatus::kFinished ? static_cast<int>(s.size()) - 1
                                                               : -1;
}

/// Index of the first sample of the unfiltered trajectory at rest on its final target.
inline int unfiltered_finish_index(const std::vector<Sample>& s) {
  int k = static_cast<int>(s.size());
  while (k > 0 && s[static_cast<std::size_t>(k - 1)].unfiltered.velocity.isZero(0.0) &&
         s[static_cast<std::size_t>(k - 1)].unfiltered.position == s.back().target) {
    --k;
  }
  return k;
}

}  // namespace dartcatch::motion::testing

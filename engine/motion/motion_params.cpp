// Parsing and validation of MotionParams (resources/config/motion.yaml).

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "motion/jerk_filter.hpp"
#include "motion/trajectory.hpp"

namespace dartcatch::motion {
namespace {

// Allowed ranges, shared by the YAML parser and validate_motion_params so that both give the
// same answer (and the same message).
struct Range {
  const char* name;
  double lo;
  double hi;
  const char* unit;
};
constexpr Range kVMax{"limits.v_max", 1e-3, 20.0, "m/s"};
constexpr Range kAMax{"limits.a_max", 1e-2, 1000.0, "m/s²"};
constexpr Range kOmegaMax{"limits.omega_max", 1e-3, 200.0, "rad/s"};
constexpr Range kOmegaDotMax{"limits.omega_dot_max", 1e-2, 10000.0, "rad/s²"};
constexpr Range kJerkStep{"jerk_filter.jerk_step", 1.0, 1e7, "m/s³"};
constexpr Range kIirOrder{"jerk_filter.iir_order", 1, kMaxIirOrder, "1"};
constexpr Range kIirPole{"jerk_filter.iir_pole", -1e5, -1.0, "1/s"};
constexpr Range kSampleTime{"sample_time", 1e-6, 0.1, "s"};

void check(const Range& r, double value) {
  if (!(value >= r.lo && value <= r.hi)) {  // also rejects NaN
    std::ostringstream os;
    os << "motion parameter '" << r.name << "' = " << value << " is out of range [" << r.lo << ", "
       << r.hi << "] " << r.unit;
    throw std::invalid_argument(os.str());
  }
}

// Cross-field checks; returns an empty string when fine, else the key and the reason.
void cross_check(const MotionParams& p, std::string& key, std::string& reason) {
  // The two-sample termination (Step VI) passes through speeds up to 3 a_max T_s.
  if (p.limits.v_max < 3.0 * p.limits.a_max * p.sample_time) {
    key = "limits.v_max";
    reason = "must be at least 3 · a_max · T_s (the set-point must be reachable within a cycle)";
    return;
  }
  if (p.limits.omega_max < 3.0 * p.limits.omega_dot_max * p.sample_time) {
    key = "limits.omega_max";
    reason = "must be at least 3 · omega_dot_max · T_s";
    return;
  }
  const double n = p.limits.a_max / (p.filter.jerk_step * p.sample_time);
  if (p.filter.type == JerkFilterType::kFir && !(n <= kMaxFirLength)) {
    std::ostringstream os;
    os << "gives an FIR length a_max / (j_step T_s) = " << n << " above the maximum "
       << kMaxFirLength << " (Eq. 4.36); raise jerk_step";
    key = "jerk_filter.jerk_step";
    reason = os.str();
  }
}

}  // namespace

int compute_fir_length(double a_max, double jerk_step, double sample_time) {
  const double n = a_max / (jerk_step * sample_time);
  // Eq. 4.36 rounds up; a relative guard keeps 80.00000000000001 (rounding of T_s = 1/8000)
  // from becoming 81.
  const double n_up = std::ceil(n * (1.0 - 1e-9));
  if (!(n_up >= 1.0 && n_up <= kMaxFirLength)) {
    std::ostringstream os;
    os << "FIR length a_max / (j_step T_s) = " << n << " is out of range [1, " << kMaxFirLength
       << "]";
    throw std::invalid_argument(os.str());
  }
  return static_cast<int>(n_up);
}

namespace {
/// Rest-to-rest time of distance d at |v| ≤ v_max, |a| ≤ a_max [s].
double profile_time(double d, double v_max, double a_max) {
  if (d <= 0.0) return 0.0;
  if (d <= v_max * v_max / a_max) return 2.0 * std::sqrt(d / a_max);
  return d / v_max + v_max / a_max;
}
}  // namespace

double rest_to_rest_time(const MotionParams& p, const Pose& from, const Pose& to) {
  const double tr =
      profile_time((to.head<2>() - from.head<2>()).norm(), p.limits.v_max, p.limits.a_max);
  const double rot =
      profile_time(std::abs(to.z() - from.z()), p.limits.omega_max, p.limits.omega_dot_max);
  double filter = 0.0;
  if (p.filter.type == JerkFilterType::kFir) filter = fir_length(p) * p.sample_time;
  if (p.filter.type == JerkFilterType::kIir) filter = p.filter.iir_order / -p.filter.iir_pole;
  return std::max(tr, rot) + filter;
}

int fir_length(const MotionParams& params) {
  return compute_fir_length(params.limits.a_max, params.filter.jerk_step, params.sample_time);
}

void validate_motion_params(const MotionParams& p) {
  check(kVMax, p.limits.v_max);
  check(kAMax, p.limits.a_max);
  check(kOmegaMax, p.limits.omega_max);
  check(kOmegaDotMax, p.limits.omega_dot_max);
  check(kSampleTime, p.sample_time);
  check(kJerkStep, p.filter.jerk_step);
  check(kIirOrder, p.filter.iir_order);
  check(kIirPole, p.filter.iir_pole);
  if (p.filter.type != JerkFilterType::kNone && p.filter.type != JerkFilterType::kFir &&
      p.filter.type != JerkFilterType::kIir) {
    throw std::invalid_argument("motion parameter 'jerk_filter.type' is not none, fir or iir");
  }
  std::string key;
  std::string reason;
  cross_check(p, key, reason);
  if (!key.empty()) {
    throw std::invalid_argument("motion parameter '" + key + "' " + reason);
  }
}

MotionParams parse_motion_params(const ConfigNode& node, double sample_time) {
  MotionParams p{};
  p.sample_time = sample_time;
  check(kSampleTime, sample_time);
  const ConfigNode l = node.child("limits");
  p.limits.v_max = l.number("v_max", kVMax.lo, kVMax.hi, kVMax.unit);
  p.limits.a_max = l.number("a_max", kAMax.lo, kAMax.hi, kAMax.unit);
  p.limits.omega_max = l.number("omega_max", kOmegaMax.lo, kOmegaMax.hi, kOmegaMax.unit);
  p.limits.omega_dot_max =
      l.number("omega_dot_max", kOmegaDotMax.lo, kOmegaDotMax.hi, kOmegaDotMax.unit);
  l.reject_unknown_keys();
  const ConfigNode f = node.child("jerk_filter");
  const std::string type = f.choice("type", {"none", "fir", "iir"});
  p.filter.type = type == "none"  ? JerkFilterType::kNone
                  : type == "fir" ? JerkFilterType::kFir
                                  : JerkFilterType::kIir;
  p.filter.jerk_step = f.number("jerk_step", kJerkStep.lo, kJerkStep.hi, kJerkStep.unit);
  p.filter.iir_order = static_cast<int>(f.integer("iir_order", 1, kMaxIirOrder));
  p.filter.iir_pole = f.number("iir_pole", kIirPole.lo, kIirPole.hi, kIirPole.unit);
  f.reject_unknown_keys();
  node.reject_unknown_keys();
  std::string key;
  std::string reason;
  cross_check(p, key, reason);
  if (!key.empty()) throw node.error(key, reason);
  return p;
}

}  // namespace dartcatch::motion

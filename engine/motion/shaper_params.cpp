#include "motion/shaper_params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "motion/shaper_design.hpp"

namespace dartcatch::motion {
namespace {

void require(bool ok, const char* field, double value, const std::string& allowed) {
  if (ok) return;
  std::ostringstream s;
  s << "shaper parameter '" << field << "' = " << value << " is invalid: " << allowed;
  throw std::invalid_argument(s.str());
}

std::string range(double lo, double hi, const char* unit) {
  std::ostringstream s;
  s << "allowed range [" << lo << ", " << hi << "] " << unit;
  return s.str();
}

}  // namespace

std::string_view to_string(ShaperType type) {
  switch (type) {
    case ShaperType::kNone:
      return "none";
    case ShaperType::kNotch:
      return "notch";
    case ShaperType::kZv:
      return "zv";
    case ShaperType::kZvd:
      return "zvd";
    case ShaperType::kEi:
      return "ei";
    case ShaperType::kRobust:
      return "robust";
  }
  return "?";
}

void validate_shaper_params(const ShaperParams& p) {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  require(in(p.sample_time, 1e-5, 1e-2), "sample_time", p.sample_time, range(1e-5, 1e-2, "s"));
  const double nyquist = 0.5 / p.sample_time;
  require(in(p.frequency, 0.5, 0.25 * nyquist), "frequency", p.frequency,
          range(0.5, 0.25 * nyquist, "Hz (up to a quarter of the Nyquist frequency)"));
  require(in(p.damping, 0.0, 0.5), "damping", p.damping, range(0.0, 0.5, "1"));
  require(in(p.notch_bandwidth, 0.1, 0.25 * nyquist), "notch_bandwidth", p.notch_bandwidth,
          range(0.1, 0.25 * nyquist, "Hz"));
  require(in(p.ei_tolerance, 0.005, 0.3), "ei_tolerance", p.ei_tolerance, range(0.005, 0.3, "1"));
  require(in(p.robust_tolerance, 0.005, 0.5), "robust_tolerance", p.robust_tolerance,
          range(0.005, 0.5, "1"));
  require(in(p.robust_band, 0.01, 0.6), "robust_band", p.robust_band, range(0.01, 0.6, "1"));
  require(p.robust_max_stages >= 1 && p.robust_max_stages <= 6, "robust_max_stages",
          p.robust_max_stages, "allowed range [1, 6] (2^stages impulses)");
  require(in(p.max_duration, 0.01, 5.0), "max_duration", p.max_duration, range(0.01, 5.0, "s"));
  require(in(p.deadline_margin, -1.0, 1.0), "deadline_margin", p.deadline_margin,
          range(-1.0, 1.0, "s"));
  require(in(p.correction_lead, -1.0, 1.0), "correction_lead", p.correction_lead,
          range(-1.0, 1.0, "s"));
}

ShaperParams parse_shaper_params(const ConfigNode& node, double sample_time) {
  ShaperParams p;
  p.sample_time = sample_time;
  const std::string type = node.choice("type", {"none", "notch", "zv", "zvd", "ei", "robust"});
  if (type == "none") p.type = ShaperType::kNone;
  if (type == "notch") p.type = ShaperType::kNotch;
  if (type == "zv") p.type = ShaperType::kZv;
  if (type == "zvd") p.type = ShaperType::kZvd;
  if (type == "ei") p.type = ShaperType::kEi;
  if (type == "robust") p.type = ShaperType::kRobust;
  const double nyquist = 0.5 / sample_time;
  p.frequency = node.number("frequency", 0.5, 0.25 * nyquist, "Hz");
  p.damping = node.number("damping", 0.0, 0.5, "1");
  p.max_duration = node.number("max_duration", 0.01, 5.0, "s");
  p.deadline_margin = node.number("deadline_margin", -1.0, 1.0, "s");
  // Optional: configurations (and logs) from before it run every change shaped.
  if (node.has("correction_lead"))
    p.correction_lead = node.number("correction_lead", -1.0, 1.0, "s");
  const ConfigNode n = node.child("notch");
  p.notch_bandwidth = n.number("bandwidth", 0.1, 0.25 * nyquist, "Hz");
  n.reject_unknown_keys();
  const ConfigNode e = node.child("ei");
  p.ei_tolerance = e.number("tolerance", 0.005, 0.3, "1");
  e.reject_unknown_keys();
  const ConfigNode r = node.child("robust");
  p.robust_tolerance = r.number("tolerance", 0.005, 0.5, "1");
  p.robust_band = r.number("band", 0.01, 0.6, "1");
  p.robust_max_stages = static_cast<int>(r.integer("max_stages", 1, 6));
  r.reject_unknown_keys();
  node.reject_unknown_keys();
  try {
    validate_shaper_params(p);
    (void)design_shaper(p);  // a band that cannot be met is a configuration error too
  } catch (const std::invalid_argument& ex) {
    throw node.error("type", ex.what());
  }
  return p;
}

}  // namespace dartcatch::motion

#include "calibration/frame_deviation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace dartcatch::calibration {
namespace {

/// Linear interpolation of x in `s` at t; `hint` is advanced monotonically. NaN outside.
double x_at(const std::vector<PoseSample>& s, double t, std::size_t& hint, double* gap) {
  while (hint + 1 < s.size() && s[hint + 1].time < t) ++hint;
  if (s.empty() || hint + 1 >= s.size() || t < s[hint].time) return std::nan("");
  const PoseSample& a = s[hint];
  const PoseSample& b = s[hint + 1];
  if (gap != nullptr) *gap = b.time - a.time;
  const double w = b.time > a.time ? (t - a.time) / (b.time - a.time) : 0.0;
  return a.pose.x() + w * (b.pose.x() - a.pose.x());
}

}  // namespace

DeviationSeries deviation_series(const std::vector<PoseSample>& measured,
                                 const std::vector<PoseSample>& fk, double start, double rate,
                                 double max_gap) {
  DeviationSeries out;
  out.rate = rate;
  if (!(rate > 0.0)) {
    out.message = "the sample rate must be positive";
    return out;
  }
  std::size_t hm = 0, hf = 0;
  for (long k = 0;; ++k) {
    const double t = start + static_cast<double>(k) / rate;
    double gap = 0.0;
    const double xm = x_at(measured, t, hm, &gap);
    const double xf = x_at(fk, t, hf, nullptr);
    if (std::isnan(xm) || std::isnan(xf)) break;
    if (gap > max_gap) {
      std::ostringstream os;
      os.precision(3);
      os << "the board's markers were not seen for " << gap << " s at t = " << t << " s (at most "
         << max_gap << " s)";
      out.x.clear();
      out.message = os.str();
      return out;
    }
    out.x.push_back(xm - xf);
  }
  if (out.x.empty()) out.message = "the camera and encoder records do not overlap after the move";
  return out;
}

}  // namespace dartcatch::calibration

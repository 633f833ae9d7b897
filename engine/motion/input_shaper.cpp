#include "motion/input_shaper.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

namespace dartcatch::motion {
namespace {

constexpr long kSteadyMax = std::numeric_limits<long>::max() / 2;

}  // namespace

InputShaper::Filter InputShaper::make_filter(const ShaperParams& params) {
  Filter f;
  f.params = params;
  f.design = design_shaper(params);  // validates, throws std::invalid_argument
  if (f.design.is_fir()) {
    f.ring.assign(static_cast<std::size_t>(f.design.length() + 1), Sample::Zero());
    const std::vector<Impulse>& imp = f.design.impulses;
    f.ref_delay = imp.back().delay;
    for (std::size_t i = 0; i + 1 < imp.size(); ++i) {
      f.tap_delay.push_back(imp[i].delay);
      f.tap_amp.push_back(imp[i].amplitude);
    }
  }
  return f;
}

InputShaper::InputShaper(const ShaperParams& params) : active_(make_filter(params)) {
  reset(TrajectoryPoint{});
}

void InputShaper::restart(const Sample& x) {
  head_ = 0;
  filled_ = 0;
  steady_ = kSteadyMax;
  rest_ = x;
  last_in_ = x;
  x1_ = x;
  x2_ = x;
  g1_.setZero();
  g2_.setZero();
  out_.position = x.segment<3>(0);
  out_.velocity = x.segment<3>(3);
  out_.acceleration = x.segment<3>(6);
}

void InputShaper::reset(const TrajectoryPoint& at_rest) {
  Sample x;
  x << at_rest.position, at_rest.velocity, at_rest.acceleration;
  restart(x);
}

const InputShaper::Sample& InputShaper::delayed(int n) const {
  if (n >= filled_) return rest_;
  int i = head_ - n;
  if (i < 0) i += static_cast<int>(active_.ring.size());
  return active_.ring[static_cast<std::size_t>(i)];
}

bool InputShaper::at_rest() const {
  if (active_.design.type == ShaperType::kNotch) {
    return steady_ >= 2 && g1_.isZero(0.0) && g2_.isZero(0.0);
  }
  return steady_ >= std::max(active_.design.length(), 1);  // none: two equal inputs
}

const TrajectoryPoint& InputShaper::step(const TrajectoryPoint& in) {
  if (pending_valid_ && at_rest()) {
    // At rest the output equals last_in_ exactly; the new filter restarts from that rest, so
    // the output is continuous. std::swap moves the vectors' buffers: no allocation.
    std::swap(active_, pending_);
    pending_valid_ = false;
    restart(last_in_);
  }
  Sample x;
  x << in.position, in.velocity, in.acceleration;
  steady_ = (x == last_in_) ? std::min(steady_ + 1, kSteadyMax) : 0;
  last_in_ = x;

  Sample y;
  if (active_.design.type == ShaperType::kNotch) {
    // Eq. 5.2 written as H = 1 − G with the band-pass G(z) = (1 − β)(1 − z⁻²) /
    // (1 − 2β cos Ω_n z⁻¹ + (2β − 1) z⁻²): G has an exact zero at DC, so a constant input gives
    // exactly zero band-pass excitation and the DC gain is exactly 1.
    const double b = active_.design.notch.beta;
    const double c = active_.design.notch.cos_omega;
    const Sample g = (1.0 - b) * (x - x2_) + (2.0 * b * c) * g1_ - (2.0 * b - 1.0) * g2_;
    x2_ = x1_;
    x1_ = x;
    g2_ = g1_;
    g1_ = g;
    if (steady_ >= 2 && g1_.cwiseAbs().maxCoeff() < kNotchFlush &&
        g2_.cwiseAbs().maxCoeff() < kNotchFlush) {
      g1_.setZero();
      g2_.setZero();
    }
    y = x - g1_;
  } else {
    const int size = static_cast<int>(active_.ring.size());
    head_ = head_ + 1 == size ? 0 : head_ + 1;
    active_.ring[static_cast<std::size_t>(head_)] = x;
    if (filled_ < size) ++filled_;
    // y = x[k − n_last] + Σ_i A_i (x[k − n_i] − x[k − n_last]): Σ A = 1 exactly (Eq. 5.6/5.8).
    const Sample& ref = delayed(active_.ref_delay);
    y = ref;
    const std::size_t taps = active_.tap_delay.size();
    for (std::size_t i = 0; i < taps; ++i) {
      y += active_.tap_amp[i] * (delayed(active_.tap_delay[i]) - ref);
    }
  }
  out_.position = y.segment<3>(0);
  out_.velocity = y.segment<3>(3);
  out_.acceleration = y.segment<3>(6);
  return out_;
}

bool InputShaper::request_params(const ShaperParams& params, std::string* error) {
  try {
    if (params.sample_time != active_.params.sample_time) {
      throw std::invalid_argument("shaper parameter 'sample_time' must not change while running");
    }
    pending_ = make_filter(params);
    pending_valid_ = true;
    return true;
  } catch (const std::exception& e) {
    if (error != nullptr) *error = e.what();
    return false;
  }
}

bool InputShaper::stage(Filter& filter) {
  if (filter.params.sample_time != active_.params.sample_time) return false;
  std::swap(pending_, filter);
  pending_valid_ = true;
  return true;
}

}  // namespace dartcatch::motion

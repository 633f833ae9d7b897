#include "motion/jerk_filter.hpp"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace dartcatch::motion {
namespace {

JerkFilterCoefficients make_iir(int n, double pole, double ts) {
  JerkFilterCoefficients c;
  c.type = JerkFilterType::kIir;
  c.iir_order = n;
  // G(s) = λⁿ/(s + λ)ⁿ, λ = −p, as a chain of n first-order lags (Eq. 4.38 with all poles at p):
  //   ż₁ = λ(u − z₁),  ż_j = λ(z_{j−1} − z_j),  y = zₙ,   i.e. A = λ(−I + S), B = λ e₁.
  // Exact discretisation: e^{A T} = e^{−λT} Σ_m (λT S)^m / m!  (S nilpotent), so
  //   Φ_ij = e^{−λT} (λT)^{i−j} / (i−j)!   for i ≥ j, 0 otherwise.
  // Γ = A⁻¹(Φ − I)B equals (I − Φ)·1 because A·1 = −B; computing it that way makes the DC gain
  // exactly one for the rounded Φ (the constant input u is a fixed point z = u·1).
  const double x = -pole * ts;
  const double decay = std::exp(-x);
  for (int i = 0; i < n; ++i) {
    double term = decay;
    for (int m = 0; m <= i; ++m) {
      c.phi(i, i - m) = term;
      term *= x / static_cast<double>(m + 1);
    }
  }
  for (int i = 0; i < n; ++i) c.gamma(i) = 1.0 - c.phi.row(i).head(n).sum();

  // Steady states for polynomial inputs (used by reset_to_output): with z[k] = d0 + d1 k + d2 k²
  // and u[k] = c0 + c1 k + c2 k², z[k] = Φ z[k−1] + Γ u[k] gives
  //   (I−Φ) d2 = Γ c2,  (I−Φ) d1 = Γ c1 − 2Φ d2,  (I−Φ) d0 = Γ c0 − Φ d1 + Φ d2.
  const Eigen::MatrixXd phi = c.phi.topLeftCorner(n, n);
  const Eigen::VectorXd gamma = c.gamma.head(n);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(n, n) - phi);
  const Eigen::VectorXd s0 = lu.solve(gamma);  // u = 1
  const Eigen::VectorXd s1_d1 = s0;            // u = k
  const Eigen::VectorXd s1 = lu.solve(-phi * s1_d1);
  const Eigen::VectorXd s2_d2 = s0;  // u = k²
  const Eigen::VectorXd s2_d1 = lu.solve(-2.0 * phi * s2_d2);
  const Eigen::VectorXd s2 = lu.solve(-phi * s2_d1 + phi * s2_d2);
  c.steady.col(0).head(n) = s0;
  c.steady.col(1).head(n) = s1;
  c.steady.col(2).head(n) = s2;
  c.gain_k = s1(n - 1);
  c.gain_k2 = s2(n - 1);
  return c;
}

}  // namespace

JerkFilterCoefficients make_jerk_filter_coefficients(const MotionParams& params) {
  validate_motion_params(params);
  switch (params.filter.type) {
    case JerkFilterType::kNone: {
      JerkFilterCoefficients c;
      c.type = JerkFilterType::kNone;
      return c;
    }
    case JerkFilterType::kFir: {
      JerkFilterCoefficients c;
      c.type = JerkFilterType::kFir;
      c.fir_length = fir_length(params);
      const double n = c.fir_length;
      c.gain_k = -(n - 1.0) / 2.0;                    // mean of −i, i = 0..N−1
      c.gain_k2 = (n - 1.0) * (2.0 * n - 1.0) / 6.0;  // mean of i²
      return c;
    }
    case JerkFilterType::kIir:
      return make_iir(params.filter.iir_order, params.filter.iir_pole, params.sample_time);
  }
  throw std::invalid_argument("unknown jerk filter type");
}

JerkFilter::JerkFilter() : fir_(kMaxFirLength, Sample::Zero()) {}

JerkFilter::Sample JerkFilter::pack(const TrajectoryPoint& p) {
  Sample s;
  s << p.position, p.velocity, p.acceleration;
  return s;
}

void JerkFilter::unpack(const Sample& s, TrajectoryPoint& p) {
  p.position = s.segment<3>(0);
  p.velocity = s.segment<3>(3);
  p.acceleration = s.segment<3>(6);
}

void JerkFilter::configure(const JerkFilterCoefficients& coefficients,
                           const TrajectoryPoint& rest) {
  c_ = coefficients;
  const Sample s = pack(rest);
  for (auto& e : fir_) e = s;
  fir_head_ = 0;
  equal_inputs_ = c_.fir_length;
  for (int ch = 0; ch < 9; ++ch) iir_.col(ch).setConstant(s(ch));
  last_in_ = s;
  settled_ = true;
}

TrajectoryPoint JerkFilter::reset_to_output(const TrajectoryPoint& output, double sample_time) {
  const double ts = sample_time;
  // Past inputs u[k], k ≤ 0, of constant acceleration â = a0: v̂[k] = V + â T k and
  // r̂[k] = R + V T k + ½ â T² k² (these obey Eq. 4.4/4.5 exactly). V and R follow from
  // requiring the output at k = 0 to equal `output`, using the filter's gains for k and k².
  TrajectoryPoint u0;
  u0.acceleration = output.acceleration;
  u0.velocity = output.velocity - c_.gain_k * ts * output.acceleration;
  u0.position = output.position - c_.gain_k * ts * u0.velocity -
                c_.gain_k2 * 0.5 * ts * ts * output.acceleration;
  if (c_.type == JerkFilterType::kNone) {
    last_in_ = pack(u0);
    settled_ = true;
    return u0;
  }
  // Polynomial coefficients (c0, c1, c2) per channel.
  Eigen::Matrix<double, 9, 3> poly;
  for (int j = 0; j < 3; ++j) {
    poly.row(j) << u0.position(j), u0.velocity(j) * ts, 0.5 * u0.acceleration(j) * ts * ts;
    poly.row(3 + j) << u0.velocity(j), u0.acceleration(j) * ts, 0.0;
    poly.row(6 + j) << u0.acceleration(j), 0.0, 0.0;
  }
  const bool at_rest = u0.velocity.isZero(0.0) && u0.acceleration.isZero(0.0);
  if (c_.type == JerkFilterType::kFir) {
    const int n = c_.fir_length;
    fir_head_ = 0;
    for (int i = 0; i < n; ++i) {  // entry (head − i) mod N holds k = −i
      const double k = -static_cast<double>(i);
      const Sample s = poly.col(0) + k * poly.col(1) + (k * k) * poly.col(2);
      fir_[static_cast<std::size_t>((n - i) % n)] = s;
    }
    fir_[0] = pack(u0);  // exact current input (k = 0)
    equal_inputs_ = at_rest ? n : 1;
  } else {
    const int n = c_.iir_order;
    for (int ch = 0; ch < 9; ++ch) {
      iir_.col(ch).head(n) = c_.steady.block(0, 0, n, 3) * poly.row(ch).transpose();
    }
    if (at_rest) {
      for (int ch = 0; ch < 9; ++ch) iir_.col(ch).setConstant(poly(ch, 0));
    }
  }
  last_in_ = pack(u0);
  settled_ = at_rest;
  return u0;
}

void JerkFilter::step(const TrajectoryPoint& in, TrajectoryPoint& out) {
  const Sample u = pack(in);
  const bool same_input = (u.array() == last_in_.array()).all();
  last_in_ = u;
  switch (c_.type) {
    case JerkFilterType::kNone:
      out = in;
      settled_ = true;
      return;
    case JerkFilterType::kFir: {
      const int n = c_.fir_length;
      fir_head_ = fir_head_ + 1 == n ? 0 : fir_head_ + 1;
      fir_[static_cast<std::size_t>(fir_head_)] = u;
      equal_inputs_ = same_input ? std::min(equal_inputs_ + 1, n) : 1;
      if (equal_inputs_ >= n) {  // every sample in the window is `in`: the mean is `in`
        out = in;
        settled_ = true;
        return;
      }
      // Full sum every cycle (O(N)) instead of a running sum: no rounding drift over hours.
      Sample sum = Sample::Zero();
      for (int i = 0; i < n; ++i) sum += fir_[static_cast<std::size_t>(i)];
      unpack(sum / static_cast<double>(n), out);
      settled_ = false;
      return;
    }
    case JerkFilterType::kIir: {
      const int n = c_.iir_order;
      bool close = same_input;
      for (int ch = 0; ch < 9; ++ch) {
        // Φ is lower triangular: update from the last state down, in place.
        for (int i = n - 1; i >= 0; --i) {
          double z = c_.gamma(i) * u(ch);
          for (int j = 0; j <= i; ++j) z += c_.phi(i, j) * iir_(j, ch);
          iir_(i, ch) = z;
          close = close && std::abs(z - u(ch)) <= kIirSettleTolerance;
        }
      }
      if (close) {  // settled within 1e-12: snap so that the output is exactly the input
        for (int ch = 0; ch < 9; ++ch) iir_.col(ch).setConstant(u(ch));
        out = in;
        settled_ = true;
        return;
      }
      Sample y;
      for (int ch = 0; ch < 9; ++ch) y(ch) = iir_(n - 1, ch);
      unpack(y, out);
      settled_ = false;
      return;
    }
  }
}

}  // namespace dartcatch::motion

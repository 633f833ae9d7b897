#include "motion/shaper_oscillator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dartcatch::motion {

void FrameOscillator::step(double a_x, double dt) {
  const double w = 2.0 * std::numbers::pi * mode_.frequency;
  const double z = mode_.damping;
  const double u = -mode_.mass_ratio * a_x;
  auto acc = [&](double x, double v) { return -2.0 * z * w * v - w * w * x + u; };
  const double k1x = v_, k1v = acc(x_, v_);
  const double k2x = v_ + 0.5 * dt * k1v, k2v = acc(x_ + 0.5 * dt * k1x, v_ + 0.5 * dt * k1v);
  const double k3x = v_ + 0.5 * dt * k2v, k3v = acc(x_ + 0.5 * dt * k2x, v_ + 0.5 * dt * k2v);
  const double k4x = v_ + dt * k3v, k4v = acc(x_ + dt * k3x, v_ + dt * k3v);
  x_ += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
  v_ += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
}

double FrameOscillator::amplitude() const {
  const double w = 2.0 * std::numbers::pi * mode_.frequency;
  const double wd = w * std::sqrt(1.0 - mode_.damping * mode_.damping);
  return std::hypot(x_, (v_ + mode_.damping * w * x_) / wd);
}

std::vector<TrajectoryPoint> straight_move(double distance, double v_max, double a_max,
                                           int fir_length, double sample_time, double tail) {
  // Continuous profile: accelerate for t1, coast for tc, brake for t1.
  double t1 = std::sqrt(distance / a_max);
  double tc = 0.0;
  if (a_max * t1 > v_max) {
    t1 = v_max / a_max;
    tc = (distance - a_max * t1 * t1) / v_max;
  }
  const double total = 2.0 * t1 + tc;
  auto state = [&](double t, double& p, double& v) {  // exact p(t), v(t)
    t = std::clamp(t, 0.0, total);
    const double vp = a_max * t1;
    if (t <= t1) {
      p = 0.5 * a_max * t * t;
      v = a_max * t;
    } else if (t <= t1 + tc) {
      p = 0.5 * a_max * t1 * t1 + vp * (t - t1);
      v = vp;
    } else {
      const double s = t - t1 - tc;
      p = 0.5 * a_max * t1 * t1 + vp * tc + vp * s - 0.5 * a_max * s * s;
      v = vp - a_max * s;
    }
    if (t >= total) {
      p = distance;
      v = 0.0;
    }
  };
  const int n = static_cast<int>(std::ceil((total + tail) / sample_time)) + fir_length + 1;
  std::vector<TrajectoryPoint> raw(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    double p = 0.0, v = 0.0, p1 = 0.0, v1 = 0.0;
    state(k * sample_time, p, v);
    state((k + 1) * sample_time, p1, v1);
    TrajectoryPoint& s = raw[static_cast<std::size_t>(k)];
    s.position.x() = p;
    s.velocity.x() = v;
    s.acceleration.x() = (v1 - v) / sample_time;  // mean acceleration over [k, k+1) T_s
  }
  // Moving average of Eq. 4.36/4.37 over fir_length samples, on p, v and a alike.
  std::vector<TrajectoryPoint> out(raw.size());
  for (int k = 0; k < n; ++k) {
    TrajectoryPoint acc;
    for (int i = 0; i < fir_length; ++i) {
      const int j = k - i;
      TrajectoryPoint s = j >= 0 ? raw[static_cast<std::size_t>(j)] : TrajectoryPoint{};
      acc.position += s.position;
      acc.velocity += s.velocity;
      acc.acceleration += s.acceleration;
    }
    TrajectoryPoint& o = out[static_cast<std::size_t>(k)];
    o.position = acc.position / fir_length;
    o.velocity = acc.velocity / fir_length;
    o.acceleration = acc.acceleration / fir_length;
  }
  return out;
}

}  // namespace dartcatch::motion

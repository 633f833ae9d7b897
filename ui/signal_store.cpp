#include "ui/signal_store.hpp"

#include <algorithm>
#include <array>
#include <limits>

namespace dartcatch::ui {
namespace {

constexpr double kNaNValue = std::numeric_limits<double>::quiet_NaN();

// The ids of the cycle signals, looked up once per batch.
struct CycleIds {
  std::array<int, 3> setpoint{}, pose{}, error{};
  std::array<int, kNumCables> force{}, torque{};
  int frame = 0;

  explicit CycleIds(SignalStore& s) {
    const char* axes[3] = {"x", "y", "φ"};
    for (std::size_t k = 0; k < 3; ++k) {
      setpoint[k] = s.signal(std::string(axes[k]) + "_d");
      pose[k] = s.signal(std::string(axes[k]) + "_est");
      error[k] = s.signal(std::string("e_") + axes[k]);
    }
    for (std::size_t i = 0; i < kNumCables; ++i) {
      // Appended, not "τ" + to_string(…): GCC 12 warns -Wrestrict on that (a false positive,
      // GCC bug 105329).
      const std::string n = std::to_string(i + 1);
      force[i] = s.signal(std::string("τ").append(n));
      torque[i] = s.signal(std::string("T").append(n));
    }
    frame = s.signal("frame");
  }
};

void push_cycle(SignalStore& store, const CycleIds& ids, const CycleSignals& c) {
  const Pose error = c.pose - c.setpoint;
  for (int k = 0; k < 3; ++k) {
    const auto j = static_cast<std::size_t>(k);
    store.push(ids.setpoint[j], c.t, c.setpoint[k]);
    store.push(ids.pose[j], c.t, c.pose[k]);
    store.push(ids.error[j], c.t, error[k]);
  }
  for (int i = 0; i < kNumCables; ++i) {
    store.push(ids.force[static_cast<std::size_t>(i)], c.t, c.cable_force[i]);
    store.push(ids.torque[static_cast<std::size_t>(i)], c.t, c.motor_torque[i]);
  }
  store.push(ids.frame, c.t, c.frame_displacement);
}

template <typename A>
Pose pose_of(const A& a) {
  return Pose(a[0], a[1], a[2]);
}

}  // namespace

std::size_t SignalSeries::lower_bound(std::int64_t t_ns) const {
  return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t_ns) - t.begin());
}

double SignalSeries::value_at(std::int64_t t_ns) const {
  const auto it = std::upper_bound(t.begin(), t.end(), t_ns);
  if (it == t.begin()) return kNaNValue;
  return v[static_cast<std::size_t>(it - t.begin()) - 1];
}

int SignalStore::signal(std::string_view name) {
  for (std::size_t i = 0; i < series_.size(); ++i) {
    if (series_[i].name == name) return static_cast<int>(i);
  }
  series_.push_back(SignalSeries{std::string(name), {}, {}});
  return static_cast<int>(series_.size()) - 1;
}

void SignalStore::push(int id, std::int64_t t_ns, double value) {
  SignalSeries& s = series_[static_cast<std::size_t>(id)];
  if (!s.t.empty() && t_ns < s.t.back()) return;  // time order: an older sample is ignored
  s.t.push_back(t_ns);
  s.v.push_back(value);
  ++revision_;
  if (retention_ > 0 && s.t.size() > retention_) {
    s.t.pop_front();
    s.v.pop_front();
  }
}

const SignalSeries* SignalStore::find(std::string_view name) const {
  for (const SignalSeries& s : series_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

void SignalStore::clear() {
  for (SignalSeries& s : series_) {
    s.t.clear();
    s.v.clear();
  }
  ++revision_;
}

std::int64_t SignalStore::begin_ns() const {
  std::int64_t b = std::numeric_limits<std::int64_t>::max();
  for (const SignalSeries& s : series_) {
    if (!s.empty()) b = std::min(b, s.t.front());
  }
  return b == std::numeric_limits<std::int64_t>::max() ? 0 : b;
}

std::int64_t SignalStore::end_ns() const {
  std::int64_t e = std::numeric_limits<std::int64_t>::min();
  for (const SignalSeries& s : series_) {
    if (!s.empty()) e = std::max(e, s.t.back());
  }
  return e == std::numeric_limits<std::int64_t>::min() ? 0 : e;
}

void push_cycle(SignalStore& store, const CycleSignals& c) {
  push_cycle(store, CycleIds(store), c);
}

void append_telemetry(SignalStore& store, std::span<const runtime::TelemetrySample> samples) {
  if (samples.empty()) return;
  const CycleIds ids(store);
  const int xp = store.signal("x_p"), yp = store.signal("y_p");
  for (const runtime::TelemetrySample& s : samples) {
    const std::int64_t t = to_ns(s.time);
    push_cycle(store, ids,
               {t, s.setpoint, s.pose, s.cable_force, s.motor_torque, s.frame_displacement});
    store.push(xp, t, s.impact_valid ? s.predicted_impact.x() : kNaNValue);
    store.push(yp, t, s.impact_valid ? s.predicted_impact.y() : kNaNValue);
  }
}

void append_cycles(SignalStore& store, std::span<const io::CycleSample> cycles) {
  if (cycles.empty()) return;
  const CycleIds ids(store);
  for (const io::CycleSample& c : cycles) {
    CycleSignals s;
    s.t = to_ns(c.time);
    s.setpoint = pose_of(c.shaped_pose);
    s.pose = pose_of(c.measured_pose);
    for (int i = 0; i < kNumCables; ++i) {
      s.cable_force[i] = c.force_setpoint[static_cast<std::size_t>(i)];
      s.motor_torque[i] = c.motor_torque[static_cast<std::size_t>(i)];
    }
    s.frame_displacement = c.frame_displacement;
    push_cycle(store, ids, s);
  }
}

void append_frames(SignalStore& store, std::span<const io::FrameSample> frames) {
  const int xs = store.signal("x_set"), ys = store.signal("y_set"), ps = store.signal("φ_set");
  const int xp = store.signal("x_p"), yp = store.signal("y_p");
  for (const io::FrameSample& f : frames) {
    const std::int64_t t = to_ns(f.time);
    const bool sp = f.set_point_valid != 0, ip = f.impact_valid != 0;
    store.push(xs, t, sp ? f.set_point[0] : kNaNValue);
    store.push(ys, t, sp ? f.set_point[1] : kNaNValue);
    store.push(ps, t, sp ? f.set_point[2] : kNaNValue);
    store.push(xp, t, ip ? f.impact_point[0] : kNaNValue);
    store.push(yp, t, ip ? f.impact_point[1] : kNaNValue);
  }
}

}  // namespace dartcatch::ui

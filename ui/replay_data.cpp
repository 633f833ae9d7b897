#include "ui/replay_data.hpp"

#include <QFileInfo>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "ui/scene.hpp"
#include "ui/style.hpp"

namespace dartcatch::ui {
namespace {

constexpr double kMm = 1e3;
constexpr double kDeg = 180.0 / std::numbers::pi;

// Re-run overlays: a second hue per coordinate, drawn dashed.
const QColor kRerunX = style::kRerun;
const QColor kRerunY{0xa3, 0xe6, 0x35};

Vec3 vec3(const io::Array3& a) { return {a[0], a[1], a[2]}; }
Pose pose(const io::Array3& a) { return {a[0], a[1], a[2]}; }

// The first event of `kind` relative to `ref` [s], NaN if none.
double first_event(const io::ThrowLog& log, io::EventKind kind, double ref) {
  double best = kNaN;
  for (const io::EventSample& e : log.events) {
    if (e.kind == static_cast<std::uint8_t>(kind) && !(e.time - ref >= best)) best = e.time - ref;
  }
  return best;
}

}  // namespace

ThrowEntry summarize_throw(const io::ThrowLog& log) {
  ThrowEntry e;
  e.path = log.path;
  e.file = QString::fromStdString(log.path.filename().string());
  e.readable = true;
  e.index = static_cast<int>(log.header.index);
  e.wall_time = QDateTime::fromMSecsSinceEpoch(log.header.wall_time_ns / 1'000'000);
  e.start_time = log.header.start_time;
  e.target = QString::fromStdString(log.target_name);
  e.profile = QString::fromStdString(log.thrower_profile);
  e.has_outcome = log.has_outcome;
  if (log.has_outcome) {
    e.area = QString::fromStdString(log.area_name);
    e.has_impact = log.outcome.has_impact != 0;
    e.hit = log.outcome.area == log.header.target;
    e.miss_distance = e.has_impact ? log.outcome.miss_distance : kNaN;
  }
  e.from_release = log.has_outcome && log.outcome.release_time > 0.0;
  e.reference_time = e.from_release ? log.outcome.release_time : log.header.start_time;
  e.detection = first_event(log, io::EventKind::kThrowDetected, e.reference_time);
  e.first_prediction = first_event(log, io::EventKind::kFirstValidPrediction, e.reference_time);
  e.settled = first_event(log, io::EventKind::kBoardSettled, e.reference_time);
  e.impact = first_event(log, io::EventKind::kImpact, e.reference_time);
  e.thrown = e.has_impact || std::isfinite(e.detection) ||
             (log.has_outcome && log.outcome.release_time > 0.0 &&
              log.outcome.release_time >= log.header.start_time);
  e.cycles = static_cast<int>(log.cycles.size());
  e.frames = static_cast<int>(log.frames.size());
  return e;
}

ThrowEntry read_throw_entry(const std::filesystem::path& path) {
  ThrowEntry e;
  try {
    e = summarize_throw(io::read_throw_log(path));
  } catch (const std::exception& ex) {
    e = ThrowEntry{};
    e.path = path;
    e.file = QString::fromStdString(path.filename().string());
    e.readable = false;
    e.error = QString::fromUtf8(ex.what());
    if (path.extension() == ".broken") {
      const QString why = QStringLiteral(
          "a throw being written when a recorder died, kept by the next recorder at start");
      e.error = QStringLiteral("%1 (%2)").arg(e.error, why);
    }
  }
  const QFileInfo info(QString::fromStdString(path.string()));
  e.size = info.size();
  e.modified = info.lastModified();
  return e;
}

std::ptrdiff_t index_at(std::span<const double> times, double t) {
  if (times.empty()) return -1;
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  return it == times.begin() ? 0 : (it - times.begin()) - 1;
}

void PlaybackClock::setRange(double begin, double end) {
  begin_ = begin;
  end_ = std::max(begin, end);
  time_ = std::clamp(time_, begin_, end_);
}

double PlaybackClock::advance(double wall_seconds) {
  if (!playing_ || !(wall_seconds > 0.0)) return time_;
  time_ += wall_seconds * speed_;
  if (time_ >= end_) {
    time_ = end_;
    playing_ = false;
  }
  return time_;
}

void PlaybackClock::seek(double t) { time_ = std::clamp(t, begin_, end_); }

void PlaybackClock::play() {
  if (time_ >= end_) time_ = begin_;
  playing_ = end_ > begin_;
}

void PlaybackClock::setSpeed(double speed) {
  speed_ = std::isfinite(speed) ? std::clamp(speed, kMinSpeed, kMaxSpeed) : 1.0;
}

ReplayLog open_replay_log(const std::filesystem::path& path) {
  ReplayLog r;
  r.log = io::read_throw_log(path);
  // A log older than a configuration key is completed from the shipped files and says so.
  config::LoggedConfig logged =
      config::load_logged_config(r.log.config, path.filename().string() + ":/config/");
  r.config = std::move(logged.config);
  r.log.config = std::move(logged.texts);  // what a re-run starts from
  r.config_note = logged.note();
  r.cycle_times.reserve(r.log.cycles.size());
  for (const io::CycleSample& c : r.log.cycles) r.cycle_times.push_back(c.time);
  r.frame_times.reserve(r.log.frames.size());
  for (const io::FrameSample& f : r.log.frames) r.frame_times.push_back(f.time);
  r.events = r.log.events;
  std::stable_sort(
      r.events.begin(), r.events.end(),
      [](const io::EventSample& a, const io::EventSample& b) { return a.time < b.time; });
  double b = std::numeric_limits<double>::infinity(), e = -b;
  for (const std::vector<double>* v : {&r.cycle_times, &r.frame_times}) {
    if (v->empty()) continue;
    b = std::min(b, v->front());
    e = std::max(e, v->back());
  }
  if (!std::isfinite(b)) b = e = r.log.header.start_time;
  r.begin = b;
  r.end = e;
  return r;
}

bool is_marker_event(std::uint8_t kind) {
  return kind <= static_cast<std::uint8_t>(io::EventKind::kFault);
}

QColor event_color(std::uint8_t kind) {
  switch (static_cast<io::EventKind>(kind)) {
    case io::EventKind::kThrowDetected:
      return style::kEstimate;
    case io::EventKind::kFirstValidPrediction:
      return style::kImpact;
    case io::EventKind::kBoardSettled:
      return style::kSetpoint;
    case io::EventKind::kImpact:
      return style::kDart;
    case io::EventKind::kFault:
      return style::kFault;
    default:
      return style::kTextDim;
  }
}

QString event_label(std::uint8_t kind) {
  switch (static_cast<io::EventKind>(kind)) {
    case io::EventKind::kThrowDetected:
      return QStringLiteral("detected");
    case io::EventKind::kFirstValidPrediction:
      return QStringLiteral("first pred.");
    case io::EventKind::kBoardSettled:
      return QStringLiteral("settled");
    case io::EventKind::kImpact:
      return QStringLiteral("impact");
    case io::EventKind::kFault:
      return QStringLiteral("fault");
    default:
      return QString::fromUtf8(io::to_string(static_cast<io::EventKind>(kind)));
  }
}

runtime::Snapshot snapshot_at(const ReplayLog& r, double t, const model::Dartboard& board) {
  runtime::Snapshot s;
  const io::ThrowLog& log = r.log;
  s.time = t;
  s.force_min = r.config.controller.forces.tau_min;
  s.force_max = r.config.controller.forces.tau_max;
  s.target_set = true;
  s.target = log.header.target;
  const std::ptrdiff_t ci = index_at(r.cycle_times, t);
  if (ci >= 0) {
    const io::CycleSample& c = log.cycles[static_cast<std::size_t>(ci)];
    s.state = static_cast<runtime::CatchState>(
        std::min<int>(c.catch_state, runtime::kNumCatchStates - 1));
    s.board_setpoint = pose(c.target);
    s.board_otg_setpoint = pose(c.otg_pose);
    s.board_shaped_setpoint = pose(c.shaped_pose);
    s.board_pose = pose(c.measured_pose);
    s.has_truth = c.has_truth != 0;
    s.board_true = s.has_truth ? pose(c.true_pose) : s.board_pose;
    for (int i = 0; i < kNumCables; ++i) {
      s.cable_force[i] = c.force_setpoint[static_cast<std::size_t>(i)];
      s.plant_force[i] = c.plant_force[static_cast<std::size_t>(i)];
      s.motor_torque[i] = c.motor_torque[static_cast<std::size_t>(i)];
    }
    s.statusword = c.statusword;
    s.frame_displacement = c.frame_displacement;
  }
  const std::ptrdiff_t fi = index_at(r.frame_times, t);
  if (fi >= 0 && r.frame_times[static_cast<std::size_t>(fi)] <= t) {
    const io::FrameSample& f = log.frames[static_cast<std::size_t>(fi)];
    s.raw_marker_count = std::clamp(f.marker_count, 0, runtime::kSnapshotMarkers);
    for (int i = 0; i < s.raw_marker_count; ++i) {
      s.raw_markers[static_cast<std::size_t>(i)] =
          vec3(f.marker_position[static_cast<std::size_t>(i)]);
    }
    // The dart: its three assigned markers F, M, B (measurements; the live view shows h(ẑ)).
    s.dart_tracked =
        f.track_id >= 0 && std::all_of(f.assigned_index.begin(), f.assigned_index.end(),
                                       [](std::int32_t k) { return k >= 0; });
    for (std::size_t i = 0; i < 3; ++i) s.dart_markers[i] = vec3(f.assigned_position[i]);
    // The flight path ahead, from the logged estimate ẑ, as the live engine draws it.
    s.dart_airborne = f.stage == static_cast<std::uint8_t>(model::FlightStage::kAirborne);
    if (s.dart_tracked && s.dart_airborne) {
      model::DartState z;
      for (int k = 0; k < model::kDartStateDim; ++k) z[k] = f.state[static_cast<std::size_t>(k)];
      runtime::fill_predicted_path(model::DartModel(r.config.dart), z, board.params().surface_z, s);
    }
    s.impact_valid = f.impact_valid != 0;
    s.predicted_impact = Vec2(f.impact_point[0], f.impact_point[1]);
    s.predicted_time_to_impact = f.time_to_impact;
    s.camera_rate = 0.0;
  }
  s.target_world = board_to_world(s.board_pose, board.target_position(log.header.target),
                                  board.params().surface_z);
  if (log.has_outcome && log.outcome.has_impact != 0 && t >= log.outcome.impact_time) {
    runtime::ThrowResult& lt = s.last_throw;
    lt.valid = true;
    lt.index = static_cast<int>(log.header.index);
    lt.target = log.header.target;
    lt.area = log.outcome.area;
    lt.miss_distance = log.outcome.miss_distance;
    lt.impact_board = Vec2(log.outcome.impact_board[0], log.outcome.impact_board[1]);
  }
  return s;
}

void fill_replay_store(SignalStore& store, const ReplayLog& r, const replay::ReplayResult* rerun,
                       const replay::MotionReplayResult* motion) {
  store.clear();
  append_cycles(store, r.log.cycles);
  append_frames(store, r.log.frames);
  if (rerun != nullptr) {
    const int xs = store.signal("x_set re-run"), ys = store.signal("y_set re-run");
    const int ps = store.signal("φ_set re-run");
    const int xp = store.signal("x_p re-run"), yp = store.signal("y_p re-run");
    for (const replay::ReplayFrame& f : rerun->frames) {
      const std::int64_t t = to_ns(f.time);
      const replay::ReplayFrameRun& rr = f.replayed;
      store.push(xs, t, rr.set_point_valid ? rr.set_point[0] : kNaN);
      store.push(ys, t, rr.set_point_valid ? rr.set_point[1] : kNaN);
      store.push(ps, t, rr.set_point_valid ? rr.set_point[2] : kNaN);
      store.push(xp, t, rr.impact_valid ? rr.impact.x() : kNaN);
      store.push(yp, t, rr.impact_valid ? rr.impact.y() : kNaN);
    }
  }
  if (motion != nullptr) {
    const int x = store.signal("x_est re-run"), y = store.signal("y_est re-run");
    const int phi = store.signal("φ_est re-run");
    for (const replay::MotionSample& m : motion->rerun.samples) {
      const std::int64_t t = to_ns(m.time);
      store.push(x, t, m.estimate.x());
      store.push(y, t, m.estimate.y());
      store.push(phi, t, m.estimate.z());
    }
  }
}

std::vector<PlotChart> replay_charts(bool rerun, bool motion) {
  // A trace whose legend is its store signal's name.
  const auto trace = [](const char* name, double scale, const QColor& color, bool scatter = false) {
    const bool overlay = std::string_view(name).ends_with(" re-run");
    return PlotTrace{QString::fromUtf8(name), name, scale, color, overlay, scatter};
  };
  std::vector<PlotChart> charts;
  PlotChart sp{QObject::tr("Set-point x/y"), QObject::tr("x, y [mm]"), {}, {}};
  sp.traces = {trace("x_set", kMm, style::kSetpoint), trace("y_set", kMm, style::kEstimate)};
  PlotChart phi{QObject::tr("Set-point φ"), QObject::tr("φ [°]"), {}, {}};
  phi.traces = {trace("φ_set", kDeg, style::kDart)};
  PlotChart pred{QObject::tr("Prediction"), QObject::tr("x_p, y_p [mm]"), {}, {}};
  pred.traces = {trace("x_p", kMm, style::kImpact, true), trace("y_p", kMm, style::kPath, true)};
  if (rerun) {
    sp.traces.push_back(trace("x_set re-run", kMm, kRerunX));
    sp.traces.push_back(trace("y_set re-run", kMm, kRerunY));
    phi.traces.push_back(trace("φ_set re-run", kDeg, kRerunX));
    pred.traces.push_back(trace("x_p re-run", kMm, kRerunX, true));
    pred.traces.push_back(trace("y_p re-run", kMm, kRerunY, true));
  }
  PlotChart pose{QObject::tr("Board pose"), QObject::tr("x, y [mm]"), {}, {}};
  pose.traces = {
      trace("x_d", kMm, style::kSetpoint), trace("y_d", kMm, style::kSetpoint.darker(140)),
      trace("x_est", kMm, style::kEstimate), trace("y_est", kMm, style::kEstimate.darker(140))};
  PlotChart bphi{QObject::tr("Board φ"), QObject::tr("φ [°]"), {}, {}};
  bphi.traces = {trace("φ_d", kDeg, style::kSetpoint), trace("φ_est", kDeg, style::kEstimate)};
  if (motion) {
    pose.traces.push_back(trace("x_est re-run", kMm, kRerunX));
    pose.traces.push_back(trace("y_est re-run", kMm, kRerunY));
    bphi.traces.push_back(trace("φ_est re-run", kDeg, kRerunX));
  }
  PlotChart forces{QObject::tr("Forces τ*"), QObject::tr("τ [N]"), {}, {}};
  for (int i = 0; i < kNumCables; ++i) {
    const std::string n = "τ" + std::to_string(i + 1);
    forces.traces.push_back({QString::fromStdString(n), n, 1.0, style::kCable[std::size_t(i)]});
  }
  for (PlotChart* c : {&sp, &phi, &pred, &pose, &bphi, &forces}) charts.push_back(std::move(*c));
  return charts;
}

ReplaySeries series_of(const PlotTrace& trace, const SignalStore& store) {
  ReplaySeries s{trace.name, trace.color, trace.dashed, trace.scatter, {}, {}};
  if (const SignalSeries* data = store.find(trace.signal)) {
    s.t.reserve(data->size());
    s.v.reserve(data->size());
    for (std::size_t i = 0; i < data->size(); ++i) {
      s.t.push_back(to_seconds(data->t[i]));
      s.v.push_back(data->v[i] * trace.scale);
    }
  }
  return s;
}

double value_at(const ReplaySeries& s, double t) {
  const std::ptrdiff_t i = index_at(s.t, t);
  if (i < 0 || s.t[static_cast<std::size_t>(i)] > t) return kNaN;
  return s.v[static_cast<std::size_t>(i)];
}

std::size_t write_series_csv(const std::filesystem::path& file,
                             std::span<const ReplaySeries> series, double t0, double t1) {
  std::vector<double> times;
  for (const ReplaySeries& s : series) {
    for (double t : s.t) {
      if (t >= t0 && t <= t1) times.push_back(t);
    }
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  std::ofstream out(file, std::ios::trunc);
  if (!out) throw std::runtime_error(file.string() + ": cannot open for writing");
  out << "time";
  for (const ReplaySeries& s : series) {
    std::string name = s.name.toStdString();
    std::replace(name.begin(), name.end(), ',', ';');
    out << ',' << name;
  }
  out << '\n';
  std::vector<std::size_t> pos(series.size(), 0);
  char buf[40];
  for (double t : times) {
    std::snprintf(buf, sizeof buf, "%.17g", t);
    out << buf;
    for (std::size_t k = 0; k < series.size(); ++k) {
      const ReplaySeries& s = series[k];
      std::size_t& j = pos[k];
      while (j < s.t.size() && s.t[j] < t) ++j;
      out << ',';
      if (j < s.t.size() && s.t[j] == t && std::isfinite(s.v[j])) {
        std::snprintf(buf, sizeof buf, "%.17g", s.v[j]);
        out << buf;
      }
    }
    out << '\n';
  }
  out.flush();
  if (!out) throw std::runtime_error(file.string() + ": write failed");
  return times.size();
}

config::Config rerun_config(const io::ThrowLog& log, const std::vector<std::string>& assignments) {
  io::ConfigTexts texts = log.config;
  for (const std::string& a : assignments) config::apply_override(texts, a);
  return config::load_config_from_texts(texts, "re-run: ");
}

QString rerun_summary(const replay::ReplayResult& r) {
  QStringList lines;
  if (r.identical) {
    lines << QObject::tr(
                 "<b style='color:%1'>identical</b> to the recorded run (every tracker "
                 "output bit for bit, %2 frames)")
                 .arg(style::css(style::kOk))
                 .arg(r.frames.size());
  } else {
    lines << QObject::tr("<b style='color:%1'>differs</b> from the recorded run: first at %2")
                 .arg(style::css(style::kWarn),
                      QString::fromStdString(r.first_difference).toHtmlEscaped());
  }
  lines << QObject::tr("max set-point difference %1 mm, %2 mrad; validity differs in %3 frames")
               .arg(r.max_set_point_difference * kMm, 0, 'f', 2)
               .arg(r.max_set_point_angle_difference * 1e3, 0, 'f', 2)
               .arg(r.validity_differences);
  auto point = [](bool has, const Vec2& p) {
    return has ? QString("(%1, %2) mm").arg(p.x() * kMm, 0, 'f', 1).arg(p.y() * kMm, 0, 'f', 1)
               : QObject::tr("none");
  };
  lines << QObject::tr("final prediction: recorded %1, re-run %2")
               .arg(point(r.original.has_final_prediction, r.original.final_prediction),
                    point(r.replayed.has_final_prediction, r.replayed.final_prediction));
  if (r.original.has_final_prediction && r.replayed.has_final_prediction) {
    lines.last() +=
        QObject::tr(" — Δ %1 mm")
            .arg((r.replayed.final_prediction - r.original.final_prediction).norm() * kMm, 0, 'f',
                 2);
  }
  auto when = [](bool has, double t) {
    return has ? QString("%1 s").arg(t, 0, 'f', 4) : QObject::tr("—");
  };
  lines << QObject::tr("first valid prediction: recorded %1, re-run %2")
               .arg(when(r.original.first_valid, r.original.first_valid_time),
                    when(r.replayed.first_valid, r.replayed.first_valid_time));
  return lines.join("<br>");
}

std::optional<Pose> rerun_pose_at(const replay::MotionReplayResult& m, double t) {
  const std::vector<replay::MotionSample>& s = m.rerun.samples;
  const auto it = std::upper_bound(
      s.begin(), s.end(), t, [](double x, const replay::MotionSample& a) { return x < a.time; });
  if (it == s.begin()) return std::nullopt;
  return std::prev(it)->estimate;
}

QString motion_summary(const replay::MotionReplayResult& m) {
  auto area = [](const replay::MotionImpact& i) {
    return i.valid ? QString("<b>%1</b> %2 mm")
                         .arg(QString::fromStdString(model::to_string(i.area)))
                         .arg(i.miss_distance * kMm, 0, 'f', 1)
                   : QObject::tr("no area");
  };
  QStringList lines;
  QString head =
      QObject::tr("board: recorded %1 · re-run %2").arg(area(m.recorded), area(m.rerun.impact));
  if (std::isfinite(m.settle_delay)) {
    const double ms = m.settle_delay * 1e3;
    head += std::abs(ms) < 0.05 ? QObject::tr(", board settled at the same time")
                                : QObject::tr(", board settled %1 ms %2")
                                      .arg(std::abs(ms), 0, 'f', 1)
                                      .arg(ms > 0 ? QObject::tr("later") : QObject::tr("earlier"));
  }
  lines << head;
  lines << QObject::tr("board motion differs from the recorded run's by up to %1 mm, %2 mrad")
               .arg(m.rerun_max_position_change * kMm, 0, 'f', 2)
               .arg(m.rerun_max_angle_change * 1e3, 0, 'f', 2);
  lines << QObject::tr(
               "impact point: %1; re-simulation of the recorded run within %2 mm, %3 mrad "
               "of the logged %4 pose")
               .arg(QString::fromUtf8(replay::to_string(m.impact_source)))
               .arg(m.original_max_position_error * kMm, 0, 'f', 3)
               .arg(m.original_max_angle_error * 1e3, 0, 'f', 3)
               .arg(m.recorded_truth ? QObject::tr("true") : QObject::tr("measured"));
  if (!m.note.empty()) {
    lines << QString("<span style='color:%1'>%2</span>")
                 .arg(style::css(style::kWarn), QString::fromStdString(m.note).toHtmlEscaped());
  }
  return lines.join("<br>");
}

}  // namespace dartcatch::ui

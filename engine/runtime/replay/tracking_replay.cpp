#include "runtime/replay/tracking_replay.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "io/log/log_schema.hpp"
#include "runtime/log_samples.hpp"
#include "tracking/tracker.hpp"

namespace dartcatch::replay {

using io::FrameSample;
using io::ThrowLog;

namespace {

ReplayFrameRun run_of(const FrameSample& s) {
  ReplayFrameRun r;
  r.events = s.events;
  r.impact_valid = s.impact_valid != 0;
  r.impact = Vec2(s.impact_point[0], s.impact_point[1]);
  r.set_point_valid = s.set_point_valid != 0;
  r.set_point = Pose(s.set_point[0], s.set_point[1], s.set_point[2]);
  r.track_id = s.track_id;
  r.time_to_impact = s.time_to_impact;
  return r;
}

void summarise(const std::vector<ReplayFrame>& frames, bool replayed, double t_impact, double lead,
               ReplaySummary& s) {
  for (const ReplayFrame& f : frames) {
    const ReplayFrameRun& r = replayed ? f.replayed : f.original;
    if (!s.detected && (r.events & tracking::kEventThrowDetected) != 0u) {
      s.detected = true;
      s.detection_time = f.time;
    }
    if (!s.first_valid && (r.events & tracking::kEventFirstValidPrediction) != 0u) {
      s.first_valid = true;
      s.first_valid_time = f.time;
    }
    if (!s.impact_event && (r.events & tracking::kEventImpact) != 0u) {
      s.impact_event = true;
      s.impact_event_time = f.time;
    }
    if (r.impact_valid) {
      if (f.time <= t_impact - lead) {
        s.has_lead_prediction = true;
        s.lead_prediction_time = f.time;
        s.lead_prediction = r.impact;
      }
      s.has_final_prediction = true;
      s.final_prediction = r.impact;
    }
    if (r.set_point_valid) {
      s.has_final_set_point = true;
      s.final_set_point = r.set_point;
    }
  }
}

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

std::string summary_json(const ReplaySummary& s) {
  auto opt = [](bool has, const std::string& v) { return has ? v : std::string("null"); };
  auto vec2 = [](const Vec2& v) {
    std::string o = "[";
    o += num(v.x());
    o += ", ";
    o += num(v.y());
    o += ']';
    return o;
  };
  std::string o = "{";
  o += "\"detection_time\": " + opt(s.detected, num(s.detection_time));
  o += ", \"first_valid_prediction_time\": " + opt(s.first_valid, num(s.first_valid_time));
  o += ", \"impact_event_time\": " + opt(s.impact_event, num(s.impact_event_time));
  o += ", \"lead_prediction_time\": " + opt(s.has_lead_prediction, num(s.lead_prediction_time));
  o += ", \"lead_prediction\": " + opt(s.has_lead_prediction, vec2(s.lead_prediction));
  o += ", \"final_prediction\": " + opt(s.has_final_prediction, vec2(s.final_prediction));
  std::string sp = "[";
  sp += num(s.final_set_point.x());
  sp += ", ";
  sp += num(s.final_set_point.y());
  sp += ", ";
  sp += num(s.final_set_point.z());
  sp += ']';
  o += ", \"final_set_point\": " + opt(s.has_final_set_point, sp);
  return o + "}";
}

}  // namespace

ReplayResult replay_tracking(const ThrowLog& log, const config::Config& config, double lead_time) {
  auto tracker = std::make_unique<tracking::Tracker>(config.observer, config.dart, config.board,
                                                     config.robot, config.impact, config.rotation);
  ReplayResult r;
  r.lead_time = lead_time;
  r.frames.reserve(log.frames.size());
  tracking::TrackerOutput out;
  for (std::size_t i = 0; i < log.frames.size(); ++i) {
    const FrameSample& logged = log.frames[i];
    const CameraFrame frame = io::raw_frame(logged);
    (void)tracker->step(frame, log.header.target, out);
    FrameSample again = logged;  // truth fields kept
    runtime::fill_frame_sample(frame, out, again);
    ReplayFrame f;
    f.time = logged.time;
    f.original = run_of(logged);
    f.replayed = run_of(again);
    if (r.identical) {
      for (const io::log_schema::Column& c : io::log_schema::frame_columns()) {
        if (std::memcmp(reinterpret_cast<const char*>(&logged) + c.offset,
                        reinterpret_cast<const char*>(&again) + c.offset,
                        io::log_schema::row_bytes(c)) != 0) {
          r.identical = false;
          char b[64];
          std::snprintf(b, sizeof b, "frame %zu (t = %.6f s): ", i, logged.time);
          r.first_difference = b + std::string(c.name);
          break;
        }
      }
    }
    if (f.original.set_point_valid != f.replayed.set_point_valid ||
        f.original.impact_valid != f.replayed.impact_valid) {
      ++r.validity_differences;
    }
    if (f.original.set_point_valid && f.replayed.set_point_valid) {
      const Pose d = f.replayed.set_point - f.original.set_point;
      r.max_set_point_difference = std::max(r.max_set_point_difference, d.head<2>().norm());
      r.max_set_point_angle_difference =
          std::max(r.max_set_point_angle_difference, std::abs(d.z()));
    }
    r.frames.push_back(f);
  }
  // The impact the lead time counts back from: simulation truth, else the original's event,
  // else the last frame.
  double t_impact = log.frames.empty() ? 0.0 : log.frames.back().time;
  ReplaySummary probe;
  summarise(r.frames, false, t_impact, 0.0, probe);
  if (log.has_outcome && log.outcome.has_impact != 0) {
    t_impact = log.outcome.impact_time;
  } else if (probe.impact_event) {
    t_impact = probe.impact_event_time;
  }
  r.impact_reference_time = t_impact;
  summarise(r.frames, false, t_impact, lead_time, r.original);
  summarise(r.frames, true, t_impact, lead_time, r.replayed);
  return r;
}

std::string to_json(const ReplayResult& r, const ThrowLog& log) {
  std::string o = "{";
  o += "\"file\": " + json_string(log.path.string());
  o += ", \"throw_index\": " + std::to_string(log.header.index);
  o += ", \"target\": " + json_string(log.target_name);
  o += ", \"frames\": " + std::to_string(r.frames.size());
  o += ", \"impact_reference_time\": " + num(r.impact_reference_time);
  o += ", \"lead_time\": " + num(r.lead_time);
  o += ", \"original\": " + summary_json(r.original);
  o += ", \"replayed\": " + summary_json(r.replayed);
  auto diff = [](bool a, bool b, double x, double y) {
    return a && b ? num(y - x) : std::string("null");
  };
  o += ", \"difference\": {";
  o += "\"detection_time\": " + diff(r.original.detected, r.replayed.detected,
                                     r.original.detection_time, r.replayed.detection_time);
  o += ", \"first_valid_prediction_time\": " + diff(r.original.first_valid, r.replayed.first_valid,
                                                    r.original.first_valid_time,
                                                    r.replayed.first_valid_time);
  const bool lead = r.original.has_lead_prediction && r.replayed.has_lead_prediction;
  o += ", \"lead_prediction\": " +
       (lead ? num((r.replayed.lead_prediction - r.original.lead_prediction).norm())
             : std::string("null"));
  const bool fin = r.original.has_final_prediction && r.replayed.has_final_prediction;
  o += ", \"final_prediction\": " +
       (fin ? num((r.replayed.final_prediction - r.original.final_prediction).norm())
            : std::string("null"));
  const bool sp = r.original.has_final_set_point && r.replayed.has_final_set_point;
  o += ", \"final_set_point\": " +
       (sp ? num((r.replayed.final_set_point - r.original.final_set_point).head<2>().norm())
           : std::string("null"));
  o += ", \"final_set_point_angle\": " +
       (sp ? num(r.replayed.final_set_point.z() - r.original.final_set_point.z())
           : std::string("null"));
  o += ", \"max_set_point\": " + num(r.max_set_point_difference);
  o += ", \"max_set_point_angle\": " + num(r.max_set_point_angle_difference);
  o += ", \"validity_differences\": " + std::to_string(r.validity_differences);
  o += "}";
  o += ", \"identical\": " + std::string(r.identical ? "true" : "false");
  o += ", \"first_difference\": " + json_string(r.first_difference);
  return o + "}";
}

}  // namespace dartcatch::replay

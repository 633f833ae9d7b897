#include "io/log/throw_log.hpp"

#include <algorithm>
#include <cstring>

#include "io/log/recorder_params.hpp"

namespace dartcatch::io {

const char* to_string(EventKind k) {
  switch (k) {
    case EventKind::kThrowDetected:
      return "throw_detected";
    case EventKind::kFirstValidPrediction:
      return "first_valid_prediction";
    case EventKind::kBoardSettled:
      return "board_settled";
    case EventKind::kImpact:
      return "impact";
    case EventKind::kFault:
      return "fault";
    case EventKind::kStateChange:
      return "state_change";
    case EventKind::kOther:
      return "other";
  }
  return "unknown";
}

const char* to_string(RecorderState s) {
  switch (s) {
    case RecorderState::kOk:
      return "ok";
    case RecorderState::kWriteFailed:
      return "write failed";
    case RecorderState::kFolderUnusable:
      return "folder unusable";
  }
  return "unknown";
}

void fill_frame_truth(const model::DartState& z, std::uint8_t phase, FrameSample& s) {
  s.has_truth = 1;
  s.true_phase = phase;
  copy_to<model::kDartStateDim>(s.true_state, z);
}

EventSample make_event(double time, EventKind kind, const char* text) {
  EventSample e;
  e.time = time;
  e.kind = static_cast<std::uint8_t>(kind);
  if (text != nullptr) {
    std::size_t n = 0;
    while (n + 1 < e.text.size() && text[n] != '\0') {
      e.text[n] = text[n];
      ++n;
    }
    e.text[n] = '\0';
  }
  return e;
}

CameraFrame raw_frame(const FrameSample& s) {
  CameraFrame f;
  f.frame_number = s.frame_number;
  f.capture_time_ns = s.capture_time_ns;
  f.arrival_time_ns = s.arrival_time_ns;
  f.count = std::clamp(s.marker_count, 0, kMaxFrameMarkers);
  for (std::size_t i = 0; i < static_cast<std::size_t>(kMaxFrameMarkers); ++i) {
    RawMarker& m = f.markers[i];
    m.position = Vec3(s.marker_position[i][0], s.marker_position[i][1], s.marker_position[i][2]);
    m.size = s.marker_size[i];
    m.residual = s.marker_residual[i];
    m.id = s.marker_id[i];
    m.flags = s.marker_flags[i];
  }
  return f;
}

std::string software_version() {
  std::string v = DARTCATCH_VERSION;
#ifdef DARTCATCH_GIT_DESCRIBE
  const std::string git = DARTCATCH_GIT_DESCRIBE;
  if (!git.empty()) v += " (git " + git + ")";
#endif
  return v;
}

RecorderParams parse_recorder_params(const ConfigNode& node) {
  RecorderParams p;
  const ConfigNode rings = node.child("rings");
  p.cycle_ring = static_cast<int>(rings.integer("cycles", 16, 1 << 22));
  p.frame_ring = static_cast<int>(rings.integer("frames", 16, 1 << 20));
  p.event_ring = static_cast<int>(rings.integer("events", 16, 1 << 20));
  rings.reject_unknown_keys();
  const ConfigNode file = node.child("file");
  p.chunk_rows = static_cast<int>(file.integer("chunk_rows", 16, 1 << 16));
  p.compression = static_cast<int>(file.integer("compression", 0, 9));
  p.fsync = file.boolean("fsync");
  file.reject_unknown_keys();
  p.drain_period = node.number("drain_period", 1e-4, 0.1, "s");
  const ConfigNode replay = node.child("replay");
  p.replay_lead_time = replay.number("prediction_lead_time", 0.0, 2.0, "s");
  replay.reject_unknown_keys();
  node.reject_unknown_keys();
  return p;
}

}  // namespace dartcatch::io

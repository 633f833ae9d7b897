#pragma once
// Throw logs for the flight-recorder tests, built before the catch loop exists: a seeded
// synthetic throw (sim::ThrowGenerator) run through tracking::Tracker gives the frames and
// tracker outputs; the control cycles are synthetic but deterministic (every field set).

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

#include "config/config.hpp"
#include "io/log/throw_log.hpp"
#include "io/log/throw_log_writer.hpp"
#include "model/dart_model.hpp"
#include "runtime/log_samples.hpp"
#include "sim/synthetic_throw.hpp"
#include "support/sweep.hpp"
#include "tracking/tracker.hpp"

namespace dartcatch::test_log {

namespace fs = std::filesystem;

using test::sweep;

/// The shipped configuration and the text of every file it was built from.
inline const config::LoadedConfig& shipped() {
  static const config::LoadedConfig c = config::load_config_with_texts();
  return c;
}

inline std::unique_ptr<tracking::Tracker> make_tracker(const config::Config& c) {
  return std::make_unique<tracking::Tracker>(c.observer, c.dart, c.board, c.robot, c.impact,
                                             c.rotation);
}

/// A fresh, empty folder under the temp dir (removed by the destructor).
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name) {
    path = fs::temp_directory_path() /
           ("dartcatch_" + name + "_" + std::to_string(::getpid()) + "_" +
            std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

/// Recorder params from the shipped recorder.yaml, writing into `folder`.
inline io::RecorderParams recorder_params(const fs::path& folder) {
  io::RecorderParams p = shipped().config.recorder;
  p.folder = folder.string();
  p.fsync = false;  // tests: no need to wait for the disk
  return p;
}

inline io::CycleSample synthetic_cycle(long k, double dt, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  io::CycleSample s;
  s.time = static_cast<double>(k) * dt;
  for (io::Array3* a : {&s.target, &s.otg_pose, &s.otg_vel, &s.otg_acc, &s.shaped_pose,
                        &s.shaped_vel, &s.shaped_acc, &s.measured_pose, &s.true_pose}) {
    for (double& v : *a) v = u(rng);
  }
  s.frame_displacement = 1e-3 * u(rng);
  for (io::Array6* a : {&s.force_setpoint, &s.motor_torque, &s.plant_force}) {
    for (double& v : *a) v = 100.0 + 50.0 * u(rng);
  }
  for (auto& w : s.statusword) w = static_cast<std::uint16_t>(rng());
  s.control_mode = static_cast<std::uint8_t>(rng() % 3);
  s.control_status = static_cast<std::uint8_t>(rng() % 3);
  s.safety_reason = static_cast<std::uint8_t>(rng() % 8);
  s.otg_status = static_cast<std::uint8_t>(rng() % 3);
  s.catch_state = static_cast<std::uint8_t>(rng() % 9);
  s.has_truth = 1;
  return s;
}

/// One complete throw log (seeded): frames from the tracker, `cycles` synthetic control cycles,
/// events from the tracker's events.
inline io::ThrowLog make_log(std::uint64_t seed, int cycles = 800, std::uint32_t index = 1) {
  const config::Config& c = shipped().config;
  const model::DartModel model(c.dart);
  const sim::ThrowGenerator gen(model, c.camera, c.thrower, c.board.surface_z);
  const sim::SyntheticThrow th = gen.generate(seed);
  auto tracker = make_tracker(c);
  io::ThrowLog log;
  log.schema_version = io::kLogSchemaVersion;
  log.software_version = io::software_version();
  log.config = shipped().texts;
  log.header.index = index;
  log.header.start_time = th.frames.empty() ? 0.0 : th.frames.front().capture_time();
  log.header.wall_time_ns = 1'700'000'000'000'000'000LL + static_cast<long long>(seed);
  log.header.target = {model::Ring::kTriple, 20};
  std::snprintf(log.header.thrower_profile.data(), log.header.thrower_profile.size(), "amateur");
  log.header.seed = seed;
  log.header.simulated = 1;
  tracking::TrackerOutput out;
  for (std::size_t i = 0; i < th.frames.size(); ++i) {
    const CameraFrame& fr = th.frames[i];
    (void)tracker->step(fr, log.header.target, out);
    io::FrameSample s;
    runtime::fill_frame_sample(fr, out, s);
    io::fill_frame_truth(th.truth[i].z, static_cast<std::uint8_t>(th.truth[i].stage), s);
    log.frames.push_back(s);
    const double t = fr.capture_time();
    if (out.has(tracking::kEventThrowDetected)) {
      log.events.push_back(io::make_event(t, io::EventKind::kThrowDetected, "throw detected"));
    }
    if (out.has(tracking::kEventFirstValidPrediction)) {
      log.events.push_back(
          io::make_event(t, io::EventKind::kFirstValidPrediction, "first valid prediction"));
    }
    if (out.has(tracking::kEventImpact)) {
      log.events.push_back(io::make_event(t, io::EventKind::kImpact, "impact"));
    }
  }
  std::mt19937_64 rng(seed);
  for (long k = 0; k < cycles; ++k) log.cycles.push_back(synthetic_cycle(k, 1.0 / 8000.0, rng));
  log.has_outcome = true;
  log.outcome.end_time = th.impact_time + 0.5;
  log.outcome.has_impact = 1;
  log.outcome.truth = 1;
  log.outcome.area = {model::Ring::kTriple, 20};
  log.outcome.miss_distance = 0.004;
  log.outcome.impact_board = {th.impact_point.x(), th.impact_point.y()};
  log.outcome.impact_time = th.impact_time;
  log.outcome.release_time = th.release_time;
  log.target_name = "T20";
  log.area_name = "T20";
  log.thrower_profile = "amateur";
  return log;
}

/// Pushes a log through a recorder as the control thread would (returns false if any push
/// failed).
/// Records `log` as the control thread would: every sample is pushed and the throw is always
/// ended (if it has an outcome), even after a drop (a full ring). True when every push was
/// accepted. (It once stopped pushing at the first drop and so never ended the throw: wait_idle
/// then waited for a file that was never closed — the "FileSizeLimit" test hung whenever the logger
/// fell 4 s behind.)
inline bool record(io::FlightRecorder& rec, const io::ThrowLog& log) {
  bool ok = rec.begin_throw(log.header) == io::PushStatus::kOk;
  auto accept = [&ok](io::PushStatus s) { ok = (s == io::PushStatus::kOk) && ok; };
  std::size_t f = 0, e = 0;
  for (const io::CycleSample& c : log.cycles) {
    accept(rec.push(c));
    if (f < log.frames.size() && log.frames[f].time <= c.time + log.header.start_time) {
      accept(rec.push(log.frames[f++]));
    }
  }
  for (; f < log.frames.size(); ++f) accept(rec.push(log.frames[f]));
  for (; e < log.events.size(); ++e) accept(rec.push(log.events[e]));
  if (log.has_outcome) accept(rec.end_throw(log.outcome));  // else the next begin closes it
  return ok;
}

/// A log of `make_log(seed, cycles)` written to `<fresh folder>/throw_0001.h5`.
struct WrittenLog {
  TempDir dir;
  io::ThrowLog log;
  fs::path path;
  WrittenLog(const std::string& name, std::uint64_t seed, int cycles)
      : dir(name), log(make_log(seed, cycles)), path(dir.path / "throw_0001.h5") {
    io::write_throw_log(path, log, recorder_params(dir.path));
  }
};

/// Runs `body` in a forked child; returns its exit status (or 128 + signal).
template <class F>
int in_child(F body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    int code = 1;
    try {
      code = body();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child: %s\n", e.what());
    }
    std::fflush(stderr);
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace dartcatch::test_log

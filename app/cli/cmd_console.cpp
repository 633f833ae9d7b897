// `dartcatch-cli console`: the engine without the window, driven by lines on stdin (issue 14,
// item 11), for operators' scripts and the safety tests. The engine is realtime's (engine_setup:
// the embedded simulator, or the robot with --camera / --drives), started with the drives off.
//
// Commands, one per line (blanks around them and `#` comments ignored): enable, disable,
// arm AREA, disarm, throw, pull, estop, reset, tune FILE.KEY=VALUE, wait SECONDS, status, quit.
// Every line printed on stdout is one JSON object (built with nlohmann/json): a command's reply
// {"command", "result": accepted|queued|refused, "message"}, a status {"event": "status" |
// "change" | "final", "t", "state", "fault", "drives", "target", "last_throw", …}, or
// {"error", "line"} for a line that changes nothing. End of input is `quit`.
//
// State changes are found by polling the engine's snapshots every 5 ms on the console's thread
// (the engine publishes them at runtime.yaml's snapshot_rate); a state shorter than that can be
// missed. The keys are documented in README.md ("Other commands").

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstring>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <string_view>
#include <thread>
#include <utility>

#include "cli/commands.hpp"
#include "cli/engine_setup.hpp"
#include "cli/json_output.hpp"
#include "common/cia402.hpp"
#include "common/clock.hpp"
#include "common/session_log.hpp"
#include "config/config.hpp"
#include "runtime/engine_api.hpp"

namespace dartcatch::cli {
namespace {

using Clock = std::chrono::steady_clock;

constexpr auto kPollPeriod = std::chrono::milliseconds(5);
constexpr std::size_t kMaxLineLength = 4096;
constexpr double kMaxWait = 3600.0;  ///< [s]

/// The keys `tune` may change: what Engine::apply_tuning puts in force (the motion limits and
/// jerk filter, the input shaper, the observer, the rotation weight). Any other key would be
/// written into later throw logs without being in force, so a replay would use parameters the
/// engine never ran with.
constexpr std::array<std::string_view, 4> kTunable = {"motion.", "shaper.", "observer.",
                                                      "prediction.rotation."};

std::atomic<bool> g_interrupted{false};  // SIGINT / SIGTERM: quit as at end of input
extern "C" void on_signal(int) { g_interrupted.store(true); }

/// One line, as the pipe's reader gets it (invalid UTF-8 in an echoed input line replaced).
bool emit(const Json& j) { return print_json_line(std::cout, j); }

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

/// The line without its comment: `#` at the start or after a blank begins one (as in YAML, so a
/// tune value may still contain `#` inside a word).
std::string_view strip_comment(std::string_view s) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '#' && (i == 0 || s[i - 1] == ' ' || s[i - 1] == '\t')) return s.substr(0, i);
  }
  return s;
}

std::optional<double> parse_seconds(std::string_view s) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !(v >= 0.0 && v <= kMaxWait)) {
    return std::nullopt;
  }
  return v;
}

const char* result_name(runtime::CommandResult::Kind k) {
  switch (k) {
    case runtime::CommandResult::Kind::kAccepted:
      return "accepted";
    case runtime::CommandResult::Kind::kQueued:
      return "queued";
    case runtime::CommandResult::Kind::kRefused:
      return "refused";
  }
  return "?";
}

std::string fault_text(const runtime::Snapshot& s) {
  if (s.fault == runtime::FaultReason::kNone) return "none";
  const std::string reason = reason_text(s);
  return reason.empty() ? runtime::to_string(s.fault) : reason;
}

/// What a change is reported for: everything of the status line except the time.
struct View {
  runtime::CatchState state = runtime::CatchState::kDisabled;
  std::string fault;
  std::array<cia402::State, cia402::kAxes> drives{};
  bool target_set = false;
  model::TargetArea target;
  bool throw_valid = false;
  int throw_index = 0;
  bool params_pending = false;
  friend bool operator==(const View&, const View&) = default;
};

View view_of(const runtime::Snapshot& s) {
  View v;
  v.state = s.state;
  v.fault = fault_text(s);
  for (int i = 0; i < cia402::kAxes; ++i) v.drives[i] = cia402::state_of(s.statusword[i]);
  v.target_set = s.target_set;
  v.target = s.target;
  v.throw_valid = s.last_throw.valid;
  v.throw_index = s.last_throw.index;
  v.params_pending = s.params_pending;
  return v;
}

/// {"x": …, "y": …} in mm, or null when not finite.
Json mm_or_null(const Vec2& v) {
  if (!v.allFinite()) return nullptr;
  return {{"x", v.x() * 1e3}, {"y", v.y() * 1e3}};
}

Json status_json(const runtime::Snapshot& s, const char* event) {
  Json j;
  j["event"] = event;
  j["t"] = s.time;
  j["state"] = runtime::to_string(s.state);
  j["fault"] = fault_text(s);
  Json drives = Json::array();
  for (const std::uint16_t sw : s.statusword) {
    drives.push_back(cia402::short_name(cia402::state_of(sw)));
  }
  j["drives"] = std::move(drives);
  j["target"] = s.target_set ? Json(model::to_string(s.target)) : Json(nullptr);
  if (s.last_throw.valid) {
    const runtime::ThrowResult& r = s.last_throw;
    j["last_throw"] = {{"index", r.index},
                       {"target", model::to_string(r.target)},
                       {"area", model::to_string(r.area)},
                       {"hit", r.area == r.target},
                       {"miss_mm", r.miss_distance * 1e3},
                       {"truth", r.truth},
                       {"seen_minus_predicted_mm", mm_or_null(r.seen_minus_predicted)},
                       {"seen_minus_target_mm", mm_or_null(r.seen_minus_target)}};
  } else {
    j["last_throw"] = nullptr;
  }
  j["throws"] = s.throws;
  j["hits"] = s.hits;
  // The session's seen − predicted impact (runtime/seen_impact.hpp) and the aim offset in force.
  const runtime::SessionOffset& o = s.session_offset;
  j["session_offset"] = {{"throws", o.throws},
                         {"landing_mm", mm_or_null(o.landing)},
                         {"landing_standard_error_mm", mm_or_null(o.landing_se)},
                         {"prediction_mm", mm_or_null(o.prediction)},
                         {"prediction_standard_error_mm", mm_or_null(o.prediction_se)},
                         {"aim_offset_mm", mm_or_null(o.aim_offset)}};
  // The darts the tracker holds in the board: their tips on the seen board [mm].
  Json darts = Json::array();
  for (int i = 0; i < std::min(s.stuck_darts, int(s.stuck.size())); ++i) {
    const Vec3& tip = s.stuck[std::size_t(i)].tip;
    darts.push_back({{"x", tip.x() * 1e3}, {"y", tip.y() * 1e3}});
  }
  j["darts_in_board"] = std::move(darts);
  j["target_blocked"] = s.target_blocked;
  j["params_pending"] = s.params_pending;
  j["drive_link"] = s.drive_link_ok;
  j["camera_link"] = s.camera_link_ok;
  return j;
}

/// The operator heartbeat (issue 14, item 2) from a thread of its own, so that neither `wait`
/// nor a slow stdin starves it. It beats only while the console's loop has come round within
/// half the operator timeout (the loop comes round every 5 ms, waiting or not): a loop stuck in
/// one command — an engine call that hangs, or stdout blocked because nobody reads it — stops the
/// heartbeat, and the engine's watchdog stops the robot. While the console itself stops the
/// engine (quit), it beats unconditionally: the stop is what the operator asked for.
class Heartbeat {
 public:
  Heartbeat(runtime::Engine& engine, double operator_timeout)
      : engine_(engine),
        limit_ns_(static_cast<std::int64_t>(operator_timeout * 0.5e9)),
        period_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(std::min(0.1, operator_timeout / 4)))) {
    alive();
    thread_ = std::jthread([this](const std::stop_token& stop) { run(stop); });
  }
  /// The console's loop came round.
  void alive() { loop_ns_.store(monotonic_ns(), std::memory_order_relaxed); }
  void stopping() { stopping_.store(true); }

 private:
  void run(const std::stop_token& stop) {
    std::mutex m;
    std::condition_variable_any cv;
    std::unique_lock lock(m);
    while (!stop.stop_requested()) {
      if (stopping_.load() ||
          monotonic_ns() - loop_ns_.load(std::memory_order_relaxed) < limit_ns_) {
        engine_.heartbeat();
      }
      cv.wait_for(lock, stop, period_, [] { return false; });
    }
  }

  runtime::Engine& engine_;
  const std::int64_t limit_ns_;
  const Clock::duration period_;
  std::atomic<std::int64_t> loop_ns_{0};
  std::atomic<bool> stopping_{false};
  std::jthread thread_;  // last: joined before the members it uses go
};

/// Lines from a file descriptor without blocking longer than a poll period.
class LineReader {
 public:
  explicit LineReader(int fd) : fd_(fd) {}
  /// The next complete line (the last one at end of input even without its newline), or
  /// nullopt. A line longer than kMaxLineLength comes as nullopt with `too_long` set; its rest
  /// is skipped.
  std::optional<std::string> next(bool* too_long) {
    *too_long = false;
    for (;;) {
      const std::size_t nl = buffer_.find('\n');
      if (nl == std::string::npos && !(eof_ && !buffer_.empty())) {
        if (buffer_.size() > kMaxLineLength) {  // no newline in sight: drop it as it comes
          buffer_.clear();
          if (!skipping_) *too_long = true;
          skipping_ = true;
        }
        return std::nullopt;
      }
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl == std::string::npos ? nl : nl + 1);
      if (std::exchange(skipping_, false)) continue;  // the rest of a line reported too long
      if (line.size() > kMaxLineLength) {
        *too_long = true;
        return std::nullopt;
      }
      return line;
    }
  }
  /// Waits up to `timeout` for input and reads what is there.
  void fill(std::chrono::milliseconds timeout) {
    if (eof_) return;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return;  // timeout or EINTR
    char chunk[4096];
    const ssize_t n = ::read(fd_, chunk, sizeof chunk);
    if (n > 0) {
      buffer_.append(chunk, static_cast<std::size_t>(n));
    } else if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
      eof_ = true;
    }
  }
  [[nodiscard]] bool eof() const { return eof_ && buffer_.empty(); }

 private:
  int fd_;
  std::string buffer_;
  bool eof_ = false;
  bool skipping_ = false;
};

class Console {
 public:
  Console(runtime::Engine& engine, double operator_timeout)
      : engine_(engine), heartbeat_(engine, operator_timeout) {}

  /// Runs until quit, end of input, SIGINT/SIGTERM or a closed stdout; then stops the engine.
  void run(int fd) {
    LineReader input(fd);
    std::string why = "quit";
    while (!done_) {
      heartbeat_.alive();
      report_change();
      if (g_interrupted.load()) {
        why = "signal";
        break;
      }
      if (waiting()) {
        std::this_thread::sleep_for(kPollPeriod);
        continue;
      }
      bool too_long = false;
      if (const std::optional<std::string> line = input.next(&too_long)) {
        handle(*line);
      } else if (too_long) {
        error("a line longer than " + std::to_string(kMaxLineLength) + " characters", "");
      } else if (input.eof()) {
        why = "end of input";
        break;
      } else {
        input.fill(kPollPeriod);
      }
    }
    if (!out_ok_) why = "stdout closed";
    quit(why);
  }

 private:
  /// In a `wait`, or the last command's effect not yet published.
  bool waiting() {
    if (wait_until_ && Clock::now() < *wait_until_) return true;
    wait_until_.reset();
    if (settle_ && Clock::now() < settle_->deadline && engine_.snapshot().time <= settle_->time) {
      return true;
    }
    settle_.reset();
    return false;
  }

  void report_change() {
    const runtime::Snapshot s = engine_.snapshot();
    View v = view_of(s);
    if (last_ && *last_ == v) return;
    last_ = std::move(v);
    print(status_json(s, "change"));
  }

  void print(const Json& j) {
    if (!emit(j)) {
      out_ok_ = false;
      done_ = true;
    }
  }

  void error(const std::string& message, std::string_view line) {
    Json j;
    j["error"] = message;
    j["line"] = std::string(line);
    print(j);
  }

  void reply(const char* command, const runtime::CommandResult& r, const std::string& key = "") {
    Json j;
    j["command"] = command;
    if (!key.empty()) j["key"] = key;
    j["result"] = result_name(r.kind);
    if (!r.message.empty()) j["message"] = r.message;
    print(j);
    // The engine answers after its control thread took the command; the next snapshot after
    // this one shows the effect. The next line waits for it (at most kSettle), so that each
    // command's state change is reported before the next command runs (arm, then throw: armed
    // is seen).
    if (r.ok()) settle_ = Settle{engine_.snapshot().time, Clock::now() + kSettle};
  }

  void handle(std::string_view raw) {
    const std::string_view line = trim(strip_comment(raw));
    if (line.empty()) return;
    const std::size_t blank = line.find_first_of(" \t");
    const std::string cmd(line.substr(0, blank));
    const std::string_view arg =
        blank == std::string_view::npos ? std::string_view() : trim(line.substr(blank));
    if (cmd == "arm" || cmd == "tune" || cmd == "wait") {
      if (arg.empty()) return error(cmd + " needs an argument: " + usage(cmd), line);
      if (cmd == "arm") return arm(arg, line);
      if (cmd == "tune") return tune(arg, line);
      return wait(arg, line);
    }
    if (!arg.empty() && known(cmd)) return error(cmd + " takes no argument", line);
    if (cmd == "enable") return reply("enable", engine_.enable());
    if (cmd == "disable") return reply("disable", engine_.disable());
    if (cmd == "disarm") return reply("disarm", engine_.disarm());
    if (cmd == "throw") return reply("throw", engine_.throw_now());
    if (cmd == "pull") return reply("pull", engine_.pull_darts());
    if (cmd == "estop") return reply("estop", engine_.emergency_stop());
    if (cmd == "reset") return reply("reset", engine_.reset_fault());
    if (cmd == "status") return print(status_json(engine_.snapshot(), "status"));
    if (cmd == "quit") {
      done_ = true;
      return;
    }
    error(
        "unknown command '" + cmd +
            "': enable, disable, arm AREA, disarm, throw, pull, estop, reset, tune FILE.KEY=VALUE, "
            "wait SECONDS, status, quit",
        line);
  }

  static bool known(const std::string& cmd) {
    for (const char* c :
         {"enable", "disable", "disarm", "throw", "pull", "estop", "reset", "status", "quit"}) {
      if (cmd == c) return true;
    }
    return false;
  }

  static std::string usage(const std::string& cmd) {
    if (cmd == "arm") return "arm AREA (T1…T20, D1…D20, S1…S20, SO1…SO20, OB, BULL)";
    if (cmd == "tune") return "tune FILE.KEY=VALUE, e.g. tune motion.limits.v_max=1.5";
    return "wait SECONDS (0 to 3600)";
  }

  void arm(std::string_view area, std::string_view line) {
    const std::optional<model::TargetArea> target = model::parse_target(area);
    if (!target) return error("unknown area '" + std::string(area) + "': " + usage("arm"), line);
    reply("arm", engine_.arm(*target));
  }

  void wait(std::string_view seconds, std::string_view line) {
    const std::optional<double> s = parse_seconds(seconds);
    if (!s) {
      return error("wait: '" + std::string(seconds) + "' is not a number of seconds in [0, " +
                       std::to_string(static_cast<int>(kMaxWait)) + "]",
                   line);
    }
    wait_until_ = Clock::now() +
                  std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*s));
    Json j;
    j["command"] = "wait";
    j["result"] = "accepted";
    j["seconds"] = *s;
    print(j);
  }

  /// Parsed and validated here, on the console's thread, with the engine's own parsers (as the
  /// window's tuning panel does); the engine gets a checked configuration.
  void tune(std::string_view assignment, std::string_view line) {
    const std::string key(trim(assignment.substr(0, assignment.find('='))));
    bool tunable = false;
    for (const std::string_view prefix : kTunable) tunable = tunable || key.starts_with(prefix);
    if (!tunable && key.find('.') != std::string::npos && assignment.find('=') != npos) {
      return error("tune: '" + key +
                       "' is not tuned live; tunable: motion.*, shaper.*, observer.*, "
                       "prediction.rotation.*",
                   line);
    }
    config::LoadedConfig tuned;
    // On top of the last tuning handed over: the engine's config_texts() lag behind a queued one,
    // and a second queued tuning built on them would undo the first.
    tuned.texts = tuned_texts_ ? *tuned_texts_ : engine_.config_texts();
    try {
      config::apply_override(tuned.texts, assignment);
      tuned.config = config::load_config_from_texts(tuned.texts, "tune: ");
    } catch (const std::exception& e) {
      std::string message = e.what();
      // apply_override names the assignment as the command line's option does.
      if (message.starts_with("--set ")) message.replace(0, 6, "tune ");
      return error(message, line);
    }
    runtime::CommandResult r = engine_.apply_tuning(tuned);
    if (r.ok()) tuned_texts_ = tuned.texts;
    if (r.kind == runtime::CommandResult::Kind::kAccepted && r.message.empty()) {
      r.message = "applied";
    }
    reply("tune", r, key);
  }

  /// Category-1 stop and drives disabled (Engine::stop), reporting the changes meanwhile.
  void quit(const std::string& why) {
    Json j;
    j["command"] = "quit";
    j["result"] = "accepted";
    j["message"] = why;
    print(j);
    heartbeat_.stopping();
    std::atomic<bool> stopped{false};
    std::thread stopper([&] {
      engine_.stop();
      stopped.store(true);
    });
    while (!stopped.load()) {
      report_change();
      std::this_thread::sleep_for(kPollPeriod);
    }
    stopper.join();
    report_change();
    print(status_json(engine_.snapshot(), "final"));
  }

  static constexpr std::size_t npos = std::string_view::npos;
  static constexpr auto kSettle = std::chrono::milliseconds(100);

  struct Settle {
    double time;  ///< engine time of the latest snapshot when the command was answered [s]
    Clock::time_point deadline;
  };

  runtime::Engine& engine_;
  Heartbeat heartbeat_;
  std::optional<View> last_;
  std::optional<Clock::time_point> wait_until_;
  std::optional<Settle> settle_;
  std::optional<io::ConfigTexts> tuned_texts_;  ///< of the last tuning the engine took
  bool done_ = false;
  bool out_ok_ = true;
};

}  // namespace

void register_console_commands(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<EngineChoice>();
  CLI::App* cmd = app.add_subcommand(
      "console",
      "The engine without the window, driven by lines on stdin (enable, disable, arm AREA, "
      "disarm, throw, pull, estop, reset, tune FILE.KEY=VALUE, wait SECONDS, status, quit); prints "
      "one JSON object per reply, status and state change");
  add_engine_options(cmd, *opt);
  cmd->callback([opt, &global] {
    const config::LoadedConfig loaded = config::load_config_with_texts(global.config_dir);
    const std::unique_ptr<runtime::Engine> engine =
        make_engine_or_fail("console", *opt, loaded, /*auto_enable=*/false, global.log_level);
    // A closed stdout ends the console with a controlled stop, not by SIGPIPE; so do Ctrl-C and
    // SIGTERM (no SA_RESTART: poll() returns at once).
    std::signal(SIGPIPE, SIG_IGN);
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    engine->start();
    spdlog::info("engine started; commands from stdin");
    Console console(*engine, loaded.config.runtime.watchdog.operator_timeout);
    console.run(STDIN_FILENO);
    spdlog::info("console ended; engine state {}", runtime::to_string(engine->snapshot().state));
  });
}

}  // namespace dartcatch::cli

// dartcatch-cli console as a script runs it (child process, the script piped into stdin): every
// stdout line is one JSON object, the catch goes through its states, the emergency stop and the
// end of input leave the drives off, and a bad line is an error that changes nothing.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "engine/io/log_test_util.hpp"
#include "io/log/throw_log.hpp"

namespace dartcatch {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

struct ConsoleRun {
  int status = -1;
  std::vector<Json> lines;  ///< every stdout line, parsed
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::stringstream ss;
  ss << std::ifstream(p, std::ios::binary).rdbuf();
  return ss.str();
}

/// Pipes `script` into `dartcatch-cli console ARGS`; every stdout line must parse as a JSON
/// object.
ConsoleRun console(const std::string& script, const std::string& args = "") {
  const test_log::TempDir dir("cli_console");
  const fs::path in = dir.path / "script.txt", out = dir.path / "stdout.txt",
                 err = dir.path / "stderr.txt";
  std::ofstream(in, std::ios::binary) << script;
  const std::string cmd = "cat " + in.string() + " | " + DARTCATCH_CLI_EXE + " console " + args +
                          " > " + out.string() + " 2> " + err.string();
  const int rc = std::system(cmd.c_str());
  ConsoleRun r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    Json j = Json::parse(line, nullptr, /*allow_exceptions=*/false);
    EXPECT_TRUE(j.is_object()) << "not a JSON object: " << line;
    if (j.is_object()) r.lines.push_back(std::move(j));
  }
  return r;
}

bool is_status(const Json& j) { return j.contains("state"); }

/// The status lines (events status, change and final) from index `from` on.
std::vector<Json> statuses(const ConsoleRun& r, std::size_t from = 0) {
  std::vector<Json> out;
  for (std::size_t i = from; i < r.lines.size(); ++i) {
    if (is_status(r.lines[i])) out.push_back(r.lines[i]);
  }
  return out;
}

/// The index of the first line that replies to `command`, or lines.size().
std::size_t reply_index(const ConsoleRun& r, const std::string& command) {
  for (std::size_t i = 0; i < r.lines.size(); ++i) {
    if (r.lines[i].value("command", "") == command) return i;
  }
  return r.lines.size();
}

bool any_drive_enabled(const Json& status) {
  const Json& d = status.at("drives");
  return std::any_of(d.begin(), d.end(), [](const Json& s) { return s == "OE"; });
}

void expect_status_keys(const Json& s) {
  for (const char* key : {"t", "state", "fault", "drives", "target", "last_throw"}) {
    EXPECT_TRUE(s.contains(key)) << key << " missing in " << s.dump();
  }
  EXPECT_TRUE(s.at("t").is_number()) << s.dump();
  ASSERT_TRUE(s.at("drives").is_array()) << s.dump();
  EXPECT_EQ(s.at("drives").size(), 6u) << s.dump();
}

TEST(CliConsole, ScriptCatchesAThrowInJsonLines) {
  const ConsoleRun r = console(
      "  # a comment, then an empty line\n"
      "\n"
      "enable\n"
      "wait 1\n"
      "  status  \n"
      "arm T20   # the treble twenty\n"
      "throw\n"
      "wait 3\n"
      "status\n"
      "quit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.lines.size(), static_cast<std::size_t>(std::count(r.out.begin(), r.out.end(), '\n')))
      << r.out;
  for (const char* c : {"enable", "arm", "throw", "quit"}) {
    const std::size_t i = reply_index(r, c);
    ASSERT_LT(i, r.lines.size()) << c << " has no reply:\n" << r.out;
    EXPECT_EQ(r.lines[i].at("result"), "accepted") << r.lines[i].dump();
  }
  for (const Json& j : r.lines) EXPECT_FALSE(j.contains("error")) << j.dump();
  const std::vector<Json> all = statuses(r);
  ASSERT_FALSE(all.empty()) << r.out;
  for (const Json& s : all) expect_status_keys(s);
  // The catch in order, as the changes report it.
  const std::vector<std::string> expected = {"ready", "armed", "tracking", "catching", "hold"};
  std::size_t next = 0;
  for (const Json& s : all) {
    if (next < expected.size() && s.at("state") == expected[next]) ++next;
  }
  EXPECT_EQ(next, expected.size())
      << "reached only up to " << (next ? expected[next - 1] : "") << ":\n"
      << r.out;
  // The second status (after the throw) has the throw's outcome.
  std::vector<Json> asked;
  for (const Json& s : all) {
    if (s.at("event") == "status") asked.push_back(s);
  }
  ASSERT_EQ(asked.size(), 2u) << r.out;
  EXPECT_EQ(asked[0].at("state"), "ready") << asked[0].dump();
  EXPECT_TRUE(asked[0].at("last_throw").is_null()) << asked[0].dump();
  const Json& last = asked[1].at("last_throw");
  ASSERT_TRUE(last.is_object()) << asked[1].dump();
  EXPECT_TRUE(last.at("area").is_string()) << last.dump();
  EXPECT_TRUE(last.at("miss_mm").is_number()) << last.dump();
  EXPECT_TRUE(last.at("hit").is_boolean()) << last.dump();
  EXPECT_EQ(last.at("target"), "T20") << last.dump();
  EXPECT_EQ(asked[1].at("fault"), "none") << asked[1].dump();
}

// Needs the lead's engine change (issue 14, item 1): today the fault state keeps the drives in
// operation enabled.
TEST(CliConsole, EmergencyStopFromReadyFaultsAndTheDrivesStayOff) {
  const ConsoleRun r = console("enable\nwait 1\nestop\nwait 1\nstatus\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::size_t estop = reply_index(r, "estop");
  ASSERT_LT(estop, r.lines.size()) << r.out;
  EXPECT_EQ(r.lines[estop].at("result"), "accepted") << r.lines[estop].dump();
  const std::vector<Json> before = statuses(r, 0);
  const std::vector<Json> after = statuses(r, estop);
  ASSERT_FALSE(after.empty()) << r.out;
  EXPECT_TRUE(std::any_of(before.begin(), before.end(), [](const Json& s) {
    return s.at("state") == "ready";
  })) << r.out;
  EXPECT_TRUE(std::any_of(after.begin(), after.end(), [](const Json& s) {
    return s.at("state") == "fault";
  })) << r.out;
  // The stop may need a few cycles from operation enabled to off; once off, they stay off.
  const auto off = std::find_if_not(after.begin(), after.end(), any_drive_enabled);
  const auto again = std::find_if(off, after.end(), any_drive_enabled);
  EXPECT_TRUE(again == after.end()) << "a drive enabled again: " << again->dump();
  std::size_t asked = r.lines.size();
  for (std::size_t i = estop; i < r.lines.size(); ++i) {
    if (r.lines[i].value("event", "") == "status") asked = i;
  }
  ASSERT_LT(asked, r.lines.size()) << r.out;
  EXPECT_EQ(r.lines[asked].at("state"), "fault") << r.lines[asked].dump();
  EXPECT_NE(r.lines[asked].at("fault").get<std::string>().find("emergency stop"), std::string::npos)
      << r.lines[asked].dump();
  EXPECT_FALSE(any_drive_enabled(r.lines[asked]))
      << "1 s after the stop: " << r.lines[asked].dump();
}

// Needs the lead's engine change (issue 14, item 1): today an emergency stop from disabled runs
// the drives' enable sequence.
TEST(CliConsole, EmergencyStopFromDisabledNeverEnablesADrive) {
  const ConsoleRun r = console("estop\nwait 0.5\nstatus\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<Json> all = statuses(r);
  ASSERT_FALSE(all.empty()) << r.out;
  const auto enabled = std::find_if(all.begin(), all.end(), any_drive_enabled);
  EXPECT_TRUE(enabled == all.end()) << "a drive enabled: " << enabled->dump();
  EXPECT_TRUE(std::any_of(all.begin(), all.end(), [](const Json& s) {
    return s.at("state") == "fault";
  })) << r.out;
}

TEST(CliConsole, BadLineIsAnErrorAndChangesNothing) {
  const std::vector<std::string> bad = {
      "arm T99",  "arm",        "wait abc",   "wait -1",
      "wait 1e9", "frobnicate", "enable now", "tune motion.limits.v_max=-1"};
  std::string script = "enable\nwait 1\nstatus\n";
  for (const std::string& b : bad) script += b + "\n";
  script += "status\nquit\n";
  const ConsoleRun r = console(script);
  ASSERT_EQ(r.status, 0) << r.err;
  std::size_t first = r.lines.size(), second = r.lines.size();
  for (std::size_t i = 0; i < r.lines.size(); ++i) {
    if (r.lines[i].value("event", "") != "status") continue;
    (first == r.lines.size() ? first : second) = i;
  }
  ASSERT_LT(second, r.lines.size()) << r.out;
  // Between the two statuses: one error per bad line, naming it, and nothing else.
  std::vector<std::string> echoed;
  for (std::size_t i = first + 1; i < second; ++i) {
    ASSERT_TRUE(r.lines[i].contains("error")) << r.lines[i].dump();
    EXPECT_FALSE(r.lines[i].at("error").get<std::string>().empty());
    echoed.push_back(r.lines[i].at("line"));
  }
  EXPECT_EQ(echoed, bad) << r.out;
  Json a = r.lines[first], b = r.lines[second];
  EXPECT_EQ(a.at("state"), "ready") << a.dump();
  for (Json* j : {&a, &b}) j->erase("t");
  EXPECT_EQ(a, b) << "changed by a bad line";
}

TEST(CliConsole, TuneAppliesAGoodValueAndNamesKeyAndRangeOfABadOne) {
  const ConsoleRun r = console(
      "tune motion.limits.v_max=-1\n"
      "tune motion.limits.v_max=abc\n"
      "tune motion.v_max=1.5\n"
      "tune robot.cable_count=5\n"
      "tune motion.limits.v_max=1.5\n"
      "quit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<Json> errors;
  for (const Json& j : r.lines) {
    if (j.contains("error")) errors.push_back(j);
  }
  ASSERT_EQ(errors.size(), 4u) << r.out;
  const std::string range = errors[0].at("error");
  EXPECT_NE(range.find("v_max"), std::string::npos) << range;
  EXPECT_NE(range.find("motion.yaml"), std::string::npos) << range;
  EXPECT_TRUE(range.find("range") != std::string::npos || range.find("> 0") != std::string::npos ||
              range.find("positive") != std::string::npos || range.find('[') != std::string::npos)
      << "no range in: " << range;
  EXPECT_NE(errors[1].at("error").get<std::string>().find("v_max"), std::string::npos)
      << errors[1].dump();
  EXPECT_NE(errors[2].at("error").get<std::string>().find("limits.v_max"), std::string::npos)
      << "the valid keys are listed: " << errors[2].dump();
  EXPECT_NE(errors[3].at("error").get<std::string>().find("not tuned live"), std::string::npos)
      << errors[3].dump();
  const std::size_t tune = reply_index(r, "tune");
  ASSERT_LT(tune, r.lines.size()) << r.out;
  EXPECT_EQ(r.lines[tune].at("result"), "accepted") << r.lines[tune].dump();
  EXPECT_EQ(r.lines[tune].at("key"), "motion.limits.v_max") << r.lines[tune].dump();
}

// Two tunings queued while armed both come into force at the next safe state (the second is
// built on the first, not on the texts still in force), and the next throw's log carries them.
TEST(CliConsole, QueuedTuningsAddUpAndReachTheThrowLog) {
  const test_log::TempDir logs("cli_console_logs");
  const ConsoleRun r = console(
      "enable\nwait 1\narm T20\ntune motion.limits.v_max=1.5\ntune motion.limits.a_max=20\n"
      "disarm\nwait 0.3\nstatus\narm T20\nthrow\nwait 3\nquit\n",
      "--log " + logs.path.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<Json> tunes;
  for (const Json& j : r.lines) {
    if (j.value("command", "") == "tune") tunes.push_back(j);
  }
  ASSERT_EQ(tunes.size(), 2u) << r.out;
  for (const Json& t : tunes) EXPECT_EQ(t.at("result"), "queued") << t.dump();
  const std::size_t disarm = reply_index(r, "disarm");
  const std::vector<Json> after = statuses(r, disarm);
  ASSERT_FALSE(after.empty()) << r.out;
  const auto asked = std::find_if(after.begin(), after.end(),
                                  [](const Json& s) { return s.at("event") == "status"; });
  ASSERT_NE(asked, after.end()) << r.out;
  EXPECT_EQ(asked->at("params_pending"), false) << asked->dump();
  fs::path newest;
  for (const auto& e : fs::directory_iterator(logs.path)) {
    if (e.path().extension() == ".h5" && e.path().filename() > newest.filename()) newest = e.path();
  }
  ASSERT_FALSE(newest.empty()) << "no throw log in " << logs.path;
  const config::Config logged = config::load_config_from_texts(io::read_throw_log(newest).config);
  EXPECT_DOUBLE_EQ(logged.motion.limits.v_max, 1.5) << newest;
  EXPECT_DOUBLE_EQ(logged.motion.limits.a_max, 20.0) << newest;
}

TEST(CliConsole, ErrorTextWithAQuoteOrBadBytesIsValidJson) {
  const ConsoleRun r =
      console("arm \"T20\nfro\"b\\ar\nwait \xff\xfe\n" + std::string(5000, 'x') + "\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> errors;
  for (const Json& j : r.lines) {
    if (j.contains("error")) errors.push_back(j.at("error"));
  }
  ASSERT_EQ(errors.size(), 4u) << r.out;
  EXPECT_NE(errors[3].find("longer than"), std::string::npos) << errors[3];
  EXPECT_NE(errors[0].find("'\"T20'"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("'fro\"b\\ar'"), std::string::npos) << errors[1];
  EXPECT_NE(errors[2].find("wait"), std::string::npos) << errors[2];
}

// The drives in the last line need the lead's engine change (issue 14, item 4: Engine::stop()
// disables the drives first).
TEST(CliConsole, EndOfInputStopsAndDisablesTheDrives) {
  const ConsoleRun r = console("enable\nwait 1\nstatus\n");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_FALSE(r.lines.empty());
  const std::size_t quit = reply_index(r, "quit");
  ASSERT_LT(quit, r.lines.size()) << r.out;
  EXPECT_EQ(r.lines[quit].at("message"), "end of input") << r.lines[quit].dump();
  const Json& last = r.lines.back();
  ASSERT_TRUE(is_status(last)) << r.out;
  EXPECT_EQ(last.at("event"), "final") << last.dump();
  EXPECT_EQ(last.at("drives"), Json(std::vector<std::string>(6, "SOD"))) << last.dump();
}

// Needs Engine::heartbeat (issue 14, item 2): the console beats on its own thread, so an armed
// engine stays armed through a wait longer than the operator timeout (0.5 s).
TEST(CliConsole, ArmedEngineStaysArmedThroughAWait) {
  const ConsoleRun r = console("enable\nwait 1\narm T20\nwait 1.5\nstatus\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  std::size_t asked = r.lines.size();
  for (std::size_t i = 0; i < r.lines.size(); ++i) {
    if (r.lines[i].value("event", "") == "status") asked = i;
  }
  ASSERT_LT(asked, r.lines.size()) << r.out;
  EXPECT_EQ(r.lines[asked].at("state"), "armed") << r.lines[asked].dump();
  EXPECT_EQ(r.lines[asked].at("fault"), "none") << r.lines[asked].dump();
  EXPECT_EQ(r.lines[asked].at("target"), "T20") << r.lines[asked].dump();
}

// Issue 19: with --darts-per-turn the dart stays in the board (the status lists it where the
// tracker holds it) until `pull`.
TEST(CliConsole, PullTakesTheDartsOutOfTheBoard) {
  const ConsoleRun r = console(
      "enable\nwait 1\narm T20\nthrow\nwait 3\nstatus\npull now\npull\nwait 1\nstatus\nquit\n",
      "--darts-per-turn 3");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<Json> asked;
  for (const Json& s : statuses(r)) {
    if (s.at("event") == "status") asked.push_back(s);
  }
  ASSERT_EQ(asked.size(), 2u) << r.out;
  ASSERT_TRUE(asked[0].at("darts_in_board").is_array()) << asked[0].dump();
  ASSERT_EQ(asked[0].at("darts_in_board").size(), 1u) << asked[0].dump();
  const Json& tip = asked[0].at("darts_in_board")[0];
  EXPECT_LT(std::hypot(tip.at("x").get<double>(), tip.at("y").get<double>()), 170.0) << tip;
  EXPECT_TRUE(asked[0].at("target_blocked").is_boolean()) << asked[0].dump();
  const std::size_t pull = reply_index(r, "pull");
  ASSERT_LT(pull, r.lines.size()) << r.out;
  EXPECT_EQ(r.lines[pull].at("result"), "accepted") << r.lines[pull].dump();
  bool argument_error = false;
  for (const Json& j : r.lines) {
    argument_error |= j.value("error", "").find("pull takes no argument") != std::string::npos;
  }
  EXPECT_TRUE(argument_error) << r.out;
  EXPECT_TRUE(asked[1].at("darts_in_board").empty()) << asked[1].dump();
}

TEST(CliConsole, DartsPerTurnOutsideOneToThreeIsRefused) {
  const ConsoleRun r = console("quit\n", "--darts-per-turn 4");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--darts-per-turn"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dartcatch

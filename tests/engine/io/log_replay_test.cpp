// Replay of throw logs (tracking and rotation planning on the logged raw frames) and the CSV
// export: without overrides the replay is bit-exact; an override changes what it must.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "io/log/csv_export.hpp"
#include "io/log/throw_log.hpp"
#include "io/log/throw_log_writer.hpp"
#include "log_test_util.hpp"
#include "runtime/replay/tracking_replay.hpp"

namespace dartcatch::io {
namespace {

namespace fs = std::filesystem;
// The tracking replay is in the replay module above io (engine/runtime/replay/); its file-level
// round trips are tested here beside the log format's.
using config::apply_override;
using config::Config;
using config::load_config_from_texts;
using replay::replay_tracking;
using replay::ReplayResult;

const double kLead = test_log::shipped().config.recorder.replay_lead_time;

TEST(Replay, WithTheLoggedConfigurationIsBitExact) {
  for (std::uint64_t seed = 41; seed < 41 + test_log::sweep(4, 2); ++seed) {
    test_log::TempDir dir("replay_exact");
    const fs::path path = dir.path / "throw_0001.h5";
    write_throw_log(path, test_log::make_log(seed, 10), test_log::recorder_params(dir.path));
    const ThrowLog log = read_throw_log(path);  // through the file: what the CLI sees
    const Config config = load_config_from_texts(log.config);
    const ReplayResult r = replay_tracking(log, config, kLead);
    EXPECT_TRUE(r.identical) << "seed " << seed << ": " << r.first_difference;
    EXPECT_EQ(r.max_set_point_difference, 0.0);
    EXPECT_EQ(r.max_set_point_angle_difference, 0.0);
    EXPECT_EQ(r.validity_differences, 0);
    ASSERT_TRUE(r.original.detected && r.original.first_valid && r.original.has_lead_prediction &&
                r.original.has_final_set_point)
        << "seed " << seed;
    EXPECT_EQ(r.replayed.detection_time, r.original.detection_time);
    EXPECT_EQ(r.replayed.first_valid_time, r.original.first_valid_time);
    EXPECT_EQ(r.replayed.lead_prediction, r.original.lead_prediction);
    EXPECT_EQ(r.replayed.final_prediction, r.original.final_prediction);
    EXPECT_EQ(r.replayed.final_set_point, r.original.final_set_point);
    // The lead prediction is the last valid one at least `lead` before the (true) impact.
    EXPECT_LE(r.original.lead_prediction_time, log.outcome.impact_time - kLead);
    EXPECT_GT(r.original.lead_prediction_time, log.outcome.impact_time - kLead - 0.02);
    EXPECT_TRUE(r.identical) << r.first_difference;
    EXPECT_EQ(r.max_set_point_difference, 0.0);
  }
}

TEST(Replay, AnOverrideChangesWhatItMust) {
  test_log::TempDir dir("replay_override");
  const ThrowLog log = test_log::make_log(47, 10);
  // K_φ = 0: pure translation (Eq. 6.49a) — every replayed set-point has φ = 0.
  ConfigTexts texts = log.config;
  apply_override(texts, "prediction.rotation.k_phi=0");
  ReplayResult r = replay_tracking(log, load_config_from_texts(texts), kLead);
  EXPECT_FALSE(r.identical);
  ASSERT_TRUE(r.replayed.has_final_set_point);
  EXPECT_EQ(r.replayed.final_set_point.z(), 0.0);
  EXPECT_NE(r.original.final_set_point.z(), 0.0);
  EXPECT_GT(r.max_set_point_angle_difference, 1e-3);
  EXPECT_EQ(r.replayed.detection_time, r.original.detection_time);  // tracking unchanged
  EXPECT_EQ(r.replayed.final_prediction, r.original.final_prediction);
  // A lower airborne threshold detects the throw later.
  texts = log.config;
  apply_override(texts, "observer.throw_detection.airborne_z=1.5");
  r = replay_tracking(log, load_config_from_texts(texts), kLead);
  ASSERT_TRUE(r.replayed.detected);
  EXPECT_GT(r.replayed.detection_time, r.original.detection_time);
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  return out;
}

TEST(CsvExport, OneFilePerRateWithTimeFirstAndExactValues) {
  test_log::TempDir dir("csv");
  ThrowLog log = test_log::make_log(48, 300);
  log.path = dir.path / "throw_0001.h5";
  const std::vector<fs::path> files = export_csv(log, dir.path / "csv", false);
  ASSERT_EQ(files.size(), 3u);
  const std::vector<std::string> cycles = lines_of(files[0]);
  ASSERT_EQ(cycles.size(), log.cycles.size() + 1);
  const std::vector<std::string> head = split(cycles[0]);
  EXPECT_EQ(head[0], "time");
  EXPECT_EQ(head[1], "target/0");
  const std::vector<std::string> row = split(cycles[17]);
  ASSERT_EQ(row.size(), head.size());
  EXPECT_EQ(std::strtod(row[0].c_str(), nullptr), log.cycles[16].time);
  EXPECT_EQ(std::strtod(row[2].c_str(), nullptr), log.cycles[16].target[1]);  // %.17g: exact
  const std::vector<std::string> frames = lines_of(files[1]);
  ASSERT_EQ(frames.size(), log.frames.size() + 1);
  const std::vector<std::string> fhead = split(frames[0]);
  EXPECT_EQ(fhead[0], "time");
  EXPECT_NE(std::find(fhead.begin(), fhead.end(), "covariance/9/9"), fhead.end());
  EXPECT_EQ(split(frames[1]).size(), fhead.size());
  const std::vector<std::string> events = lines_of(files[2]);
  ASSERT_EQ(events.size(), log.events.size() + 1);
  EXPECT_EQ(events[0], "time,kind,text");
  EXPECT_NE(events[1].find(",0,\"throw detected\""), std::string::npos) << events[1];
}

TEST(CsvExport, NeverOverwritesWithoutForce) {
  test_log::TempDir dir("csv_force");
  ThrowLog log = test_log::make_log(49, 50);
  log.path = dir.path / "throw_0002.h5";
  { std::ofstream(dir.path / "throw_0002_frames.csv") << "keep me\n"; }
  try {
    (void)export_csv(log, dir.path, false);
    FAIL() << "overwrote";
  } catch (const LogError& e) {
    EXPECT_NE(std::string(e.what()).find("throw_0002_frames.csv: exists"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(lines_of(dir.path / "throw_0002_frames.csv"), std::vector<std::string>{"keep me"});
  EXPECT_FALSE(fs::exists(dir.path / "throw_0002_cycles.csv")) << "nothing written";
  (void)export_csv(log, dir.path, true);
  EXPECT_EQ(lines_of(dir.path / "throw_0002_frames.csv").size(), log.frames.size() + 1);
}

}  // namespace
}  // namespace dartcatch::io

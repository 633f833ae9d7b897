// Configuration checks of issue 14, item 8: a key defined twice is an error naming the file, the
// key and both lines (yaml-cpp alone keeps the first silently); runtime.yaml's watchdogs are
// checked against drives.yaml's own watchdog and the shortest flight of thrower.yaml, naming both
// files, the keys and their values; the shipped configuration passes.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

#include "common/config_node.hpp"
#include "config/config.hpp"
#include "config_test_util.hpp"

namespace dartcatch {
namespace {

namespace fs = std::filesystem;

using test_config::error_of;

/// A copy of the shipped configuration folder (removed by the destructor).
struct ConfigCopy {
  fs::path dir;
  explicit ConfigCopy(const std::string& name) {
    dir = fs::temp_directory_path() / ("dartcatch_cfg_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const auto& e : fs::directory_iterator(config::default_config_dir())) {
      fs::copy_file(e.path(), dir / e.path().filename());
    }
  }
  ~ConfigCopy() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  [[nodiscard]] std::vector<std::string> lines(const std::string& file) const {
    std::ifstream in(dir / file);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }
  void write(const std::string& file, const std::vector<std::string>& lines) const {
    std::ofstream out(dir / file, std::ios::trunc);
    for (const std::string& l : lines) out << l << "\n";
  }
  /// The 1-based line of the first line matching `pattern`.
  [[nodiscard]] int line_of(const std::string& file, const std::string& pattern) const {
    const std::vector<std::string> ls = lines(file);
    for (std::size_t i = 0; i < ls.size(); ++i) {
      if (std::regex_search(ls[i], std::regex(pattern))) return static_cast<int>(i) + 1;
    }
    ADD_FAILURE() << pattern << " not in " << file;
    return 0;
  }
  /// Replaces the value of the first line `<indent>key: value` (keeps the comment out).
  void set(const std::string& file, const std::string& key, const std::string& value) const {
    std::vector<std::string> ls = lines(file);
    const std::regex re("^(\\s*" + key + ":\\s*)[^#]*");
    for (std::string& l : ls) {
      std::smatch m;
      if (std::regex_search(l, m, re)) {
        l = m[1].str() + value + " " + m.suffix().str();
        write(file, ls);
        return;
      }
    }
    ADD_FAILURE() << key << " not in " << file;
  }
};

TEST(ConfigDuplicateKeys, ADuplicatedPeakTorqueNamesFileKeyAndBothLines) {
  ConfigCopy c("dup");
  const int real = c.line_of("robot.yaml", "^\\s+peak_torque:");
  std::vector<std::string> ls = c.lines("robot.yaml");
  const std::string indent = ls[static_cast<std::size_t>(real - 1)].substr(
      0, ls[static_cast<std::size_t>(real - 1)].find('p'));
  ls.insert(ls.begin() + real, indent + "peak_torque: 6000");  // right after the real one
  c.write("robot.yaml", ls);
  const std::string msg = error_of([&] { (void)config::load_config(c.dir); });
  EXPECT_NE(msg.find((c.dir / "robot.yaml").string() +
                     ": key 'winch.peak_torque' is defined "
                     "twice, at line " +
                     std::to_string(real) + " and at line " + std::to_string(real + 1)),
            std::string::npos)
      << msg;
  // Also when the second one is far away (appended at the end of the section's file).
  ConfigCopy d("dup_end");
  std::vector<std::string> ld = d.lines("runtime.yaml");
  ld.push_back("hold_time: 2.0");
  d.write("runtime.yaml", ld);
  const std::string m2 = error_of([&] { (void)config::load_config(d.dir); });
  EXPECT_NE(m2.find("runtime.yaml: key 'hold_time' is defined twice, at line " +
                    std::to_string(d.line_of("runtime.yaml", "^hold_time:")) + " and at line " +
                    std::to_string(ld.size())),
            std::string::npos)
      << m2;
}

TEST(ConfigDuplicateKeys, InsideListsAndInTextsOfALog) {
  const std::string yaml =
      "cables:\n"
      "  - anchor: [1, 2, 3]\n"
      "    wrap: 1\n"
      "  - anchor: [1, 2, 3]\n"
      "    wrap: 1\n"
      "    wrap: -1\n";
  const std::string msg =
      error_of([&] { (void)ConfigNode::from_string(yaml, "log.h5:/config/r"); });
  EXPECT_NE(msg.find("log.h5:/config/r: key 'cables[1].wrap' is defined twice, at line 5 and at "
                     "line 6"),
            std::string::npos)
      << msg;
  // The same key in different mappings is fine.
  EXPECT_NO_THROW((void)ConfigNode::from_string("a: {x: 1}\nb: {x: 2}\n", "f.yaml"));
  io::ConfigTexts texts = config::load_config_with_texts().texts;
  texts["motion.yaml"] += "\nlimits:\n  v_max: 9\n";
  const std::string m3 =
      error_of([&] { (void)config::load_config_from_texts(texts, "t.h5:/config/"); });
  EXPECT_NE(m3.find("t.h5:/config/motion.yaml: key 'limits' is defined twice"), std::string::npos)
      << m3;
}

TEST(ConfigCrossChecks, TheEnginesDriveTimeoutMustBeShorterThanTheDrivesWatchdog) {
  // The engine counts control cycles without drive feedback (runtime.yaml) and must react —
  // fault, controlled stop — while the drives still hold torque; their own watchdog (drives.yaml)
  // switches the torque off when the engine's data stop coming. So engine < drive, strictly.
  ConfigCopy c("drive_wd");
  c.set("runtime.yaml", "drive_timeout_cycles", "80");
  c.set("drives.yaml", "watchdog_cycles", "80");
  const std::string msg = error_of([&] { (void)config::load_config(c.dir); });
  EXPECT_NE(msg.find((c.dir / "runtime.yaml").string() +
                     ": key 'watchdog.drive_timeout_cycles' = 80 must be shorter than " +
                     (c.dir / "drives.yaml").string() + ": key 'drive.watchdog_cycles' = 80"),
            std::string::npos)
      << msg;
  c.set("runtime.yaml", "drive_timeout_cycles", "120");
  EXPECT_NE(error_of([&] { (void)config::load_config(c.dir); }).find("= 120 must be shorter than"),
            std::string::npos);
  c.set("runtime.yaml", "drive_timeout_cycles", "79");
  const config::Config ok = config::load_config(c.dir);
  EXPECT_EQ(ok.runtime.watchdog.drive_timeout_cycles, 79);
  EXPECT_EQ(ok.drives.watchdog_cycles, 80);
}

TEST(ConfigCrossChecks, TheCameraTimeoutMustBeShorterThanTheShortestFlight) {
  const config::Config shipped = config::load_config();
  std::string profile;
  const double flight = config::shortest_flight(shipped, &profile);
  EXPECT_EQ(profile, "pro");
  EXPECT_NEAR(flight, (1.9 - 0.0) / 9.5, 1e-12);  // thrower.yaml: release z ≥ 1.9 m, ≤ 9.5 m/s
  ConfigCopy c("camera_wd");
  c.set("runtime.yaml", "camera_timeout", "0.3");
  const std::string msg = error_of([&] { (void)config::load_config(c.dir); });
  EXPECT_NE(
      msg.find((c.dir / "runtime.yaml").string() +
               ": key 'watchdog.camera_timeout' = 0.3 s must be shorter than the shortest "
               "flight, 0.2 s: " +
               (c.dir / "thrower.yaml").string() +
               ": profile 'pro' key 'release.z' min = 1.9 m, 'release.speed' max = 9.5 m/s, " +
               (c.dir / "board.yaml").string() + ": key 'surface_z' = 0 m"),
      std::string::npos)
      << msg;
  c.set("runtime.yaml", "camera_timeout", "0.2");  // equal is not shorter
  EXPECT_NE(error_of([&] { (void)config::load_config(c.dir); }).find("= 0.2 s must be shorter"),
            std::string::npos);
  c.set("runtime.yaml", "camera_timeout", "0.19");
  EXPECT_EQ(config::load_config(c.dir).runtime.watchdog.camera_timeout, 0.19);
}

TEST(ConfigCrossChecks, TheShippedConfigurationPasses) {
  const config::Config c = config::load_config();
  EXPECT_NO_THROW(config::check_config_consistency(c));
  std::printf(
      "drive timeout %d cycles < drive watchdog %ld cycles; camera timeout %.3f s < "
      "shortest flight %.4f s\n",
      c.runtime.watchdog.drive_timeout_cycles, c.drives.watchdog_cycles,
      c.runtime.watchdog.camera_timeout, config::shortest_flight(c));
  EXPECT_LT(c.runtime.watchdog.drive_timeout_cycles, c.drives.watchdog_cycles);
  EXPECT_LT(c.runtime.watchdog.camera_timeout, config::shortest_flight(c));
}

TEST(ConfigChecks, TheHomingReferenceHasAllSixMotorAnglesOrNone) {
  config::ConfigTexts texts = config::load_config_with_texts(config::default_config_dir()).texts;
  EXPECT_FALSE(config::load_config_from_texts(texts, "shipped").runtime.homing_motor_angles);
  config::apply_override(texts, "runtime.homing.motor_angles=[0.5, -1, 2, 0, 0, 3.25]");
  const config::Config c = config::load_config_from_texts(texts, "six");
  ASSERT_TRUE(c.runtime.homing_motor_angles.has_value());
  EXPECT_DOUBLE_EQ((*c.runtime.homing_motor_angles)[5], 3.25);
  config::apply_override(texts, "runtime.homing.motor_angles=[0.5, -1, 2]");
  const std::string msg = error_of([&] { (void)config::load_config_from_texts(texts, "three"); });
  EXPECT_NE(msg.find("motor_angles"), std::string::npos) << msg;
  EXPECT_NE(msg.find("all six"), std::string::npos) << msg;
}

TEST(ConfigChecks, FrictionCompensationIsOptionalAndCheckedWhenPresent) {
  config::ConfigTexts texts = config::load_config_with_texts(config::default_config_dir()).texts;
  const config::Config shipped = config::load_config_from_texts(texts, "shipped");
  EXPECT_DOUBLE_EQ(shipped.controller.friction.force, 11.0);
  EXPECT_DOUBLE_EQ(shipped.controller.friction.angular_width, 4.0e-3);
  config::apply_override(texts, "controller.friction_compensation.width=0");
  std::string msg = error_of([&] { (void)config::load_config_from_texts(texts, "zero width"); });
  EXPECT_NE(msg.find("controller.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'friction_compensation.width' = 0 is out of range"), std::string::npos)
      << msg;
  config::apply_override(texts, "controller.friction_compensation.width=3e-4");
  config::apply_override(texts, "controller.friction_compensation.torque=-1");
  msg = error_of([&] { (void)config::load_config_from_texts(texts, "negative"); });
  EXPECT_NE(msg.find("'friction_compensation.torque'"), std::string::npos) << msg;
  // Without the section (a configuration from before it): off, the thesis's PD+.
  YAML::Node root = YAML::Load(texts["controller.yaml"]);
  root.remove("friction_compensation");
  texts["controller.yaml"] = YAML::Dump(root);
  const config::Config old = config::load_config_from_texts(texts, "old");
  EXPECT_EQ(old.controller.friction.force, 0.0);
  EXPECT_EQ(old.controller.friction.torque, 0.0);
}

}  // namespace
}  // namespace dartcatch

// Configuration errors name the file, the key and the allowed range (issue 2, "Configuration").

#include "common/config_node.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "config/config.hpp"
#include "config_test_util.hpp"

namespace dartcatch {
namespace {

using test_config::error_of;

TEST(ConfigNode, NumberOutOfRangeNamesFileKeyAndRange) {
  const ConfigNode n = ConfigNode::from_string("winch: {inertia: -1}", "robot.yaml");
  const std::string msg =
      error_of([&] { (void)n.child("winch").number("inertia", 1e-6, 0.1, "kg·m²"); });
  EXPECT_NE(msg.find("robot.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'winch.inertia'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[1e-06, 0.1] kg·m²"), std::string::npos) << msg;
}

TEST(ConfigNode, MissingKeyWrongTypeAndUnknownKey) {
  const ConfigNode n = ConfigNode::from_string("a: 1\nb: text\nc: [1, 2]\ntypo: 3", "f.yaml");
  EXPECT_NE(error_of([&] { (void)n.number("zz", 0, 1, "m"); }).find("'zz' is missing"),
            std::string::npos);
  EXPECT_NE(error_of([&] { (void)n.number("b", 0, 1, "m"); }).find("must be a number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { (void)n.numbers("c", 3, 3, 0, 5, "m"); }).find("list of 3"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              (void)n.choice("b", {"fir", "iir"});
            }).find("fir, iir"),
            std::string::npos);
  (void)n.number("a", 0, 2, "1");
  (void)n.text("b");
  (void)n.numbers("c", 2, 2, 0, 5, "m");
  EXPECT_NE(error_of([&] { n.reject_unknown_keys(); }).find("'typo' is not a known key"),
            std::string::npos);
  EXPECT_NE(error_of([&] { (void)n.integer("a", 2, 3); }).find("out of range [2, 3]"),
            std::string::npos);
}

TEST(ConfigNode, MalformedFileNamesLine) {
  const auto dir = std::filesystem::temp_directory_path() / "dartcatch_cfg_malformed";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "robot.yaml") << "gravity: 9.81\nwinch: [unclosed\n";
  const std::string msg = error_of([&] { (void)config::load_config(dir); });
  EXPECT_NE(msg.find("robot.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed YAML at line"), std::string::npos) << msg;
}

TEST(ConfigNode, MissingFileIsNamed) {
  const std::string msg = error_of([&] { (void)config::load_config("/nonexistent/dir"); });
  EXPECT_NE(msg.find("/nonexistent/dir/robot.yaml: cannot open"), std::string::npos) << msg;
}

TEST(Config, ShippedConfigurationLoads) {
  const config::Config c = config::load_config();
  EXPECT_DOUBLE_EQ(c.robot.ee_mass, 7.5);
  EXPECT_DOUBLE_EQ(c.controller.sample_time, 1.0 / 8000.0);
  EXPECT_DOUBLE_EQ(c.controller.forces.tau_min, 10.0);
}

// Every shipped file with one key removed fails with that key's name: a missing key is never
// silently defaulted — except the commissioning's results, which configurations and throw logs
// from before commissioning (issue 18) lack and whose absence is the identity, and the later
// additions whose absence is the engine of before (shaper.yaml correction_lead, controller.yaml
// friction_compensation); those load.
TEST(Config, EveryShippedKeyIsRequired) {
  const std::set<std::string> optional{"camera.yaml:extrinsic",
                                       "camera.yaml:clock_offset",
                                       "board.yaml:mount",
                                       "runtime.yaml:homing",
                                       "shaper.yaml:correction_lead",
                                       "controller.yaml:friction_compensation"};
  const auto src = config::default_config_dir();
  const auto dir = std::filesystem::temp_directory_path() / "dartcatch_cfg_missing";
  for (const auto& entry : std::filesystem::directory_iterator(src)) {
    if (entry.path().extension() != ".yaml") continue;
    const YAML::Node root = YAML::LoadFile(entry.path().string());
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      std::filesystem::remove_all(dir);
      std::filesystem::copy(src, dir);
      YAML::Node copy = YAML::Clone(root);
      copy.remove(key);
      std::ofstream(dir / entry.path().filename()) << copy;
      if (optional.contains(entry.path().filename().string() + ":" + key)) {
        EXPECT_NO_THROW((void)config::load_config(dir)) << key;
        continue;
      }
      const std::string msg = error_of([&] { (void)config::load_config(dir); });
      EXPECT_NE(msg.find(entry.path().filename().string()), std::string::npos) << msg;
      EXPECT_NE(msg.find("'" + key), std::string::npos) << key << ": " << msg;
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dartcatch

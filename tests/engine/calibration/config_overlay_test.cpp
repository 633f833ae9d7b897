// What a commissioning step writes (calibration/config_overlay.hpp): a complete configuration
// folder that the engine's loader reads with the identified keys, the other files unchanged, and
// overlay.yaml; an unknown key or a value the parser refuses is a ConfigError.

#include "calibration/config_overlay.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "engine/io/log_test_util.hpp"

namespace dartcatch::calibration {
namespace {

std::string read(const std::filesystem::path& p) {
  std::stringstream ss;
  ss << std::ifstream(p, std::ios::binary).rdbuf();
  return ss.str();
}

TEST(ConfigOverlay, WritesAFolderTheLoaderReads) {
  const test_log::TempDir dir("calib_overlay");
  const config::LoadedConfig base = config::load_config_with_texts();
  const config::Config c = write_calibrated_config(
      base.texts, {{"dart.aerodynamics.lift", 0.0712345}, {"dart.aerodynamics.lever", 126.5}},
      dir.path);
  EXPECT_DOUBLE_EQ(c.dart.C_f, 0.0712345);
  EXPECT_DOUBLE_EQ(c.dart.C_l, 126.5);
  EXPECT_DOUBLE_EQ(c.dart.C_d, base.config.dart.C_d);
  EXPECT_DOUBLE_EQ(config::load_config(dir.path).dart.C_f, 0.0712345);
  for (const auto& [name, text] : base.texts) {
    if (name != "dart.yaml") EXPECT_EQ(read(dir.path / name), text) << name;
  }
  const YAML::Node overlay = YAML::LoadFile((dir.path / "overlay.yaml").string());
  EXPECT_DOUBLE_EQ(overlay["dart"]["aerodynamics"]["lift"].as<double>(), 0.0712345);
  EXPECT_DOUBLE_EQ(overlay["dart"]["aerodynamics"]["lever"].as<double>(), 126.5);
  EXPECT_FALSE(overlay["dart"]["aerodynamics"]["damping"]);
}

TEST(ConfigOverlay, RefusesAnUnknownKeyAndAnInvalidValue) {
  const test_log::TempDir dir("calib_overlay");
  const config::ConfigTexts texts = config::load_config_with_texts().texts;
  EXPECT_THROW((void)write_calibrated_config(texts, {{"dart.aerodynamics.lfit", 0.07}}, dir.path),
               ConfigError);
  try {
    (void)write_calibrated_config(texts, {{"dart.aerodynamics.lift", 20.0}}, dir.path);
    FAIL() << "a lift of 20 1/m passed dart.yaml's range";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lift"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dartcatch::calibration

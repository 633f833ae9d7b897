// A throw log's configuration (config::load_logged_config): a log as written today parses as
// logged; a log written before a required section was added (dart.yaml `body`, thrower.yaml
// `turn` of issue 19) is completed from the shipped files, keeps every value it has and names
// the keys it predates; a log whose own value is bad keeps its own error.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <string>

#include "config/config.hpp"
#include "config_test_util.hpp"

namespace dartcatch {
namespace {

using test_config::error_of;

/// `text` without its top-level key `key`.
std::string without(const std::string& text, const std::string& key) {
  YAML::Node root = YAML::Load(text);
  EXPECT_TRUE(root[key]) << key;
  root.remove(key);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

bool names(const std::vector<std::string>& completed, const std::string& key) {
  return std::find(completed.begin(), completed.end(), key) != completed.end();
}

TEST(LoggedConfig, ALogOfTodayParsesAsLogged) {
  const config::LoadedConfig shipped = config::load_config_with_texts();
  const config::LoggedConfig r = config::load_logged_config(shipped.texts, "t.h5:/config/");
  EXPECT_TRUE(r.completed.empty());
  EXPECT_EQ(r.note(), "");
  EXPECT_EQ(r.texts, shipped.texts);
  EXPECT_EQ(r.config.motion.limits.v_max, shipped.config.motion.limits.v_max);
}

TEST(LoggedConfig, AnOlderLogTakesTheShippedDefaultsForTheKeysItPredates) {
  const config::LoadedConfig shipped = config::load_config_with_texts();
  io::ConfigTexts old = shipped.texts;
  old["dart.yaml"] = without(old["dart.yaml"], "body");
  old["thrower.yaml"] = without(old["thrower.yaml"], "turn");
  config::apply_override(old, "motion.limits.v_max=1.75");  // the log's own value
  const std::string as_logged =
      error_of([&] { (void)config::load_config_from_texts(old, "old.h5:/config/"); });
  EXPECT_NE(as_logged.find("body"), std::string::npos) << as_logged;  // what failed before

  const config::LoggedConfig r = config::load_logged_config(old, "old.h5:/config/");
  EXPECT_TRUE(names(r.completed, "dart.yaml body")) << r.note();
  EXPECT_TRUE(names(r.completed, "thrower.yaml turn")) << r.note();
  EXPECT_EQ(r.completed.size(), 2u) << r.note();
  EXPECT_NE(r.note().find("dart.yaml body"), std::string::npos) << r.note();
  EXPECT_EQ(r.config.motion.limits.v_max, 1.75);  // kept
  EXPECT_EQ(r.config.dart.body.length, shipped.config.dart.body.length);
  EXPECT_EQ(r.config.dart.body.mass, shipped.config.dart.body.mass);
  EXPECT_EQ(r.config.dart.C_f, shipped.config.dart.C_f);  // the rest of dart.yaml as logged
  // The completed texts parse on their own (a re-run of the log starts from them).
  EXPECT_NO_THROW((void)config::load_config_from_texts(r.texts, "old.h5:/config/"));
}

TEST(LoggedConfig, ALogsOwnBadValueKeepsItsOwnError) {
  io::ConfigTexts bad = config::load_config_with_texts().texts;
  config::apply_override(bad, "motion.limits.v_max=-1");
  const std::string as_logged =
      error_of([&] { (void)config::load_config_from_texts(bad, "bad.h5:/config/"); });
  const std::string logged =
      error_of([&] { (void)config::load_logged_config(bad, "bad.h5:/config/"); });
  EXPECT_EQ(logged, as_logged);
  EXPECT_NE(logged.find("v_max"), std::string::npos) << logged;
}

}  // namespace
}  // namespace dartcatch

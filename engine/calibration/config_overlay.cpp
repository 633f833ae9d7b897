#include "calibration/config_overlay.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace dartcatch::calibration {
namespace {

void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(p.string() + ": cannot write the file");
}

}  // namespace

std::string yaml_number(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.8g", value);
  return buf;
}

std::string yaml_value(const Assignment& a) {
  if (a.values.empty()) return yaml_number(a.value);
  std::string out = "[";
  for (std::size_t i = 0; i < a.values.size(); ++i)
    out += (i > 0 ? ", " : "") + yaml_number(a.values[i]);
  return out + "]";
}

config::Config write_calibrated_config(const config::ConfigTexts& base,
                                       const std::vector<Assignment>& assignments,
                                       const std::filesystem::path& dir) {
  config::ConfigTexts texts = base;
  YAML::Node overlay(YAML::NodeType::Map);
  for (const Assignment& a : assignments) {
    config::apply_override(texts, a.key + "=" + yaml_value(a));
    // "dart.aerodynamics.lift" → overlay["dart"]["aerodynamics"]["lift"]
    YAML::Node node;
    node.reset(overlay);
    std::size_t start = 0;
    for (std::size_t dot = a.key.find('.'); dot != std::string::npos;
         start = dot + 1, dot = a.key.find('.', start)) {
      YAML::Node child = node[a.key.substr(start, dot - start)];
      node.reset(child);
    }
    node[a.key.substr(start)] = YAML::Load(yaml_value(a));
  }
  std::filesystem::create_directories(dir);
  for (const auto& [name, text] : texts) write_file(dir / name, text);
  YAML::Emitter out;
  out << overlay;
  write_file(dir / "overlay.yaml",
             "# Keys identified by dartcatch-cli calibrate (docs/commissioning.md)\n" +
                 std::string(out.c_str()) + "\n");
  // The engine's own loader and checks: what `--config DIR` will run on.
  return config::load_config(dir);
}

}  // namespace dartcatch::calibration

#pragma once
// What a commissioning step writes: the identified keys applied to the configuration it ran
// with, as a complete configuration folder that `dartcatch-cli --config DIR` reads, validated by
// reading it back through the engine's own loader (config::load_config).
//
//   DIR/<file>.yaml  every file of the configuration; the files with identified keys rewritten
//                    by config::apply_override (the `--set` mechanism: same keys, same
//                    validation; yaml-cpp re-emits such a file without its comments), the others
//                    copied byte for byte
//   DIR/overlay.yaml the identified keys alone, `<file>: {<key>: value}` (the format of the
//                    window's tuning overlay, docs/operator-app.md)
//
// Offline: allocates, throws.

#include <filesystem>
#include <string>
#include <vector>

#include "config/config.hpp"

namespace dartcatch::calibration {

/// One identified key: `key` is `<file>.<key path>` as in `--set` ("dart.aerodynamics.lift").
struct Assignment {
  std::string key;
  double value = 0.0;
  /// A list key (camera.extrinsic.translation): its numbers, written as [a, b, …]; `value` unused.
  std::vector<double> values{};
};

/// `value` as written into the YAML (8 significant digits).
[[nodiscard]] std::string yaml_number(double value);
/// The assignment's value as written into the YAML: a number, or a flow list of them.
[[nodiscard]] std::string yaml_value(const Assignment& a);

/// Writes `base` with `assignments` into `dir` (created if needed), reads it back with
/// config::load_config and returns what the engine will run on. Throws ConfigError if an
/// assignment names an unknown key or the result does not validate, std::runtime_error if a
/// file cannot be written.
config::Config write_calibrated_config(const config::ConfigTexts& base,
                                       const std::vector<Assignment>& assignments,
                                       const std::filesystem::path& dir);

}  // namespace dartcatch::calibration

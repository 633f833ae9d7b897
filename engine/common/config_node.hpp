#pragma once
// Typed, validated access to one YAML mapping of a configuration file.
//
// Every accessor names the file, the full key path and the allowed range in its error, so a
// bad configuration stops start-up with a message a user can act on, e.g.
//   resources/config/robot.yaml: key 'winch.inertia' = -1 is out of range [1e-06, 0.1] kg·m²
// Not real-time safe (allocates, throws): use it in construction/configure only.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstddef>
#include <initializer_list>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace dartcatch {

/// Raised for a missing key, a value out of its range, a wrong type or a malformed file.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigNode {
 public:
  /// Parses `file` (a YAML mapping at the top level). Throws ConfigError if it cannot be read.
  static ConfigNode load_file(const std::string& file);
  /// Parses YAML text; `origin` names it in messages (tests, `--set key=value` overrides).
  static ConfigNode from_string(const std::string& yaml, const std::string& origin);

  ConfigNode(YAML::Node node, std::string file, std::string path);

  /// A required number within [lo, hi]; `unit` is printed in messages ("m", "kg·m²", "1").
  [[nodiscard]] double number(std::string_view key, double lo, double hi,
                              std::string_view unit) const;
  /// A required integer within [lo, hi].
  [[nodiscard]] long integer(std::string_view key, long lo, long hi) const;
  [[nodiscard]] bool boolean(std::string_view key) const;
  /// A required string that must be one of `options`.
  [[nodiscard]] std::string choice(std::string_view key,
                                   std::initializer_list<std::string_view> options) const;
  [[nodiscard]] std::string text(std::string_view key) const;
  /// A required fixed-length list of numbers, each within [lo, hi].
  template <int N>
  [[nodiscard]] Eigen::Matrix<double, N, 1> vector(std::string_view key, double lo, double hi,
                                                   std::string_view unit) const {
    const std::vector<double> v = numbers(key, N, N, lo, hi, unit);
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) out[i] = v[static_cast<std::size_t>(i)];
    return out;
  }
  /// A required list of numbers with min_len..max_len entries, each within [lo, hi].
  [[nodiscard]] std::vector<double> numbers(std::string_view key, std::size_t min_len,
                                            std::size_t max_len, double lo, double hi,
                                            std::string_view unit) const;

  [[nodiscard]] bool has(std::string_view key) const;
  /// A required nested mapping.
  [[nodiscard]] ConfigNode child(std::string_view key) const;
  /// A required sequence of mappings with min_len..max_len entries.
  [[nodiscard]] std::vector<ConfigNode> list(std::string_view key, std::size_t min_len,
                                             std::size_t max_len) const;

  /// Throws if the mapping holds a key that no accessor has read: catches typos such as
  /// `v_mx` that would otherwise silently fall back to nothing. Call once a section is parsed.
  void reject_unknown_keys() const;

  /// An error for this node's `key` with a free-form reason (cross-field checks).
  [[nodiscard]] ConfigError error(std::string_view key, std::string_view reason) const;

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  [[nodiscard]] YAML::Node get(std::string_view key) const;
  [[nodiscard]] std::string full_key(std::string_view key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> used_;
};

}  // namespace dartcatch

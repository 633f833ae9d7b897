#include "common/config_node.hpp"

#include <cmath>
#include <map>
#include <sstream>

namespace dartcatch {
namespace {

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

std::string range_text(double lo, double hi, std::string_view unit) {
  std::string s = "[" + format_number(lo) + ", " + format_number(hi) + "]";
  if (!unit.empty() && unit != "1") s += " " + std::string(unit);
  return s;
}

/// yaml-cpp keeps every pair of a mapping, duplicates included, and `node[key]` finds the first:
/// a key written twice (the second one silently ignored) is refused here, naming both lines.
void check_duplicate_keys(const YAML::Node& node, const std::string& file, const std::string& path,
                          int depth) {
  if (depth > 64) throw ConfigError(file + ": nested deeper than 64 levels at '" + path + "'");
  if (node.IsMap()) {
    std::map<std::string, int> lines;  // key → first line (1-based)
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) continue;
      const std::string& key = kv.first.Scalar();
      const std::string full = path.empty() ? key : path + "." + key;
      const int line = kv.first.Mark().line + 1;
      const auto [it, inserted] = lines.emplace(key, line);
      if (!inserted) {
        throw ConfigError(file + ": key '" + full + "' is defined twice, at line " +
                          std::to_string(it->second) + " and at line " + std::to_string(line) +
                          " (remove one)");
      }
      check_duplicate_keys(kv.second, file, full, depth + 1);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      check_duplicate_keys(node[i], file, path + "[" + std::to_string(i) + "]", depth + 1);
    }
  }
}

}  // namespace

ConfigNode ConfigNode::load_file(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw ConfigError(file + ": cannot open the file");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file + ": malformed YAML at line " + std::to_string(e.mark.line + 1) +
                      ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(file + ": the top level must be a mapping of keys");
  check_duplicate_keys(root, file, "", 0);
  return ConfigNode(root, file, "");
}

ConfigNode ConfigNode::from_string(const std::string& yaml, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(origin + ": malformed YAML at line " + std::to_string(e.mark.line + 1) +
                      ": " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(origin + ": the top level must be a mapping of keys");
  check_duplicate_keys(root, origin, "", 0);
  return ConfigNode(root, origin, "");
}

ConfigNode::ConfigNode(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()) {}

std::string ConfigNode::full_key(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

ConfigError ConfigNode::error(std::string_view key, std::string_view reason) const {
  return ConfigError(file_ + ": key '" + full_key(key) + "' " + std::string(reason));
}

bool ConfigNode::has(std::string_view key) const {
  return node_.IsMap() && node_[std::string(key)].IsDefined() && !node_[std::string(key)].IsNull();
}

YAML::Node ConfigNode::get(std::string_view key) const {
  used_->insert(std::string(key));
  if (!has(key)) throw error(key, "is missing");
  return node_[std::string(key)];
}

double ConfigNode::number(std::string_view key, double lo, double hi, std::string_view unit) const {
  const YAML::Node n = get(key);
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
    throw error(key, "must be a number in " + range_text(lo, hi, unit));
  }
  if (v < lo || v > hi) {
    throw error(key, "= " + format_number(v) + " is out of range " + range_text(lo, hi, unit));
  }
  return v;
}

long ConfigNode::integer(std::string_view key, long lo, long hi) const {
  const YAML::Node n = get(key);
  long v = 0;
  if (!n.IsScalar() || !YAML::convert<long>::decode(n, v)) {
    throw error(
        key, "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  if (v < lo || v > hi) {
    throw error(key, "= " + std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "]");
  }
  return v;
}

bool ConfigNode::boolean(std::string_view key) const {
  const YAML::Node n = get(key);
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
    throw error(key, "must be true or false");
  }
  return v;
}

std::string ConfigNode::text(std::string_view key) const {
  const YAML::Node n = get(key);
  if (!n.IsScalar()) throw error(key, "must be a text value");
  return n.Scalar();
}

std::string ConfigNode::choice(std::string_view key,
                               std::initializer_list<std::string_view> options) const {
  const std::string v = text(key);
  std::string list;
  for (std::string_view o : options) {
    if (o == v) return v;
    list += (list.empty() ? "" : ", ") + std::string(o);
  }
  throw error(key, "= '" + v + "' is not one of: " + list);
}

std::vector<double> ConfigNode::numbers(std::string_view key, std::size_t min_len,
                                        std::size_t max_len, double lo, double hi,
                                        std::string_view unit) const {
  const YAML::Node n = get(key);
  const std::string len_text = min_len == max_len
                                   ? std::to_string(min_len)
                                   : std::to_string(min_len) + ".." + std::to_string(max_len);
  if (!n.IsSequence() || n.size() < min_len || n.size() > max_len) {
    throw error(key,
                "must be a list of " + len_text + " numbers, each in " + range_text(lo, hi, unit));
  }
  std::vector<double> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], v) || !std::isfinite(v)) {
      throw error(
          key, "entry " + std::to_string(i) + " must be a number in " + range_text(lo, hi, unit));
    }
    if (v < lo || v > hi) {
      throw error(key, "entry " + std::to_string(i) + " = " + format_number(v) +
                           " is out of range " + range_text(lo, hi, unit));
    }
    out.push_back(v);
  }
  return out;
}

ConfigNode ConfigNode::child(std::string_view key) const {
  const YAML::Node n = get(key);
  if (!n.IsMap()) throw error(key, "must be a mapping of keys");
  return ConfigNode(n, file_, full_key(key));
}

std::vector<ConfigNode> ConfigNode::list(std::string_view key, std::size_t min_len,
                                         std::size_t max_len) const {
  const YAML::Node n = get(key);
  if (!n.IsSequence() || n.size() < min_len || n.size() > max_len) {
    throw error(key, "must be a list of " + std::to_string(min_len) + ".." +
                         std::to_string(max_len) + " entries");
  }
  std::vector<ConfigNode> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsMap()) throw error(key, "entry " + std::to_string(i) + " must be a mapping");
    out.emplace_back(n[i], file_, full_key(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

void ConfigNode::reject_unknown_keys() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (used_->count(k) == 0) throw error(k, "is not a known key (misspelt?)");
  }
}

}  // namespace dartcatch

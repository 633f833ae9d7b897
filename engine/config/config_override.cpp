// `--set <file>.<key path>=<value>` overrides on the YAML texts (config::apply_override).

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>

#include "config/config.hpp"

namespace dartcatch::config {
namespace {

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t p = s.find(sep, start);
    out.push_back(s.substr(start, p == std::string::npos ? std::string::npos : p - start));
    if (p == std::string::npos) break;
    start = p + 1;
  }
  return out;
}

bool is_scalar_list(const YAML::Node& n) {
  if (!n.IsSequence()) return false;
  for (const auto& e : n) {
    if (!e.IsScalar()) return false;
  }
  return true;
}

void collect_keys(const YAML::Node& n, const std::string& prefix, std::vector<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string key =
          prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
      collect_keys(kv.second, key, out);
    }
  } else if (n.IsSequence() && !is_scalar_list(n)) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      collect_keys(n[i], prefix + "." + std::to_string(i), out);
    }
  } else {
    out.push_back(prefix);
  }
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& k : v) {
    if (!s.empty()) s += ", ";
    s += k;
  }
  return s;
}

YAML::Node parse(const std::string& text, const std::string& origin) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": malformed YAML: " + e.msg);
  }
}

bool parse_index(const std::string& s, std::size_t* out) {
  if (s.empty() || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return false;
  }
  *out = static_cast<std::size_t>(std::stoul(s));
  return true;
}

/// Adds to `logged` every map key of `defaults` it lacks (recursively into maps both have);
/// appends the paths added to `added`.
void complete_map(YAML::Node logged, const YAML::Node& defaults, const std::string& prefix,
                  std::vector<std::string>& added) {
  for (const auto& kv : defaults) {
    const std::string key = kv.first.as<std::string>();
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (!logged[key]) {
      logged[key] = YAML::Clone(kv.second);
      added.push_back(path);
    } else if (kv.second.IsMap() && logged[key].IsMap()) {
      complete_map(logged[key], kv.second, path, added);
    }
  }
}

}  // namespace

std::vector<std::string> complete_config_texts(ConfigTexts& logged, const ConfigTexts& defaults) {
  std::vector<std::string> added;
  for (const auto& [file, text] : defaults) {
    const auto it = logged.find(file);
    if (it == logged.end()) {
      logged[file] = text;
      added.push_back(file);
      continue;
    }
    YAML::Node root = parse(it->second, file);
    const YAML::Node shipped = parse(text, file);
    if (!root.IsMap() || !shipped.IsMap()) continue;
    std::vector<std::string> keys;
    complete_map(root, shipped, "", keys);
    if (keys.empty()) continue;
    YAML::Emitter out;
    out.SetDoublePrecision(17);
    out << root;
    it->second = std::string(out.c_str()) + "\n";
    for (const std::string& k : keys) added.push_back(file + " " + k);
  }
  return added;
}

LoggedConfig load_logged_config(const ConfigTexts& logged, const std::string& origin,
                                const std::filesystem::path& defaults_dir) {
  LoggedConfig r;
  r.texts = logged;
  try {
    r.config = load_config_from_texts(r.texts, origin);
    return r;  // complete as logged: exactly the parameters in force then
  } catch (const ConfigError& as_logged) {
    LoadedConfig shipped;
    try {
      shipped = load_config_with_texts(defaults_dir);
    } catch (const ConfigError&) {
      throw as_logged;
    }
    r.completed = complete_config_texts(r.texts, shipped.texts);
    if (r.completed.empty()) throw;  // nothing missing: the log's own error
    try {
      r.config = load_config_from_texts(r.texts, origin);
    } catch (const ConfigError& e) {
      throw ConfigError(std::string(as_logged.what()) + " (completed with the defaults of " +
                        defaults_dir.string() + ": " + e.what() + ")");
    }
  }
  return r;
}

std::string LoggedConfig::note() const {
  if (completed.empty()) return "";
  return "the log predates " + std::to_string(completed.size()) +
         " configuration key(s); they take the shipped defaults: " + join(completed);
}

std::vector<std::string> config_keys(const std::string& yaml) {
  std::vector<std::string> out;
  collect_keys(parse(yaml, "configuration"), "", out);
  return out;
}

void apply_override(ConfigTexts& texts, std::string_view assignment) {
  const std::string what = "--set '" + std::string(assignment) + "'";
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos) {
    throw ConfigError(what + ": expected <file>.<key>=<value>, e.g. motion.v_max=2.0");
  }
  const std::string lhs = trim(assignment.substr(0, eq));
  const std::string rhs = trim(assignment.substr(eq + 1));
  const std::size_t dot = lhs.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 >= lhs.size() || rhs.empty()) {
    throw ConfigError(what + ": expected <file>.<key>=<value>, e.g. motion.v_max=2.0");
  }
  const std::string file = lhs.substr(0, dot) + ".yaml";
  const auto it = texts.find(file);
  if (it == texts.end()) {
    std::vector<std::string> files;
    for (const auto& [name, text] : texts) files.push_back(name.substr(0, name.rfind(".yaml")));
    throw ConfigError(what + ": no configuration file '" + file + "' (files: " + join(files) + ")");
  }
  YAML::Node root = parse(it->second, file);
  const std::vector<std::string> path = split(lhs.substr(dot + 1), '.');
  const auto unknown = [&](const std::string& key) {
    std::vector<std::string> keys;
    collect_keys(root, "", keys);
    return ConfigError(what + ": unknown key '" + key + "' in " + file +
                       "; valid keys: " + join(keys));
  };
  // Walk to the parent of the last segment; yaml-cpp nodes are references into the tree.
  YAML::Node parent;
  parent.reset(root);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    std::size_t index = 0;
    // Node::reset rebinds; operator= would assign the child's value into the tree.
    if (parent.IsMap() && parent[path[i]]) {
      parent.reset(parent[path[i]]);
    } else if (parent.IsSequence() && parse_index(path[i], &index) && index < parent.size()) {
      parent.reset(parent[index]);
    } else {
      throw unknown(lhs.substr(dot + 1));
    }
  }
  const std::string& last = path.back();
  std::size_t index = 0;
  YAML::Node target;
  if (parent.IsMap() && parent[last]) {
    target.reset(parent[last]);
  } else if (parent.IsSequence() && parse_index(last, &index) && index < parent.size()) {
    target.reset(parent[index]);
  } else {
    throw unknown(lhs.substr(dot + 1));
  }
  if (target.IsMap() || (target.IsSequence() && !is_scalar_list(target))) {
    throw ConfigError(what + ": '" + lhs.substr(dot + 1) + "' in " + file +
                      " is a section, not a value; set one of its keys");
  }
  const YAML::Node value = parse(rhs, what);
  if (parent.IsMap()) {
    parent[last] = value;
  } else {
    parent[index] = value;
  }
  YAML::Emitter out;
  out << root;
  it->second = std::string(out.c_str()) + "\n";
}

}  // namespace dartcatch::config

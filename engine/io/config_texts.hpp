#pragma once
// The text of configuration files, as a throw log stores them (/config) and the configuration
// module loads them (config/config.hpp).

#include <map>
#include <string>

namespace dartcatch::io {

/// The YAML text of configuration files by file name ("robot.yaml" → text), as loaded (overrides
/// applied). The flight recorder stores them in every throw file (/config).
using ConfigTexts = std::map<std::string, std::string>;

}  // namespace dartcatch::io

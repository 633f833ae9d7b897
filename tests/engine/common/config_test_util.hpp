#pragma once
// Helpers of the configuration tests.

#include <functional>
#include <string>

#include "common/config_node.hpp"

namespace dartcatch::test_config {

/// The message of the ConfigError `f` throws, "(no error)" if it throws none.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace dartcatch::test_config

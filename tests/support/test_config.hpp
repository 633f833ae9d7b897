#pragma once
// The shipped configuration, loaded once per test executable.

#include "config/config.hpp"

namespace dartcatch::test {

inline const config::Config& shipped_config() {
  static const config::Config c = config::load_config();
  return c;
}

}  // namespace dartcatch::test

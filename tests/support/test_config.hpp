#pragma once
// The shipped configuration, loaded once per test executable.

#include "io/config.hpp"

namespace dartcatch::test {

inline const io::Config& shipped_config() {
  static const io::Config c = io::load_config();
  return c;
}

}  // namespace dartcatch::test

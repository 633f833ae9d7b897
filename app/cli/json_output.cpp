#include "cli/json_output.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>

namespace dartcatch::cli {

Json json_number(double v, int digits) {
  if (!std::isfinite(v)) return nullptr;
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return std::strtod(buf, nullptr);
}

bool print_json_line(std::ostream& out, const Json& j) {
  out << j.dump(-1, ' ', false, Json::error_handler_t::replace) << '\n' << std::flush;
  return static_cast<bool>(out);
}

}  // namespace dartcatch::cli

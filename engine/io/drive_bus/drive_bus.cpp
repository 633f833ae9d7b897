#include "io/drive_bus/drive_bus.hpp"

namespace dartcatch::io {

const char* to_string(BusStatus s) {
  switch (s) {
    case BusStatus::kOk:
      return "ok";
    case BusStatus::kStale:
      return "stale";
    case BusStatus::kTimeout:
      return "timeout";
    case BusStatus::kSocketError:
      return "socket error";
  }
  return "?";
}

}  // namespace dartcatch::io

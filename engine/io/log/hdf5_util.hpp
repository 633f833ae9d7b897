#pragma once
// Small RAII and error helpers over the HDF5 C API, internal to engine/io/log.
//
// Why the C API: it is the one Debian's libhdf5-dev always ships with (`COMPONENTS C`), it has no
// exceptions of its own, so every failure is a return code this code turns into a message that
// names the file and the object, and it gives full control over the error stack (silenced, then
// walked for the innermost description).

#include <hdf5.h>

#include <string>
#include <utility>

#include "io/log/log_schema.hpp"

namespace dartcatch::io::h5 {

/// An owned hid_t, closed with the matching H5?close.
class Id {
 public:
  using Closer = herr_t (*)(hid_t);
  Id() = default;
  Id(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  Id(Id&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), closer_(o.closer_) {}
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      closer_ = o.closer_;
    }
    return *this;
  }
  ~Id() { reset(); }

  /// Closes; returns false if the close failed (for files: the final write failed).
  bool reset() {
    bool ok = true;
    if (id_ >= 0 && closer_ != nullptr) ok = closer_(id_) >= 0;
    id_ = H5I_INVALID_HID;
    return ok;
  }
  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }
  explicit operator bool() const { return valid(); }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// Turns off HDF5's automatic printing of errors for this thread (we report them ourselves).
void silence_errors();
/// The innermost descriptions of the current thread's HDF5 error stack ("" if empty); clears it.
[[nodiscard]] std::string error_text();
/// " (HDF5: <error_text()>)", or "" if the stack is empty; clears it.
[[nodiscard]] std::string error_suffix();

/// Memory (native) and file (little-endian) type of a column; the caller closes strings.
[[nodiscard]] Id memory_type(const log_schema::Column& c);
[[nodiscard]] Id file_type(const log_schema::Column& c);

}  // namespace dartcatch::io::h5

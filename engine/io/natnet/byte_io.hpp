#pragma once
// Bounds-checked little-endian reads and writes over a byte span (NatNet wire format,
// docs/natnet.md; shared/spec/natnet.md §4: every value is little-endian and packed).
//
// Both classes fail softly: the first read or write that would cross the end of the buffer sets
// `ok() == false`, returns zero / writes nothing, and every later call does the same. A decoder
// reads a whole record and checks `ok()` once. Real-time safe: no allocation, no exceptions.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>
#include <type_traits>

namespace dartcatch::io::natnet {

static_assert(std::endian::native == std::endian::little,
              "the NatNet codec copies little-endian wire values directly");

class ByteReader {
 public:
  explicit ByteReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] std::size_t offset() const { return offset_; }
  [[nodiscard]] std::size_t remaining() const { return ok_ ? bytes_.size() - offset_ : 0u; }

  /// Reads one arithmetic value (int8..int64, float, double) stored little-endian.
  template <typename T>
  [[nodiscard]] T read() {
    static_assert(std::is_arithmetic_v<T>);
    T value{};
    if (!take(sizeof(T))) return value;
    std::memcpy(&value, bytes_.data() + offset_ - sizeof(T), sizeof(T));
    return value;
  }

  /// Reads n raw bytes into `out` (size n); zero-fills it on failure.
  void read_bytes(std::uint8_t* out, std::size_t n) {
    if (!take(n)) {
      std::memset(out, 0, n);
      return;
    }
    std::memcpy(out, bytes_.data() + offset_ - n, n);
  }

  /// Skips n bytes.
  void skip(std::size_t n) { (void)take(n); }

  /// A NUL-terminated string (§4). The view excludes the NUL and points into the buffer. Fails
  /// if there is no NUL before the end of the buffer.
  [[nodiscard]] std::string_view read_cstring() {
    if (!ok_) return {};
    const std::size_t n = bytes_.size() - offset_;
    const void* nul = std::memchr(bytes_.data() + offset_, 0, n);
    if (nul == nullptr) {
      ok_ = false;
      return {};
    }
    const auto len =
        static_cast<std::size_t>(static_cast<const std::uint8_t*>(nul) - (bytes_.data() + offset_));
    const std::string_view s(reinterpret_cast<const char*>(bytes_.data() + offset_), len);
    offset_ += len + 1;
    return s;
  }

  /// A fixed-size text field (§3.2: char[256]): the text up to the first NUL inside the field;
  /// the bytes after the NUL are junk on the wire and are ignored.
  [[nodiscard]] std::string_view read_fixed_string(std::size_t field_size) {
    if (!take(field_size)) return {};
    const char* p = reinterpret_cast<const char*>(bytes_.data() + offset_ - field_size);
    const void* nul = std::memchr(p, 0, field_size);
    const std::size_t len =
        nul == nullptr ? field_size : static_cast<std::size_t>(static_cast<const char*>(nul) - p);
    return {p, len};
  }

  /// Marks the reader failed (a semantic check of the caller did not hold).
  void fail() { ok_ = false; }

 private:
  bool take(std::size_t n) {
    if (!ok_ || n > bytes_.size() - offset_) {
      ok_ = false;
      return false;
    }
    offset_ += n;
    return true;
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t offset_ = 0;
  bool ok_ = true;
};

class ByteWriter {
 public:
  explicit ByteWriter(std::span<std::uint8_t> buffer) : buffer_(buffer) {}

  [[nodiscard]] bool ok() const { return ok_; }
  /// Bytes written so far.
  [[nodiscard]] std::size_t size() const { return offset_; }

  template <typename T>
  void write(T value) {
    static_assert(std::is_arithmetic_v<T>);
    if (!take(sizeof(T))) return;
    std::memcpy(buffer_.data() + offset_ - sizeof(T), &value, sizeof(T));
  }
  void write_bytes(const std::uint8_t* data, std::size_t n) {
    if (!take(n)) return;
    if (n > 0) std::memcpy(buffer_.data() + offset_ - n, data, n);
  }
  void write_zeros(std::size_t n) {
    if (!take(n)) return;
    std::memset(buffer_.data() + offset_ - n, 0, n);
  }
  /// Writes `s` and a terminating NUL.
  void write_cstring(std::string_view s) {
    write_bytes(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
    write<std::uint8_t>(0);
  }
  /// Writes `s` into a zero-padded field of `field_size` bytes (truncated to field_size − 1).
  void write_fixed_string(std::string_view s, std::size_t field_size) {
    if (field_size == 0) return;
    const std::size_t n = s.size() < field_size - 1 ? s.size() : field_size - 1;
    write_bytes(reinterpret_cast<const std::uint8_t*>(s.data()), n);
    write_zeros(field_size - n);
  }
  /// Overwrites a value at an earlier offset (section byte counts, the header's size field).
  template <typename T>
  void patch(std::size_t at, T value) {
    static_assert(std::is_arithmetic_v<T>);
    if (!ok_ || at + sizeof(T) > offset_) {
      ok_ = false;
      return;
    }
    std::memcpy(buffer_.data() + at, &value, sizeof(T));
  }

 private:
  bool take(std::size_t n) {
    if (!ok_ || n > buffer_.size() - offset_) {
      ok_ = false;
      return false;
    }
    offset_ += n;
    return true;
  }

  std::span<std::uint8_t> buffer_;
  std::size_t offset_ = 0;
  bool ok_ = true;
};

}  // namespace dartcatch::io::natnet

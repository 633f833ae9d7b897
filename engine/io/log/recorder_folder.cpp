// The recorder's folder beside the throw files (docs/log-format.md "Session index" and
// "Recovery"): the session index session.csv, the recovery of what a recorder that died left
// behind, fsync of files and folders. Used by the logger thread and the FlightRecorder's
// constructor; not real-time safe (system calls, allocation).

#include "io/log/recorder_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

namespace dartcatch::io {
namespace {

namespace fs = std::filesystem;

std::string csv_field(std::string s) {
  for (char& c : s) {
    if (c == ',' || c == '"' || c == '\n' || c == '\r') c = '_';
  }
  return s;
}

/// A `.part` file written to this recently may be another recorder's (keep_stale_parts).
constexpr std::chrono::seconds kLivePartAge{10};

/// True if some process holds `p` open for writing: HDF5 (1.10+, file locking on) keeps an
/// flock on every file it has open, exclusive for writers, for as long as it is open.
bool held_open(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);  // releases our lock, if we got it
  return held;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string fmt_time(bool present, double t) {
  if (!present) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", t);
  return b;
}

}  // namespace

std::string errno_text(int e) { return std::string(std::strerror(e)); }

bool fsync_path(const fs::path& p, bool directory) {
  const int fd = ::open(p.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

/// Renames every stale `*.h5.part` of `folder` to `*.h5.broken` (a free name); returns the
/// number kept and appends what was done to `notes`.
std::uint64_t keep_stale_parts(const fs::path& folder, std::string& notes) {
  std::uint64_t kept = 0;
  std::error_code ec;
  std::vector<fs::path> parts;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (ends_with(e.path().filename().string(), ".h5.part") && e.is_regular_file(ec)) {
      parts.push_back(e.path());
    }
  }
  std::sort(parts.begin(), parts.end());
  const auto now = fs::file_time_type::clock::now();
  for (const fs::path& part : parts) {
    if (held_open(part)) continue;  // another recorder is writing it right now
    // HDF5 takes its lock a moment after it created the file: a .part written to in the last
    // kLivePartAge may be another recorder's new file. It is left as it is (no recorder ever
    // writes to an existing .part name), and a later start renames it if it was a crash's.
    const auto modified = fs::last_write_time(part, ec);
    if (!ec && now - modified < kLivePartAge) {
      notes +=
          (notes.empty() ? "" : "; ") + part.filename().string() +
          " left alone (written to in the last " +
          std::to_string(std::chrono::duration_cast<std::chrono::seconds>(kLivePartAge).count()) +
          " s: another recorder may be writing it)";
      continue;
    }
    const std::string name = part.filename().string();
    const std::string stem = name.substr(0, name.size() - 5);  // throw_0004.h5
    fs::path broken = folder / (stem + ".broken");
    for (int k = 1; fs::exists(broken, ec) && k < 1000; ++k) {
      broken = folder / (stem + "." + std::to_string(k) + ".broken");
    }
    const auto size = fs::file_size(part, ec);
    if (std::rename(part.c_str(), broken.c_str()) != 0) {
      notes += (notes.empty() ? "" : "; ") + name + ": cannot rename: " + errno_text(errno);
      continue;
    }
    ++kept;
    notes += (notes.empty() ? "" : "; ") + name + " (" + std::to_string(ec ? 0 : size) +
             " bytes, a throw being written when a recorder died) kept as " +
             broken.filename().string();
  }
  return kept;
}

/// Cuts a half-written last line (no newline at the end) off `index`; notes what was removed.
void repair_index(const fs::path& index, bool sync, std::string& notes) {
  const int fd = ::open(index.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return;  // none yet
  const off_t size = ::lseek(fd, 0, SEEK_END);
  char last = '\n';
  if (size > 0 && ::pread(fd, &last, 1, size - 1) == 1 && last != '\n') {
    // The line is one ::write of < 1 KiB: look back at most 64 KiB for the previous newline.
    const off_t from = std::max<off_t>(0, size - 65536);
    std::string tail(static_cast<std::size_t>(size - from), '\0');
    if (::pread(fd, tail.data(), tail.size(), from) == static_cast<ssize_t>(tail.size())) {
      const std::size_t nl = tail.rfind('\n');
      if (nl != std::string::npos || from == 0) {
        const off_t keep = nl == std::string::npos ? 0 : from + static_cast<off_t>(nl) + 1;
        std::string fragment = tail.substr(static_cast<std::size_t>(keep - from));
        if (fragment.size() > 80) fragment = fragment.substr(0, 80) + "…";
        if (::ftruncate(fd, keep) == 0) {
          if (sync) (void)::fsync(fd);
          notes += (notes.empty() ? "" : "; ") + index.filename().string() +
                   ": removed a half-written last line (" + std::to_string(size - keep) +
                   " bytes: \"" + fragment + "\")";
        } else {
          notes += (notes.empty() ? "" : "; ") + index.string() +
                   ": cannot cut a half-written last line: " + errno_text(errno);
        }
      }
    }
  }
  ::close(fd);
}

bool append_session_index(const fs::path& folder, bool sync, const fs::path& file,
                          const ThrowHeader& h, const ThrowOutcome* outcome, const ThrowDrops& d,
                          const ThrowTimings& t, const std::uint64_t rows[3], std::string* error) {
  const fs::path index = folder / "session.csv";
  const int fd = ::open(index.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
  if (fd < 0) {
    *error = index.string() + ": cannot open: " + errno_text(errno);
    return false;
  }
  std::string line;
  if (::lseek(fd, 0, SEEK_END) == 0) line = session_index_header() + "\n";
  const bool has = outcome != nullptr;
  const ThrowOutcome o = has ? *outcome : ThrowOutcome{};
  const double t0 = h.start_time;
  char num[256];
  std::snprintf(num, sizeof num, "%u,%s,%lld,%.6f,", h.index, file.filename().c_str(),
                static_cast<long long>(h.wall_time_ns), h.start_time);
  line += num;
  line += model::to_string(h.target) + ",";
  line += csv_field(std::string(h.thrower_profile.data(),
                                strnlen(h.thrower_profile.data(), h.thrower_profile.size()))) +
          ",";
  std::snprintf(num, sizeof num, "%llu,%d,%d,", static_cast<unsigned long long>(h.seed),
                has ? 1 : 0, has && o.has_impact ? 1 : 0);
  line += num;
  line += (has && o.has_impact ? model::to_string(o.area) : std::string()) + ",";
  if (has && o.has_impact) {
    std::snprintf(num, sizeof num, "%d,%.6f,%.6f,%.6f,%.6f,", o.area == h.target ? 1 : 0,
                  o.miss_distance, o.impact_board[0], o.impact_board[1], o.impact_time - t0);
  } else {
    std::snprintf(num, sizeof num, "0,,,,,");
  }
  line += num;
  line += fmt_time(has && o.release_time != 0.0, o.release_time - t0) + ",";
  line += fmt_time(t.has_detected, t.detected) + ",";
  line += fmt_time(t.has_first_valid, t.first_valid) + ",";
  line += fmt_time(t.has_settled, t.settled) + ",";
  line += fmt_time(t.has_impact, t.impact) + ",";
  std::snprintf(num, sizeof num, "%llu,%llu,%llu,%llu\n", static_cast<unsigned long long>(rows[0]),
                static_cast<unsigned long long>(rows[1]), static_cast<unsigned long long>(rows[2]),
                static_cast<unsigned long long>(d.cycles + d.frames + d.events));
  line += num;
  const off_t before = ::lseek(fd, 0, SEEK_END);
  const ssize_t n = ::write(fd, line.data(), line.size());
  const int e = errno;
  const bool ok = n == static_cast<ssize_t>(line.size()) && (!sync || ::fsync(fd) == 0);
  if (!ok && n > 0 && before >= 0) {
    (void)::ftruncate(fd, before);  // never leave half a line (a full disk, ENOSPC)
  }
  ::close(fd);
  if (!ok) {
    *error = index.string() + ": write failed: " + errno_text(n < 0 ? e : ENOSPC) +
             " (the line of " + file.filename().string() + " is missing; the file is complete)";
    return false;
  }
  return true;
}

}  // namespace dartcatch::io

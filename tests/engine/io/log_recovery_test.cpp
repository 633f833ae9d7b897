// The flight recorder after a crash and on a full disk (issue 14, items 7 and 9): stale `.part`
// files are kept as `*.h5.broken` and reported, a `.part` another recorder holds open is left
// alone, a half-written last line of session.csv is cut off; ENOSPC while writing a throw (a
// small tmpfs in a private mount namespace) loses only that throw, is reported, and the next
// throws are written with session.csv consistent.

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <random>
#include <thread>

#include "io/log/throw_log.hpp"
#include "io/log/throw_log_writer.hpp"
#include "log_test_util.hpp"

namespace dartcatch::io {
namespace {

namespace fs = std::filesystem;

RecorderContext context() { return {test_log::shipped().texts, ""}; }

std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

/// session.csv: ends with a newline and every line has the header's number of fields.
std::string index_problem(const fs::path& index) {
  const std::string t = text_of(index);
  if (t.empty()) return "empty";
  if (t.back() != '\n') return "the last line has no newline";
  const auto fields = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  const std::vector<std::string> lines = lines_of(index);
  for (const std::string& l : lines) {
    if (fields(l) != fields(lines[0])) return "line with another field count: " + l;
  }
  return "";
}

TEST(FlightRecorderRecovery, StalePartsAreKeptAsBrokenAndAHalfLineIsCut) {
  test_log::TempDir dir("rec_recover");
  const ThrowLog one = test_log::make_log(41, 300, 1);
  {
    FlightRecorder rec(test_log::recorder_params(dir.path), context());
    ASSERT_TRUE(test_log::record(rec, one));
    ASSERT_TRUE(rec.wait_idle(30));
    EXPECT_EQ(rec.health().stale_parts, 0u);
    EXPECT_EQ(rec.health().recovery, "");
  }
  // What a recorder killed while writing throw 2 leaves: half of a file as .part, and (killed
  // during the append of throw 1's line in another run) a line without its end.
  const std::string full = text_of(dir.path / "throw_0001.h5");
  const std::string half = full.substr(0, full.size() / 2);
  std::ofstream(dir.path / "throw_0002.h5.part", std::ios::binary) << half;
  std::ofstream(dir.path / "throw_0003.h5.part", std::ios::binary) << "x";
  std::ofstream(dir.path / "throw_0003.h5.broken", std::ios::binary) << "earlier";
  // Left by a crash a while ago (a .part written to in the last 10 s may be a live recorder's).
  for (const char* f : {"throw_0002.h5.part", "throw_0003.h5.part"}) {
    fs::last_write_time(dir.path / f, fs::file_time_type::clock::now() - std::chrono::minutes(5));
  }
  const std::vector<std::string> before = lines_of(dir.path / "session.csv");
  ASSERT_EQ(before.size(), 2u);
  { std::ofstream(dir.path / "session.csv", std::ios::app) << "2,throw_0002.h5,17000"; }

  RecorderHealth h;
  {
    FlightRecorder rec(test_log::recorder_params(dir.path), context());
    h = rec.health();
    EXPECT_EQ(h.state, RecorderState::kOk) << "recovering is not a failure";
    EXPECT_EQ(h.stale_parts, 2u);
    EXPECT_NE(h.recovery.find("throw_0002.h5.part (" + std::to_string(half.size()) +
                              " bytes, a throw being written when a recorder died) kept as "
                              "throw_0002.h5.broken"),
              std::string::npos)
        << h.recovery;
    EXPECT_NE(h.recovery.find("kept as throw_0003.h5.1.broken"), std::string::npos)
        << h.recovery << " (an existing .broken is never overwritten)";
    EXPECT_NE(h.recovery.find("session.csv: removed a half-written last line (21 bytes: "
                              "\"2,throw_0002.h5,17000\")"),
              std::string::npos)
        << h.recovery;
    std::printf("recovery: %s\n", h.recovery.c_str());
    // Nothing lost: the bytes are kept; the browser lists them (refused by the reader).
    EXPECT_FALSE(fs::exists(dir.path / "throw_0002.h5.part"));
    EXPECT_EQ(text_of(dir.path / "throw_0002.h5.broken"), half);
    EXPECT_EQ(text_of(dir.path / "throw_0003.h5.broken"), "earlier");
    EXPECT_EQ(text_of(dir.path / "throw_0003.h5.1.broken"), "x");
    EXPECT_THROW((void)read_throw_log(dir.path / "throw_0002.h5.broken"), LogError);
    EXPECT_EQ(lines_of(dir.path / "session.csv"), before);
    // The next throw is written and indexed after the repaired lines.
    ThrowLog two = test_log::make_log(42, 300, 2);
    ASSERT_TRUE(test_log::record(rec, two));
    ASSERT_TRUE(rec.wait_idle(30));
    EXPECT_EQ(rec.health().throws_written, 1u);
  }
  EXPECT_NO_THROW((void)read_throw_log(dir.path / "throw_0002.h5"));
  EXPECT_EQ(lines_of(dir.path / "session.csv").size(), 3u);
  EXPECT_EQ(index_problem(dir.path / "session.csv"), "");
  // A half-written header alone is cut to nothing; the next line brings the header back.
  test_log::TempDir other("rec_recover_header");
  { std::ofstream(other.path / "session.csv") << "index,file,wall_ti"; }
  {
    FlightRecorder rec(test_log::recorder_params(other.path), context());
    EXPECT_NE(rec.health().recovery.find("removed a half-written last line (18 bytes"),
              std::string::npos)
        << rec.health().recovery;
    ASSERT_TRUE(test_log::record(rec, one));
    ASSERT_TRUE(rec.wait_idle(30));
  }
  EXPECT_EQ(lines_of(other.path / "session.csv").size(), 2u);
  EXPECT_EQ(index_problem(other.path / "session.csv"), "");
}

TEST(FlightRecorderRecovery, AJustCreatedPartIsLeftForItsWriter) {
  // Another recorder's file in the moment between its creation and HDF5's lock on it: not yet
  // held, but written to just now. Renaming it would break that recorder's throw.
  test_log::TempDir dir("rec_recover_fresh");
  std::ofstream(dir.path / "throw_0005.h5.part", std::ios::binary) << "x";
  FlightRecorder rec(test_log::recorder_params(dir.path), context());
  EXPECT_EQ(rec.health().stale_parts, 0u);
  EXPECT_TRUE(fs::exists(dir.path / "throw_0005.h5.part"));
  EXPECT_NE(rec.health().recovery.find("throw_0005.h5.part left alone"), std::string::npos)
      << rec.health().recovery;
}

TEST(FlightRecorderRecovery, APartAnotherRecorderWritesIsLeftAlone) {
  test_log::TempDir dir("rec_recover_live");
  RecorderParams p = test_log::recorder_params(dir.path);
  p.chunk_rows = 64;
  FlightRecorder first(p, context());
  ThrowHeader h;
  h.index = 9;
  ASSERT_EQ(first.begin_throw(h), PushStatus::kOk);
  std::mt19937_64 rng(3);
  for (long k = 0; k < 500; ++k) (void)first.push(test_log::synthetic_cycle(k, 1.0 / 8000, rng));
  const fs::path part = dir.path / "throw_0009.h5.part";
  for (int i = 0; i < 2000 && !fs::exists(part); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(fs::exists(part));
  {
    FlightRecorder second(p, context());  // the same folder, while `first` writes
    EXPECT_EQ(second.health().stale_parts, 0u) << second.health().recovery;
    EXPECT_TRUE(fs::exists(part)) << "a live .part was renamed";
  }
  ThrowOutcome o;
  ASSERT_EQ(first.end_throw(o), PushStatus::kOk);
  ASSERT_TRUE(first.wait_idle(30));
  EXPECT_EQ(first.health().throws_written, 1u) << first.health().message;
  EXPECT_NO_THROW((void)read_throw_log(dir.path / "throw_0009.h5"));
}

// ---------------------------------------------------------------------------------------------
// ENOSPC

using test_log::in_child;

constexpr int kCannotMount = 77;

TEST(FlightRecorder, FullDiskLosesOnlyThatThrowAndTheNextThrowsAreWritten) {
  test_log::TempDir dir("rec_enospc");
  const ThrowLog small = test_log::make_log(6, 200, 1);
  const ThrowLog big = test_log::make_log(7, 48000, 2);  // 6 s at 8 kHz: ~22 MB uncompressed
  ThrowLog small3 = small;
  small3.header.index = 3;
  ThrowLog small4 = small;
  small4.header.index = 4;
  const int code = in_child([&]() -> int {
    // A 16 MiB tmpfs over the test folder (a small throw ≈ 3.8 MB uncompressed, the big one
    // ≈ 23 MB), visible only in this child's mount namespace.
    if (::unshare(CLONE_NEWNS) != 0) {
      std::fprintf(stderr, "child: unshare(CLONE_NEWNS): %s\n", std::strerror(errno));
      return kCannotMount;
    }
    if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
        ::mount("tmpfs", dir.path.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, "size=16m") != 0) {
      std::fprintf(stderr, "child: mount tmpfs: %s\n", std::strerror(errno));
      return kCannotMount;
    }
    RecorderParams p = test_log::recorder_params(dir.path);
    p.compression = 0;
    p.fsync = true;  // as shipped: the fsyncs see the full disk too
    FlightRecorder rec(p, context());
    if (!test_log::record(rec, small) || !rec.wait_idle(30)) return 4;
    if (rec.health().throws_written != 1) return 5;
    (void)test_log::record(rec, big);  // pushing never blocks, whatever the disk does
    if (!rec.wait_idle(60)) return 6;
    RecorderHealth h = rec.health();
    std::fprintf(stderr, "child: reported: %s\n", h.message.c_str());
    if (h.state != RecorderState::kWriteFailed || h.throws_failed != 1 ||
        h.message.find("throw_0002.h5.part") == std::string::npos ||
        h.message.find("No space left on device") == std::string::npos) {
      std::fprintf(stderr, "child: state %s, failed %llu\n", to_string(h.state),
                   static_cast<unsigned long long>(h.throws_failed));
      return 7;
    }
    if (fs::exists(dir.path / "throw_0002.h5.part") || fs::exists(dir.path / "throw_0002.h5")) {
      return 8;  // the failed file is removed: the disk has room again
    }
    if (!test_log::record(rec, small3) || !test_log::record(rec, small4) || !rec.wait_idle(30)) {
      return 9;
    }
    h = rec.health();
    if (h.state != RecorderState::kOk || h.throws_written != 3) {
      std::fprintf(stderr, "child: after: %s, written %llu: %s\n", to_string(h.state),
                   static_cast<unsigned long long>(h.throws_written), h.message.c_str());
      return 10;
    }
    for (const char* f : {"throw_0001.h5", "throw_0003.h5", "throw_0004.h5"}) {
      (void)read_throw_log(dir.path / f);  // a LogError ends the child with 1
    }
    const std::vector<std::string> lines = lines_of(dir.path / "session.csv");
    if (lines.size() != 4 || lines[1].rfind("1,throw_0001.h5,", 0) != 0 ||
        lines[2].rfind("3,throw_0003.h5,", 0) != 0 || lines[3].rfind("4,throw_0004.h5,", 0) != 0) {
      return 11;
    }
    const std::string problem = index_problem(dir.path / "session.csv");
    if (!problem.empty()) {
      std::fprintf(stderr, "child: session.csv: %s\n", problem.c_str());
      return 12;
    }
    return 0;
  });
  if (code == kCannotMount) {
    GTEST_SKIP() << "cannot mount a tmpfs in a private mount namespace here (needs root or "
                    "CAP_SYS_ADMIN and unshare(CLONE_NEWNS)): the full-disk test did not run";
  }
  ASSERT_EQ(code, 0) << "see the child's messages above";
  EXPECT_TRUE(fs::is_empty(dir.path)) << "the tmpfs was private to the child";
}

}  // namespace
}  // namespace dartcatch::io

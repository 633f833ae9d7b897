// Flight recorder (issue 7 "Throw logs"): bit-exact round trip through the rings, the logger and
// HDF5; session index; drops counted, never blocking; real-time pushes allocate nothing;
// unusable folder and file-size limit reported; SIGKILL mid-throw loses only that throw.

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "io/log/log_schema.hpp"
#include "io/log/throw_log.hpp"
#include "io/log/throw_log_writer.hpp"
#include "log_test_util.hpp"
#include "support/alloc_counter.hpp"

namespace dartcatch::io {
namespace {

namespace fs = std::filesystem;
using log_schema::Column;

/// The bytes of every column of two samples are equal; returns the first differing column.
template <class S>
std::string first_difference(const S& a, const S& b, std::span<const Column> cols) {
  for (const Column& c : cols) {
    const auto* pa = reinterpret_cast<const unsigned char*>(&a) + c.offset;
    const auto* pb = reinterpret_cast<const unsigned char*>(&b) + c.offset;
    if (std::memcmp(pa, pb, log_schema::row_bytes(c)) != 0) return c.name;
  }
  return "";
}

void expect_same(const ThrowLog& want, const ThrowLog& got) {
  ASSERT_EQ(got.cycles.size(), want.cycles.size());
  ASSERT_EQ(got.frames.size(), want.frames.size());
  ASSERT_EQ(got.events.size(), want.events.size());
  for (std::size_t i = 0; i < want.cycles.size(); ++i) {
    ASSERT_EQ(first_difference(want.cycles[i], got.cycles[i], log_schema::cycle_columns()), "")
        << "cycle " << i;
  }
  for (std::size_t i = 0; i < want.frames.size(); ++i) {
    ASSERT_EQ(first_difference(want.frames[i], got.frames[i], log_schema::frame_columns()), "")
        << "frame " << i;
  }
  for (std::size_t i = 0; i < want.events.size(); ++i) {
    ASSERT_EQ(first_difference(want.events[i], got.events[i], log_schema::event_columns()), "")
        << "event " << i;
  }
  EXPECT_EQ(got.config, want.config);
  EXPECT_EQ(got.software_version, software_version());
  EXPECT_EQ(got.header.index, want.header.index);
  EXPECT_EQ(got.header.start_time, want.header.start_time);
  EXPECT_EQ(got.header.wall_time_ns, want.header.wall_time_ns);
  EXPECT_EQ(got.header.target, want.header.target);
  EXPECT_EQ(got.header.seed, want.header.seed);
  EXPECT_EQ(got.target_name, "T20");
  EXPECT_EQ(got.thrower_profile, "amateur");
  EXPECT_EQ(got.has_outcome, want.has_outcome);
  if (want.has_outcome) {
    EXPECT_EQ(got.outcome.area, want.outcome.area);
    EXPECT_EQ(got.area_name, "T20");
    EXPECT_EQ(got.outcome.miss_distance, want.outcome.miss_distance);
    EXPECT_EQ(got.outcome.impact_board, want.outcome.impact_board);
    EXPECT_EQ(got.outcome.impact_time, want.outcome.impact_time);
    EXPECT_EQ(got.outcome.release_time, want.outcome.release_time);
  }
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<fs::path> files_with(const fs::path& dir, const std::string& suffix) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.size() >= suffix.size() &&
        n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0) {
      out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

RecorderContext context() { return {test_log::shipped().texts, ""}; }

TEST(LogSchema, ColumnsCoverEveryFieldOfTheSamples) {
  // Sorted by offset, the columns must not overlap and leave no gap larger than padding: a
  // field missing from the table (never written) leaves a gap ≥ its size.
  auto check = [](std::span<const Column> cols, std::size_t size, const char* what) {
    std::vector<Column> v(cols.begin(), cols.end());
    std::sort(v.begin(), v.end(),
              [](const Column& a, const Column& b) { return a.offset < b.offset; });
    std::size_t end = 0;
    for (const Column& c : v) {
      EXPECT_GE(c.offset, end) << what << "." << c.name << " overlaps";
      EXPECT_LT(c.offset - end, 8u) << what << ": gap before " << c.name;
      end = c.offset + log_schema::row_bytes(c);
    }
    EXPECT_LE(end, size);
    EXPECT_LT(size - end, 8u) << what << ": gap at the end";
  };
  check(log_schema::cycle_columns(), sizeof(CycleSample), "CycleSample");
  check(log_schema::frame_columns(), sizeof(FrameSample), "FrameSample");
  check(log_schema::event_columns(), sizeof(EventSample), "EventSample");
}

TEST(FlightRecorder, ThreeThrowsRoundTripBitExactWithSessionIndex) {
  test_log::TempDir dir("rec_roundtrip");
  std::vector<ThrowLog> logs;
  for (std::uint32_t i = 1; i <= 3; ++i) logs.push_back(test_log::make_log(10 + i, 3000, i));
  {
    FlightRecorder rec(test_log::recorder_params(dir.path), context());
    for (const ThrowLog& l : logs) ASSERT_TRUE(test_log::record(rec, l));
    ASSERT_TRUE(rec.wait_idle(30.0));
    const RecorderHealth h = rec.health();
    EXPECT_EQ(h.state, RecorderState::kOk) << h.message;
    EXPECT_EQ(h.throws_begun, 3u);
    EXPECT_EQ(h.throws_written, 3u);
    EXPECT_EQ(h.throws_failed, 0u);
    EXPECT_EQ(h.cycles_dropped + h.frames_dropped + h.events_dropped, 0u);
    EXPECT_GT(h.bytes_written, 3u * 3000u * sizeof(CycleSample));
  }
  EXPECT_TRUE(files_with(dir.path, ".part").empty());
  const std::vector<fs::path> files = files_with(dir.path, ".h5");
  ASSERT_EQ(files.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(files[i].filename(), "throw_000" + std::to_string(i + 1) + ".h5");
    SCOPED_TRACE(files[i].string());
    expect_same(logs[i], read_throw_log(files[i]));
  }
  const std::vector<std::string> index = lines_of(dir.path / "session.csv");
  ASSERT_EQ(index.size(), 4u);
  EXPECT_EQ(index[0], session_index_header());
  EXPECT_EQ(index[1].rfind("1,throw_0001.h5,", 0), 0u) << index[1];
  EXPECT_NE(index[2].find(",T20,amateur,12,1,1,T20,1,0.004000,"), std::string::npos) << index[2];
  // Key timings present (detected, first valid prediction, impact) and the row counts.
  EXPECT_NE(index[3].find(",3000,"), std::string::npos) << index[3];
}

TEST(FlightRecorder, RealTimePushesAllocateNothing) {
  test_log::TempDir dir("rec_alloc");
  const ThrowLog log = test_log::make_log(3, 2000);
  FlightRecorder rec(test_log::recorder_params(dir.path), context());
  std::size_t allocations = 0;
  {
    test::AllocationScope scope;
    (void)test_log::record(rec, log);
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
  ASSERT_TRUE(rec.wait_idle(30.0));
  EXPECT_EQ(rec.health().throws_written, 1u);
}

TEST(FlightRecorder, FullRingDropsAndCountsWithoutBlocking) {
  test_log::TempDir dir("rec_drop");
  RecorderParams p = test_log::recorder_params(dir.path);
  p.cycle_ring = 16;
  p.drain_period = 0.1;  // the logger sleeps: the ring must overflow
  FlightRecorder rec(p, context());
  ThrowLog log = test_log::make_log(4, 0);
  std::mt19937_64 rng(1);
  std::vector<CycleSample> samples;
  for (long k = 0; k < 5000; ++k) samples.push_back(test_log::synthetic_cycle(k, 1.0 / 8000, rng));
  ASSERT_EQ(rec.begin_throw(log.header), PushStatus::kOk);
  int ok = 0, dropped = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const CycleSample& s : samples) (rec.push(s) == PushStatus::kOk ? ok : dropped) += 1;
  const double push_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // A push that waited for the logger would wait for its wake-up (drain_period = 0.1 s).
  EXPECT_LT(push_time, 0.05) << "5000 pushes took " << push_time << " s: they must not wait";
  ASSERT_EQ(rec.end_throw(log.outcome), PushStatus::kOk);
  ASSERT_TRUE(rec.wait_idle(30.0));
  EXPECT_GT(dropped, 0);
  const RecorderHealth h = rec.health();
  EXPECT_EQ(h.cycles_dropped, static_cast<std::uint64_t>(dropped));
  const ThrowLog got = read_throw_log(dir.path / "throw_0001.h5");
  EXPECT_EQ(got.cycles.size(), static_cast<std::size_t>(ok));
  EXPECT_EQ(got.cycles_dropped, static_cast<std::uint64_t>(dropped));
}

// The test helper that records a whole log must end the throw even when the ring overflowed:
// it once stopped at the first drop, left the throw open, and wait_idle() waited for ever (the
// FileSizeLimit test hung whenever its logger fell behind under load).
TEST(FlightRecorder, RecordingALogThatOverflowsTheRingStillEndsTheThrow) {
  test_log::TempDir dir("rec_overflow");
  RecorderParams p = test_log::recorder_params(dir.path);
  p.cycle_ring = 16;
  p.drain_period = 0.1;  // the logger sleeps: the ring must overflow
  FlightRecorder rec(p, context());
  const ThrowLog log = test_log::make_log(8, 3000, 1);
  EXPECT_FALSE(test_log::record(rec, log)) << "pushes were dropped: record() says so";
  ASSERT_TRUE(rec.wait_idle(10.0)) << "the throw was not ended after the drops";
  const RecorderHealth h = rec.health();
  EXPECT_EQ(h.throws_written, 1u);
  EXPECT_GT(h.cycles_dropped, 0u);
  const ThrowLog got = read_throw_log(dir.path / "throw_0001.h5");
  EXPECT_TRUE(got.has_outcome);
  EXPECT_EQ(got.cycles.size() + got.cycles_dropped, log.cycles.size());
}

TEST(FlightRecorder, OnlyBetweenBeginAndEndAndBeginClosesAnOpenThrow) {
  test_log::TempDir dir("rec_seq");
  FlightRecorder rec(test_log::recorder_params(dir.path), context());
  std::mt19937_64 rng(2);
  EXPECT_EQ(rec.push(test_log::synthetic_cycle(0, 1e-3, rng)), PushStatus::kNotRecording);
  EXPECT_EQ(rec.end_throw(ThrowOutcome{}), PushStatus::kNotRecording);
  ThrowHeader h;
  h.index = 5;
  ASSERT_EQ(rec.begin_throw(h), PushStatus::kOk);
  EXPECT_TRUE(rec.recording());
  EXPECT_EQ(rec.push(test_log::synthetic_cycle(1, 1e-3, rng)), PushStatus::kOk);
  h.index = 6;
  ASSERT_EQ(rec.begin_throw(h), PushStatus::kOk);  // 5 is closed without outcome
  EXPECT_EQ(rec.push(test_log::synthetic_cycle(2, 1e-3, rng)), PushStatus::kOk);
  EXPECT_EQ(rec.push(test_log::synthetic_cycle(3, 1e-3, rng)), PushStatus::kOk);
  ASSERT_EQ(rec.end_throw(ThrowOutcome{}), PushStatus::kOk);
  EXPECT_FALSE(rec.recording());
  ASSERT_TRUE(rec.wait_idle(30.0));
  const ThrowLog five = read_throw_log(dir.path / "throw_0005.h5");
  EXPECT_FALSE(five.has_outcome);
  EXPECT_EQ(five.cycles.size(), 1u);
  const ThrowLog six = read_throw_log(dir.path / "throw_0006.h5");
  EXPECT_TRUE(six.has_outcome);
  ASSERT_EQ(six.cycles.size(), 2u);
  EXPECT_EQ(six.cycles[0].time, 2e-3);
  // A second session in the same folder never overwrites: throw 5 again gets a new name.
  h.index = 5;
  ASSERT_EQ(rec.begin_throw(h), PushStatus::kOk);
  ASSERT_EQ(rec.end_throw(ThrowOutcome{}), PushStatus::kOk);
  ASSERT_TRUE(rec.wait_idle(30.0));
  EXPECT_TRUE(fs::exists(dir.path / "throw_0005_1.h5"));
  EXPECT_EQ(read_throw_log(dir.path / "throw_0005.h5").cycles.size(), 1u);
}

TEST(FlightRecorder, UnusableFolderIsReportedAndNeverBlocks) {
  test_log::TempDir dir("rec_unusable");
  { std::ofstream(dir.path / "a_file") << "x"; }
  const fs::path folder = dir.path / "a_file" / "logs";  // a path below a regular file
  FlightRecorder rec(test_log::recorder_params(folder), context());
  RecorderHealth h = rec.health();
  EXPECT_EQ(h.state, RecorderState::kFolderUnusable);
  EXPECT_NE(h.message.find(folder.string()), std::string::npos) << h.message;
  const ThrowLog log = test_log::make_log(5, 500);
  (void)test_log::record(rec, log);  // pushes still return at once
  ASSERT_TRUE(rec.wait_idle(30.0));
  h = rec.health();
  EXPECT_EQ(h.state, RecorderState::kFolderUnusable) << h.message;
  EXPECT_EQ(h.throws_failed, 1u);
  EXPECT_EQ(h.throws_written, 0u);
  EXPECT_NE(h.message.find("throw_0001.h5.part"), std::string::npos) << h.message;
}

using test_log::in_child;

TEST(FlightRecorder, FileSizeLimitIsReportedAndTheNextThrowWorksAgain) {
  test_log::TempDir dir("rec_fsize");
  const ThrowLog small = test_log::make_log(6, 200, 1);
  const ThrowLog big = test_log::make_log(7, 48000, 2);  // 6 s at 8 kHz: ~22 MB of samples
  ThrowLog small2 = small;
  small2.header.index = 3;
  const int code = in_child([&] {
    ::signal(SIGXFSZ, SIG_IGN);  // write() then fails with EFBIG instead of killing the process
    const rlimit lim{12'000'000, 12'000'000};  // a throw of ~1 s: ~4 MB uncompressed
    if (::setrlimit(RLIMIT_FSIZE, &lim) != 0) return 3;
    RecorderParams p = test_log::recorder_params(dir.path);
    p.compression = 0;
    FlightRecorder rec(p, context());
    if (!test_log::record(rec, small) || !rec.wait_idle(30)) return 4;
    if (rec.health().throws_written != 1) {
      std::fprintf(stderr, "child: first throw: %s\n", rec.health().message.c_str());
      return 5;
    }
    (void)test_log::record(rec, big);
    if (!rec.wait_idle(30)) return 6;
    RecorderHealth h = rec.health();
    if (h.state != RecorderState::kWriteFailed || h.throws_failed != 1 ||
        h.message.find("throw_0002.h5.part") == std::string::npos) {
      std::fprintf(stderr, "child: state %s, failed %llu, message '%s'\n", to_string(h.state),
                   static_cast<unsigned long long>(h.throws_failed), h.message.c_str());
      return 7;
    }
    std::fprintf(stderr, "child: reported: %s\n", h.message.c_str());
    if (!test_log::record(rec, small2) || !rec.wait_idle(30)) return 8;
    h = rec.health();
    if (h.state != RecorderState::kOk || h.throws_written != 2) return 9;
    return 0;
  });
  ASSERT_EQ(code, 0);
  EXPECT_TRUE(files_with(dir.path, ".part").empty()) << "the failed file is removed";
  const std::vector<fs::path> files = files_with(dir.path, ".h5");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "throw_0001.h5");
  EXPECT_EQ(files[1].filename(), "throw_0003.h5");
  for (const fs::path& f : files) EXPECT_NO_THROW((void)read_throw_log(f)) << f;
  EXPECT_EQ(lines_of(dir.path / "session.csv").size(), 3u);
}

TEST(FlightRecorder, KilledMidThrowLosesOnlyThatThrow) {
  test_log::TempDir dir("rec_kill");
  std::vector<ThrowLog> logs;
  for (std::uint32_t i = 1; i <= 3; ++i) logs.push_back(test_log::make_log(20 + i, 2000, i));
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    RecorderParams p = test_log::recorder_params(dir.path);
    p.chunk_rows = 256;  // the open throw reaches the file early
    FlightRecorder rec(p, context());
    for (const ThrowLog& l : logs) (void)test_log::record(rec, l);
    (void)rec.wait_idle(30);
    ThrowHeader h;
    h.index = 4;
    (void)rec.begin_throw(h);
    std::mt19937_64 rng(9);
    for (long k = 0;; ++k) {
      (void)rec.push(test_log::synthetic_cycle(k, 1.0 / 8000, rng));
      if (k == 5000) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let it write
        const char c = 'r';
        (void)!::write(fds[1], &c, 1);
      }
      if (k % 64 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  ::close(fds[1]);
  pollfd pfd{fds[0], POLLIN, 0};
  ASSERT_EQ(::poll(&pfd, 1, 60'000), 1) << "the child did not get to the fourth throw";
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(fds[0]);
  ASSERT_TRUE(WIFSIGNALED(status));
  const std::vector<fs::path> files = files_with(dir.path, ".h5");
  ASSERT_EQ(files.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(files[i].string());
    expect_same(logs[i], read_throw_log(files[i]));
  }
  const std::vector<fs::path> parts = files_with(dir.path, ".part");
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].filename(), "throw_0004.h5.part");
  EXPECT_GT(fs::file_size(parts[0]), 0u);
  EXPECT_THROW((void)read_throw_log(parts[0]), LogError);    // never mistaken for a complete log
  EXPECT_EQ(lines_of(dir.path / "session.csv").size(), 4u);  // header + the three closed throws
}

}  // namespace
}  // namespace dartcatch::io

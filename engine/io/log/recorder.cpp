// FlightRecorder: the rings (producer side) and the logger thread that writes one HDF5 file per
// throw (docs/log-format.md). See throw_log.hpp for the data flow; the HDF5 file itself is
// throw_log_writer's, the folder's other files (session.csv, recovery) recorder_folder's.

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <boost/lockfree/spsc_queue.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "io/log/hdf5_util.hpp"
#include "io/log/log_schema.hpp"
#include "io/log/recorder_folder.hpp"
#include "io/log/throw_log.hpp"
#include "io/log/throw_log_writer.hpp"

namespace dartcatch::io {
namespace {

namespace fs = std::filesystem;

template <class S>
struct Tagged {
  std::uint32_t seq;
  S sample;
};

struct Marker {
  enum class Kind : std::uint8_t { kBegin, kStart, kEnd };
  Kind kind = Kind::kBegin;
  std::uint32_t seq = 0;
  bool has_outcome = false;
  ThrowHeader header;
  ThrowStart start;
  ThrowOutcome outcome;
  ThrowDrops drops;
};

template <class S>
using Ring = boost::lockfree::spsc_queue<Tagged<S>>;

}  // namespace

struct FlightRecorder::Impl {
  Impl(const RecorderParams& p, RecorderContext c)
      : params(p),
        context(std::move(c)),
        cycles(static_cast<std::size_t>(p.cycle_ring)),
        frames(static_cast<std::size_t>(p.frame_ring)),
        events(static_cast<std::size_t>(p.event_ring)),
        markers(64) {}

  RecorderParams params;
  std::mutex context_mutex;
  RecorderContext context;  // guarded by context_mutex (set_context)
  Ring<CycleSample> cycles;
  Ring<FrameSample> frames;
  Ring<EventSample> events;
  boost::lockfree::spsc_queue<Marker> markers;

  // Producer → anyone.
  std::atomic<std::uint64_t> cycles_dropped{0}, frames_dropped{0}, events_dropped{0},
      markers_dropped{0}, throws_begun{0}, pushed{0};
  ThrowDrops throw_drops;  // producer only: drops of the open throw
  // Logger → anyone.
  std::atomic<std::uint64_t> consumed{0};
  std::atomic<bool> file_open{false};
  std::atomic<bool> stop{false};
  mutable std::mutex status_mutex;
  RecorderHealth status;  // state, message, throws_written/failed, bytes, last_file
  std::thread thread;

  // Logger only.
  struct Open {
    std::uint32_t seq = 0;
    ThrowHeader header;
    std::optional<ThrowStart> start;        // set_throw_start's, written at the close
    std::unique_ptr<ThrowFileWriter> file;  // null: not writable (discard the samples)
    fs::path final_path;
    std::vector<CycleSample> cycle_batch;
    std::vector<FrameSample> frame_batch;
    std::vector<EventSample> event_batch;
    ThrowTimings timings;
  };
  std::optional<Open> cur;
  std::uint32_t last_seq = 0;

  void report(RecorderState state, const std::string& message) {
    std::lock_guard lock(status_mutex);
    status.state = state;
    status.message = message;
  }

  void run();
  bool drain();
  void handle(const Marker& m);
  void open_throw(const Marker& m);
  void finish(const Marker* end);
  void fail(const std::string& message);
  bool flush_batches();
};

void FlightRecorder::Impl::run() {
  h5::silence_errors();
  const auto period = std::chrono::duration<double>(params.drain_period);
  for (;;) {
    const bool stopping = stop.load(std::memory_order_acquire);
    bool progress = drain();
    if (markers.read_available() > 0) {
      const Marker m = markers.front();
      markers.pop();
      handle(m);
      consumed.fetch_add(1, std::memory_order_release);
      progress = true;
    }
    if (!progress) {
      if (stopping) break;
      std::this_thread::sleep_for(period);
    }
  }
  if (cur) finish(nullptr);
}

bool FlightRecorder::Impl::drain() {
  bool progress = false;
  const std::uint32_t seq = cur ? cur->seq : last_seq;
  auto take = [&](auto& ring, auto& batch) {
    while (ring.read_available() > 0) {
      auto& item = ring.front();
      if (item.seq > seq) break;  // belongs to a throw whose begin is not handled yet
      if (cur && item.seq == seq && cur->file) {
        batch.push_back(item.sample);
      }
      ring.pop();
      consumed.fetch_add(1, std::memory_order_release);
      progress = true;
      if (cur && cur->file && batch.size() >= static_cast<std::size_t>(params.chunk_rows)) {
        if (!flush_batches()) return;
      }
    }
  };
  if (cur) {
    take(cycles, cur->cycle_batch);
    take(frames, cur->frame_batch);
    take(events, cur->event_batch);
  } else {
    std::vector<CycleSample> c;
    std::vector<FrameSample> f;
    std::vector<EventSample> e;
    take(cycles, c);
    take(frames, f);
    take(events, e);
  }
  return progress;
}

bool FlightRecorder::Impl::flush_batches() {
  if (!cur || !cur->file) return false;
  std::string error;
  for (const EventSample& e : cur->event_batch) cur->timings.add(e, cur->header.start_time);
  const bool ok = cur->file->append_cycles(cur->cycle_batch, &error) &&
                  cur->file->append_frames(cur->frame_batch, &error) &&
                  cur->file->append_events(cur->event_batch, &error);
  const std::uint64_t bytes = cur->cycle_batch.size() * sizeof(CycleSample) +
                              cur->frame_batch.size() * sizeof(FrameSample) +
                              cur->event_batch.size() * sizeof(EventSample);
  cur->cycle_batch.clear();
  cur->frame_batch.clear();
  cur->event_batch.clear();
  if (!ok) {
    fail(error);
    return false;
  }
  std::lock_guard lock(status_mutex);
  status.bytes_written += bytes;
  return true;
}

void FlightRecorder::Impl::fail(const std::string& message) {
  if (cur && cur->file) {
    const fs::path part = cur->file->path();
    cur->file->abandon();
    cur->file.reset();
    std::error_code ec;
    fs::remove(part, ec);
  }
  {
    std::lock_guard lock(status_mutex);
    ++status.throws_failed;
  }
  report(RecorderState::kWriteFailed, message);
}

void FlightRecorder::Impl::handle(const Marker& m) {
  if (m.kind == Marker::Kind::kBegin) {
    if (cur) finish(nullptr);  // the previous throw never ended
    open_throw(m);
  } else if (m.kind == Marker::Kind::kStart) {
    if (cur && m.seq == cur->seq) cur->start = m.start;
  } else if (cur && m.seq == cur->seq) {
    drain();  // everything pushed before the end marker is visible now
    finish(&m);
  }
}

void FlightRecorder::Impl::open_throw(const Marker& m) {
  cur.emplace();
  cur->seq = m.seq;
  last_seq = m.seq;
  cur->header = m.header;
  file_open.store(true, std::memory_order_release);
  const std::size_t rows = static_cast<std::size_t>(params.chunk_rows);
  cur->cycle_batch.reserve(rows);
  cur->frame_batch.reserve(rows);
  cur->event_batch.reserve(rows);

  const fs::path folder(params.folder);
  std::error_code ec;
  fs::create_directories(folder, ec);
  char name[64];
  fs::path final_path;
  for (int k = 0; k < 1000; ++k) {
    if (k == 0) {
      std::snprintf(name, sizeof name, "throw_%04u.h5", m.header.index);
    } else {
      std::snprintf(name, sizeof name, "throw_%04u_%d.h5", m.header.index, k);
    }
    final_path = folder / name;
    fs::path part = final_path;
    part += ".part";
    if (!fs::exists(final_path, ec) && !fs::exists(part, ec)) break;
  }
  cur->final_path = final_path;
  fs::path part = final_path;
  part += ".part";
  auto file = std::make_unique<ThrowFileWriter>();
  std::string error;
  RecorderContext ctx;
  {
    const std::lock_guard lock(context_mutex);
    ctx = context;
  }
  if (!file->open(part, params, m.header, ctx, &error)) {
    const int e = errno;
    const bool folder_problem = e == EACCES || e == EROFS || e == ENOENT || e == ENOTDIR ||
                                e == EPERM || ::access(folder.c_str(), W_OK) != 0;
    {
      std::lock_guard lock(status_mutex);
      ++status.throws_failed;
    }
    report(folder_problem ? RecorderState::kFolderUnusable : RecorderState::kWriteFailed, error);
    std::error_code ec2;
    fs::remove(part, ec2);
    return;
  }
  cur->file = std::move(file);
}

void FlightRecorder::Impl::finish(const Marker* end) {
  if (!cur) return;
  if (cur->file) {
    std::string error;
    bool ok = flush_batches();
    if (ok && cur->file) {
      const ThrowDrops drops = end != nullptr ? end->drops : ThrowDrops{};
      std::uint64_t rows[3] = {cur->file->cycle_rows(), cur->file->frame_rows(),
                               cur->file->event_rows()};
      const fs::path part = cur->file->path();
      const ThrowOutcome* outcome = end != nullptr && end->has_outcome ? &end->outcome : nullptr;
      const ThrowStart* start = cur->start ? &*cur->start : nullptr;
      if (!cur->file->close(outcome, start, drops, &error)) {
        cur->file.reset();
        std::error_code ec;
        fs::remove(part, ec);
        fail(error);
      } else {
        cur->file.reset();
        if (params.fsync && !fsync_path(part, false)) {
          fail(part.string() + ": fsync failed: " + errno_text(errno));
        } else if (std::rename(part.c_str(), cur->final_path.c_str()) != 0) {
          const std::string msg =
              cur->final_path.string() + ": rename from .part failed: " + errno_text(errno);
          std::error_code ec;
          fs::remove(part, ec);
          fail(msg);
        } else {
          if (params.fsync) fsync_path(cur->final_path.parent_path(), true);
          std::string index_error;
          const bool indexed =
              append_session_index(params.folder, params.fsync, cur->final_path, cur->header,
                                   outcome, drops, cur->timings, rows, &index_error);
          std::lock_guard lock(status_mutex);
          ++status.throws_written;
          status.last_file = cur->final_path;
          if (!indexed) {
            status.state = RecorderState::kWriteFailed;
            status.message = index_error;
          } else if (status.state == RecorderState::kWriteFailed ||
                     status.state == RecorderState::kFolderUnusable) {
            // a throw went through again: keep the message for the UI, but clear the state
            status.state = RecorderState::kOk;
          }
        }
      }
    }
  }
  cur.reset();
  file_open.store(false, std::memory_order_release);
}

// ---------------------------------------------------------------------------------------------

void FlightRecorder::set_context(RecorderContext context) {
  if (context.software_version.empty()) context.software_version = software_version();
  const std::lock_guard lock(impl_->context_mutex);
  impl_->context = std::move(context);
}

FlightRecorder::FlightRecorder(const RecorderParams& params, RecorderContext context)
    : params_(params) {
  if (params.cycle_ring < 1 || params.frame_ring < 1 || params.event_ring < 1 ||
      params.chunk_rows < 1 || params.compression < 0 || params.compression > 9 ||
      !(params.drain_period > 0.0)) {
    throw std::invalid_argument(
        "FlightRecorder: ring sizes, chunk_rows and drain_period must be "
        "positive, compression 0…9 (recorder.yaml)");
  }
  if (params.folder.empty()) throw std::invalid_argument("FlightRecorder: no folder given");
  if (context.software_version.empty()) context.software_version = software_version();
  impl_ = std::make_unique<Impl>(params, std::move(context));
  std::error_code ec;
  fs::create_directories(params.folder, ec);
  if (ec) {
    impl_->report(RecorderState::kFolderUnusable,
                  "cannot create the log folder " + params.folder + ": " + ec.message());
  } else if (::access(params.folder.c_str(), W_OK) != 0) {
    impl_->report(RecorderState::kFolderUnusable,
                  "cannot write to the log folder " + params.folder + ": " + errno_text(errno));
  } else {
    std::string notes;
    const std::uint64_t kept = keep_stale_parts(params.folder, notes);
    repair_index(fs::path(params.folder) / "session.csv", params.fsync, notes);
    if (kept > 0 && params.fsync) fsync_path(params.folder, true);
    impl_->status.stale_parts = kept;
    impl_->status.recovery = std::move(notes);
  }
  impl_->thread = std::thread([this] { impl_->run(); });
}

FlightRecorder::~FlightRecorder() {
  if (open_) (void)end_throw_incomplete();
  impl_->stop.store(true, std::memory_order_release);
  if (impl_->thread.joinable()) impl_->thread.join();
}

namespace {
/// A begin or end marker into the logger's queue (`Impl` deduced: FlightRecorder's own).
template <class Impl>
PushStatus push_marker(Impl& impl, const Marker& m) {
  if (!impl.markers.push(m)) {
    impl.markers_dropped.fetch_add(1, std::memory_order_relaxed);
    return PushStatus::kDropped;
  }
  impl.pushed.fetch_add(1, std::memory_order_release);
  return PushStatus::kOk;
}
}  // namespace

PushStatus FlightRecorder::begin_throw(const ThrowHeader& header) {
  if (open_) (void)end_throw_incomplete();
  Marker m;
  m.kind = Marker::Kind::kBegin;
  m.seq = seq_ + 1;
  m.header = header;
  impl_->throws_begun.fetch_add(1, std::memory_order_relaxed);
  if (push_marker(*impl_, m) != PushStatus::kOk) return PushStatus::kDropped;
  ++seq_;
  impl_->throw_drops = {};
  open_ = true;
  return PushStatus::kOk;
}

PushStatus FlightRecorder::end_throw_incomplete() {
  open_ = false;
  Marker m;
  m.kind = Marker::Kind::kEnd;
  m.seq = seq_;
  m.has_outcome = false;
  m.drops = impl_->throw_drops;
  // If this marker is lost, the logger closes the file (without outcome) at the next begin.
  return push_marker(*impl_, m);
}

namespace {
template <class S>
PushStatus push_to(Ring<S>& ring, std::uint32_t seq, const S& s,
                   std::atomic<std::uint64_t>& dropped, std::uint64_t& throw_dropped,
                   std::atomic<std::uint64_t>& pushed) {
  if (!ring.push(Tagged<S>{seq, s})) {
    dropped.fetch_add(1, std::memory_order_relaxed);
    ++throw_dropped;
    return PushStatus::kDropped;
  }
  pushed.fetch_add(1, std::memory_order_release);
  return PushStatus::kOk;
}
}  // namespace

PushStatus FlightRecorder::push(const CycleSample& s) {
  if (!open_) return PushStatus::kNotRecording;
  return push_to(impl_->cycles, seq_, s, impl_->cycles_dropped, impl_->throw_drops.cycles,
                 impl_->pushed);
}

PushStatus FlightRecorder::push(const FrameSample& s) {
  if (!open_) return PushStatus::kNotRecording;
  return push_to(impl_->frames, seq_, s, impl_->frames_dropped, impl_->throw_drops.frames,
                 impl_->pushed);
}

PushStatus FlightRecorder::push(const EventSample& s) {
  if (!open_) return PushStatus::kNotRecording;
  return push_to(impl_->events, seq_, s, impl_->events_dropped, impl_->throw_drops.events,
                 impl_->pushed);
}

PushStatus FlightRecorder::push_event(double time, EventKind kind, const char* text) {
  return push(make_event(time, kind, text));
}

PushStatus FlightRecorder::set_throw_start(const ThrowStart& start) {
  if (!open_) return PushStatus::kNotRecording;
  Marker m;
  m.kind = Marker::Kind::kStart;
  m.seq = seq_;
  m.start = start;
  return push_marker(*impl_, m);
}

PushStatus FlightRecorder::end_throw(const ThrowOutcome& outcome) {
  if (!open_) return PushStatus::kNotRecording;
  open_ = false;
  Marker m;
  m.kind = Marker::Kind::kEnd;
  m.seq = seq_;
  m.has_outcome = true;
  m.outcome = outcome;
  m.drops = impl_->throw_drops;
  return push_marker(*impl_, m);
}

RecorderHealth FlightRecorder::health() const {
  RecorderHealth h;
  {
    std::lock_guard lock(impl_->status_mutex);
    h = impl_->status;
  }
  h.throws_begun = impl_->throws_begun.load(std::memory_order_relaxed);
  h.cycles_dropped = impl_->cycles_dropped.load(std::memory_order_relaxed);
  h.frames_dropped = impl_->frames_dropped.load(std::memory_order_relaxed);
  h.events_dropped = impl_->events_dropped.load(std::memory_order_relaxed);
  h.markers_dropped = impl_->markers_dropped.load(std::memory_order_relaxed);
  return h;
}

bool FlightRecorder::wait_idle(double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const std::uint64_t pushed = impl_->pushed.load(std::memory_order_acquire);
    const bool idle = impl_->consumed.load(std::memory_order_acquire) == pushed &&
                      !impl_->file_open.load(std::memory_order_acquire);
    if (idle) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

std::filesystem::path FlightRecorder::session_index() const {
  return fs::path(params_.folder) / "session.csv";
}

}  // namespace dartcatch::io

#include "io/log/throw_log_writer.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

#include "io/log/hdf5_util.hpp"
#include "io/log/log_schema.hpp"

namespace dartcatch::io {
namespace {

using log_schema::Column;
using log_schema::ColumnType;

bool attr(hid_t obj, const char* name, hid_t mem, hid_t file, const void* value, hsize_t n = 0) {
  h5::Id space = n == 0 ? h5::Id(H5Screate(H5S_SCALAR), H5Sclose)
                        : h5::Id(H5Screate_simple(1, &n, nullptr), H5Sclose);
  h5::Id a(H5Acreate2(obj, name, file, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  return a && H5Awrite(a.get(), mem, value) >= 0;
}
bool attr_f64(hid_t o, const char* n, double v) {
  return attr(o, n, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, &v);
}
bool attr_i64(hid_t o, const char* n, std::int64_t v) {
  return attr(o, n, H5T_NATIVE_INT64, H5T_STD_I64LE, &v);
}
bool attr_u64(hid_t o, const char* n, std::uint64_t v) {
  return attr(o, n, H5T_NATIVE_UINT64, H5T_STD_U64LE, &v);
}
bool attr_i32(hid_t o, const char* n, std::int32_t v) {
  return attr(o, n, H5T_NATIVE_INT32, H5T_STD_I32LE, &v);
}
bool attr_str(hid_t o, const char* n, const std::string& v) {
  h5::Id t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), v.empty() ? 1 : v.size());
  H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
  const std::string padded = v.empty() ? std::string(1, '\0') : v;
  return attr(o, n, t.get(), t.get(), padded.data());
}

/// One group of extendible datasets, one per column.
struct Table {
  std::span<const Column> columns;
  h5::Id group;
  std::vector<h5::Id> sets;
  std::vector<h5::Id> memory_types;
  hsize_t rows = 0;
  std::vector<unsigned char> scratch;

  static int rank(const Column& c) {
    if (c.type == ColumnType::kChar || c.dim1 == 0) return 1;
    return c.dim2 == 0 ? 2 : 3;
  }
  static std::array<hsize_t, 3> shape(const Column& c, hsize_t rows) {
    return {rows, static_cast<hsize_t>(c.dim1), static_cast<hsize_t>(c.dim2)};
  }

  bool create(hid_t file, const char* name, std::span<const Column> cols,
              const RecorderParams& params, std::string* error) {
    columns = cols;
    group = h5::Id(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!group) {
      *error = std::string("cannot create group /") + name + ": " + h5::error_text();
      return false;
    }
    for (const Column& c : cols) {
      const int r = rank(c);
      std::array<hsize_t, 3> dims = shape(c, 0);
      std::array<hsize_t, 3> max = shape(c, H5S_UNLIMITED);
      // Chunks of ~64 KiB, at most chunk_rows rows: small throws stay small files.
      const std::size_t rb = log_schema::row_bytes(c);
      std::array<hsize_t, 3> chunk =
          shape(c, static_cast<hsize_t>(std::clamp<std::size_t>(
                       65536 / rb, 1, static_cast<std::size_t>(params.chunk_rows))));
      h5::Id space(H5Screate_simple(r, dims.data(), max.data()), H5Sclose);
      h5::Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
      H5Pset_chunk(dcpl.get(), r, chunk.data());
      if (params.compression > 0) {
        H5Pset_shuffle(dcpl.get());
        H5Pset_deflate(dcpl.get(), static_cast<unsigned>(params.compression));
      }
      H5Pset_fletcher32(dcpl.get());  // the reader refuses chunks whose checksum fails
      h5::Id ftype = h5::file_type(c);
      h5::Id ds(H5Dcreate2(group.get(), c.name, ftype.get(), space.get(), H5P_DEFAULT, dcpl.get(),
                           H5P_DEFAULT),
                H5Dclose);
      if (!ds || !attr_str(ds.get(), "unit", c.unit) ||
          !attr_str(ds.get(), "description", c.description)) {
        *error =
            std::string("cannot create dataset /") + name + "/" + c.name + ": " + h5::error_text();
        return false;
      }
      sets.push_back(std::move(ds));
      memory_types.push_back(h5::memory_type(c));
    }
    return true;
  }

  bool append(const void* data, std::size_t n, std::size_t stride, std::string* error) {
    if (n == 0) return true;
    errno = 0;
    const auto* base = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const Column& c = columns[i];
      const std::size_t rb = log_schema::row_bytes(c);
      scratch.resize(rb * n);
      for (std::size_t k = 0; k < n; ++k) {
        std::memcpy(scratch.data() + k * rb, base + k * stride + c.offset, rb);
        if (c.type == ColumnType::kChar) scratch[k * rb + rb - 1] = 0;
      }
      const int r = rank(c);
      const std::array<hsize_t, 3> new_dims = shape(c, rows + n);
      const std::array<hsize_t, 3> start = {rows, 0, 0};
      const std::array<hsize_t, 3> count = shape(c, n);
      const hid_t ds = sets[i].get();
      bool ok = H5Dset_extent(ds, new_dims.data()) >= 0;
      if (ok) {
        h5::Id fspace(H5Dget_space(ds), H5Sclose);
        h5::Id mspace(H5Screate_simple(r, count.data(), nullptr), H5Sclose);
        ok = fspace && mspace &&
             H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                                 nullptr) >= 0 &&
             H5Dwrite(ds, memory_types[i].get(), mspace.get(), fspace.get(), H5P_DEFAULT,
                      scratch.data()) >= 0;
      }
      if (!ok) {
        const int e = errno;
        *error = "write of dataset " + std::string(c.name) + " failed: " +
                 (e != 0 ? std::string(std::strerror(e)) : std::string("HDF5 error")) +
                 h5::error_suffix();
        return false;
      }
    }
    rows += n;
    return true;
  }

  void close() {
    sets.clear();
    memory_types.clear();
    group.reset();
  }
};

}  // namespace

void ThrowTimings::add(const EventSample& e, double start_time) {
  const double t = e.time - start_time;
  switch (static_cast<EventKind>(e.kind)) {
    case EventKind::kThrowDetected:
      if (!has_detected) detected = t;
      has_detected = true;
      break;
    case EventKind::kFirstValidPrediction:
      if (!has_first_valid) first_valid = t;
      has_first_valid = true;
      break;
    case EventKind::kBoardSettled:
      if (!has_settled) settled = t;
      has_settled = true;
      break;
    case EventKind::kImpact:
      if (!has_impact) impact = t;
      has_impact = true;
      break;
    default:
      break;
  }
}

std::string session_index_header() {
  return "index,file,wall_time_ns,start_time_s,target,thrower_profile,seed,has_outcome,"
         "has_impact,area,hit,miss_distance_m,impact_x_m,impact_y_m,impact_s,release_s,"
         "detected_s,first_valid_prediction_s,board_settled_s,impact_event_s,cycles,frames,"
         "events,dropped";
}

struct ThrowFileWriter::Impl {
  h5::Id file;
  Table cycles, frames, events;
};

ThrowFileWriter::ThrowFileWriter() : impl_(std::make_unique<Impl>()) {}
ThrowFileWriter::~ThrowFileWriter() { abandon(); }

bool ThrowFileWriter::open(const std::filesystem::path& path, const RecorderParams& params,
                           const ThrowHeader& h, const RecorderContext& context,
                           std::string* error) {
  path_ = path;
  auto fail = [&](const std::string& what) {
    const int e = errno;
    *error = path.string() + ": " + what + ": " + h5::error_text();
    abandon();
    errno = e;
    return false;
  };
  errno = 0;
  h5::Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // v2 superblock and object headers: HDF5 checksums all metadata (corruption is detected).
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  impl_->file = h5::Id(H5Fcreate(path.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl.get()), H5Fclose);
  if (!impl_->file) return fail("cannot create");
  const hid_t f = impl_->file.get();
  const std::string profile(h.thrower_profile.data(),
                            strnlen(h.thrower_profile.data(), h.thrower_profile.size()));
  const bool ok = attr_i32(f, "schema_version", kLogSchemaVersion) &&
                  attr_str(f, "software_version", context.software_version) &&
                  attr_u64(f, "throw_index", h.index) && attr_f64(f, "start_time", h.start_time) &&
                  attr_i64(f, "wall_time_ns", h.wall_time_ns) &&
                  attr_str(f, "target", model::to_string(h.target)) &&
                  attr_i32(f, "target_ring", static_cast<std::int32_t>(h.target.ring)) &&
                  attr_i32(f, "target_number", h.target.number) &&
                  attr_str(f, "thrower_profile", profile) && attr_u64(f, "seed", h.seed) &&
                  attr_i32(f, "simulated", h.simulated) && attr_i32(f, "complete", 0);
  if (!ok) return fail("cannot write the header attributes");
  {
    h5::Id g(H5Gcreate2(f, "config", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g) return fail("cannot create /config");
    for (const auto& [name, text] : context.config) {
      h5::Id t(H5Tcopy(H5T_C_S1), H5Tclose);
      H5Tset_size(t.get(), text.empty() ? 1 : text.size());
      H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
      // One string in a chunked 1-element dataset: chunks carry a Fletcher-32 checksum.
      const hsize_t one = 1;
      h5::Id space(H5Screate_simple(1, &one, nullptr), H5Sclose);
      h5::Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
      H5Pset_chunk(dcpl.get(), 1, &one);
      H5Pset_fletcher32(dcpl.get());
      h5::Id ds(H5Dcreate2(g.get(), name.c_str(), t.get(), space.get(), H5P_DEFAULT, dcpl.get(),
                           H5P_DEFAULT),
                H5Dclose);
      const std::string padded = text.empty() ? std::string(1, '\0') : text;
      if (!ds || H5Dwrite(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, padded.data()) < 0) {
        return fail("cannot write /config/" + name);
      }
    }
  }
  std::string e;
  if (!impl_->cycles.create(f, "cycles", log_schema::cycle_columns(), params, &e) ||
      !impl_->frames.create(f, "frames", log_schema::frame_columns(), params, &e) ||
      !impl_->events.create(f, "events", log_schema::event_columns(), params, &e)) {
    return fail(e);
  }
  return true;
}

bool ThrowFileWriter::append_cycles(std::span<const CycleSample> rows, std::string* error) {
  std::string e;
  if (impl_->cycles.append(rows.data(), rows.size(), sizeof(CycleSample), &e)) return true;
  *error = path_.string() + ": /cycles: " + e;
  return false;
}
bool ThrowFileWriter::append_frames(std::span<const FrameSample> rows, std::string* error) {
  std::string e;
  if (impl_->frames.append(rows.data(), rows.size(), sizeof(FrameSample), &e)) return true;
  *error = path_.string() + ": /frames: " + e;
  return false;
}
bool ThrowFileWriter::append_events(std::span<const EventSample> rows, std::string* error) {
  std::string e;
  if (impl_->events.append(rows.data(), rows.size(), sizeof(EventSample), &e)) return true;
  *error = path_.string() + ": /events: " + e;
  return false;
}

std::uint64_t ThrowFileWriter::cycle_rows() const { return impl_->cycles.rows; }
std::uint64_t ThrowFileWriter::frame_rows() const { return impl_->frames.rows; }
std::uint64_t ThrowFileWriter::event_rows() const { return impl_->events.rows; }

bool ThrowFileWriter::close(const ThrowOutcome* o, const ThrowStart* start, const ThrowDrops& d,
                            std::string* error) {
  const hid_t f = impl_->file.get();
  bool ok = attr_u64(f, "cycles_dropped", d.cycles) && attr_u64(f, "frames_dropped", d.frames) &&
            attr_u64(f, "events_dropped", d.events) &&
            attr_i32(f, "has_outcome", o != nullptr ? 1 : 0);
  if (ok && o != nullptr) {
    h5::Id g(H5Gcreate2(f, "outcome", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    ok = g && attr_f64(g.get(), "end_time", o->end_time) &&
         attr_i32(g.get(), "has_impact", o->has_impact) && attr_i32(g.get(), "truth", o->truth) &&
         attr_str(g.get(), "area", model::to_string(o->area)) &&
         attr_i32(g.get(), "area_ring", static_cast<std::int32_t>(o->area.ring)) &&
         attr_i32(g.get(), "area_number", o->area.number) &&
         attr_f64(g.get(), "miss_distance", o->miss_distance) &&
         attr(g.get(), "impact_board", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, o->impact_board.data(),
              2) &&
         attr_f64(g.get(), "impact_time", o->impact_time) &&
         attr_f64(g.get(), "release_time", o->release_time);
  }
  if (ok && start != nullptr) {
    const hsize_t n = std::min<hsize_t>(start->stuck_darts, kLogMaxStuckDarts);
    h5::Id g(H5Gcreate2(f, "start", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    ok = g && attr_i32(g.get(), "turn", start->turn) &&
         attr_i32(g.get(), "stuck_darts", static_cast<std::int32_t>(n));
    if (ok && n > 0) {
      std::array<double, 9 * kLogMaxStuckDarts> markers{};
      std::array<double, kLogMaxStuckDarts> seen{};
      std::array<std::int32_t, kLogMaxStuckDarts> sightings{};
      for (std::size_t i = 0; i < n; ++i) {
        std::copy(start->stuck[i].markers.begin(), start->stuck[i].markers.end(),
                  markers.begin() + static_cast<std::ptrdiff_t>(9 * i));
        seen[i] = start->stuck[i].last_seen;
        sightings[i] = start->stuck[i].sightings;
      }
      ok = attr(g.get(), "stuck_markers", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, markers.data(),
                9 * n) &&
           attr(g.get(), "stuck_last_seen", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, seen.data(), n) &&
           attr(g.get(), "stuck_sightings", H5T_NATIVE_INT32, H5T_STD_I32LE, sightings.data(), n);
    }
  }
  if (ok) {
    const std::int32_t one = 1;
    h5::Id a(H5Aopen(f, "complete", H5P_DEFAULT), H5Aclose);
    ok = a && H5Awrite(a.get(), H5T_NATIVE_INT32, &one) >= 0;
  }
  impl_->cycles.close();
  impl_->frames.close();
  impl_->events.close();
  errno = 0;
  if (ok) ok = H5Fflush(f, H5F_SCOPE_LOCAL) >= 0;
  const int e = errno;
  const bool closed = impl_->file.reset();
  if (!ok || !closed) {
    *error = path_.string() + ": closing failed: " +
             (e != 0 ? std::string(std::strerror(e)) : std::string("HDF5 error")) +
             h5::error_suffix();
    return false;
  }
  return true;
}

void ThrowFileWriter::abandon() {
  if (!impl_) return;
  impl_->cycles.close();
  impl_->frames.close();
  impl_->events.close();
  impl_->file.reset();
  H5Eclear2(H5E_DEFAULT);
}

void write_throw_log(const std::filesystem::path& path, const ThrowLog& log,
                     const RecorderParams& params) {
  h5::silence_errors();
  ThrowFileWriter w;
  std::string error;
  RecorderContext ctx{log.config, log.software_version};
  const ThrowDrops drops{log.cycles_dropped, log.frames_dropped, log.events_dropped};
  if (!w.open(path, params, log.header, ctx, &error) || !w.append_cycles(log.cycles, &error) ||
      !w.append_frames(log.frames, &error) || !w.append_events(log.events, &error) ||
      !w.close(log.has_outcome ? &log.outcome : nullptr, log.has_start ? &log.start : nullptr,
               drops, &error)) {
    throw LogError(error);
  }
}

}  // namespace dartcatch::io

// read_throw_log(): the whole file into vectors, checked against the schema (offline).

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <span>

#include "io/log/hdf5_util.hpp"
#include "io/log/log_schema.hpp"
#include "io/log/throw_log.hpp"

namespace dartcatch::io {
namespace {

using log_schema::Column;
using log_schema::ColumnType;

/// Most chunks per dataset whose stored size is checked (a 13-minute log has a few thousand).
constexpr std::uint64_t kMaxLogChunks = std::uint64_t{1} << 20;

class Reader {
 public:
  /// `image`: the file's bytes in memory (read through HDF5's core driver), else read `path`.
  Reader(std::filesystem::path p, std::span<const std::byte> image = {}, bool from_image = false)
      : path_(std::move(p)), image_(image), from_image_(from_image) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw LogError(path_.string() + ": " + what + h5::error_suffix());
  }

  h5::Id open_attr(hid_t obj, const char* name, const char* where) const {
    h5::Id a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    if (!a) fail(std::string("missing attribute ") + where + name);
    return a;
  }
  /// Elements of an attribute's dataspace (a crafted one may hold many: H5Aread would write
  /// them all into the one value it is given).
  void expect_points(hid_t attr, hssize_t n, const char* name, const char* where) const {
    h5::Id s(H5Aget_space(attr), H5Sclose);
    const hssize_t got = s ? H5Sget_simple_extent_npoints(s.get()) : -1;
    if (got != n) {
      fail(std::string("attribute ") + where + name + " holds " + std::to_string(got) +
           " values, expected " + std::to_string(n));
    }
  }
  template <class T>
  T number(hid_t obj, const char* name, hid_t mem, const char* where = "/") const {
    h5::Id a = open_attr(obj, name, where);
    expect_points(a.get(), 1, name, where);
    h5::Id t(H5Aget_type(a.get()), H5Tclose);
    const H5T_class_t cls = t ? H5Tget_class(t.get()) : H5T_NO_CLASS;
    if (cls != H5T_INTEGER && cls != H5T_FLOAT) {
      fail(std::string("attribute ") + where + name + " is not a number");
    }
    T v{};
    if (H5Aread(a.get(), mem, &v) < 0) fail(std::string("cannot read attribute ") + where + name);
    return v;
  }
  double f64(hid_t o, const char* n, const char* w = "/") const {
    return number<double>(o, n, H5T_NATIVE_DOUBLE, w);
  }
  std::int64_t i64(hid_t o, const char* n, const char* w = "/") const {
    return number<std::int64_t>(o, n, H5T_NATIVE_INT64, w);
  }
  std::uint64_t u64(hid_t o, const char* n, const char* w = "/") const {
    return number<std::uint64_t>(o, n, H5T_NATIVE_UINT64, w);
  }
  std::int32_t i32(hid_t o, const char* n, const char* w = "/") const {
    return number<std::int32_t>(o, n, H5T_NATIVE_INT32, w);
  }
  std::string text(hid_t o, const char* n, const char* w = "/") const {
    h5::Id a = open_attr(o, n, w);
    expect_points(a.get(), 1, n, w);
    h5::Id t(H5Aget_type(a.get()), H5Tclose);
    if (H5Tget_class(t.get()) != H5T_STRING || H5Tis_variable_str(t.get()) > 0) {
      fail(std::string("attribute ") + w + n + " is not a fixed-length string");
    }
    const std::size_t size = H5Tget_size(t.get());
    if (size == 0 || size > kMaxLogAttributeText) {
      fail(std::string("attribute ") + w + n + " is a string of " + std::to_string(size) +
           " bytes (limit " + std::to_string(kMaxLogAttributeText) + ")");
    }
    std::string s(size, '\0');
    if (H5Aread(a.get(), t.get(), s.data()) < 0) fail(std::string("cannot read ") + w + n);
    s.resize(strnlen(s.data(), s.size()));
    return s;
  }

  /// Refuses a dataset that claims more data than its file storage can hold (each chunk is
  /// compressed at most kMaxLogCompressionRatio : 1) or than the reader's hard limit, and chunks
  /// larger than kMaxLogChunkBytes (HDF5 allocates a whole chunk to read it). Checked before
  /// anything is allocated.
  void check_storage(hid_t ds, const std::string& name, std::uint64_t logical_bytes,
                     std::size_t element_bytes) const {
    if (logical_bytes > kMaxLogSampleBytes) {
      fail("dataset " + name + " claims " + std::to_string(logical_bytes) + " bytes (limit " +
           std::to_string(kMaxLogSampleBytes) + ")");
    }
    const std::uint64_t stored = H5Dget_storage_size(ds);
    if (logical_bytes > 0 && logical_bytes / kMaxLogCompressionRatio > stored) {
      fail("dataset " + name + " claims " + std::to_string(logical_bytes) + " bytes but stores " +
           std::to_string(stored) + " (more than " + std::to_string(kMaxLogCompressionRatio) +
           ":1)");
    }
    h5::Id dcpl(H5Dget_create_plist(ds), H5Pclose);
    if (dcpl && H5Pget_layout(dcpl.get()) == H5D_CHUNKED) {
      std::array<hsize_t, H5S_MAX_RANK> chunk{};
      const int r = H5Pget_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
      std::uint64_t bytes = element_bytes;
      for (int i = 0; i < r; ++i) {
        if (chunk[static_cast<std::size_t>(i)] == 0 ||
            bytes > kMaxLogChunkBytes / chunk[static_cast<std::size_t>(i)]) {
          fail("dataset " + name + " has chunks larger than " + std::to_string(kMaxLogChunkBytes) +
               " bytes");
        }
        bytes *= chunk[static_cast<std::size_t>(i)];
      }
      if (r < 0) fail("dataset " + name + ": cannot read its chunk layout");
      check_chunks(ds, name, std::span(chunk.data(), static_cast<std::size_t>(r)), bytes);
    }
  }

  /// The stored size of every allocated chunk: HDF5 1.10's Fletcher-32 filter reads
  /// `size − 4` bytes of a chunk of fewer than 4 (an unsigned underflow: out-of-bounds read,
  /// found by the fuzzer), and no chunk may be far larger than its data. At most
  /// kMaxLogChunks chunk positions per dataset are looked up (each in O(log n)).
  void check_chunks(hid_t ds, const std::string& name, std::span<const hsize_t> chunk,
                    std::uint64_t chunk_bytes) const {
    h5::Id space(H5Dget_space(ds), H5Sclose);
    std::array<hsize_t, H5S_MAX_RANK> dims{};
    const int rank = H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    if (rank < 0 || static_cast<std::size_t>(rank) != chunk.size()) {
      fail("dataset " + name + ": its chunks do not match its rank");
    }
    std::array<hsize_t, H5S_MAX_RANK> grid{};  // chunks along each dimension
    std::uint64_t positions = 1;
    for (int i = 0; i < rank; ++i) {
      const auto k = static_cast<std::size_t>(i);
      grid[k] = (dims[k] + chunk[k] - 1) / chunk[k];
      if (grid[k] == 0) return;  // empty
      if (grid[k] > kMaxLogChunks || positions > kMaxLogChunks / grid[k]) {
        fail("dataset " + name + " has more than " + std::to_string(kMaxLogChunks) + " chunks");
      }
      positions *= grid[k];
    }
    const std::uint64_t max_stored = chunk_bytes + chunk_bytes / 64 + 1024;  // deflate's worst
    std::array<hsize_t, H5S_MAX_RANK> index{}, offset{};
    for (std::uint64_t n = 0; n < positions; ++n) {
      std::uint64_t rest = n;
      for (int i = rank - 1; i >= 0; --i) {
        const auto k = static_cast<std::size_t>(i);
        index[k] = rest % grid[k];
        rest /= grid[k];
        offset[k] = index[k] * chunk[k];
      }
      hsize_t stored = 0;
      // The writer fills every row it extends a dataset by: a chunk that is not allocated
      // (HDF5 would read it as the fill value, without a checksum) is a damaged chunk index.
      if (H5Dget_chunk_storage_size(ds, offset.data(), &stored) < 0) {
        H5Eclear2(H5E_DEFAULT);
        stored = 0;
      }
      if (stored < 4 || stored > max_stored) {
        fail("dataset " + name + " has a chunk of " + std::to_string(stored) +
             " stored bytes (corrupt chunk index)");
      }
    }
  }

  /// Opens /group/c, checks rank (before reading any extent), shape, element type and storage.
  h5::Id open_column(hid_t g, const char* group, const Column& c, hsize_t* rows) const {
    const std::string name = std::string("/") + group + "/" + c.name;
    h5::Id ds(H5Dopen2(g, c.name, H5P_DEFAULT), H5Dclose);
    if (!ds) fail("missing dataset " + name);
    h5::Id space(H5Dget_space(ds.get()), H5Sclose);
    if (!space) fail("dataset " + name + ": cannot read its dataspace");
    const int want_rank = (c.type == ColumnType::kChar || c.dim1 == 0) ? 1 : (c.dim2 == 0 ? 2 : 3);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank != want_rank) {
      fail("dataset " + name + " has rank " + std::to_string(rank) + ", expected " +
           std::to_string(want_rank));
    }
    std::array<hsize_t, 3> dims{0, 0, 0};  // rank ≤ 3 checked above
    if (H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) != rank) {
      fail("dataset " + name + ": cannot read its extent");
    }
    if ((want_rank >= 2 && dims[1] != static_cast<hsize_t>(c.dim1)) ||
        (want_rank == 3 && dims[2] != static_cast<hsize_t>(c.dim2))) {
      fail("dataset " + name + " has the wrong shape");
    }
    h5::Id ftype(H5Dget_type(ds.get()), H5Tclose);
    const H5T_class_t cls = ftype ? H5Tget_class(ftype.get()) : H5T_NO_CLASS;
    const bool type_ok =
        c.type == ColumnType::kChar
            ? (cls == H5T_STRING && H5Tis_variable_str(ftype.get()) == 0 &&
               H5Tget_size(ftype.get()) == static_cast<std::size_t>(c.dim1))
            : ((c.type == ColumnType::kF64 ? cls == H5T_FLOAT : cls == H5T_INTEGER) &&
               H5Tget_size(ftype.get()) == log_schema::element_size(c.type));
    if (!type_ok) fail("dataset " + name + " has the wrong element type");
    const std::size_t rb = log_schema::row_bytes(c);
    if (dims[0] > kMaxLogSampleBytes / rb) {
      fail("dataset " + name + " claims " + std::to_string(dims[0]) + " rows (limit " +
           std::to_string(kMaxLogSampleBytes) + " bytes)");
    }
    const std::size_t element_bytes = rb / static_cast<std::size_t>(log_schema::elements(c));
    check_storage(ds.get(), name, dims[0] * rb, element_bytes);
    *rows = dims[0];
    return ds;
  }

  /// Reads every column of `group` into `rows` samples; checks shapes, types and row counts of
  /// all columns first, then allocates (within the budget left of kMaxLogSampleBytes).
  /// An optional column (Column::optional) a log from before it lacks is left zero; returns
  /// how many were absent.
  template <class S>
  int table(hid_t file, const char* group, std::span<const Column> cols, std::vector<S>& out) {
    h5::Id g(H5Gopen2(file, group, H5P_DEFAULT), H5Gclose);
    if (!g) fail(std::string("missing group /") + group);
    auto absent = [&g](const Column& c) {
      return c.optional && H5Lexists(g.get(), c.name, H5P_DEFAULT) <= 0;
    };
    int absent_columns = 0;
    hsize_t rows = 0;
    for (std::size_t i = 0; i < cols.size(); ++i) {
      if (absent(cols[i])) {
        ++absent_columns;
        continue;
      }
      hsize_t n = 0;
      (void)open_column(g.get(), group, cols[i], &n);
      if (i == 0) {
        rows = n;
      } else if (n != rows) {
        fail("dataset /" + std::string(group) + "/" + cols[i].name + " has " + std::to_string(n) +
             " rows, /" + group + "/" + cols[0].name + " has " + std::to_string(rows));
      }
    }
    if (absent_columns > 0) {
      // An absent optional column only in a group that has nothing else: a damaged name is not
      // taken for a log from before the column.
      H5G_info_t info{};
      if (H5Gget_info(g.get(), &info) < 0 ||
          info.nlinks != cols.size() - static_cast<std::size_t>(absent_columns)) {
        fail("/" + std::string(group) + " has a dataset this version does not know");
      }
    }
    if (rows > (kMaxLogSampleBytes - budget_used_) / sizeof(S)) {
      fail("/" + std::string(group) + ": " + std::to_string(rows) + " rows exceed the limit of " +
           std::to_string(kMaxLogSampleBytes) + " bytes of samples per file");
    }
    budget_used_ += rows * sizeof(S);
    out.assign(static_cast<std::size_t>(rows), S{});
    if (rows == 0) return absent_columns;
    std::vector<unsigned char> buf;
    for (const Column& c : cols) {
      if (absent(c)) continue;
      const std::string name = std::string("/") + group + "/" + c.name;
      hsize_t n = 0;
      h5::Id ds = open_column(g.get(), group, c, &n);
      const std::size_t rb = log_schema::row_bytes(c);
      buf.assign(rb * static_cast<std::size_t>(rows), 0);
      h5::Id mtype = h5::memory_type(c);
      if (H5Dread(ds.get(), mtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) {
        fail("cannot read dataset " + name + " (truncated or corrupt: checksum)");
      }
      for (std::size_t k = 0; k < static_cast<std::size_t>(rows); ++k) {
        auto* dst = reinterpret_cast<unsigned char*>(&out[k]) + c.offset;
        std::memcpy(dst, buf.data() + k * rb, rb);
        if (c.type == ColumnType::kChar) dst[rb - 1] = 0;
      }
    }
    return absent_columns;
  }

  h5::Id open_file() const {
    h5::Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
    if (from_image_) {
      // The core driver over a copy of the bytes (HDF5 owns it); nothing is written back.
      if (H5Pset_fapl_core(fapl.get(), 1 << 16, 0) < 0 ||
          H5Pset_file_image(fapl.get(), const_cast<std::byte*>(image_.data()), image_.size()) < 0) {
        fail("cannot set up the in-memory file");
      }
    } else {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path_, ec)) fail("no such file");
      const htri_t is = H5Fis_hdf5(path_.c_str());
      if (is <= 0) fail("not an HDF5 file (wrong signature or truncated)");
    }
    // An image is opened under a name that cannot exist on disk (the core driver refuses an
    // image whose name is an existing file) and is unique (HDF5 shares an open file by name).
    static std::atomic<std::uint64_t> images{0};
    const std::string name =
        from_image_ ? "/dev/null/dartcatch_log_image_" + std::to_string(images.fetch_add(1))
                    : path_.string();
    h5::Id file(H5Fopen(name.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
    if (!file) {
      fail(from_image_ ? "not an HDF5 file, or truncated or corrupt"
                       : "cannot open (truncated or corrupt)");
    }
    return file;
  }

  /// `/start` (ThrowStart): the counts in range, every value finite.
  void read_start(hid_t f, ThrowLog& log) const {
    h5::Id g(H5Gopen2(f, "start", H5P_DEFAULT), H5Gclose);
    if (!g) fail("/start is not a group");
    const char* w = "/start/";
    ThrowStart& s = log.start;
    const std::int32_t turn = i32(g.get(), "turn", w);
    const std::int32_t n = i32(g.get(), "stuck_darts", w);
    if ((turn != 0 && turn != 1) || n < 0 || n > kLogMaxStuckDarts) {
      fail("/start: turn " + std::to_string(turn) + ", stuck_darts " + std::to_string(n) +
           " (0 or 1, and 0 … " + std::to_string(kLogMaxStuckDarts) + ")");
    }
    s.turn = static_cast<std::uint8_t>(turn);
    s.stuck_darts = static_cast<std::uint8_t>(n);
    if (n > 0) {
      std::array<double, 9 * kLogMaxStuckDarts> markers{};
      std::array<double, kLogMaxStuckDarts> seen{};
      std::array<std::int32_t, kLogMaxStuckDarts> sightings{};
      const auto read = [&](const char* name, hssize_t count, hid_t mem, void* into) {
        h5::Id a = open_attr(g.get(), name, w);
        expect_points(a.get(), count, name, w);
        if (H5Aread(a.get(), mem, into) < 0) fail(std::string("cannot read ") + w + name);
      };
      read("stuck_markers", 9 * n, H5T_NATIVE_DOUBLE, markers.data());
      read("stuck_last_seen", n, H5T_NATIVE_DOUBLE, seen.data());
      read("stuck_sightings", n, H5T_NATIVE_INT32, sightings.data());
      for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
        LoggedStuckDart& d = s.stuck[i];
        std::copy_n(markers.begin() + static_cast<std::ptrdiff_t>(9 * i), 9, d.markers.begin());
        d.last_seen = seen[i];
        d.sightings = sightings[i];
        const bool finite =
            std::isfinite(d.last_seen) && std::all_of(d.markers.begin(), d.markers.end(),
                                                      [](double v) { return std::isfinite(v); });
        if (!finite || d.sightings < 1) {
          fail("/start: stuck dart " + std::to_string(i) +
               " has a value that is not finite or no sighting");
        }
      }
    }
    log.has_start = true;
  }

  ThrowLog read() {
    h5::silence_errors();
    h5::Id file = open_file();
    const hid_t f = file.get();
    ThrowLog log;
    log.path = path_;
    log.schema_version = i32(f, "schema_version");
    if (log.schema_version != kLogSchemaVersion) {
      fail("schema version " + std::to_string(log.schema_version) + ", this build reads " +
           std::to_string(kLogSchemaVersion));
    }
    if (i32(f, "complete") != 1) fail("incomplete (the writer did not close it)");
    log.software_version = text(f, "software_version");
    ThrowHeader& h = log.header;
    h.index = static_cast<std::uint32_t>(u64(f, "throw_index"));
    h.start_time = f64(f, "start_time");
    h.wall_time_ns = i64(f, "wall_time_ns");
    log.target_name = text(f, "target");
    const auto target = model::parse_target(log.target_name);
    if (target) {
      h.target = *target;
    } else {
      h.target.ring = static_cast<model::Ring>(i32(f, "target_ring"));
      h.target.number = i32(f, "target_number");
    }
    log.thrower_profile = text(f, "thrower_profile");
    std::strncpy(h.thrower_profile.data(), log.thrower_profile.c_str(),
                 h.thrower_profile.size() - 1);
    h.seed = u64(f, "seed");
    h.simulated = static_cast<std::uint8_t>(i32(f, "simulated"));
    log.cycles_dropped = u64(f, "cycles_dropped");
    log.frames_dropped = u64(f, "frames_dropped");
    log.events_dropped = u64(f, "events_dropped");
    log.has_outcome = i32(f, "has_outcome") != 0;
    if (log.has_outcome) {
      h5::Id g(H5Gopen2(f, "outcome", H5P_DEFAULT), H5Gclose);
      if (!g) fail("missing group /outcome");
      ThrowOutcome& o = log.outcome;
      const char* w = "/outcome/";
      o.end_time = f64(g.get(), "end_time", w);
      o.has_impact = static_cast<std::uint8_t>(i32(g.get(), "has_impact", w));
      o.truth = static_cast<std::uint8_t>(i32(g.get(), "truth", w));
      log.area_name = text(g.get(), "area", w);
      o.area.ring = static_cast<model::Ring>(i32(g.get(), "area_ring", w));
      o.area.number = i32(g.get(), "area_number", w);
      o.miss_distance = f64(g.get(), "miss_distance", w);
      {
        h5::Id a = open_attr(g.get(), "impact_board", w);
        expect_points(a.get(), 2, "impact_board", w);
        if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, o.impact_board.data()) < 0) {
          fail("cannot read /outcome/impact_board");
        }
      }
      o.impact_time = f64(g.get(), "impact_time", w);
      o.release_time = f64(g.get(), "release_time", w);
    }
    // The tracker's start (optional: logs written before it existed have none).
    if (H5Lexists(f, "start", H5P_DEFAULT) > 0) read_start(f, log);
    {
      h5::Id g(H5Gopen2(f, "config", H5P_DEFAULT), H5Gclose);
      if (!g) fail("missing group /config");
      H5G_info_t info{};
      if (H5Gget_info(g.get(), &info) < 0) fail("cannot list /config");
      if (info.nlinks > kMaxLogConfigFiles) {
        fail("/config holds " + std::to_string(info.nlinks) + " entries (limit " +
             std::to_string(kMaxLogConfigFiles) + ")");
      }
      for (hsize_t i = 0; i < info.nlinks; ++i) {
        char name[256];
        const ssize_t n = H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name,
                                             sizeof name, H5P_DEFAULT);
        if (n <= 0 || n >= static_cast<ssize_t>(sizeof name)) fail("bad entry in /config");
        h5::Id ds(H5Dopen2(g.get(), name, H5P_DEFAULT), H5Dclose);
        if (!ds) fail(std::string("cannot open /config/") + name);
        h5::Id t(H5Dget_type(ds.get()), H5Tclose);
        h5::Id sp(H5Dget_space(ds.get()), H5Sclose);
        if (H5Sget_simple_extent_npoints(sp.get()) != 1) {
          fail(std::string("/config/") + name + " is not one string");
        }
        if (H5Tget_class(t.get()) != H5T_STRING || H5Tis_variable_str(t.get()) > 0) {
          fail(std::string("/config/") + name + " is not a fixed-length string");
        }
        const std::size_t size = H5Tget_size(t.get());
        if (size == 0 || size > kMaxLogConfigText) {
          fail(std::string("/config/") + name + " is a string of " + std::to_string(size) +
               " bytes (limit " + std::to_string(kMaxLogConfigText) + ")");
        }
        check_storage(ds.get(), std::string("/config/") + name, size, size);
        std::string s(size, '\0');
        if (H5Dread(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()) < 0) {
          fail(std::string("cannot read /config/") + name);
        }
        s.resize(strnlen(s.data(), s.size()));
        log.config[name] = std::move(s);
      }
    }
    (void)table(f, "cycles", log_schema::cycle_columns(), log.cycles);
    // The optional frame columns so far: the request's board_prior and wait_phi, both or none.
    const int absent = table(f, "frames", log_schema::frame_columns(), log.frames);
    if (absent != 0 && absent != 2) fail("/frames has board_prior or wait_phi but not both");
    log.frames_have_request = absent == 0;
    (void)table(f, "events", log_schema::event_columns(), log.events);
    if (!file.reset()) fail("cannot close");
    return log;
  }

 private:
  std::filesystem::path path_;
  std::span<const std::byte> image_;
  bool from_image_ = false;
  std::uint64_t budget_used_ = 0;  ///< bytes of samples allocated so far (kMaxLogSampleBytes)
};

}  // namespace

ThrowLog read_throw_log(const std::filesystem::path& path) { return Reader(path).read(); }

ThrowLog read_throw_log_image(std::span<const std::byte> bytes, const std::string& name) {
  if (bytes.empty()) throw LogError(name + ": not an HDF5 file (empty)");
  return Reader(name, bytes, true).read();
}

}  // namespace dartcatch::io

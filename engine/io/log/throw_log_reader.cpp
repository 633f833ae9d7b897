// read_throw_log(): the whole file into vectors, checked against the schema (offline).

#include <array>
#include <cstring>
#include <mutex>

#include "io/log/hdf5_util.hpp"
#include "io/log/log_schema.hpp"
#include "io/log/throw_log.hpp"

namespace dartcatch::io {
namespace {

using log_schema::Column;
using log_schema::ColumnType;

class Reader {
 public:
  explicit Reader(std::filesystem::path p) : path_(std::move(p)) {}

  [[noreturn]] void fail(const std::string& what) const {
    std::string detail = h5::error_text();
    std::string msg = path_.string() + ": " + what;
    if (!detail.empty()) msg += " (HDF5: " + detail + ")";
    throw LogError(msg);
  }

  h5::Id open_attr(hid_t obj, const char* name, const char* where) const {
    h5::Id a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    if (!a) fail(std::string("missing attribute ") + where + name);
    return a;
  }
  template <class T>
  T number(hid_t obj, const char* name, hid_t mem, const char* where = "/") const {
    h5::Id a = open_attr(obj, name, where);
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
    h5::Id t(H5Aget_type(a.get()), H5Tclose);
    if (H5Tget_class(t.get()) != H5T_STRING || H5Tis_variable_str(t.get()) > 0) {
      fail(std::string("attribute ") + w + n + " is not a fixed-length string");
    }
    const std::size_t size = H5Tget_size(t.get());
    std::string s(size, '\0');
    if (H5Aread(a.get(), t.get(), s.data()) < 0) fail(std::string("cannot read ") + w + n);
    s.resize(strnlen(s.data(), s.size()));
    return s;
  }

  /// Reads every column of `group` into `rows` samples; checks shapes, types and row counts.
  template <class S>
  void table(hid_t file, const char* group, std::span<const Column> cols, std::vector<S>& out) {
    h5::Id g(H5Gopen2(file, group, H5P_DEFAULT), H5Gclose);
    if (!g) fail(std::string("missing group /") + group);
    bool first = true;
    hsize_t rows = 0;
    std::vector<unsigned char> buf;
    for (const Column& c : cols) {
      const std::string name = std::string("/") + group + "/" + c.name;
      h5::Id ds(H5Dopen2(g.get(), c.name, H5P_DEFAULT), H5Dclose);
      if (!ds) fail("missing dataset " + name);
      h5::Id space(H5Dget_space(ds.get()), H5Sclose);
      const int want_rank =
          (c.type == ColumnType::kChar || c.dim1 == 0) ? 1 : (c.dim2 == 0 ? 2 : 3);
      std::array<hsize_t, 3> dims{0, 0, 0};
      const int rank = H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
      if (rank != want_rank) {
        fail("dataset " + name + " has rank " + std::to_string(rank) + ", expected " +
             std::to_string(want_rank));
      }
      if ((want_rank >= 2 && dims[1] != static_cast<hsize_t>(c.dim1)) ||
          (want_rank == 3 && dims[2] != static_cast<hsize_t>(c.dim2))) {
        fail("dataset " + name + " has the wrong shape");
      }
      h5::Id ftype(H5Dget_type(ds.get()), H5Tclose);
      const H5T_class_t cls = H5Tget_class(ftype.get());
      const bool type_ok =
          c.type == ColumnType::kChar
              ? (cls == H5T_STRING && H5Tget_size(ftype.get()) == static_cast<std::size_t>(c.dim1))
              : ((c.type == ColumnType::kF64 ? cls == H5T_FLOAT : cls == H5T_INTEGER) &&
                 H5Tget_size(ftype.get()) == log_schema::element_size(c.type));
      if (!type_ok) fail("dataset " + name + " has the wrong element type");
      if (first) {
        rows = dims[0];
        out.assign(static_cast<std::size_t>(rows), S{});
        first = false;
      } else if (dims[0] != rows) {
        fail("dataset " + name + " has " + std::to_string(dims[0]) + " rows, /" + group + "/" +
             cols[0].name + " has " + std::to_string(rows));
      }
      if (rows == 0) continue;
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
  }

  ThrowLog read() {
    h5::silence_errors();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path_, ec)) fail("no such file");
    const htri_t is = H5Fis_hdf5(path_.c_str());
    if (is <= 0) fail("not an HDF5 file (wrong signature or truncated)");
    h5::Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
    h5::Id file(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
    if (!file) fail("cannot open (truncated or corrupt)");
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
        h5::Id s(H5Aget_space(a.get()), H5Sclose);
        if (H5Sget_simple_extent_npoints(s.get()) != 2)
          fail("/outcome/impact_board is not 2 values");
        if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, o.impact_board.data()) < 0) {
          fail("cannot read /outcome/impact_board");
        }
      }
      o.impact_time = f64(g.get(), "impact_time", w);
      o.release_time = f64(g.get(), "release_time", w);
    }
    {
      h5::Id g(H5Gopen2(f, "config", H5P_DEFAULT), H5Gclose);
      if (!g) fail("missing group /config");
      H5G_info_t info{};
      if (H5Gget_info(g.get(), &info) < 0) fail("cannot list /config");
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
        std::string s(H5Tget_size(t.get()), '\0');
        if (H5Dread(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()) < 0) {
          fail(std::string("cannot read /config/") + name);
        }
        s.resize(strnlen(s.data(), s.size()));
        log.config[name] = std::move(s);
      }
    }
    table(f, "cycles", log_schema::cycle_columns(), log.cycles);
    table(f, "frames", log_schema::frame_columns(), log.frames);
    table(f, "events", log_schema::event_columns(), log.events);
    if (!file.reset()) fail("cannot close");
    return log;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace

ThrowLog read_throw_log(const std::filesystem::path& path) { return Reader(path).read(); }

}  // namespace dartcatch::io

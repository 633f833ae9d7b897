#include "io/log/csv_export.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "io/log/log_schema.hpp"

namespace dartcatch::io {
namespace {

namespace fs = std::filesystem;
using log_schema::Column;
using log_schema::ColumnType;

void header(std::string& out, std::span<const Column> cols) {
  bool first = true;
  auto name = [&](const Column& c, int i, int j) {
    if (!first) out += ',';
    first = false;
    out += c.name;
    if (i >= 0) {
      out += '/';
      out += std::to_string(i);
    }
    if (j >= 0) {
      out += '/';
      out += std::to_string(j);
    }
  };
  for (const Column& c : cols) {
    if (c.type == ColumnType::kChar || c.dim1 == 0) {
      name(c, -1, -1);
    } else if (c.dim2 == 0) {
      for (int i = 0; i < c.dim1; ++i) name(c, i, -1);
    } else {
      for (int i = 0; i < c.dim1; ++i) {
        for (int j = 0; j < c.dim2; ++j) name(c, i, j);
      }
    }
  }
  out += '\n';
}

void value(std::string& out, ColumnType t, const unsigned char* p) {
  char b[40];
  switch (t) {
    case ColumnType::kF64: {
      double v;
      std::memcpy(&v, p, sizeof v);
      std::snprintf(b, sizeof b, "%.17g", v);  // round-trips exactly
      break;
    }
    case ColumnType::kI64: {
      std::int64_t v;
      std::memcpy(&v, p, sizeof v);
      std::snprintf(b, sizeof b, "%lld", static_cast<long long>(v));
      break;
    }
    case ColumnType::kI32: {
      std::int32_t v;
      std::memcpy(&v, p, sizeof v);
      std::snprintf(b, sizeof b, "%d", v);
      break;
    }
    case ColumnType::kU32: {
      std::uint32_t v;
      std::memcpy(&v, p, sizeof v);
      std::snprintf(b, sizeof b, "%u", v);
      break;
    }
    case ColumnType::kU16: {
      std::uint16_t v;
      std::memcpy(&v, p, sizeof v);
      std::snprintf(b, sizeof b, "%u", static_cast<unsigned>(v));
      break;
    }
    case ColumnType::kU8:
      std::snprintf(b, sizeof b, "%u", static_cast<unsigned>(*p));
      break;
    case ColumnType::kChar: {
      const std::string s(reinterpret_cast<const char*>(p),
                          strnlen(reinterpret_cast<const char*>(p), kEventTextSize));
      out += '"';
      for (const char c : s) {
        if (c == '"') out += '"';
        out += (c == '\n' || c == '\r') ? ' ' : c;
      }
      out += '"';
      return;
    }
  }
  out += b;
}

template <class S>
std::string table(const std::vector<S>& rows, std::span<const Column> cols) {
  std::string out;
  header(out, cols);
  for (const S& s : rows) {
    const auto* base = reinterpret_cast<const unsigned char*>(&s);
    bool first = true;
    for (const Column& c : cols) {
      const std::size_t es = log_schema::element_size(c.type);
      const int n = log_schema::elements(c);
      for (int k = 0; k < n; ++k) {
        if (!first) out += ',';
        first = false;
        value(out, c.type, base + c.offset + static_cast<std::size_t>(k) * es);
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace

std::vector<fs::path> export_csv(const ThrowLog& log, const fs::path& out_dir, bool overwrite) {
  const std::string stem = log.path.stem().string().empty() ? "throw" : log.path.stem().string();
  const std::vector<fs::path> files = {out_dir / (stem + "_cycles.csv"),
                                       out_dir / (stem + "_frames.csv"),
                                       out_dir / (stem + "_events.csv")};
  std::error_code ec;
  if (!overwrite) {
    for (const fs::path& f : files) {
      if (fs::exists(f, ec)) {
        throw LogError(f.string() + ": exists (use --force to overwrite); nothing written");
      }
    }
  }
  fs::create_directories(out_dir, ec);
  if (ec) throw LogError(out_dir.string() + ": cannot create the folder: " + ec.message());
  const std::string texts[3] = {table(log.cycles, log_schema::cycle_columns()),
                                table(log.frames, log_schema::frame_columns()),
                                table(log.events, log_schema::event_columns())};
  for (std::size_t i = 0; i < files.size(); ++i) {
    fs::path tmp = files[i];
    tmp += ".tmp";
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      out << texts[i];
      out.flush();
      if (!out) {
        fs::remove(tmp, ec);
        throw LogError(tmp.string() + ": write failed");
      }
    }
    fs::rename(tmp, files[i], ec);
    if (ec) throw LogError(files[i].string() + ": rename failed: " + ec.message());
  }
  return files;
}

}  // namespace dartcatch::io

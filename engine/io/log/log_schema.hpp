#pragma once
// The column tables of the throw log (docs/log-format.md): one HDF5 dataset per sample field,
// /<group>/<name> with shape (rows[, dim1[, dim2]]). The writer, the reader and the CSV export
// all walk these tables, so a field added to a sample type needs one line here. Internal to
// engine/io/log.

#include <cstddef>
#include <cstdint>
#include <span>

namespace dartcatch::io::log_schema {

enum class ColumnType : std::uint8_t { kF64, kI64, kI32, kU32, kU16, kU8, kChar };

struct Column {
  const char* name;    ///< dataset name inside the group
  ColumnType type;     ///< element type (kChar: a fixed-length string of dim1 bytes per row)
  std::size_t offset;  ///< offsetof the field in the sample struct
  int dim1;            ///< 0: scalar per row; else elements per row (kChar: string length)
  int dim2;            ///< 0: vector per row; else a dim1 × dim2 matrix per row (row-major)
  const char* unit;    ///< "m", "rad", "N", "1", "enum <Type>", …
  const char* description;
  /// A column added after logs were written without it: the reader leaves it zero there.
  bool optional = false;
};

[[nodiscard]] std::size_t element_size(ColumnType t);
/// Elements per row (1 for a scalar and for a string).
[[nodiscard]] int elements(const Column& c);
/// Bytes of one row of this column.
[[nodiscard]] std::size_t row_bytes(const Column& c);

[[nodiscard]] std::span<const Column> cycle_columns();
[[nodiscard]] std::span<const Column> frame_columns();
[[nodiscard]] std::span<const Column> event_columns();

}  // namespace dartcatch::io::log_schema

#include "io/log/hdf5_util.hpp"

namespace dartcatch::io::h5 {
namespace {

herr_t no_close(hid_t) { return 0; }  // predefined types are never closed

herr_t collect(unsigned n, const H5E_error2_t* e, void* data) {
  auto* out = static_cast<std::string*>(data);
  if (e->desc != nullptr && e->desc[0] != '\0') {
    if (!out->empty()) out->append("; ");
    out->append(e->desc);
  }
  return n >= 2 ? 1 : 0;  // the innermost three are the informative ones
}

}  // namespace

void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

std::string error_text() {
  std::string s;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect, &s);
  H5Eclear2(H5E_DEFAULT);
  return s;
}

std::string error_suffix() {
  const std::string s = error_text();
  return s.empty() ? s : " (HDF5: " + s + ")";
}

Id memory_type(const log_schema::Column& c) {
  using T = log_schema::ColumnType;
  switch (c.type) {
    case T::kF64:
      return {H5T_NATIVE_DOUBLE, no_close};
    case T::kI64:
      return {H5T_NATIVE_INT64, no_close};
    case T::kI32:
      return {H5T_NATIVE_INT32, no_close};
    case T::kU32:
      return {H5T_NATIVE_UINT32, no_close};
    case T::kU16:
      return {H5T_NATIVE_UINT16, no_close};
    case T::kU8:
      return {H5T_NATIVE_UINT8, no_close};
    case T::kChar: {
      Id t(H5Tcopy(H5T_C_S1), H5Tclose);
      H5Tset_size(t.get(), static_cast<std::size_t>(c.dim1));
      H5Tset_strpad(t.get(), H5T_STR_NULLTERM);
      return t;
    }
  }
  return {};
}

Id file_type(const log_schema::Column& c) {
  using T = log_schema::ColumnType;
  switch (c.type) {
    case T::kF64:
      return {H5T_IEEE_F64LE, no_close};
    case T::kI64:
      return {H5T_STD_I64LE, no_close};
    case T::kI32:
      return {H5T_STD_I32LE, no_close};
    case T::kU32:
      return {H5T_STD_U32LE, no_close};
    case T::kU16:
      return {H5T_STD_U16LE, no_close};
    case T::kU8:
      return {H5T_STD_U8LE, no_close};
    case T::kChar:
      return memory_type(c);
  }
  return {};
}

}  // namespace dartcatch::io::h5

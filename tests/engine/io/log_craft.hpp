#pragma once
// Crafting bad throw logs with the HDF5 C API (tests of untrusted files: the reader, its fuzz
// corpus, the replay browser). Test code: failures are reported through gtest-free return codes
// so that the Qt tests can use it too.

#include <hdf5.h>

#include <filesystem>
#include <vector>

namespace dartcatch::test_log {

/// Replaces dataset `name` of `file` by a chunked, deflated one of `type` with extent `dims`
/// (unlimited maxdims) and chunk `chunk`; the first `written_rows` rows are written as zeros
/// (the rest is never stored). Returns false if HDF5 refused a step.
inline bool replace_dataset(const std::filesystem::path& file, const char* name, hid_t type,
                            const std::vector<hsize_t>& dims, const std::vector<hsize_t>& chunk,
                            hsize_t written_rows = 0) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return false;
  bool ok = H5Ldelete(f, name, H5P_DEFAULT) >= 0;
  const std::vector<hsize_t> maxdims(dims.size(), H5S_UNLIMITED);
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data());
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  ok = ok && H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()) >= 0;
  H5Pset_deflate(dcpl, 9);
  const hid_t ds = ok ? H5Dcreate2(f, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT) : -1;
  ok = ok && ds >= 0;
  if (ok && written_rows > 0) {
    hsize_t elements = written_rows;
    for (std::size_t i = 1; i < dims.size(); ++i) elements *= dims[i];
    std::vector<unsigned char> zeros(elements * H5Tget_size(type), 0);
    const hid_t mspace = H5Screate_simple(1, &elements, nullptr);
    const hid_t fspace = H5Dget_space(ds);
    std::vector<hsize_t> start(dims.size(), 0), count = dims;
    count[0] = written_rows;
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
    ok = H5Dwrite(ds, type, mspace, fspace, H5P_DEFAULT, zeros.data()) >= 0;
    H5Sclose(fspace);
    H5Sclose(mspace);
  }
  if (ds >= 0) H5Dclose(ds);
  H5Pclose(dcpl);
  H5Sclose(space);
  return H5Fclose(f) >= 0 && ok;
}

/// Replaces root attribute `name` of `file` by one of `type` holding `count` values (0: a
/// scalar) read from `data` as `mem_type`. Returns false if HDF5 refused a step.
inline bool replace_attribute(const std::filesystem::path& file, const char* name, hid_t type,
                              hsize_t count, hid_t mem_type, const void* data) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return false;
  bool ok = H5Adelete(f, name) >= 0;
  const hid_t space = count == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr);
  const hid_t a = ok ? H5Acreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT) : -1;
  ok = ok && a >= 0 && H5Awrite(a, mem_type, data) >= 0;
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  return H5Fclose(f) >= 0 && ok;
}

/// A fixed-length string type of `size` bytes (the caller closes it).
inline hid_t string_type(std::size_t size) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, size);
  return t;
}

}  // namespace dartcatch::test_log

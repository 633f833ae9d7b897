// A throw log is untrusted input (issue 14, item 7): files crafted with the HDF5 C API — a
// dataset of rank 8 (SIGSEGV in `dartcatch-cli export` before the rank was checked), extents far
// beyond what the file stores, a chunk larger than the reader's limit, the wrong element type,
// an attribute holding many values, a missing dataset — each gives a LogError naming the file and
// the dataset or attribute, through the file and the in-memory (fuzz) path alike, and never a
// crash or an allocation the file's bytes cannot back.

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <vector>

#include "io/log/throw_log.hpp"
#include "io/log/throw_log_writer.hpp"
#include "log_craft.hpp"
#include "log_test_util.hpp"

namespace dartcatch::io {
namespace {

namespace fs = std::filesystem;

struct LogFile : test_log::WrittenLog {
  LogFile() : WrittenLog("untrusted", 17, 400) {}
};

std::vector<std::byte> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::vector<char> c{std::istreambuf_iterator<char>(in), {}};
  std::vector<std::byte> b(c.size());
  std::memcpy(b.data(), c.data(), c.size());
  return b;
}

/// The LogError of both reading paths; they must agree on the problem ("" if accepted).
std::string refusal(const fs::path& p) {
  std::string from_file, from_image;
  try {
    (void)read_throw_log(p);
  } catch (const LogError& e) {
    from_file = e.what();
  }
  try {
    (void)read_throw_log_image(bytes_of(p), p.string());
  } catch (const LogError& e) {
    from_image = e.what();
  }
  EXPECT_EQ(from_file.substr(0, from_file.find(" (HDF5")),
            from_image.substr(0, from_image.find(" (HDF5")));
  return from_file;
}

void replace_dataset(const fs::path& file, const char* name, hid_t type, std::vector<hsize_t> dims,
                     std::vector<hsize_t> chunk, hsize_t written_rows = 0) {
  ASSERT_TRUE(test_log::replace_dataset(file, name, type, dims, chunk, written_rows)) << name;
}

void expect_refused(const fs::path& p, const std::string& what) {
  const std::string msg = refusal(p);
  EXPECT_NE(msg.find(p.string() + ": "), std::string::npos) << msg;
  EXPECT_NE(msg.find(what), std::string::npos) << "expected '" << what << "' in: " << msg;
}

TEST(ThrowLogUntrusted, RankEightIsRefusedBeforeItsExtentIsRead) {
  LogFile f;
  const hsize_t n = f.log.cycles.size();
  replace_dataset(f.path, "/cycles/time", H5T_IEEE_F64LE, {n, 1, 1, 1, 1, 1, 1, 1},
                  {64, 1, 1, 1, 1, 1, 1, 1}, 64);
  expect_refused(f.path, "dataset /cycles/time has rank 8, expected 1");
  replace_dataset(f.path, "/frames/covariance", H5T_IEEE_F64LE, {4, 10, 10, 1, 1, 1, 1, 1},
                  {4, 10, 10, 1, 1, 1, 1, 1}, 4);
  expect_refused(f.path, "rank 8");
}

TEST(ThrowLogUntrusted, HugeExtentsWithLittleStorageAreRefusedBeforeAllocating) {
  LogFile f;
  // 2^40 rows of f64: beyond the hard limit.
  replace_dataset(f.path, "/cycles/time", H5T_IEEE_F64LE, {hsize_t{1} << 40}, {4096});
  expect_refused(f.path, "dataset /cycles/time claims 1099511627776 rows");
  // 10^7 rows (80 MB, within the limit) of which nothing is stored.
  replace_dataset(f.path, "/cycles/time", H5T_IEEE_F64LE, {10'000'000}, {4096});
  expect_refused(f.path, "dataset /cycles/time claims 80000000 bytes but stores 0");
  // A frame column of 10^6 rows (768 MB) with one chunk of zeros written: a few bytes stored.
  LogFile g;
  replace_dataset(g.path, "/frames/marker_position", H5T_IEEE_F64LE, {1'000'000, 32, 3},
                  {16, 32, 3}, 16);
  expect_refused(g.path, "dataset /frames/marker_position claims 768000000 bytes but stores");
}

TEST(ThrowLogUntrusted, OversizedChunksAreRefused) {
  LogFile f;
  const hsize_t n = f.log.cycles.size();
  // 4 Mi rows per chunk = 32 MiB: HDF5 would allocate the whole chunk to read 400 rows.
  replace_dataset(f.path, "/cycles/time", H5T_IEEE_F64LE, {n}, {hsize_t{1} << 22}, n);
  expect_refused(f.path, "dataset /cycles/time has chunks larger than 16777216 bytes");
}

TEST(ThrowLogUntrusted, WrongElementTypesAreRefused) {
  LogFile f;
  const hsize_t n = f.log.cycles.size();
  replace_dataset(f.path, "/cycles/statusword", H5T_IEEE_F64LE, {n, 6}, {64, 6}, n);
  expect_refused(f.path, "dataset /cycles/statusword has the wrong element type");
  LogFile g;
  replace_dataset(g.path, "/cycles/time", H5T_STD_I64LE, {n}, {64}, n);
  expect_refused(g.path, "dataset /cycles/time has the wrong element type");
  LogFile h;
  const hid_t str = test_log::string_type(8);
  replace_dataset(h.path, "/cycles/time", str, {n}, {64}, n);
  H5Tclose(str);
  expect_refused(h.path, "dataset /cycles/time has the wrong element type");
  LogFile k;  // the event text with another string length than the schema's
  const hid_t longer = test_log::string_type(4096);
  replace_dataset(k.path, "/events/text", longer, {k.log.events.size()}, {16}, k.log.events.size());
  H5Tclose(longer);
  expect_refused(k.path, "dataset /events/text has the wrong element type");
}

TEST(ThrowLogUntrusted, AttributesHoldingManyValuesOrHugeStringsAreRefused) {
  using test_log::replace_attribute;
  LogFile f;
  // schema_version as 1000 int32: H5Aread into the reader's one int would overrun the stack.
  const std::vector<std::int32_t> versions(1000, kLogSchemaVersion);
  ASSERT_TRUE(replace_attribute(f.path, "schema_version", H5T_STD_I32LE, versions.size(),
                                H5T_NATIVE_INT32, versions.data()));
  expect_refused(f.path, "attribute /schema_version holds 1000 values, expected 1");
  // A 1 MiB software_version string (dense attribute storage of the v2 headers).
  LogFile g;
  const hid_t mib = test_log::string_type(1 << 20);
  const std::string text(1 << 20, 'v');
  ASSERT_TRUE(replace_attribute(g.path, "software_version", mib, 0, mib, text.data()));
  H5Tclose(mib);
  expect_refused(g.path, "attribute /software_version is a string of 1048576 bytes");
  // A number attribute that is a string.
  LogFile h;
  const hid_t eight = test_log::string_type(8);
  ASSERT_TRUE(replace_attribute(h.path, "seed", eight, 0, eight, "12345678"));
  H5Tclose(eight);
  expect_refused(h.path, "attribute /seed is not a number");
}

TEST(ThrowLogUntrusted, MissingDatasetsAndGroupsAreNamed) {
  for (const char* name : {"/events/text", "/cycles/time", "/frames/set_point"}) {
    LogFile f;
    {
      const hid_t file = H5Fopen(f.path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      ASSERT_GE(H5Ldelete(file, name, H5P_DEFAULT), 0);
      H5Fclose(file);
    }
    expect_refused(f.path, std::string("missing dataset ") + name);
  }
  LogFile g;
  {
    const hid_t file = H5Fopen(g.path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(H5Ldelete(file, "/frames", H5P_DEFAULT), 0);
    H5Fclose(file);
  }
  expect_refused(g.path, "missing group /frames");
}

TEST(ThrowLogUntrusted, TheInMemoryPathReadsAValidFileAsTheFilePathDoes) {
  LogFile f;
  const ThrowLog a = read_throw_log(f.path);
  const ThrowLog b = read_throw_log_image(bytes_of(f.path), "image.h5");
  EXPECT_EQ(b.path, fs::path("image.h5"));
  EXPECT_EQ(a.cycles.size(), b.cycles.size());
  EXPECT_EQ(a.frames.size(), b.frames.size());
  EXPECT_EQ(a.events.size(), b.events.size());
  EXPECT_EQ(a.config, b.config);
  EXPECT_EQ(std::memcmp(a.cycles.data(), b.cycles.data(), a.cycles.size() * sizeof(CycleSample)),
            0);
  // Truncated and empty images are refused with the name.
  std::vector<std::byte> cut = bytes_of(f.path);
  cut.resize(cut.size() / 2);
  for (const auto& img : {cut, std::vector<std::byte>{}, std::vector<std::byte>(7)}) {
    try {
      (void)read_throw_log_image(img, "cut.h5");
      ADD_FAILURE() << "an image of " << img.size() << " bytes was accepted";
    } catch (const LogError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("cut.h5: ", 0), 0u) << e.what();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The fuzz corpus (tests/fuzz/corpus/throw_log, tests/fuzz/throw_log_reader_fuzz.cpp): small
// valid logs (valid_*), crafted ones (crafted_*; the other crafted cases are the tests above) and
// inputs the fuzzer found (regression_*), replayed here with truncations and seeded byte edits.
// DARTCATCH_WRITE_LOG_CORPUS=<dir> ./test_io --gtest_filter=ThrowLogCorpus.Write regenerates it.

fs::path corpus_dir() { return fs::path(DARTCATCH_SOURCE_DIR) / "tests/fuzz/corpus/throw_log"; }

/// A small log: `cycles` cycles, the first `frames` frames, one configuration file.
ThrowLog small_log(std::uint64_t seed, int cycles, std::size_t frames) {
  ThrowLog log = test_log::make_log(seed, cycles);
  if (log.frames.size() > frames) log.frames.resize(frames);
  log.config = {{"runtime.yaml", test_log::shipped().texts.at("runtime.yaml")}};
  return log;
}

TEST(ThrowLogCorpus, Write) {
  const char* out = std::getenv("DARTCATCH_WRITE_LOG_CORPUS");
  if (out == nullptr) GTEST_SKIP() << "set DARTCATCH_WRITE_LOG_CORPUS=<dir> to write";
  const fs::path dir(out);
  fs::create_directories(dir);
  for (const char* name :
       {"valid_small.h5", "valid_no_outcome_no_events.h5", "crafted_rank8_time.h5",
        "crafted_huge_extent.h5", "crafted_truncated.h5"}) {
    fs::remove(dir / name);  // the writer never overwrites
  }
  test_log::TempDir tmp("corpus");
  RecorderParams p = test_log::recorder_params(tmp.path);
  p.chunk_rows = 16;  // several chunks in the cycle datasets even in a small file
  write_throw_log(dir / "valid_small.h5", small_log(3, 48, 4), p);
  ThrowLog none = small_log(4, 20, 2);
  none.has_outcome = false;
  none.events.clear();
  write_throw_log(dir / "valid_no_outcome_no_events.h5", none, p);
  auto craft = [&](const char* name, auto&& edit) {
    const fs::path f = dir / name;
    write_throw_log(f, small_log(6, 32, 2), p);
    edit(f);
  };
  craft("crafted_rank8_time.h5", [](const fs::path& f) {
    replace_dataset(f, "/cycles/time", H5T_IEEE_F64LE, {32, 1, 1, 1, 1, 1, 1, 1},
                    {16, 1, 1, 1, 1, 1, 1, 1}, 16);
  });
  craft("crafted_huge_extent.h5", [](const fs::path& f) {
    replace_dataset(f, "/frames/marker_position", H5T_IEEE_F64LE, {1'000'000, 32, 3}, {16, 32, 3},
                    16);
  });
  const std::vector<std::byte> valid = bytes_of(dir / "valid_small.h5");
  // The first 16 KiB: the superblock and the root object header, cut inside the metadata.
  std::ofstream(dir / "crafted_truncated.h5", std::ios::binary)
      .write(reinterpret_cast<const char*>(valid.data()), 16384);
}

/// Reads an image; true if accepted, false if refused with a LogError naming it. Anything else
/// (another exception) fails the test; a crash ends it.
bool read_or_refuse(const std::vector<std::byte>& image, const std::string& name) {
  bool ok = false;
  try {
    (void)read_throw_log_image(image, name);
    ok = true;
  } catch (const LogError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(name + ": ", 0), 0u) << e.what();
  }
  // Refused or not, the reader leaves no HDF5 object open.
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0);
  return ok;
}

TEST(ThrowLogCorpus, EveryFileAndMutationIsReadOrRefused) {
  std::mt19937_64 rng(20261219);
  int files = 0, cases = 0, accepted = 0, refused = 0;
  std::uintmax_t total = 0;
  for (const auto& entry : fs::directory_iterator(corpus_dir())) {
    if (!entry.is_regular_file()) continue;
    ++files;
    total += entry.file_size();
    const std::string name = entry.path().filename().string();
    const std::vector<std::byte> file = bytes_of(entry.path());
    SCOPED_TRACE(name);
    const bool ok = read_or_refuse(file, name);
    try {
      (void)read_throw_log_image(file, name);
      std::printf("%s: read\n", name.c_str());
    } catch (const LogError& e) {
      std::printf("%s\n", e.what());
    }
    if (name.rfind("valid_", 0) == 0) EXPECT_TRUE(ok) << "a valid seed was refused";
    if (name.rfind("crafted_", 0) == 0) EXPECT_FALSE(ok) << "a crafted seed was accepted";
    if (name.rfind("valid_", 0) == 0 || name.rfind("regression_", 0) == 0) {
      // The same bytes through the file path.
      try {
        (void)read_throw_log(entry.path());
        EXPECT_TRUE(ok);
      } catch (const LogError&) {
        EXPECT_FALSE(ok);
      }
    }
    const int truncations = test_log::sweep(24, 6);
    for (int k = 1; k <= truncations; ++k) {
      const std::vector<std::byte> cut(
          file.begin(), file.begin() + static_cast<long>(file.size() * k / (truncations + 1)));
      (read_or_refuse(cut, name) ? accepted : refused)++;
      ++cases;
    }
    const int mutations = test_log::sweep(60, 10);
    for (int k = 0; k < mutations; ++k) {
      std::vector<std::byte> m = file;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits; ++e) {
        const std::size_t at = rng() % m.size();
        switch (rng() % 3) {
          case 0:
            m[at] ^= std::byte{static_cast<unsigned char>(1u << (rng() % 8))};
            break;
          case 1:
            m[at] = (rng() % 2) != 0 ? std::byte{0xFF} : std::byte{0x7F};
            break;
          default:
            m[at] = std::byte{static_cast<unsigned char>(rng())};
            break;
        }
      }
      SCOPED_TRACE("mutation " + std::to_string(k));
      (read_or_refuse(m, name) ? accepted : refused)++;
      ++cases;
    }
  }
  std::printf("throw-log corpus: %d files (%ju bytes), %d cases: %d accepted, %d refused\n", files,
              total, cases, accepted, refused);
  EXPECT_GE(files, 5);
  // Keep it small: a valid log with every dataset is ≈ 200 KB of HDF5 metadata already.
  EXPECT_LE(total, std::uintmax_t{1024} * 1024) << "keep the corpus small";
  EXPECT_GT(refused, 0);
}

}  // namespace
}  // namespace dartcatch::io

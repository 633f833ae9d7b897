// Bad input to the throw-log reader (issue 7 "Bad input"): truncated files, flipped bytes, a
// wrong schema version, missing or inconsistent datasets — refused with a message naming the
// file and the problem; and the `--set` overrides on the configuration texts.

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <fstream>
#include <random>

#include "io/log/log_schema.hpp"
#include "io/log/throw_log.hpp"
#include "io/log/throw_log_writer.hpp"
#include "log_test_util.hpp"

namespace dartcatch::io {
namespace {

namespace fs = std::filesystem;
using config::default_config_dir;
using config::LoadedConfig;

struct LogFile : test_log::WrittenLog {
  LogFile() : WrittenLog("reader", 31, 1500) {}
};

std::vector<char> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
void write_bytes(const fs::path& p, const std::vector<char>& b) {
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(b.data(), static_cast<long>(b.size()));
}

/// The message of the LogError read_throw_log throws ("" if it does not throw).
std::string refusal(const fs::path& p) {
  try {
    (void)read_throw_log(p);
  } catch (const LogError& e) {
    return e.what();
  }
  return "";
}

bool same_samples(const ThrowLog& a, const ThrowLog& b) {
  auto eq = [](const auto& x, const auto& y, std::span<const log_schema::Column> cols) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i) {
      for (const auto& c : cols) {
        if (std::memcmp(reinterpret_cast<const char*>(&x[i]) + c.offset,
                        reinterpret_cast<const char*>(&y[i]) + c.offset,
                        log_schema::row_bytes(c)) != 0) {
          return false;
        }
      }
    }
    return true;
  };
  return eq(a.cycles, b.cycles, log_schema::cycle_columns()) &&
         eq(a.frames, b.frames, log_schema::frame_columns()) &&
         eq(a.events, b.events, log_schema::event_columns()) && a.config == b.config &&
         a.header.seed == b.header.seed && a.outcome.miss_distance == b.outcome.miss_distance &&
         a.target_name == b.target_name && a.software_version == b.software_version;
}

TEST(ThrowLogReader, ReadsWhatWasWritten) {
  LogFile f;
  EXPECT_TRUE(same_samples(f.log, read_throw_log(f.path)));
}

TEST(ThrowLogReader, RefusesTruncatedFilesNamingThem) {
  LogFile f;
  const std::vector<char> full = bytes_of(f.path);
  const fs::path cut = f.dir.path / "cut.h5";
  for (const std::size_t size :
       {std::size_t{0}, std::size_t{7}, std::size_t{100}, std::size_t{4096}, full.size() / 3,
        full.size() / 2, full.size() - 100, full.size() - 1}) {
    write_bytes(cut, std::vector<char>(full.begin(), full.begin() + static_cast<long>(size)));
    const std::string msg = refusal(cut);
    EXPECT_NE(msg, "") << "truncated to " << size << " of " << full.size() << " bytes: accepted";
    EXPECT_NE(msg.find("cut.h5"), std::string::npos) << msg;
  }
}

TEST(ThrowLogReader, FlippedBytesAreRefusedOrHarmless) {
  // HDF5 checksums the metadata (v2 objects) and every chunk (Fletcher-32): a flipped byte is
  // refused, unless it lies in unused space, where the content read back is unchanged.
  LogFile f;
  const std::vector<char> full = bytes_of(f.path);
  const fs::path bad = f.dir.path / "flipped.h5";
  std::mt19937_64 rng(2024);
  int refused = 0, harmless = 0;
  const int n = test_log::sweep(60, 24);
  for (int k = 0; k < n; ++k) {
    std::vector<char> b = full;
    const std::size_t pos = std::uniform_int_distribution<std::size_t>(0, b.size() - 1)(rng);
    b[pos] = static_cast<char>(b[pos] ^ 0x5A);
    write_bytes(bad, b);
    try {
      const ThrowLog got = read_throw_log(bad);
      EXPECT_TRUE(same_samples(f.log, got)) << "byte " << pos << " flipped: wrong data accepted";
      ++harmless;
    } catch (const LogError& e) {
      EXPECT_NE(std::string(e.what()).find("flipped.h5"), std::string::npos) << e.what();
      ++refused;
    }
  }
  std::printf("flipped bytes: %d refused, %d in unused space (file %zu bytes)\n", refused, harmless,
              full.size());
  EXPECT_GE(refused, n * 3 / 4);
}

/// Opens the file read-write with HDF5 for tampering.
struct Tamper {
  hid_t file;
  explicit Tamper(const fs::path& p) : file(H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT)) {
    EXPECT_GE(file, 0);
  }
  ~Tamper() { H5Fclose(file); }
};

// A turn's tracker start (/start, issue 19): read as written; a log without it has none; a count
// beyond three darts or a value that is not finite is refused naming it.
TEST(ThrowLogReader, TheTrackersStartRoundTripsAndIsChecked) {
  test_log::TempDir dir("reader_start");
  ThrowLog log = test_log::make_log(33, 200);
  EXPECT_FALSE(log.has_start);
  const fs::path none = dir.path / "throw_0001.h5", two = dir.path / "throw_0002.h5";
  write_throw_log(none, log, test_log::recorder_params(dir.path));
  EXPECT_FALSE(read_throw_log(none).has_start);  // written before /start existed: none
  log.has_start = true;
  log.start.turn = 1;
  log.start.stuck_darts = 2;
  for (std::size_t i = 0; i < 2; ++i) {
    for (std::size_t m = 0; m < 9; ++m) log.start.stuck[i].markers[m] = 0.01 * double(i * 9 + m);
    log.start.stuck[i].last_seen = 2.5 + double(i);
    log.start.stuck[i].sightings = 40 + int(i);
  }
  write_throw_log(two, log, test_log::recorder_params(dir.path));
  const ThrowLog back = read_throw_log(two);
  ASSERT_TRUE(back.has_start);
  EXPECT_EQ(back.start.turn, 1);
  ASSERT_EQ(back.start.stuck_darts, 2);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.start.stuck[i].markers, log.start.stuck[i].markers) << i;
    EXPECT_EQ(back.start.stuck[i].last_seen, log.start.stuck[i].last_seen) << i;
    EXPECT_EQ(back.start.stuck[i].sightings, log.start.stuck[i].sightings) << i;
  }
  {
    Tamper t(two);
    const hid_t g = H5Gopen2(t.file, "start", H5P_DEFAULT);
    const hid_t a = H5Aopen(g, "stuck_darts", H5P_DEFAULT);
    const std::int32_t five = 5;
    ASSERT_GE(H5Awrite(a, H5T_NATIVE_INT32, &five), 0);
    H5Aclose(a);
    H5Gclose(g);
  }
  std::string msg = refusal(two);
  EXPECT_NE(msg.find("throw_0002.h5: /start: turn 1, stuck_darts 5"), std::string::npos) << msg;
  log.start.stuck[1].markers[4] = std::nan("");
  fs::remove(two);
  write_throw_log(two, log, test_log::recorder_params(dir.path));
  msg = refusal(two);
  EXPECT_NE(msg.find("/start: stuck dart 1 has a value that is not finite"), std::string::npos)
      << msg;
}

TEST(ThrowLogReader, RefusesAnotherSchemaVersion) {
  LogFile f;
  {
    Tamper t(f.path);
    const hid_t a = H5Aopen(t.file, "schema_version", H5P_DEFAULT);
    const std::int32_t v = kLogSchemaVersion + 1;
    ASSERT_GE(H5Awrite(a, H5T_NATIVE_INT32, &v), 0);
    H5Aclose(a);
  }
  const std::string msg = refusal(f.path);
  EXPECT_NE(msg.find("throw_0001.h5: schema version " + std::to_string(kLogSchemaVersion + 1)),
            std::string::npos)
      << msg;
}

TEST(ThrowLogReader, RefusesMissingAndInconsistentDatasets) {
  LogFile f;
  const fs::path copy = f.dir.path / "copy.h5";
  fs::copy_file(f.path, copy);
  {
    Tamper t(f.path);
    ASSERT_GE(H5Ldelete(t.file, "/frames/covariance", H5P_DEFAULT), 0);
  }
  std::string msg = refusal(f.path);
  EXPECT_NE(msg.find("missing dataset /frames/covariance"), std::string::npos) << msg;
  {
    Tamper t(copy);
    const hid_t ds = H5Dopen2(t.file, "/cycles/motor_torque", H5P_DEFAULT);
    const hsize_t dims[2] = {f.log.cycles.size() + 3, 6};
    ASSERT_GE(H5Dset_extent(ds, dims), 0);
    H5Dclose(ds);
  }
  msg = refusal(copy);
  EXPECT_NE(msg.find("/cycles/motor_torque has 1503 rows, /cycles/time has 1500"),
            std::string::npos)
      << msg;
}

// The frames' optional columns (the tracking request: board_prior, wait_phi, issue 19): a log
// written before them reads with them zero and frames_have_request false, every other sample as
// written; one of the two without the other, or one renamed (a damaged name is not an old log),
// is refused.
TEST(ThrowLogReader, TheFramesRequestColumnsAreOptionalTogether) {
  LogFile f;
  ASSERT_TRUE(read_throw_log(f.path).frames_have_request);
  const fs::path old_log = f.dir.path / "old.h5", half = f.dir.path / "half.h5",
                 renamed = f.dir.path / "renamed.h5";
  for (const fs::path& p : {old_log, half, renamed}) fs::copy_file(f.path, p);
  {
    Tamper t(old_log);
    ASSERT_GE(H5Ldelete(t.file, "/frames/board_prior", H5P_DEFAULT), 0);
    ASSERT_GE(H5Ldelete(t.file, "/frames/wait_phi", H5P_DEFAULT), 0);
  }
  const ThrowLog got = read_throw_log(old_log);
  EXPECT_FALSE(got.frames_have_request);
  ASSERT_EQ(got.frames.size(), f.log.frames.size());
  ThrowLog expected = f.log;
  for (FrameSample& s : expected.frames) {
    s.board_prior = {};
    s.wait_phi = 0.0;
  }
  EXPECT_TRUE(same_samples(expected, got));
  {
    Tamper t(half);
    ASSERT_GE(H5Ldelete(t.file, "/frames/wait_phi", H5P_DEFAULT), 0);
  }
  std::string msg = refusal(half);
  EXPECT_NE(msg.find("board_prior or wait_phi but not both"), std::string::npos) << msg;
  {
    Tamper t(renamed);
    ASSERT_GE(
        H5Lmove(t.file, "/frames/wait_phi", t.file, "/frames/wait_phj", H5P_DEFAULT, H5P_DEFAULT),
        0);
  }
  msg = refusal(renamed);
  EXPECT_NE(msg.find("a dataset this version does not know"), std::string::npos) << msg;
}

TEST(ThrowLogReader, RefusesOtherFiles) {
  test_log::TempDir dir("reader_other");
  EXPECT_NE(refusal(dir.path / "nope.h5").find("nope.h5: no such file"), std::string::npos);
  { std::ofstream(dir.path / "text.h5") << "index,file\n1,throw_0001.h5\n"; }
  EXPECT_NE(refusal(dir.path / "text.h5").find("text.h5: not an HDF5 file"), std::string::npos);
  // An HDF5 file that is not a throw log.
  const hid_t f =
      H5Fcreate((dir.path / "other.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Fclose(f);
  EXPECT_NE(refusal(dir.path / "other.h5").find("missing attribute /schema_version"),
            std::string::npos)
      << refusal(dir.path / "other.h5");
}

// ---------------------------------------------------------------------------------------------
// --set overrides

TEST(ConfigOverride, ChangesOneKeyAndNothingElse) {
  ConfigTexts texts = test_log::shipped().texts;
  const config::Config base = config::load_config_from_texts(texts);
  EXPECT_EQ(base.motion.limits.v_max, test_log::shipped().config.motion.limits.v_max);
  config::apply_override(texts, "motion.limits.v_max=2.0");
  config::apply_override(texts, " prediction.rotation.k_phi = 0 ");
  const config::Config c = config::load_config_from_texts(texts);
  EXPECT_EQ(c.motion.limits.v_max, 2.0);
  EXPECT_EQ(c.rotation.k_phi, 0.0);
  EXPECT_EQ(c.motion.limits.a_max, base.motion.limits.a_max);
  EXPECT_EQ(c.robot.ee_mass, base.robot.ee_mass);
  for (const auto& [name, text] : texts) {
    if (name != "motion.yaml" && name != "prediction.yaml") {
      EXPECT_EQ(text, test_log::shipped().texts.at(name)) << name;
    }
  }
}

TEST(ConfigOverride, UnknownKeyNamesItAndListsTheValidKeys) {
  ConfigTexts texts = test_log::shipped().texts;
  const ConfigTexts before = texts;
  try {
    config::apply_override(texts, "motion.limits.v_mx=2.0");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unknown key 'limits.v_mx' in motion.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("limits.v_max"), std::string::npos) << m;
    EXPECT_NE(m.find("jerk_filter.type"), std::string::npos) << m;
  }
  EXPECT_THROW(config::apply_override(texts, "motoin.limits.v_max=2"), ConfigError);
  EXPECT_THROW(config::apply_override(texts, "motion.limits=2"), ConfigError);  // a section
  EXPECT_THROW(config::apply_override(texts, "motion.limits.v_max"), ConfigError);
  EXPECT_THROW(config::apply_override(texts, "v_max=2"), ConfigError);
  EXPECT_THROW(config::apply_override(texts, "motion.limits.v_max="), ConfigError);
  EXPECT_EQ(texts, before) << "a refused override changed nothing";
}

TEST(ConfigOverride, OutOfRangeIsTheParsersError) {
  ConfigTexts texts = test_log::shipped().texts;
  config::apply_override(texts, "motion.limits.v_max=-3");
  try {
    (void)config::load_config_from_texts(texts, "throw_0001.h5:/config/");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("throw_0001.h5:/config/motion.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("limits.v_max"), std::string::npos) << m;
    EXPECT_NE(m.find("out of range"), std::string::npos) << m;
  }
  ConfigTexts missing = test_log::shipped().texts;
  missing.erase("robot.yaml");
  EXPECT_THROW((void)config::load_config_from_texts(missing), ConfigError);
}

TEST(ConfigOverride, ListsAndSequenceIndices) {
  ConfigTexts texts = test_log::shipped().texts;
  config::apply_override(texts, "natnet.coordinates.offset=[0.0, -1.5, 0.25]");
  config::Config c = config::load_config_from_texts(texts);
  EXPECT_EQ(c.natnet.coordinates.offset.y(), -1.5);
  config::apply_override(texts, "natnet.coordinates.offset.2=0.5");
  c = config::load_config_from_texts(texts);
  EXPECT_EQ(c.natnet.coordinates.offset.z(), 0.5);
  EXPECT_EQ(c.natnet.coordinates.offset.y(), -1.5);
}

TEST(ConfigOverride, TextsOfTheShippedFolderAreTheFiles) {
  const LoadedConfig& l = test_log::shipped();
  int files = 0;
  for (const auto& e : fs::directory_iterator(default_config_dir())) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    const std::string name = e.path().filename().string();
    ASSERT_EQ(l.texts.count(name), 1u) << name << " is not read by load_config";
    std::ifstream in(e.path(), std::ios::binary);
    const std::string text{std::istreambuf_iterator<char>(in), {}};
    EXPECT_EQ(l.texts.at(name), text) << name;
  }
  EXPECT_EQ(static_cast<std::size_t>(files), l.texts.size());
}

}  // namespace
}  // namespace dartcatch::io

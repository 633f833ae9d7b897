// The simulator's virtual cameras (issue 5 "Camera system", PARAMETERS.md "Tracking cameras"):
// the exposure grid, per-axis noise σ, missing fraction and burst length, ghost counts, latency
// range and ordering, static markers, determinism per seed, bad parameters, no allocation.

#include "sim/camera_system.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>

#include "support/alloc_counter.hpp"
#include "support/test_config.hpp"

namespace dartcatch::sim {
namespace {

#ifdef NDEBUG
constexpr int kFrames = 200000;
#else
constexpr int kFrames = 20000;  // Debug / sanitizer builds
#endif

const std::array<Vec3, 3> kDart{Vec3(0.0, 0.1, 1.5), Vec3(0.0, 0.12, 1.55), Vec3(0.0, 0.13, 1.6)};

sim::CameraParams shipped() { return test::shipped_config().camera; }

/// Index of the frame marker within `tol` of `r`, or −1.
int find(const CameraFrame& f, const Vec3& r, double tol) {
  for (int i = 0; i < f.count; ++i) {
    if ((f.markers[static_cast<std::size_t>(i)].position - r).norm() < tol) return i;
  }
  return -1;
}

TEST(CameraSystem, FramesOnTheExposureGridWithIncreasingNumbers) {
  const sim::CameraParams p = shipped();
  ASSERT_EQ(p.rate, 360.0);  // PARAMETERS.md
  CameraSystem cams(p, 1);
  CameraFrame f;
  for (int k = 0; k < 1000; ++k) {
    EXPECT_DOUBLE_EQ(cams.next_exposure_time(), k / 360.0);
    cams.capture(kDart, f);
    ASSERT_EQ(f.frame_number, k);
    ASSERT_EQ(f.capture_time_ns, std::llround(k / 360.0 * 1e9)) << "frame " << k;
  }
}

TEST(CameraSystem, NoiseSigmaPerAxis) {
  sim::CameraParams p = shipped();
  p.missing_probability = 0.0;
  p.ghosts_max = 0;
  CameraSystem cams(p, 2);
  CameraFrame f;
  Vec3 sum = Vec3::Zero(), sum2 = Vec3::Zero();
  const int n = kFrames / 4;
  for (int k = 0; k < n; ++k) {
    cams.capture(std::span<const Vec3>(kDart.data(), 1), f);
    ASSERT_EQ(f.count, 1);
    const Vec3 e = f.markers[0].position - kDart[0];
    sum += e;
    sum2 += e.cwiseProduct(e);
    ASSERT_TRUE(f.markers[0].has(kMarkerHasResidual));
    ASSERT_GE(f.markers[0].residual, 0.5 * p.residual_scale);
    ASSERT_LT(f.markers[0].residual, 1.5 * p.residual_scale);
  }
  for (int a = 0; a < 3; ++a) {
    const double sd = std::sqrt(sum2[a] / n - (sum[a] / n) * (sum[a] / n));
    // PARAMETERS.md: 0.5 mm in x, 0.2 mm in y and z; the sample σ within 4 standard errors.
    EXPECT_NEAR(sd, p.noise_sigma[a], 4.0 * p.noise_sigma[a] / std::sqrt(2.0 * n)) << "axis " << a;
    EXPECT_NEAR(sum[a] / n, 0.0, 4.0 * p.noise_sigma[a] / std::sqrt(n)) << "axis " << a;
  }
  EXPECT_EQ(p.noise_sigma, Vec3(0.0005, 0.0002, 0.0002));
}

TEST(CameraSystem, MissingFractionAndMeanBurstLength) {
  sim::CameraParams p = shipped();
  p.ghosts_max = 0;
  CameraSystem cams(p, 3);
  CameraFrame f;
  std::array<long, 3> missing{}, bursts{};
  std::array<bool, 3> was_missing{};
  for (int k = 0; k < kFrames; ++k) {
    cams.capture(kDart, f);
    for (std::size_t i = 0; i < 3; ++i) {
      const bool miss = find(f, kDart[i], 0.01) < 0;
      missing[i] += miss ? 1 : 0;
      if (miss && !was_missing[i]) ++bursts[i];
      was_missing[i] = miss;
    }
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const double fraction = static_cast<double>(missing[i]) / kFrames;
    const double burst = static_cast<double>(missing[i]) / static_cast<double>(bursts[i]);
    // PARAMETERS.md: about 5 % of frames, in bursts (camera.yaml: mean 3 frames).
    EXPECT_NEAR(fraction, p.missing_probability, 0.15 * p.missing_probability) << "marker " << i;
    EXPECT_NEAR(burst, p.missing_mean_burst, 0.1 * p.missing_mean_burst) << "marker " << i;
  }
}

TEST(CameraSystem, GhostCountsCoverZeroToMaxUniformlyInsideTheVolume) {
  sim::CameraParams p = shipped();
  p.missing_probability = 0.0;
  ASSERT_EQ(p.ghosts_max, 3);  // PARAMETERS.md: 0–3 ghosts per frame
  CameraSystem cams(p, 4);
  CameraFrame f;
  std::array<long, 4> histogram{};
  const int n = kFrames / 4;
  for (int k = 0; k < n; ++k) {
    cams.capture(kDart, f);
    const int ghosts = f.count - 3;
    ASSERT_GE(ghosts, 0);
    ASSERT_LE(ghosts, p.ghosts_max);
    ++histogram[static_cast<std::size_t>(ghosts)];
    for (int i = 0; i < f.count; ++i) {
      const Vec3& r = f.markers[static_cast<std::size_t>(i)].position;
      ASSERT_TRUE((r.array() >= p.ghost_min.array() - 0.01).all() &&
                  (r.array() <= p.ghost_max.array() + 0.01).all());
    }
  }
  for (long h : histogram) EXPECT_NEAR(static_cast<double>(h) / n, 0.25, 0.02);
}

TEST(CameraSystem, LatencyRangeJitterAndOrder) {
  const sim::CameraParams p = shipped();
  CameraSystem cams(p, 5);
  CameraFrame f;
  double lo = 1e9, hi = -1e9, mean = 0.0;
  std::int64_t last = -1;
  const int n = kFrames / 4;
  for (int k = 0; k < n; ++k) {
    cams.capture(kDart, f);
    const double lat = 1e-9 * static_cast<double>(f.arrival_time_ns - f.capture_time_ns);
    lo = std::min(lo, lat);
    hi = std::max(hi, lat);
    mean += lat / n;
    ASSERT_GE(f.arrival_time_ns, last) << "frame " << k << " overtook the previous one";
    last = f.arrival_time_ns;
  }
  // PARAMETERS.md: 3–5 ms after mid-exposure, with jitter (never below min).
  EXPECT_GE(lo, p.latency_min - 1e-9);
  EXPECT_LT(lo, p.latency_min + 1e-4);
  EXPECT_LE(hi, p.latency_max + 6.0 * p.latency_jitter);
  EXPECT_GT(hi, p.latency_max);
  EXPECT_NEAR(mean, 0.5 * (p.latency_min + p.latency_max), 1e-4);
}

TEST(CameraSystem, ShuffledOrder) {
  sim::CameraParams p = shipped();
  p.missing_probability = 0.0;
  p.ghosts_max = 0;
  CameraSystem cams(p, 6);
  CameraFrame f;
  std::array<int, 3> first_is{};
  for (int k = 0; k < 3000; ++k) {
    cams.capture(kDart, f);
    for (std::size_t i = 0; i < 3; ++i) {
      if (find(f, kDart[i], 0.005) == 0) ++first_is[i];
    }
  }
  for (int c : first_is) EXPECT_NEAR(c / 3000.0, 1.0 / 3.0, 0.05);
}

TEST(CameraSystem, StaticMarkersOnTheBoardFollowItsPose) {
  sim::CameraParams p = shipped();
  p.missing_probability = 0.0;
  p.ghosts_max = 0;
  p.noise_sigma.setZero();
  p.board_marker_count = 1;
  p.board_markers[0] = Vec3(0.2, 0.0, 0.01);
  p.frame_marker_count = 1;
  p.frame_markers[0] = Vec3(-0.9, 0.9, 0.0);
  CameraSystem cams(p, 7);
  CameraFrame f;
  cams.set_board_pose(Pose(0.1, 0.05, std::acos(0.0)));  // φ = 90°: b = (0.2, 0) → (0, 0.2)
  cams.capture({}, f);
  ASSERT_EQ(f.count, 2);
  EXPECT_GE(find(f, Vec3(0.1, 0.25, 0.01), 1e-12), 0);
  EXPECT_GE(find(f, Vec3(-0.9, 0.9, 0.0), 1e-12), 0);
  // Default: none.
  EXPECT_EQ(shipped().board_marker_count + shipped().frame_marker_count, 0);
}

TEST(CameraSystem, DeterministicPerSeed) {
  const sim::CameraParams p = shipped();
  CameraSystem a(p, 8), b(p, 8), c(p, 9);
  CameraFrame fa, fb, fc;
  bool differs = false;
  for (int k = 0; k < 500; ++k) {
    a.capture(kDart, fa);
    b.capture(kDart, fb);
    c.capture(kDart, fc);
    ASSERT_EQ(fa.count, fb.count);
    ASSERT_EQ(fa.arrival_time_ns, fb.arrival_time_ns);
    for (int i = 0; i < fa.count; ++i) {
      ASSERT_EQ(fa.markers[static_cast<std::size_t>(i)].position,
                fb.markers[static_cast<std::size_t>(i)].position);
    }
    differs = differs || fa.arrival_time_ns != fc.arrival_time_ns;
  }
  EXPECT_TRUE(differs);
  a.reset(8);
  CameraSystem d(p, 8);
  a.capture(kDart, fa);
  d.capture(kDart, fb);
  EXPECT_EQ(fa.arrival_time_ns, fb.arrival_time_ns);
  EXPECT_EQ(fa.frame_number, 0);
}

TEST(CameraSystem, ImpossibleParametersAreRefused) {
  auto refuses = [](auto change, const char* what) {
    sim::CameraParams p = shipped();
    change(p);
    EXPECT_THROW(CameraSystem(p, 1), std::invalid_argument) << what;
  };
  refuses([](sim::CameraParams& p) { p.rate = 0.0; }, "rate 0");
  refuses([](sim::CameraParams& p) { p.rate = -360.0; }, "negative rate");
  refuses([](sim::CameraParams& p) { p.noise_sigma.y() = -1e-4; }, "negative sigma");
  refuses([](sim::CameraParams& p) { p.missing_mean_burst = 0.5; }, "burst < 1");
  refuses([](sim::CameraParams& p) { p.latency_max = 0.001; }, "max < min");
  // The YAML parser names the key.
  const std::string yaml = R"(rate: 360
noise_sigma: [0.0005, -0.0002, 0.0002]
residual_scale: 0.0003
missing: {probability: 0.05, mean_burst: 3.0}
ghosts: {max_per_frame: 3, volume_min: [-1, -1, 0], volume_max: [1, 1, 3]}
latency: {min: 0.003, max: 0.005, jitter: 0.0002}
static_markers: {board: [], frame: []}
)";
  const std::string registration =
      "extrinsic: {translation: [0, 0, 0], rotation: [0, 0, 0]}\nclock_offset: 0.0\n";
  try {
    (void)sim::parse_camera_params(ConfigNode::from_string(yaml, "camera.yaml"));
    FAIL() << "negative sigma accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("noise_sigma"), std::string::npos) << e.what();
  }
  std::string rate0 = yaml;
  rate0.replace(0, 9, "rate: 0");
  EXPECT_THROW((void)sim::parse_camera_params(ConfigNode::from_string(rate0, "c.yaml")),
               ConfigError);
  std::string bad_static = yaml;
  bad_static.replace(bad_static.find("-0.0002"), 7, "0.0002");
  bad_static.replace(bad_static.find("board: []"), 9, "board: [0.1, 0.2]");
  try {
    (void)sim::parse_camera_params(ConfigNode::from_string(bad_static, "camera.yaml"));
    FAIL() << "two coordinates accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("static_markers.board"), std::string::npos) << e.what();
  }
  // The engine's registration (calibrate cameras, latency): optional (absent: the identity — a
  // configuration from before commissioning), read, range-checked.
  std::string good = yaml;
  good.replace(good.find("-0.0002"), 7, "0.0002");
  EXPECT_TRUE(sim::parse_camera_params(ConfigNode::from_string(good, "camera.yaml"))
                  .registration.identity());
  EXPECT_TRUE(sim::parse_camera_params(ConfigNode::from_string(good + registration, "camera.yaml"))
                  .registration.identity());
  const sim::CameraParams reg = sim::parse_camera_params(ConfigNode::from_string(
      good + "extrinsic: {translation: [0.002, -0.002, 0.0], rotation: [0.0, 0.0, 0.001]}\n"
             "clock_offset: 0.001\n",
      "camera.yaml"));
  EXPECT_EQ(reg.registration.translation, Vec3(0.002, -0.002, 0.0));
  EXPECT_EQ(reg.registration.rotation, Vec3(0.0, 0.0, 0.001));
  EXPECT_EQ(reg.registration.clock_offset, 0.001);
  for (const char* bad :
       {"extrinsic: {translation: [0, 0, 0], rotation: [0, 0, 0]}\nclock_offset: 0.2\n",
        "extrinsic: {translation: [0.6, 0, 0], rotation: [0, 0, 0]}\nclock_offset: 0.0\n",
        "extrinsic: {translation: [0, 0, 0]}\nclock_offset: 0.0\n",
        "extrinsic: {translation: [0, 0, 0], rotation: [0, 0, 0], scale: 1}\nclock_offset: "
        "0.0\n"}) {
    EXPECT_THROW((void)sim::parse_camera_params(ConfigNode::from_string(good + bad, "camera.yaml")),
                 ConfigError)
        << bad;
  }
}

TEST(CameraRegistrationKeys, TakeAFrameIntoTheRobotFrameAndOntoTheEnginesClock) {
  // The inverse of a world's extrinsic (sim/world.hpp: p_c = R(ω)ᵀ (r − t)) and clock offset.
  CameraRegistration reg;
  reg.translation = Vec3(0.003, -0.001, 0.002);
  reg.rotation = Vec3(0.01, -0.02, 0.3);
  reg.clock_offset = 0.001;
  const Vec3 r(0.2, -0.1, 1.5);
  CameraFrame f;
  f.capture_time_ns = 5'000'000;
  f.add({rotation_from_vector(reg.rotation).transpose() * (r - reg.translation)});
  reg.to_robot(f);
  EXPECT_LT((f.markers[0].position - r).norm(), 1e-15);
  EXPECT_EQ(f.capture_time_ns, 4'000'000);
  EXPECT_LT((rotation_vector(rotation_from_vector(reg.rotation)) - reg.rotation).norm(), 1e-15);
}

TEST(CameraSystem, CaptureDoesNotAllocate) {
  CameraSystem cams(shipped(), 10);
  CameraFrame f;
  test::AllocationScope scope;
  for (int k = 0; k < 1000; ++k) cams.capture(kDart, f);
  EXPECT_EQ(scope.count(), 0u);
}

TEST(CameraSystem, TheBoardsMarkersMoveWithTheBoardAndLeaveTheDartsFramesAsTheyWere) {
  const model::BoardParams& board = test::shipped_config().board;
  sim::CameraParams with = shipped();
  with.face_marker_count = board.marker_count;
  with.face_markers = board.markers;
  with.face_marker_z = board.surface_z;
  CameraSystem a(shipped(), 11), b(with, 11);
  const Pose pose(0.05, -0.02, 0.2);
  b.set_board_pose(pose);
  a.set_board_pose(pose);
  CameraFrame fa, fb;
  int seen = 0;
  for (int k = 0; k < 2000; ++k) {
    a.capture(kDart, fa);
    b.capture(kDart, fb);
    ASSERT_EQ(fa.capture_time_ns, fb.capture_time_ns);
    ASSERT_EQ(fa.arrival_time_ns, fb.arrival_time_ns);
    // Every marker of the frame without the board's is in the frame with them, bit for bit;
    // the others are the board's, where the board pose puts them.
    ASSERT_EQ(fb.count - fa.count, [&] {
      int extra = 0;
      for (int i = 0; i < fb.count; ++i) {
        const Vec3& r = fb.markers[static_cast<std::size_t>(i)].position;
        bool in_a = false;
        for (int j = 0; j < fa.count; ++j) {
          in_a = in_a || fa.markers[static_cast<std::size_t>(j)].position == r;
        }
        if (in_a) continue;
        ++extra;
        bool on_board = false;
        for (int m = 0; m < board.marker_count; ++m) {
          const Vec2 w = model::board_to_world(pose, board.markers[static_cast<std::size_t>(m)]);
          on_board = on_board || (r - Vec3(w.x(), w.y(), board.surface_z)).norm() < 0.005;
        }
        EXPECT_TRUE(on_board) << "frame " << k << ": a marker that is neither the dart's frame's "
                              << "nor the board's";
      }
      return extra;
    }());
    seen += fb.count - fa.count;
  }
  // Each board marker is missing in about camera.yaml's fraction of frames.
  const double visible = seen / (2000.0 * board.marker_count);
  EXPECT_NEAR(visible, 1.0 - shipped().missing_probability, 0.03);
}

}  // namespace
}  // namespace dartcatch::sim

// Simulated worlds that differ from the configuration (issue 17, item 1; sim/world.hpp): the
// world file loader refuses bad files naming the key, the shipped worlds load, `nominal` builds
// exactly the configuration, and each deviation reaches the truth; the cameras' part of a world
// (extrinsic, clock offset, reflections near the board and the hand, occlusion) acts on frames.

#include "sim/world.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <string>

#include "sim/camera_system.hpp"
#include "support/test_config.hpp"

namespace dartcatch::sim {
namespace {

World from_text(const std::string& yaml) {
  return parse_world(ConfigNode::from_string(yaml, "test_world.yaml"));
}

/// The message of the ConfigError that parsing `yaml` throws ("" if none).
std::string error_of(const std::string& yaml) {
  try {
    (void)from_text(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// The shipped board without its markers: the tests below count the markers of a frame (the
/// board's own markers are camera_system_test.cpp's).
const model::BoardParams& board_without_markers() {
  static const model::BoardParams b = [] {
    model::BoardParams p = test::shipped_config().board;
    p.marker_count = 0;
    return p;
  }();
  return b;
}

Configured configured() {
  const config::Config& c = test::shipped_config();
  return {c.robot, c.simulator, c.drives, c.camera, c.dart, board_without_markers()};
}

/// Cameras that show exactly what they are given (no noise, missing markers or ghosts).
CameraParams clean_cameras() {
  CameraParams p = test::shipped_config().camera;
  p.noise_sigma.setZero();
  p.missing_probability = 0.0;
  p.ghosts_max = 0;
  return p;
}

TEST(WorldFile, ShippedWorldsLoad) {
  for (const char* name : {"nominal", "typical_lab", "rough_lab"}) {
    const World w = load_world(name);
    EXPECT_EQ(w.name, name);
  }
  const World t = load_world("typical_lab");
  EXPECT_NEAR(t.cameras.translation.norm(), 0.003, 1e-4);  // issue 17: 3 mm / 3 mrad
  EXPECT_NEAR(t.cameras.rotation.norm(), 0.003, 1e-4);
  EXPECT_NEAR(t.board.mount_offset.norm(), 0.0015, 1e-5);  // 1.5 mm / 10 mrad
  EXPECT_DOUBLE_EQ(t.board.mount_angle, 0.010);
  EXPECT_DOUBLE_EQ(t.board.face_offset, 0.002);
  EXPECT_DOUBLE_EQ(t.cameras.clock_offset, 0.001);
  EXPECT_DOUBLE_EQ(t.cameras.noise_factor, 1.5);
  EXPECT_DOUBLE_EQ(std::abs(t.plant.ee_mass_relative), 0.05);
  EXPECT_DOUBLE_EQ(std::abs(t.plant.cable_stiffness_relative), 0.15);
  EXPECT_DOUBLE_EQ(std::abs(t.plant.frame_frequency_relative), 0.06);
  EXPECT_DOUBLE_EQ(t.plant.surface_friction_relative, 0.2);  // the friction a lab guesses
  EXPECT_DOUBLE_EQ(std::abs(t.dart.C_f_relative), 0.10);
  EXPECT_GT(t.cameras.board_reflections.spots, 0);
  EXPECT_GT(t.cameras.hand_occlusion.probability, 0.0);
  // rough_lab doubles every deviation of typical_lab.
  const World r = load_world("rough_lab");
  EXPECT_NEAR(r.cameras.translation.norm(), 2.0 * t.cameras.translation.norm(), 1e-9);
  EXPECT_NEAR(r.cameras.rotation.norm(), 2.0 * t.cameras.rotation.norm(), 1e-9);
  EXPECT_NEAR(r.board.mount_offset.norm(), 2.0 * t.board.mount_offset.norm(), 1e-9);
  EXPECT_DOUBLE_EQ(r.board.mount_angle, 2.0 * t.board.mount_angle);
  EXPECT_DOUBLE_EQ(r.cameras.clock_offset, 2.0 * t.cameras.clock_offset);
  EXPECT_DOUBLE_EQ(r.cameras.noise_factor - 1.0, 2.0 * (t.cameras.noise_factor - 1.0));
  EXPECT_DOUBLE_EQ(r.plant.ee_mass_relative, 2.0 * t.plant.ee_mass_relative);
  EXPECT_DOUBLE_EQ(r.plant.cable_stiffness_relative, 2.0 * t.plant.cable_stiffness_relative);
  EXPECT_DOUBLE_EQ(r.plant.frame_frequency_relative, 2.0 * t.plant.frame_frequency_relative);
  EXPECT_DOUBLE_EQ(r.plant.surface_friction_relative, 2.0 * t.plant.surface_friction_relative);
  EXPECT_DOUBLE_EQ(r.dart.C_l_relative, 2.0 * t.dart.C_l_relative);
}

TEST(WorldFile, UnknownKeysAreRefusedNamingThem) {
  EXPECT_NE(error_of("cameras: {noise_factr: 2}").find("'cameras.noise_factr'"), std::string::npos);
  EXPECT_NE(error_of("plant_relative: {ee_mas: 0.1}").find("'plant_relative.ee_mas'"),
            std::string::npos);
  EXPECT_NE(error_of("gravity: 9.81").find("'gravity'"), std::string::npos);
  const std::string e = error_of("cameras: {reflections: {board: {spots: 2, radius: 0.1}}}");
  EXPECT_NE(e.find("'cameras.reflections.board.probability' is missing"), std::string::npos) << e;
}

TEST(WorldFile, ValuesOutOfRangeAreRefusedWithKeyAndRange) {
  const std::string e = error_of("plant_relative: {ee_mass: 0.7}");
  EXPECT_NE(e.find("test_world.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("'plant_relative.ee_mass' = 0.7 is out of range [-0.5, 0.5]"), std::string::npos)
      << e;
  EXPECT_NE(error_of("cameras: {extrinsic: {translation: [0.2, 0, 0]}}")
                .find("'cameras.extrinsic.translation'"),
            std::string::npos);
  EXPECT_NE(error_of("cameras: {extrinsic: {rotation: [0, 0]}}").find("cameras.extrinsic.rotation"),
            std::string::npos);
  EXPECT_NE(error_of("cameras: {noise_factor: 0}").find("'cameras.noise_factor'"),
            std::string::npos);
  EXPECT_NE(error_of("dart: {geometry_offset: {tip_length: 0.05}}")
                .find("'dart.geometry_offset.tip_length'"),
            std::string::npos);
  EXPECT_NE(error_of("board: {mount_angle: fast}").find("'board.mount_angle' must be a number"),
            std::string::npos);
}

TEST(WorldFile, AnUnknownNameListsTheShippedWorlds) {
  try {
    (void)load_world("no_such_lab");
    FAIL() << "an unknown world was accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unknown world 'no_such_lab'"), std::string::npos) << m;
    EXPECT_NE(m.find("nominal, rough_lab, typical_lab"), std::string::npos) << m;
  }
  EXPECT_THROW((void)load_world("../config/robot"), ConfigError);  // a path: no such file
  EXPECT_THROW((void)load_world("/no/such/world.yaml"), ConfigError);
}

TEST(WorldTruth, NominalIsTheConfigurationItself) {
  const Configured c = configured();
  const Truth t = make_truth(c, load_world("nominal"));
  EXPECT_EQ(t.robot.ee_mass, c.robot.ee_mass);
  EXPECT_EQ(t.robot.ee_inertia, c.robot.ee_inertia);
  EXPECT_EQ(t.robot.winch_inertia, c.robot.winch_inertia);
  EXPECT_EQ(t.simulator.cables.axial_stiffness, c.simulator.cables.axial_stiffness);
  EXPECT_EQ(t.simulator.frame.frequency, c.simulator.frame.frequency);
  EXPECT_EQ(t.simulator.frame.damping, c.simulator.frame.damping);
  EXPECT_EQ(t.simulator.friction.static_force, c.simulator.friction.static_force);
  EXPECT_EQ(t.simulator.friction.coulomb_torque, c.simulator.friction.coulomb_torque);
  EXPECT_EQ(t.drives.torque_gain, 1.0);
  EXPECT_EQ(t.camera.noise_sigma, c.camera.noise_sigma);
  EXPECT_EQ(t.camera.latency_min, c.camera.latency_min);
  EXPECT_FALSE(t.camera.world.extrinsic);
  EXPECT_EQ(t.camera.world.clock_offset_ns, 0);
  EXPECT_EQ(t.camera.world.board_spots.count + t.camera.world.hand_spots.count, 0);
  EXPECT_FALSE(t.camera.world.occludes());
  EXPECT_EQ(t.dart.C_f, c.dart.C_f);
  EXPECT_EQ(t.dart.l_T, c.dart.l_T);
  EXPECT_EQ(t.board.surface_z, c.board.surface_z);
  const Pose p(0.01234, -0.0567, 0.0891);
  EXPECT_EQ(t.mount.board_pose(p), p);  // bit for bit
}

TEST(WorldTruth, EachDeviationReachesTheTruth) {
  const Configured c = configured();
  const World w = load_world("typical_lab");
  const Truth t = make_truth(c, w);
  EXPECT_DOUBLE_EQ(t.robot.ee_mass, c.robot.ee_mass * (1.0 + w.plant.ee_mass_relative));
  EXPECT_DOUBLE_EQ(t.robot.ee_inertia, c.robot.ee_inertia * (1.0 + w.plant.ee_inertia_relative));
  EXPECT_DOUBLE_EQ(t.robot.winch_inertia,
                   c.robot.winch_inertia * (1.0 + w.plant.winch_inertia_relative));
  EXPECT_DOUBLE_EQ(t.simulator.cables.axial_stiffness,
                   c.simulator.cables.axial_stiffness * (1.0 + w.plant.cable_stiffness_relative));
  EXPECT_DOUBLE_EQ(t.simulator.frame.frequency,
                   c.simulator.frame.frequency * (1.0 + w.plant.frame_frequency_relative));
  EXPECT_DOUBLE_EQ(t.simulator.frame.damping,
                   c.simulator.frame.damping * (1.0 + w.plant.frame_damping_relative));
  EXPECT_DOUBLE_EQ(t.drives.torque_gain, 1.0 + w.plant.torque_constant_relative);
  const double friction = 1.0 + w.plant.surface_friction_relative;
  EXPECT_DOUBLE_EQ(t.simulator.friction.static_force, c.simulator.friction.static_force * friction);
  EXPECT_DOUBLE_EQ(t.simulator.friction.coulomb_force,
                   c.simulator.friction.coulomb_force * friction);
  EXPECT_DOUBLE_EQ(t.simulator.friction.viscous, c.simulator.friction.viscous * friction);
  EXPECT_DOUBLE_EQ(t.simulator.friction.static_torque,
                   c.simulator.friction.static_torque * friction);
  EXPECT_DOUBLE_EQ(t.simulator.friction.coulomb_torque,
                   c.simulator.friction.coulomb_torque * friction);
  EXPECT_DOUBLE_EQ(t.simulator.friction.viscous_torque,
                   c.simulator.friction.viscous_torque * friction);
  EXPECT_EQ(t.simulator.friction.bristle_stiffness, c.simulator.friction.bristle_stiffness);
  EXPECT_TRUE(t.camera.noise_sigma.isApprox(c.camera.noise_sigma * 1.5));
  EXPECT_DOUBLE_EQ(t.dart.C_f, c.dart.C_f * 1.1);
  EXPECT_DOUBLE_EQ(t.dart.C_d, c.dart.C_d * 0.9);
  EXPECT_DOUBLE_EQ(t.dart.C_l, c.dart.C_l * 1.1);
  EXPECT_DOUBLE_EQ(t.dart.l_T, c.dart.l_T + w.dart.l_T_offset);
  EXPECT_DOUBLE_EQ(t.dart.l_D, c.dart.l_D + w.dart.l_D_offset);
  EXPECT_DOUBLE_EQ(t.dart.l_B, c.dart.l_B + w.dart.l_B_offset);
  EXPECT_DOUBLE_EQ(t.dart.l_S, c.dart.l_S + w.dart.l_S_offset);
  EXPECT_DOUBLE_EQ(t.board.surface_z, c.board.surface_z + 0.002);
  EXPECT_EQ(t.camera.world.clock_offset_ns, 1000000);
  // The board mounting: the board centre sits at r + R(φ) d, turned by the mount angle.
  const Pose ee(0.02, -0.01, 0.3);
  const Pose b = t.mount.board_pose(ee);
  const Vec2 d = w.board.mount_offset;
  EXPECT_NEAR(b[0], ee[0] + std::cos(0.3) * d.x() - std::sin(0.3) * d.y(), 1e-15);
  EXPECT_NEAR(b[1], ee[1] + std::sin(0.3) * d.x() + std::cos(0.3) * d.y(), 1e-15);
  EXPECT_DOUBLE_EQ(b[2], 0.3 + w.board.mount_angle);
  // The configuration the truth was built from is untouched.
  EXPECT_EQ(test::shipped_config().robot.ee_mass, c.robot.ee_mass);
}

TEST(WorldTruth, ReflectionSpotsFollowTheWorldSeed) {
  const Configured c = configured();
  World w = load_world("typical_lab");
  const Truth a = make_truth(c, w), b = make_truth(c, w);
  const auto& sa = a.camera.world.board_spots;
  ASSERT_EQ(sa.count, w.cameras.board_reflections.spots);
  for (int i = 0; i < sa.count; ++i) {
    const Vec3& p = sa.points[static_cast<std::size_t>(i)];
    EXPECT_EQ(p, b.camera.world.board_spots.points[static_cast<std::size_t>(i)]);
    EXPECT_LE(p.head<2>().norm(), w.cameras.board_reflections.radius);
    EXPECT_NEAR(p.z(), a.board.surface_z + kWireHeight, 1e-12);
  }
  for (int i = 0; i < a.camera.world.hand_spots.count; ++i) {
    EXPECT_LE(a.camera.world.hand_spots.points[static_cast<std::size_t>(i)].norm(),
              w.cameras.hand_reflections.radius + 1e-12);
  }
  w.seed += 1;
  const Truth other = make_truth(c, w);
  EXPECT_NE(other.camera.world.board_spots.points[0], sa.points[0]);
}

// The cameras report markers in their own frame: p_c = R(ω)ᵀ (r − t). The engine takes p_c for
// the robot frame, so it receives every marker offset by the extrinsic.
TEST(WorldCameras, ExtrinsicOffsetMovesTheReportedMarkers) {
  const Configured c = configured();
  const CameraParams clean = clean_cameras();
  World w;
  w.cameras.translation = Vec3(0.003, -0.002, 0.001);
  w.cameras.rotation = Vec3(0.0, 0.0, 0.003);
  const Truth t =
      make_truth({c.robot, c.simulator, c.drives, clean, c.dart, board_without_markers()}, w);
  CameraSystem cams(t.camera, 3);
  const std::array<Vec3, 1> dart{Vec3(0.1, 0.2, 1.5)};
  CameraFrame f;
  cams.capture(dart, f);
  ASSERT_EQ(f.count, 1);
  const Matrix3 R = Eigen::AngleAxisd(0.003, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 expected = R.transpose() * (dart[0] - w.cameras.translation);
  EXPECT_LT((f.markers[0].position - expected).norm(), 1e-12);
  EXPECT_GT((f.markers[0].position - dart[0]).norm(), 0.003);
}

TEST(WorldCameras, ClockOffsetShiftsTheReportedCaptureTime) {
  const Configured c = configured();
  World w;
  w.cameras.clock_offset = 0.001;
  const Truth t = make_truth(c, w);
  CameraSystem shifted(t.camera, 4), plain(c.camera, 4);
  CameraFrame a, b;
  for (int k = 0; k < 20; ++k) {
    const std::array<Vec3, 1> m{Vec3(0.0, 0.0, 1.0)};
    shifted.capture(m, a);
    plain.capture(m, b);
    EXPECT_EQ(a.capture_time_ns - b.capture_time_ns, 1000000);
    EXPECT_EQ(a.arrival_time_ns, b.arrival_time_ns);  // the frame still arrives when it does
  }
}

TEST(WorldCameras, ReflectionsAppearNearTheBoardAndTheHand) {
  const Configured c = configured();
  World w;
  w.seed = 5;
  w.cameras.board_reflections = {4, 0.2, 1.0};
  w.cameras.hand_reflections = {2, 0.08, 1.0};
  const Truth t = make_truth(
      {c.robot, c.simulator, c.drives, clean_cameras(), c.dart, board_without_markers()}, w);
  CameraSystem cams(t.camera, 6);
  const Pose board(0.05, -0.03, 0.2);
  const Vec3 hand(0.1, 1.9, 2.2);
  cams.set_board_pose(board);
  CameraFrame f;
  cams.capture({}, f);
  EXPECT_EQ(f.count, 4) << "no hand in view: the board's spots only";
  for (int i = 0; i < f.count; ++i) {
    const Vec3& p = f.markers[static_cast<std::size_t>(i)].position;
    EXPECT_LE(std::hypot(p.x() - board[0], p.y() - board[1]), 0.2 + 1e-12);
    EXPECT_NEAR(p.z(), t.board.surface_z + kWireHeight, 1e-12);
  }
  cams.set_hand(true, hand);
  cams.capture({}, f);
  ASSERT_EQ(f.count, 6);
  int near_hand = 0;
  for (int i = 0; i < f.count; ++i) {
    if ((f.markers[static_cast<std::size_t>(i)].position - hand).norm() <= 0.08 + 1e-12) {
      ++near_hand;
    }
  }
  EXPECT_EQ(near_hand, 2);
}

TEST(WorldCameras, MarkersNearTheBoardAndTheHandAreOccluded) {
  const Configured c = configured();
  World w;
  w.cameras.board_occlusion = {0.05, 0.5};
  w.cameras.hand_occlusion = {0.06, 1.0};
  const Truth t = make_truth(
      {c.robot, c.simulator, c.drives, clean_cameras(), c.dart, board_without_markers()}, w);
  CameraSystem cams(t.camera, 7);
  const Vec3 hand(0.0, 1.9, 2.1);
  cams.set_hand(true, hand);
  // Near the face (2 cm in front of it), far from both, and at the hand.
  const std::array<Vec3, 3> m{Vec3(0.05, 0.05, t.board.surface_z + 0.02), Vec3(0.0, 0.5, 1.0),
                              hand + Vec3(0.0, 0.0, 0.03)};
  std::array<int, 3> seen{};
  constexpr int kN = 4000;
  CameraFrame f;
  for (int k = 0; k < kN; ++k) {
    cams.capture(m, f);
    for (int i = 0; i < f.count; ++i) {
      for (std::size_t j = 0; j < m.size(); ++j) {
        if ((f.markers[static_cast<std::size_t>(i)].position - m[j]).norm() < 1e-9) ++seen[j];
      }
    }
  }
  EXPECT_NEAR(seen[0] / double(kN), 0.5, 0.03);  // 4 σ of a binomial at n = 4000 is 0.032
  EXPECT_EQ(seen[1], kN);
  EXPECT_EQ(seen[2], 0);
}

}  // namespace
}  // namespace dartcatch::sim

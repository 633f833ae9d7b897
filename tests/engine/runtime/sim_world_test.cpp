// The simulated world runs on the truth of a sim::World while the engine keeps its configuration
// (issue 17, item 1): the engine receives markers offset by the cameras' extrinsic, the plant
// has the world's mass while the controller has the configured one, the motors produce the
// world's torque constant, ghosts appear near the board, the board sits where its mounting puts
// it, the dart flies with the world's constants onto the world's face plane — and the default
// world is `nominal`, which changes nothing.

#include "runtime/sim_world.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "runtime/catch_loop.hpp"
#include "sim/elastic_plant.hpp"
#include "sim/world.hpp"
#include "support/test_config.hpp"

namespace dartcatch::runtime {
namespace {

const model::TargetArea kT20{model::Ring::kTriple, 20};

/// The shipped configuration with cameras that show exactly what is there (no noise, no missing
/// markers, no ghosts).
config::Config clean_cameras() {
  config::Config c = test::shipped_config();
  c.camera.noise_sigma.setZero();
  c.camera.missing_probability = 0.0;
  c.camera.ghosts_max = 0;
  c.board.marker_count = 0;  // the tests count a frame's markers (the board's: camera_system_test)
  return c;
}

/// Advances the world with the drives disabled (brakes on) until a frame has arrived.
CameraFrame next_frame(SimWorld& w) {
  for (int k = 0; k < 1000; ++k) {
    w.advance_without_data();
    if (const CameraFrame* f = w.next_arrived_frame()) return *f;
  }
  ADD_FAILURE() << "no camera frame arrived";
  return {};
}

TEST(SimWorldTruth, TheEngineReceivesMarkersOffsetByTheExtrinsic) {
  config::Config c = clean_cameras();
  c.camera.frame_marker_count = 1;  // a marker fixed on the frame, robot frame
  const Vec3 r(0.1, 0.3, 1.0);
  c.camera.frame_markers[0] = r;
  sim::World w;
  w.cameras.translation = Vec3(0.003, -0.002, 0.001);
  SimWorld offset(c, sim::PlantKind::kElastic, "amateur", 1, w);
  SimWorld nominal(c, sim::PlantKind::kElastic, "amateur", 1);
  const CameraFrame a = next_frame(offset), b = next_frame(nominal);
  ASSERT_EQ(a.count, 1);
  ASSERT_EQ(b.count, 1);
  EXPECT_LT((b.markers[0].position - r).norm(), 1e-12);
  EXPECT_LT((a.markers[0].position - (r - w.cameras.translation)).norm(), 1e-12);
}

TEST(SimWorldTruth, ThePlantHasTheWorldsMassTheControllerTheConfigured) {
  const config::Config& c = test::shipped_config();
  sim::World w;
  w.plant.ee_mass_relative = 0.05;
  CatchLoopOptions o;
  o.world = w;
  CatchLoop heavy(c, o);
  CatchLoop plain(c, CatchLoopOptions{});
  const auto& plant = dynamic_cast<const sim::ElasticPlant&>(heavy.world().plant());
  EXPECT_DOUBLE_EQ(plant.robot().params().ee_mass, 1.05 * c.robot.ee_mass);
  EXPECT_EQ(heavy.control().controller().robot().params().ee_mass, c.robot.ee_mass);
  // The plant holds the heavier board: at rest its cables carry the extra weight Δm g
  // (−J_ikᵀ Δτ = Δg, Eq. 2.17 at rest).
  CableVector l;
  Jacobian J;
  ASSERT_EQ(plant.robot().inverse_kinematics(heavy.world().plant().pose(), l, &J),
            model::PoseStatus::kOk);
  const Wrench dg =
      -J.transpose() * (heavy.world().plant().cable_force() - plain.world().plant().cable_force());
  const double dw = 0.05 * c.robot.ee_mass * c.robot.gravity;
  EXPECT_NEAR(std::abs(dg.y()), dw, 1e-6 * dw + 1e-9) << dg.transpose();
  EXPECT_GT(dw, 0.1);
}

TEST(SimWorldTruth, TheMotorsProduceTheWorldsTorqueConstant) {
  sim::World w;
  w.plant.torque_constant_relative = 0.03;
  CatchLoopOptions o;
  o.world = w;
  CatchLoop loop(test::shipped_config(), o);
  loop.reset_ready(2);
  for (int k = 0; k < 100; ++k) (void)loop.step();
  const sim::DriveSet& d = loop.world().drives();
  for (int i = 0; i < cia402::kAxes; ++i) {
    ASSERT_GT(std::abs(d.drive(i).torque()), 0.01) << "axis " << i << " holds its cable";
    EXPECT_NEAR(d.torque()[i], 1.03 * d.drive(i).torque(), 1e-12) << "axis " << i;
  }
}

TEST(SimWorldTruth, GhostsAppearNearTheBoard) {
  const config::Config c = clean_cameras();
  const sim::World w = sim::load_world("typical_lab");
  SimWorld lab(c, sim::PlantKind::kElastic, "amateur", 1, w);
  SimWorld nominal(c, sim::PlantKind::kElastic, "amateur", 1);
  int near_board = 0, frames = 0, nominal_markers = 0;
  const double z_face = lab.truth().board.surface_z;
  for (int k = 0; k < 200; ++k) {
    const CameraFrame f = next_frame(lab);
    ++frames;
    for (int i = 0; i < f.count; ++i) {
      const Vec3& p = f.markers[static_cast<std::size_t>(i)].position;
      // Within the spots' radius of the board (the extrinsic moves them by ≤ 3 mm + 3 mrad).
      if (p.head<2>().norm() < w.cameras.board_reflections.radius + 0.01 &&
          std::abs(p.z() - z_face) < 0.01) {
        ++near_board;
      }
    }
    nominal_markers += next_frame(nominal).count;
  }
  EXPECT_EQ(nominal_markers, 0) << "nothing to see in the nominal world with clean cameras";
  const double expected =
      frames * w.cameras.board_reflections.spots * w.cameras.board_reflections.probability;
  EXPECT_NEAR(near_board, expected, 4.0 * std::sqrt(expected));
}

TEST(SimWorldTruth, TheBoardSitsWhereItsMountingPutsIt) {
  config::Config c = clean_cameras();
  c.camera.board_marker_count = 1;  // a marker at the board's centre
  c.camera.board_markers[0] = Vec3(0.0, 0.0, 0.01);
  sim::World w;
  w.board.mount_offset = Vec2(0.0012, -0.0009);
  w.board.mount_angle = 0.01;
  SimWorld world(c, sim::PlantKind::kElastic, "amateur", 1, w);
  const CameraFrame f = next_frame(world);
  const Pose ee = world.plant().pose();
  const Pose board = world.board_pose();
  EXPECT_NEAR(board[2], ee[2] + 0.01, 1e-15);
  EXPECT_LT((board.head<2>() - model::board_to_world(ee, w.board.mount_offset)).norm(), 1e-15);
  ASSERT_EQ(f.count, 1);
  EXPECT_LT((f.markers[0].position.head<2>() - board.head<2>()).norm(), 1e-6);
}

TEST(SimWorldTruth, TheDartFliesWithTheWorldsConstantsOntoTheWorldsFace) {
  sim::World w;
  w.dart.C_f_relative = 0.1;
  w.board.face_offset = 0.002;
  CatchLoopOptions o;
  o.world = w;
  CatchLoop loop(test::shipped_config(), o);
  const ThrowReport r = loop.run_throw(kT20, 11);
  ASSERT_TRUE(r.impacted);
  EXPECT_NEAR(r.outcome.tip_world.z(), test::shipped_config().board.surface_z + 0.002, 1e-9);
  // Per throw C_f' = C_f (1 + w) (1 + U(−a, a)).
  const double a = test::shipped_config().thrower_sim.true_dart.aero_perturbation;
  const double ratio = loop.world().thrower().draw().C_f / test::shipped_config().dart.C_f / 1.1;
  EXPECT_GE(ratio, 1.0 - a);
  EXPECT_LE(ratio, 1.0 + a);
}

// The default world is nominal, and nominal changes nothing: the same throw, to the bit.
TEST(SimWorldTruth, NominalIsTheDefaultAndChangesNothing) {
  CatchLoopOptions named;
  named.world = sim::load_world("nominal");
  CatchLoop a(test::shipped_config(), CatchLoopOptions{});
  CatchLoop b(test::shipped_config(), named);
  const ThrowReport ra = a.run_throw(kT20, 7), rb = b.run_throw(kT20, 7);
  EXPECT_EQ(ra.miss_distance, rb.miss_distance);
  EXPECT_EQ(ra.outcome.impact_board, rb.outcome.impact_board);
  EXPECT_EQ(ra.positioning_error, rb.positioning_error);
  EXPECT_EQ(ra.prediction_error_final, rb.prediction_error_final);
  EXPECT_EQ(a.world().world_name(), "nominal");
}

}  // namespace
}  // namespace dartcatch::runtime

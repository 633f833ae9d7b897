// camera.yaml's extrinsic and clock offset where the cameras' frame meets the engine
// (runtime::TrackingStage): every frame is taken into the robot frame and onto the engine's clock
// before the tracker sees it, so the board it fits moves by the configured registration.

#include <gtest/gtest.h>

#include "config/config.hpp"
#include "model/dartboard.hpp"
#include "runtime/catch_stages.hpp"

namespace dartcatch::runtime {
namespace {

/// A frame with board.yaml's markers on the board at `pose` (face plane), as the cameras report.
CameraFrame board_frame(const config::Config& c, const Pose& pose, std::int64_t t_ns) {
  CameraFrame f;
  f.capture_time_ns = f.arrival_time_ns = t_ns;
  for (int i = 0; i < c.board.marker_count; ++i) {
    const Vec2 r = model::board_to_world(pose, c.board.markers[static_cast<std::size_t>(i)]);
    f.add({Vec3(r.x(), r.y(), c.board.surface_z)});
  }
  return f;
}

TEST(TrackingRegistration, TheBoardIsSeenThroughCameraYamlsExtrinsic) {
  config::Config c = config::load_config();
  const CameraFrame f = board_frame(c, c.runtime.home, 10'000'000);
  TrackingStage plain(c);
  const TrackingMessage& a = plain.process(f, TrackingRequest{});
  ASSERT_EQ(a.board.fits, 1u);
  EXPECT_LT((a.board.pose - c.runtime.home).norm(), 1e-12);
  EXPECT_EQ(a.board.capture_ns, 10'000'000);

  c.camera.registration.translation = Vec3(0.004, -0.002, 0.001);
  c.camera.registration.rotation = Vec3(0.0, 0.0, 0.01);
  c.camera.registration.clock_offset = 0.002;
  TrackingStage registered(c);
  const TrackingMessage& b = registered.process(f, TrackingRequest{});
  ASSERT_EQ(b.board.fits, 1u);
  // r = R(ω) p_c + t: the board at home is seen at t, turned by ω_z.
  EXPECT_NEAR(b.board.pose.x(), 0.004, 1e-9);
  EXPECT_NEAR(b.board.pose.y(), -0.002, 1e-9);
  EXPECT_NEAR(b.board.pose.z(), 0.01, 1e-9);
  EXPECT_NEAR(b.board.face_z, c.board.surface_z + 0.001, 1e-9);
  EXPECT_EQ(b.board.capture_ns, 8'000'000);  // 2 ms earlier on the engine's clock
}

// A turn of several darts reaches the planner through the request, the real-time engine's and the
// lockstep loop's one way (ControlStage::set_turn → TrackingRequest::turn), every frame.
TEST(TrackingRequest, ATurnReachesThePlannerWithTheNextFrame) {
  const config::Config c = config::load_config();
  const CameraFrame f = board_frame(c, c.runtime.home, 10'000'000);
  TrackingStage stage(c);
  TrackingRequest req;
  (void)stage.process(f, req);
  EXPECT_FALSE(stage.tracker().turn());
  req.turn = true;
  (void)stage.process(f, req);
  EXPECT_TRUE(stage.tracker().turn());
  ++req.reset_count;  // a reset (arming) keeps the turn: the request still asks for it
  (void)stage.process(f, req);
  EXPECT_TRUE(stage.tracker().turn());
  req.turn = false;
  (void)stage.process(f, req);
  EXPECT_FALSE(stage.tracker().turn());
}

}  // namespace
}  // namespace dartcatch::runtime

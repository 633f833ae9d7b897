// The frame step on the simulated robot (thesis Sect. 7.3): the unshaped test move of Eq. 7.4 on
// the world's plant, the board the cameras see minus the forward kinematics, the fit of Eq. 5.5.
// On typical_lab (f₀ −6 %, ζ −20 % of simulator.yaml's mode, cameras 3 mm / 3 mrad off, board
// mounting off) f₀ and ζ are recovered within their tolerances; a board marker that is never
// seen, a move too small to excite the mode and a record too short are refused with a message.

#include "calibration/frame_mode.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "config/config.hpp"
#include "runtime/sim_world.hpp"
#include "sim/world.hpp"

namespace dartcatch::calibration {
namespace {

struct Recorded {
  Recording rec;
  double rest = 0.0;
};

const Recorded& typical_lab_move() {
  static const Recorded r = [] {
    Recorded out;
    const config::Config c = config::load_config();
    CommissioningRig rig(c, sim::load_world("typical_lab"), 1);
    out.rec = record_frame_test_move(rig, c, FrameModeOptions{}, out.rest);
    return out;
  }();
  return r;
}

TEST(FrameMode, RecoversTheWorldsModeOnTypicalLab) {
  const config::Config c = config::load_config();
  const sim::Truth truth = runtime::make_truth(c, sim::load_world("typical_lab"));
  const FrameModeResult r =
      identify_frame_mode(c, typical_lab_move().rec, typical_lab_move().rest, FrameModeOptions{});
  ASSERT_TRUE(r.ok) << r.message;
  const double f0 = truth.simulator.frame.frequency, zeta = truth.simulator.frame.damping;
  // The tolerances of docs/commissioning.md (the coupled mode the cameras see lies ≈ 1.4 %
  // below the frame's own f₀: the end effector's mass rides on it).
  EXPECT_NEAR(r.fit.frequency, f0, 0.03 * f0);
  EXPECT_NEAR(r.fit.damping, zeta, 0.25 * zeta);
  EXPECT_GT(r.fit.frequency_ci95, 0.0);
  EXPECT_LT(r.fit.frequency_ci95, 0.01 * f0);
  EXPECT_GT(r.board_fits, 0.9 * r.frames);
  // The unshaped 0.1 m move leaves millimetres of oscillation (Eq. 7.5: ≈ 1.6 mm).
  EXPECT_GT(std::abs(r.fit.amplitude), 1e-3);
}

TEST(FrameMode, AMissingBoardMarkerIsRefused) {
  // The marker at board.yaml markers[2] fell off: every frame without what lies near it.
  const config::Config c = config::load_config();
  Recording rec = typical_lab_move().rec;
  const Vec2 b = c.board.markers[2];
  for (CameraFrame& f : rec.frames) {
    CameraFrame kept = f;
    kept.clear();
    for (int m = 0; m < f.count; ++m) {
      const Vec3& p = f.markers[static_cast<std::size_t>(m)].position;
      // The board moves ≤ 0.1 m in x: drop what lies within 0.03 m of the marker's path.
      const bool near = std::abs(p.y() - b.y()) < 0.03 && p.x() > b.x() - 0.03 &&
                        p.x() < b.x() + 0.13 && std::abs(p.z()) < 0.03;
      if (!near) (void)kept.add(f.markers[static_cast<std::size_t>(m)]);
    }
    f = kept;
  }
  const FrameModeResult r =
      identify_frame_mode(c, rec, typical_lab_move().rest, FrameModeOptions{});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("board marker 2"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("missing"), std::string::npos) << r.message;
}

TEST(FrameMode, AMoveThatDoesNotExciteTheModeIsRefused) {
  const config::Config c = config::load_config();
  FrameModeOptions o;
  o.excursion = Pose(0.0005, 0.0, 0.0);  // half a millimetre: below the cameras' noise
  double rest = 0.0;
  CommissioningRig rig(c, sim::load_world("typical_lab"), 1);
  const Recording rec = record_frame_test_move(rig, c, o, rest);
  const FrameModeResult r = identify_frame_mode(c, rec, rest, o);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.fit.status, OscillationStatus::kNotExcited) << r.message;
  EXPECT_NE(r.message.find("did not excite"), std::string::npos) << r.message;
}

TEST(FrameMode, ARecordTooShortIsRefused) {
  const config::Config c = config::load_config();
  FrameModeOptions o;
  o.duration = 0.3;  // under two periods of a 5.5 Hz mode
  const FrameModeResult r =
      identify_frame_mode(c, typical_lab_move().rec, typical_lab_move().rest, o);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.fit.status, OscillationStatus::kTooShort) << r.message;
}

TEST(FrameMode, ABoardNotSeenIsRefused) {
  // No board markers in board.yaml: the cameras cannot see the board.
  config::Config c = config::load_config();
  c.board.marker_count = 0;
  const FrameModeResult r =
      identify_frame_mode(c, typical_lab_move().rec, typical_lab_move().rest, FrameModeOptions{});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("no board markers"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace dartcatch::calibration

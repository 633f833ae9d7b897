// The latency step (calibration/clock_offset.hpp) on the simulated robot: typical_lab's cameras
// stamp their frames 1 ms late; shaped moves in y and the board they see against the forward
// kinematics recover it within the tolerance; a configured offset is what remains subtracted;
// a robot that does not move is refused.

#include "calibration/clock_offset.hpp"

#include <gtest/gtest.h>

#include "config/config.hpp"
#include "sim/world.hpp"

namespace dartcatch::calibration {
namespace {

TEST(ClockOffset, RecoversTypicalLabsOffset) {
  const config::Config c = config::load_config();
  const sim::World w = sim::load_world("typical_lab");
  const ClockOffsetOptions o;
  CommissioningRig rig(c, w, 1);
  const Recording rec = record_clock_test_moves(rig, c, o);
  const ClockOffsetResult r = identify_clock_offset(c, rec, o);
  ASSERT_TRUE(r.ok) << r.message;
  std::printf("tau %.4f ms +- %.4f (truth %.4f) rms %.3g -> %.3g speed %.3g\n", 1e3 * r.offset,
              1e3 * r.offset_ci95, 1e3 * w.cameras.clock_offset, r.rms_at_zero, r.rms, r.speed_rms);
  EXPECT_NEAR(r.offset, w.cameras.clock_offset, 2e-4);
  EXPECT_LT(r.rms, r.rms_at_zero);
  // With the identified offset configured, what remains is within the tolerance of zero.
  config::Config calibrated = c;
  calibrated.camera.registration.clock_offset = r.offset;
  const ClockOffsetResult again = identify_clock_offset(calibrated, rec, o);
  ASSERT_TRUE(again.ok) << again.message;
  EXPECT_NEAR(again.offset, 0.0, 1e-4);
}

TEST(ClockOffset, UnevenlySpacedCyclesOfARobotGiveTheSameOffset) {
  // A robot's control cycles run late and skip grid points (runtime::PeriodicClock, kSkip): the
  // encoders' record is not evenly spaced. Dropping cycles — the second one, and every 37th —
  // must not move the identified offset (it did when the sample at a time was computed from the
  // first period: 18 ms off on dartcatch-sim's sockets).
  const config::Config c = config::load_config();
  const ClockOffsetOptions o;
  CommissioningRig rig(c, sim::load_world("typical_lab"), 1);
  const Recording rec = record_clock_test_moves(rig, c, o);
  Recording uneven = rec;
  uneven.fk.clear();
  for (std::size_t k = 0; k < rec.fk.size(); ++k) {
    if (k == 1 || k % 37 == 5) continue;
    uneven.fk.push_back(rec.fk[k]);
  }
  const ClockOffsetResult even = identify_clock_offset(c, rec, o);
  const ClockOffsetResult r = identify_clock_offset(c, uneven, o);
  ASSERT_TRUE(even.ok && r.ok) << even.message << r.message;
  EXPECT_NEAR(r.offset, even.offset, 2e-6);
  EXPECT_NEAR(r.rms, even.rms, 1e-5);
}

TEST(ClockOffset, ARobotThatDoesNotMoveIsRefused) {
  const config::Config c = config::load_config();
  ClockOffsetOptions o;
  o.distance = 0.0;
  CommissioningRig rig(c, sim::load_world("typical_lab"), 1);
  const Recording rec = record_clock_test_moves(rig, c, o);
  const ClockOffsetResult r = identify_clock_offset(c, rec, o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("did not move the board"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace dartcatch::calibration

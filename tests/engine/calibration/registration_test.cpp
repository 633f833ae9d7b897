// The cameras step's fits (calibration/registration.hpp): the Kabsch fit exact without noise and
// past an outlier; the registration and the board's mounting on the simulated robot of
// typical_lab (the world's extrinsic 3 mm / 3 mrad, mounting 1.5 mm / 10 mrad) within their
// tolerances; too few poses and a marker missing refused.

#include "calibration/registration.hpp"

#include <gtest/gtest.h>

#include <random>

#include "config/config.hpp"
#include "runtime/sim_world.hpp"
#include "sim/world.hpp"

namespace dartcatch::calibration {
namespace {

TEST(RigidFit, IsExactWithoutNoiseAndDropsAnOutlier) {
  const Matrix3 r = rotation_from_vector(Vec3(0.01, -0.02, 0.3));
  const Vec3 t(0.004, -0.002, 0.001);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<Vec3> p, q;
  for (int k = 0; k < 20; ++k) {
    p.emplace_back(u(rng), u(rng), 0.01 * u(rng));
    q.push_back(r * p.back() + t);
  }
  RigidFit f = fit_rigid(p, q);
  ASSERT_TRUE(f.ok);
  EXPECT_LT((f.rotation - r).norm(), 1e-12);
  EXPECT_LT((f.translation - t).norm(), 1e-12);
  EXPECT_EQ(f.rejected, 0);
  q[7] += Vec3(0.01, 0.0, 0.0);  // a ghost taken for a marker
  f = fit_rigid(p, q);
  ASSERT_TRUE(f.ok);
  EXPECT_EQ(f.rejected, 1);
  EXPECT_LT((f.translation - t).norm(), 1e-12);
  // Collinear points cannot fix a rotation.
  std::vector<Vec3> line, line_q;
  for (int k = 0; k < 5; ++k) {
    line.emplace_back(0.1 * k, 0.0, 0.0);
    line_q.push_back(line.back());
  }
  EXPECT_FALSE(fit_rigid(line, line_q).ok);
}

struct Recorded {
  std::vector<Standstill> stills;
};

const Recorded& typical_lab_stills() {
  static const Recorded r = [] {
    const config::Config c = config::load_config();
    Recorded out;
    CommissioningRig rig(c, sim::load_world("typical_lab"), 1);
    out.stills = record_standstills(rig, c, registration_poses(c.runtime.home, 12, 0.15, 0.5), 0.5,
                                    0.3, CameraRegistration{});
    return out;
  }();
  return r;
}

/// The cameras step on them, from the frames as the cameras report them.
CameraCalibration typical_lab_cameras() {
  return identify_cameras(config::load_config(), typical_lab_stills().stills, CameraRegistration{},
                          RegistrationOptions{});
}

TEST(CameraRegistration, RecoversTypicalLabsExtrinsicAndMounting) {
  const sim::World w = sim::load_world("typical_lab");
  const CameraCalibration cal = typical_lab_cameras();
  ASSERT_TRUE(cal.ok) << cal.message;
  EXPECT_LT((cal.registration.translation.head<2>() - w.cameras.translation.head<2>()).norm(),
            3e-4);
  EXPECT_LT((cal.registration.rotation - w.cameras.rotation).norm(), 5e-4);
  EXPECT_LT((cal.mount_offset - w.board.mount_offset).norm(), 3e-4);
  EXPECT_NEAR(cal.mount_angle, w.board.mount_angle, 1e-3);
  EXPECT_LT(cal.fit.rms, 0.25 * cal.rms_before);
  // t_z is not observable: kept as configured; the face plane seen in that frame instead
  // (typical_lab: face +2 mm, cameras' origin +1 mm in z).
  EXPECT_EQ(cal.registration.translation.z(), 0.0);
  EXPECT_NEAR(cal.face_z, w.board.face_offset - w.cameras.translation.z(), 2e-4);
  EXPECT_GT(cal.rotation_ci95.minCoeff(), 0.0);
}

TEST(CameraRegistration, TheBoardStepFitsTheMountingThroughTheRegistration) {
  // A lab after the cameras step: frames through the identified registration; only the
  // mounting and the face plane are fitted.
  const config::Config c = config::load_config();
  const sim::World w = sim::load_world("typical_lab");
  const CameraCalibration cams = typical_lab_cameras();
  ASSERT_TRUE(cams.ok) << cams.message;
  CommissioningRig rig(c, w, 2);
  const std::vector<Standstill> stills = record_standstills(
      rig, c, registration_poses(c.runtime.home, 8, 0.15, 0.5), 0.5, 0.3, cams.registration);
  RegistrationOptions o;
  o.board_only = true;
  const CameraCalibration b = identify_cameras(c, stills, CameraRegistration{}, o);
  ASSERT_TRUE(b.ok) << b.message;
  EXPECT_TRUE(b.registration.identity());  // not refitted
  EXPECT_LT((b.mount_offset - w.board.mount_offset).norm(), 3e-4);
  EXPECT_NEAR(b.mount_angle, w.board.mount_angle, 1e-3);
  EXPECT_NEAR(b.face_z, w.board.face_offset - w.cameras.translation.z(), 3e-4);
  EXPECT_LT(b.fit.rms, 3e-4);
  EXPECT_EQ(b.rotation_ci95, Vec3::Zero());
}

TEST(CameraRegistration, TooFewPosesAreRefused) {
  const config::Config c = config::load_config();
  std::vector<Standstill> few(typical_lab_stills().stills.begin(),
                              typical_lab_stills().stills.begin() + 3);
  const CameraCalibration cal =
      identify_cameras(c, few, CameraRegistration{}, RegistrationOptions{});
  EXPECT_FALSE(cal.ok);
  EXPECT_EQ(cal.message, "too few poses: 3 given, at least 6 needed");
}

TEST(CameraRegistration, AMarkerMissingIsRefused) {
  const config::Config c = config::load_config();
  std::vector<Standstill> stills = typical_lab_stills().stills;
  stills[4].frames[1] = 0;  // marker 1 not seen at pose 4
  const CameraCalibration cal =
      identify_cameras(c, stills, CameraRegistration{}, RegistrationOptions{});
  EXPECT_FALSE(cal.ok);
  EXPECT_NE(cal.message.find("board marker 1"), std::string::npos) << cal.message;
  EXPECT_NE(cal.message.find("missing at pose 4"), std::string::npos) << cal.message;
}

}  // namespace
}  // namespace dartcatch::calibration

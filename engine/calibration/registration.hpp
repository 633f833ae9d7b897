#pragma once
// The cameras and board steps of commissioning (docs/commissioning.md): the robot commanded
// through N poses; at each standstill the board markers as the cameras see them (board_sighting
// .hpp, averaged over the standstill) against where the forward kinematics x̂ of the encoders and
// the configuration put them,
//
//   r_ij = [x̂_j,xy + R(φ̂_j) d + R(φ̂_j + α) b_i, z_p],   b_i board.yaml markers, z_p surface_z,
//   d, α the board's mounting on the end effector (board.yaml mount).
//
// `fit_rigid` is the Kabsch (Horn) fit of r ≈ R p + t to point pairs (JacobiSVD of the
// cross-covariance, det-corrected), refitted without the pairs whose residual exceeds a robust
// bound (a ghost or a dart marker the board fit took). `identify_cameras` starts from it with the
// configured mounting, then fits R (rotation vector ω), t_x, t_y and the mounting d, α together
// (Levenberg–Marquardt, least_squares.hpp; 95 % intervals from its covariance), dropping pairs
// beyond the robust bound and refitting: the cameras' rotation about z and the mounting angle are
// nearly alike (they differ by ω_z times the board's distance from the origin), which an
// alternation between the two resolves only slowly. The mounting's offset shows only as it turns
// with φ, so the poses span φ. The planar motion cannot
// tell the cameras' height t_z from the face plane z_p (both shift every seen marker's z alike):
// t_z stays as configured and the face plane z_f is fitted instead (for the board step).
//
// Offline: allocates, not real-time safe.

#include <array>
#include <bitset>
#include <string>
#include <vector>

#include "calibration/commissioning_rig.hpp"
#include "common/camera_registration.hpp"
#include "config/config.hpp"
#include "model/dartboard.hpp"

namespace dartcatch::calibration {

/// One standstill of the registration: x̂ and each board marker as the cameras saw it (means
/// over the standstill's frames).
struct Standstill {
  Pose fk = Pose::Zero();                             ///< mean x̂ [m, m, rad]
  std::array<Vec3, model::kMaxBoardMarkers> seen{};   ///< marker i as seen [m]
  std::array<int, model::kMaxBoardMarkers> frames{};  ///< frames that saw marker i
  int board_fits = 0;
  int frames_total = 0;
};

/// Means over the frames captured in [from, to] [s] of `rec` (frames through `registration`).
[[nodiscard]] Standstill standstill(const config::Config& config, const Recording& rec, double from,
                                    double to, const CameraRegistration& registration);

/// The registration's poses: `n` poses spread over the workspace (x, y within `radius`, φ
/// alternating ±`phi`), the first at home + (radius, 0, phi). n ≥ 1.
[[nodiscard]] std::vector<Pose> registration_poses(const Pose& home, int n, double radius,
                                                   double phi);

struct RigidFit {
  bool ok = false;
  Matrix3 rotation = Matrix3::Identity();
  Vec3 translation = Vec3::Zero();
  double rms = 0.0;          ///< residual RMS of the kept pairs [m]
  int used = 0;              ///< pairs kept
  int rejected = 0;          ///< pairs dropped as outliers
  std::vector<bool> inlier;  ///< per pair: kept
};

/// r ≈ R p + t over the pairs (p[k], r[k]) (Kabsch), then refitted without pairs beyond
/// max(`floor`, 4 × 1.4826 × the median residual) until none is dropped. ok = false if fewer
/// than 3 pairs remain or they are collinear.
[[nodiscard]] RigidFit fit_rigid(const std::vector<Vec3>& p, const std::vector<Vec3>& r,
                                 double floor = 5e-4);

struct RegistrationOptions {
  int min_poses = 6;      ///< fewer standstills: refused
  double min_seen = 0.5;  ///< each marker in this fraction of a standstill's frames [1]
  /// The board step: the registration stays as configured; only the mounting d, α and the
  /// face plane z_f are fitted.
  bool board_only = false;
};

struct CameraCalibration {
  bool ok = false;
  std::string message;               ///< why not, if !ok
  CameraRegistration registration;   ///< identified (clock_offset: as configured)
  Vec2 mount_offset = Vec2::Zero();  ///< the mounting fitted with it [m]
  double mount_angle = 0.0;          ///< [rad]
  /// 95 % half-widths (1.96 σ of the Gauss–Newton covariance at the optimum; t_z: 0, not fitted).
  Vec3 rotation_ci95 = Vec3::Zero(), translation_ci95 = Vec3::Zero();
  Vec2 mount_offset_ci95 = Vec2::Zero();
  double mount_angle_ci95 = 0.0;
  /// The face plane in the robot frame the registration defines (t_z as configured) [m].
  double face_z = 0.0, face_z_ci95 = 0.0;
  double rms_before = 0.0;  ///< residual RMS with the configured registration [m]
  RigidFit fit;             ///< the last Kabsch fit
  /// Per standstill: the residual RMS of its markers with the configured registration and
  /// mounting, and with the identified ones (outliers left out) [m] — the fit shown as a plot.
  std::vector<double> pose_rms_before, pose_rms_after;
  int poses = 0;
  int iterations = 0;  ///< Levenberg–Marquardt iterations, over the outlier rounds
};

/// The cameras' registration (and, as a by-product, the board's mounting) from the standstills;
/// `configured` is the registration in force (its t_z is kept, and rms_before is its residual).
/// Refuses (ok = false, message) too few poses, a marker missing at a pose, a degenerate fit.
[[nodiscard]] CameraCalibration identify_cameras(const config::Config& config,
                                                 const std::vector<Standstill>& stills,
                                                 const CameraRegistration& configured,
                                                 const RegistrationOptions& options);

/// Records the registration on the robot: enable, then each pose (shaped moves) with a
/// standstill of `hold` seconds; the last `window` seconds of each are the standstill.
[[nodiscard]] std::vector<Standstill> record_standstills(CommissioningRig& rig,
                                                         const config::Config& config,
                                                         const std::vector<Pose>& poses,
                                                         double hold, double window,
                                                         const CameraRegistration& registration);

}  // namespace dartcatch::calibration

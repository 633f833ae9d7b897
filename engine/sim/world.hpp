#pragma once
// A simulated world that differs from the engine's configuration (issue 17, item 1): the
// truth's deviations from the configuration, read from a world file (resources/worlds/NAME.yaml,
// docs/simulator.md "Worlds"). The engine keeps its configuration; only the simulated world —
// plant, drives, cameras, thrower and board — is built from make_truth(configuration, world).
// `nominal` (every deviation zero) builds exactly the configuration: the simulator of before,
// bit for bit.
//
// Frames: the truth lives in the robot frame (= inertial frame at rest, the frame of the plant
// and the thrower). The cameras report markers in their own frame; the engine takes that frame
// for the robot frame through camera.yaml's registration (identity unless calibrated), so an
// extrinsic offset reaches the engine as a marker offset. The extrinsic here is absolute (where
// the cameras are), not relative to camera.yaml's.
//
// Relative deviations are named *_relative (true = configured · (1 + value)), additive ones
// *_offset or by their quantity (units in the key's comment and in docs/simulator.md). Random
// parts (the reflection spots) are drawn from the world's `seed`, so a world is reproducible.
// Parsing allocates and throws ConfigError naming file, key and range; not real-time.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "common/config_node.hpp"
#include "common/types.hpp"
#include "model/dart_model.hpp"
#include "model/dartboard.hpp"
#include "model/robot_params.hpp"
#include "sim/camera_params.hpp"
#include "sim/drive_params.hpp"
#include "sim/sim_params.hpp"

namespace dartcatch::sim {

/// Fixed reflection spots of the cameras' strobes near one site (the board's wires, the
/// thrower's watch or ring): `spots` points placed from the world seed within `radius` of the
/// site, each seen as a marker in a frame with `probability`.
struct ReflectionSite {
  int spots = 0;             ///< [1] (0..kMaxReflectionSpots)
  double radius = 0.0;       ///< [m]
  double probability = 0.0;  ///< per spot and frame [1]
};

/// Markers hidden near one site (the board's edge and the thrower's hand): a dart marker within
/// `distance` is missing in a frame with `probability`, on top of camera.yaml's missing chain.
struct OcclusionZone {
  double distance = 0.0;     ///< [m]
  double probability = 0.0;  ///< per marker and frame [1]
};

struct CameraDeviation {
  /// The cameras' frame in the robot frame: a point the cameras report at p_c is at
  /// r = R(rotation)·p_c + translation (rotation vector, small angles) [m], [rad].
  Vec3 translation = Vec3::Zero();
  Vec3 rotation = Vec3::Zero();
  double clock_offset = 0.0;   ///< reported capture time − true mid-exposure time [s]
  double extra_latency = 0.0;  ///< added to camera.yaml latency.min and .max [s]
  double noise_factor = 1.0;   ///< camera.yaml noise_sigma × this [1] (the EKF's R is not)
  ReflectionSite board_reflections;
  ReflectionSite hand_reflections;
  OcclusionZone board_occlusion;
  OcclusionZone hand_occlusion;
};

struct BoardDeviation {
  Vec2 mount_offset = Vec2::Zero();  ///< board centre in end-effector coordinates [m]
  double mount_angle = 0.0;          ///< board rotation on the end effector [rad]
  double face_offset = 0.0;          ///< true face plane z − board.yaml surface_z [m]
};

/// true = configured · (1 + value) [1].
struct PlantDeviation {
  double ee_mass_relative = 0.0;          ///< robot.yaml disk.mass
  double ee_inertia_relative = 0.0;       ///< robot.yaml disk.inertia_z
  double winch_inertia_relative = 0.0;    ///< robot.yaml winch.inertia
  double cable_stiffness_relative = 0.0;  ///< simulator.yaml cables.axial_stiffness
  double torque_constant_relative = 0.0;  ///< produced / commanded motor torque − 1
  double frame_frequency_relative = 0.0;  ///< simulator.yaml frame.frequency
  double frame_damping_relative = 0.0;    ///< simulator.yaml frame.damping
  /// simulator.yaml surface_friction: its static, Coulomb and viscous force and torque (the
  /// controller's friction_compensation stays)
  double surface_friction_relative = 0.0;
};

struct DartDeviation {
  double C_f_relative = 0.0;  ///< dart.yaml aerodynamics.lift [1]
  double C_d_relative = 0.0;  ///< dart.yaml aerodynamics.damping [1]
  double C_l_relative = 0.0;  ///< dart.yaml aerodynamics.lever [1]
  double l_T_offset = 0.0;    ///< geometry.tip_length [m]
  double l_D_offset = 0.0;    ///< geometry.marker_f_offset [m]
  double l_B_offset = 0.0;    ///< geometry.marker_fm_distance [m]
  double l_S_offset = 0.0;    ///< geometry.marker_mb_distance [m]
};

struct World {
  std::string name = "nominal";
  std::uint64_t seed = 0;  ///< places the reflection spots
  CameraDeviation cameras;
  BoardDeviation board;
  PlantDeviation plant;
  DartDeviation dart;
};

/// The folder of the shipped worlds (resources/worlds).
[[nodiscard]] std::filesystem::path default_worlds_dir();
/// Reads a world file; every section and key is optional (absent: no deviation), unknown keys
/// are refused. Throws ConfigError naming file, key and range.
[[nodiscard]] World parse_world(const ConfigNode& node);
/// A world by name (resources/worlds/NAME.yaml; names are [A-Za-z0-9_-]) or by path (anything
/// with a '/' or ending in .yaml). An unknown name is a ConfigError listing the shipped ones.
[[nodiscard]] World load_world(std::string_view name_or_path,
                               const std::filesystem::path& dir = default_worlds_dir());

/// Where the board sits on the end effector: the board pose [x, y, φ] (a board point b lands at
/// r + R(φ) b) of the end-effector pose `ee`. Exact identity when the mounting is nominal.
struct BoardMount {
  Vec2 offset = Vec2::Zero();
  double angle = 0.0;
  [[nodiscard]] Pose board_pose(const Pose& ee) const;
};

/// The parameters the simulated world runs on.
struct Truth {
  model::RobotParams robot;
  SimParams simulator;
  DriveParams drives;
  CameraParams camera;
  model::DartParams dart;
  model::BoardParams board;
  BoardMount mount;
};

/// The configured parameters the truth is built from (the engine's configuration).
struct Configured {
  const model::RobotParams& robot;
  const SimParams& simulator;
  const DriveParams& drives;
  const CameraParams& camera;
  const model::DartParams& dart;
  const model::BoardParams& board;
};

/// The truth of `world` built on the configuration `c`; for a nominal world, exactly `c`.
/// Throws ConfigError (naming the world) if a deviation makes a parameter impossible.
[[nodiscard]] Truth make_truth(const Configured& c, const World& world);

}  // namespace dartcatch::sim

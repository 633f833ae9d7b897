#include "sim/world.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "common/camera_registration.hpp"
#include "sim/throw_sampling.hpp"

namespace dartcatch::sim {
namespace {

/// Largest relative deviation of a world [1]: ±50 % keeps every mass, stiffness and constant
/// positive.
constexpr double kRelative = 0.5;

double relative(const ConfigNode& n, const char* key) {
  return n.has(key) ? n.number(key, -kRelative, kRelative, "1 (true = configured · (1 + value))")
                    : 0.0;
}
double optional_number(const ConfigNode& n, const char* key, double lo, double hi, const char* unit,
                       double absent = 0.0) {
  return n.has(key) ? n.number(key, lo, hi, unit) : absent;
}
template <int N>
Eigen::Matrix<double, N, 1> optional_vector(const ConfigNode& n, const char* key, double lo,
                                            double hi, const char* unit) {
  return n.has(key) ? n.vector<N>(key, lo, hi, unit) : Eigen::Matrix<double, N, 1>::Zero();
}

/// Reads the optional mapping `key` of `n` with `read`, then refuses its unknown keys.
template <class Read>
void section(const ConfigNode& n, const char* key, Read read) {
  if (!n.has(key)) return;
  const ConfigNode s = n.child(key);
  read(s);
  s.reject_unknown_keys();
}

ReflectionSite parse_reflections(const ConfigNode& n) {
  ReflectionSite r;
  r.spots = static_cast<int>(n.integer("spots", 0, kMaxReflectionSpots));
  r.radius = n.number("radius", 0.0, 0.5, "m");
  r.probability = n.number("probability", 0.0, 1.0, "1 (per spot and frame)");
  return r;
}

OcclusionZone parse_occlusion(const ConfigNode& n) {
  OcclusionZone o;
  o.distance = n.number("distance", 0.0, 0.5, "m");
  o.probability = n.number("probability", 0.0, 1.0, "1 (per marker and frame)");
  return o;
}

bool valid_name(std::string_view name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_' || ch == '-';
  });
}

std::string shipped_worlds(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void place_reflections(ThrowRng& rng, const ReflectionSite& site, bool on_board, double board_z,
                       CameraWorldEffects::Spots& out) {
  out.count = site.spots;
  out.probability = site.probability;
  for (int i = 0; i < site.spots; ++i) {
    Vec3& p = out.points[static_cast<std::size_t>(i)];
    if (on_board) {  // on the face, uniform over the disc: board x, y and the robot frame's z
      const double r = site.radius * std::sqrt(rng.uniform());
      const double a = rng.uniform(0.0, 2.0 * std::numbers::pi);
      p = Vec3(r * std::cos(a), r * std::sin(a), board_z + kWireHeight);
    } else {  // uniform in the ball around the hand
      const Vec3 d(rng.normal(), rng.normal(), rng.normal());
      p = site.radius * std::cbrt(rng.uniform()) * d.normalized();
    }
  }
}

}  // namespace

std::filesystem::path default_worlds_dir() { return DARTCATCH_WORLDS_DIR; }

World parse_world(const ConfigNode& node) {
  World w;
  if (node.has("seed")) w.seed = static_cast<std::uint64_t>(node.integer("seed", 0, 1L << 40));
  if (node.has("description")) (void)node.text("description");
  section(node, "cameras", [&](const ConfigNode& c) {
    CameraDeviation& d = w.cameras;
    section(c, "extrinsic", [&](const ConfigNode& e) {
      d.translation = optional_vector<3>(e, "translation", -0.1, 0.1, "m");
      d.rotation = optional_vector<3>(e, "rotation", -0.1, 0.1, "rad (rotation vector)");
    });
    d.clock_offset = optional_number(c, "clock_offset", -0.1, 0.1, "s");
    d.extra_latency = optional_number(c, "extra_latency", 0.0, 0.03, "s");
    d.noise_factor = optional_number(c, "noise_factor", 0.1, 10.0, "1", 1.0);
    section(c, "reflections", [&](const ConfigNode& r) {
      section(r, "board", [&](const ConfigNode& s) { d.board_reflections = parse_reflections(s); });
      section(r, "hand", [&](const ConfigNode& s) { d.hand_reflections = parse_reflections(s); });
    });
    section(c, "occlusion", [&](const ConfigNode& o) {
      section(o, "board", [&](const ConfigNode& s) { d.board_occlusion = parse_occlusion(s); });
      section(o, "hand", [&](const ConfigNode& s) { d.hand_occlusion = parse_occlusion(s); });
    });
  });
  section(node, "board", [&](const ConfigNode& b) {
    w.board.mount_offset = optional_vector<2>(b, "mount_offset", -0.05, 0.05, "m");
    w.board.mount_angle = optional_number(b, "mount_angle", -0.1, 0.1, "rad");
    w.board.face_offset = optional_number(b, "face_offset", -0.05, 0.05, "m");
  });
  section(node, "plant_relative", [&](const ConfigNode& p) {
    PlantDeviation& d = w.plant;
    d.ee_mass_relative = relative(p, "ee_mass");
    d.ee_inertia_relative = relative(p, "ee_inertia");
    d.winch_inertia_relative = relative(p, "winch_inertia");
    d.cable_stiffness_relative = relative(p, "cable_stiffness");
    d.torque_constant_relative = relative(p, "torque_constant");
    d.frame_frequency_relative = relative(p, "frame_frequency");
    d.frame_damping_relative = relative(p, "frame_damping");
    d.surface_friction_relative = relative(p, "surface_friction");
  });
  section(node, "dart", [&](const ConfigNode& dart) {
    section(dart, "aerodynamics_relative", [&](const ConfigNode& a) {
      w.dart.C_f_relative = relative(a, "lift");
      w.dart.C_d_relative = relative(a, "damping");
      w.dart.C_l_relative = relative(a, "lever");
    });
    section(dart, "geometry_offset", [&](const ConfigNode& g) {
      w.dart.l_T_offset = optional_number(g, "tip_length", -0.01, 0.01, "m");
      w.dart.l_D_offset = optional_number(g, "marker_f_offset", -0.01, 0.01, "m");
      w.dart.l_B_offset = optional_number(g, "marker_fm_distance", -0.01, 0.01, "m");
      w.dart.l_S_offset = optional_number(g, "marker_mb_distance", -0.01, 0.01, "m");
    });
  });
  node.reject_unknown_keys();
  return w;
}

World load_world(std::string_view name_or_path, const std::filesystem::path& dir) {
  const std::string arg(name_or_path);
  const bool is_path = arg.find('/') != std::string::npos ||
                       (arg.size() > 5 && arg.compare(arg.size() - 5, 5, ".yaml") == 0);
  std::filesystem::path file;
  if (is_path) {
    file = arg;
    if (!std::filesystem::exists(file)) throw ConfigError(arg + ": no such world file");
  } else {
    file = dir / (arg + ".yaml");
    if (!valid_name(arg) || !std::filesystem::exists(file)) {
      throw ConfigError("unknown world '" + arg + "': one of " + shipped_worlds(dir) + " (" +
                        dir.string() + ") or the path of a world file");
    }
  }
  World w = parse_world(ConfigNode::load_file(file.string()));
  w.name = is_path ? file.string() : arg;
  return w;
}

Pose BoardMount::board_pose(const Pose& ee) const {
  if (offset.isZero() && angle == 0.0) return ee;
  return model::mounted_board_pose(ee, offset, angle);
}

Truth make_truth(const Configured& c, const World& w) {
  Truth t{c.robot, c.simulator, c.drives, c.camera, c.dart, c.board, BoardMount{}};
  const PlantDeviation& p = w.plant;
  t.robot.ee_mass *= 1.0 + p.ee_mass_relative;
  t.robot.ee_inertia *= 1.0 + p.ee_inertia_relative;
  t.robot.winch_inertia *= 1.0 + p.winch_inertia_relative;
  t.simulator.cables.axial_stiffness *= 1.0 + p.cable_stiffness_relative;
  t.simulator.frame.frequency *= 1.0 + p.frame_frequency_relative;
  t.simulator.frame.damping *= 1.0 + p.frame_damping_relative;
  sim::SurfaceFriction& f = t.simulator.friction;
  for (double* v : {&f.static_force, &f.coulomb_force, &f.viscous, &f.static_torque,
                    &f.coulomb_torque, &f.viscous_torque}) {
    *v *= 1.0 + p.surface_friction_relative;
  }
  t.drives.torque_gain *= 1.0 + p.torque_constant_relative;

  const DartDeviation& d = w.dart;
  t.dart.C_f *= 1.0 + d.C_f_relative;
  t.dart.C_d *= 1.0 + d.C_d_relative;
  t.dart.C_l *= 1.0 + d.C_l_relative;
  t.dart.l_T += d.l_T_offset;
  t.dart.l_D += d.l_D_offset;
  t.dart.l_B += d.l_B_offset;
  t.dart.l_S += d.l_S_offset;

  t.board.surface_z += w.board.face_offset;
  t.mount.offset = w.board.mount_offset;
  t.mount.angle = w.board.mount_angle;

  const CameraDeviation& cd = w.cameras;
  CameraParams& cam = t.camera;
  cam.noise_sigma *= cd.noise_factor;
  cam.latency_min += cd.extra_latency;
  cam.latency_max += cd.extra_latency;
  CameraWorldEffects& fx = cam.world;
  if (!cd.translation.isZero() || !cd.rotation.isZero()) {
    fx.extrinsic = true;
    fx.robot_to_camera = rotation_from_vector(cd.rotation).transpose();
    fx.camera_origin = cd.translation;
  }
  fx.clock_offset_ns = std::llround(cd.clock_offset * 1e9);
  ThrowRng rng(w.seed);
  place_reflections(rng, cd.board_reflections, true, t.board.surface_z, fx.board_spots);
  place_reflections(rng, cd.hand_reflections, false, 0.0, fx.hand_spots);
  fx.board_occlusion_distance = cd.board_occlusion.distance;
  fx.board_occlusion_probability = cd.board_occlusion.probability;
  fx.hand_occlusion_distance = cd.hand_occlusion.distance;
  fx.hand_occlusion_probability = cd.hand_occlusion.probability;
  fx.board_surface_z = t.board.surface_z;
  fx.board_face_radius = t.board.face_radius;
  // The board's markers sit on the true board: its mounting (the board pose) and face plane.
  cam.face_marker_count = t.board.marker_count;
  cam.face_markers = t.board.markers;
  cam.face_marker_z = t.board.surface_z;
  return t;
}

}  // namespace dartcatch::sim

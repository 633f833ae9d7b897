// `dartcatch-cli calibrate STEP`: the commissioning procedures of issue 18 (docs/commissioning.md).
// Each step identifies keys the configuration lacks from what the engine receives (camera
// frames through its own tracking chain), writes a complete configuration folder with them into
// --out DIR (validated by reading it back through the engine's loader), DIR/overlay.yaml with
// the identified keys alone, and DIR/report.json (fit, residuals, confidence intervals, before
// and after; in simulation the world's truth beside them — used for the report only).
//
// Steps: cameras (camera.yaml extrinsic: the camera↔robot registration over N standstills),
// board (board.yaml mount and surface_z), frame (shaper.yaml frequency, damping: thesis
// Sect. 7.3), latency (camera.yaml clock_offset), dart (C_f, C_d, C_l of dart.yaml, thesis
// Eq. 6.20, and the marker spacing l_B, l_S, Eq. 6.10, from simulated flights or throw logs), and
// all (the five in that order, each on the configuration the steps before it identified).
// Where the cameras, board, frame and latency steps run: the simulated world (--world), or a
// robot over its sockets — --camera (NatNet server) and --drives (UDP drive-bus peer) as
// `realtime` takes them, or a configuration whose drives.yaml bus.backend is udp and whose
// runtime.yaml camera.source is natnet: dartcatch-sim, or Motive and a drive gateway
// (calibration::make_robot_link). On a robot the report has no truth; the dart step's flights are
// then the robot's throw logs (--logs).
// Exit status: 0 identified and written; 2 bad input; 3 the data cannot support the fit (the
// refusal's reason on stderr and in DIR/report.json; no configuration written); 4 the robot did
// not answer or stopped the step (a fault; the reason on stderr).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calibration/clock_offset.hpp"
#include "calibration/commissioning_rig.hpp"
#include "calibration/config_overlay.hpp"
#include "calibration/dart_fit.hpp"
#include "calibration/dart_flights.hpp"
#include "calibration/frame_mode.hpp"
#include "calibration/oscillation_fit.hpp"
#include "calibration/registration.hpp"
#include "cli/commands.hpp"
#include "cli/engine_setup.hpp"
#include "cli/json_output.hpp"
#include "common/camera_registration.hpp"
#include "config/config.hpp"
#include "runtime/sim_world.hpp"
#include "sim/world.hpp"

namespace dartcatch::cli {
namespace {

/// Options every step shares.
struct StepOptions {
  std::string world = "nominal";
  std::optional<std::uint64_t> world_seed;
  std::uint64_t seed = 1;
  std::string out;
  std::string camera;     ///< a robot: NatNet server IPv4[:PORT]
  std::string multicast;  ///< a robot: camera frames from this multicast group
  std::string drives;     ///< a robot: UDP drive-bus peer IPv4[:PORT]
};

/// The steps run on a robot: its endpoints are given, or the configuration names one.
bool on_robot(const StepOptions& o, const config::Config& c) {
  return !o.camera.empty() || !o.drives.empty() ||
         (c.drive_bus.backend == io::DriveBusBackend::kUdp &&
          c.runtime.camera_source == runtime::CameraSourceKind::kNatNet);
}

/// `robot`: the step moves the robot (cameras, board, frame, latency, all), so it takes a
/// robot's endpoints instead of a simulated world.
void add_step_options(CLI::App* cmd, StepOptions& o, bool robot = true) {
  add_world_option(cmd, o.world);
  CLI::Option* world_seed =
      cmd->add_option("--world-seed", o.world_seed,
                      "replace the world file's seed (it places the reflection spots)");
  CLI::Option* seed = cmd->add_option("--seed", o.seed, "seed of the simulation (throws, noise)")
                          ->capture_default_str();
  cmd->add_option("--out", o.out, "folder for the configuration, overlay.yaml and report.json")
      ->required();
  if (!robot) return;
  CLI::Option* camera = cmd->add_option(
      "--camera", o.camera,
      "a robot: NatNet camera server IPv4[:PORT] (Motive, dartcatch-sim); with --camera or "
      "--drives the step moves that robot and nothing is simulated");
  cmd->add_option("--multicast", o.multicast, "a robot: camera frames from this multicast group");
  CLI::Option* drives =
      cmd->add_option("--drives", o.drives, "a robot: UDP drive-bus peer IPv4[:PORT]");
  for (CLI::Option* robot_option : {camera, drives}) {
    for (CLI::Option* sim_option : {cmd->get_option("--world"), world_seed, seed})
      robot_option->excludes(sim_option);
  }
}

[[noreturn]] void fail(const char* step, const std::string& m, int code = 2) {
  std::cerr << "calibrate " << step << ": " << m << '\n';
  throw CLI::RuntimeError(code);
}

void write_report(const std::filesystem::path& dir, const Json& report) {
  std::filesystem::create_directories(dir);
  std::ofstream out(dir / "report.json", std::ios::trunc);
  out << report.dump(2) << '\n';
  if (!out) throw std::runtime_error((dir / "report.json").string() + ": cannot write the file");
}

sim::World load_world_or_fail(const char* step, const StepOptions& o) {
  try {
    sim::World w = sim::load_world(o.world);
    if (o.world_seed) w.seed = *o.world_seed;
    return w;
  } catch (const ConfigError& e) {
    fail(step, std::string("--world: ") + e.what());
  }
}

Json num(double v) { return json_number(v); }

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// What a step found: the report section, and the keys it identified.
struct StepResult {
  bool ok = false;
  std::string refusal;  ///< why not, if !ok
  Json report;          ///< step, status, source, fit, parameters, …
  std::vector<calibration::Assignment> assignments;
};

/// The value of an identified key in a configuration the engine loaded (the read-back check).
/// `index` selects a list key's element.
double read_back(const config::Config& c, const std::string& key, std::size_t index) {
  const CameraRegistration& reg = c.camera.registration;
  if (key == "shaper.frequency") return c.shaper.frequency;
  if (key == "shaper.damping") return c.shaper.damping;
  if (key == "camera.extrinsic.translation")
    return reg.translation[static_cast<Eigen::Index>(index)];
  if (key == "camera.extrinsic.rotation") return reg.rotation[static_cast<Eigen::Index>(index)];
  if (key == "camera.clock_offset") return reg.clock_offset;
  if (key == "board.mount.offset") return c.board.mount_offset[static_cast<Eigen::Index>(index)];
  if (key == "board.mount.angle") return c.board.mount_angle;
  if (key == "board.surface_z") return c.board.surface_z;
  if (key == "dart.aerodynamics.lift") return c.dart.C_f;
  if (key == "dart.aerodynamics.damping") return c.dart.C_d;
  if (key == "dart.aerodynamics.lever") return c.dart.C_l;
  if (key == "dart.geometry.marker_fm_distance") return c.dart.l_B;
  if (key == "dart.geometry.marker_mb_distance") return c.dart.l_S;
  if (key == "dart.geometry.marker_f_offset") return c.dart.l_D;
  if (key == "runtime.homing.motor_angles") {
    return c.runtime.homing_motor_angles
               ? (*c.runtime.homing_motor_angles)[static_cast<Eigen::Index>(index)]
               : kNaN;
  }
  throw std::logic_error("calibrate: no read-back for " + key);
}

/// Fails unless `written` reads every assignment back.
void check_read_back(const char* step, const config::Config& written,
                     const std::vector<calibration::Assignment>& assignments) {
  for (const calibration::Assignment& a : assignments) {
    const std::vector<double> want = a.values.empty() ? std::vector<double>{a.value} : a.values;
    for (std::size_t i = 0; i < want.size(); ++i) {
      const double got = read_back(written, a.key, i);
      if (std::abs(got - want[i]) > 1e-6 * std::abs(want[i]) + 1e-12) {
        fail(step, "the written configuration reads " + a.key + " = " +
                       calibration::yaml_number(got) + ", not " +
                       calibration::yaml_number(want[i]));
      }
    }
  }
}

/// A step run on its own: refused → report.json only, exit 3; identified → the folder, the
/// overlay and report.json.
void write_step(const char* step, const config::LoadedConfig& loaded, StepResult r,
                const std::filesystem::path& dir) {
  if (!r.ok) {
    write_report(dir, r.report);
    fail(step, r.refusal + " (report: " + (dir / "report.json").string() + ")", 3);
  }
  const config::Config written =
      calibration::write_calibrated_config(loaded.texts, r.assignments, dir);
  check_read_back(step, written, r.assignments);
  r.report["written"] = {{"config_dir", dir.string()},
                         {"overlay", (dir / "overlay.yaml").string()}};
  write_report(dir, r.report);
  std::printf("  written: %s (use --config %s)\n", dir.string().c_str(), dir.string().c_str());
}

/// report.json "plot": the fit as the window's calibration wizard draws it — series of (x, y)
/// in the units the labels name; `points`: markers, not a line.
struct PlotSeries {
  std::string name;
  std::vector<double> x, y;
  bool points = false;
};

Json plot_json(const std::string& title, const std::string& x_label, const std::string& y_label,
               const std::vector<PlotSeries>& series) {
  Json out = Json::array();
  for (const PlotSeries& s : series) {
    Json x = Json::array(), y = Json::array();
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      x.push_back(num(s.x[i]));
      y.push_back(num(s.y[i]));
    }
    out.push_back({{"name", s.name}, {"x", x}, {"y", y}, {"points", s.points}});
  }
  return {{"title", title}, {"x_label", x_label}, {"y_label", y_label}, {"series", out}};
}

/// Values × 1e3 (m → mm).
std::vector<double> mm(const std::vector<double>& v) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = 1e3 * v[i];
  return out;
}

/// 1, 2, …, n.
std::vector<double> ordinals(std::size_t n) {
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<double>(i + 1);
  return out;
}

/// The registration steps' plot: each pose's residual RMS before and after the fit.
Json pose_residual_plot(const calibration::CameraCalibration& c) {
  return plot_json("board markers against the forward kinematics, per pose", "pose",
                   "residual RMS [mm]",
                   {{"configured", ordinals(c.pose_rms_before.size()), mm(c.pose_rms_before), true},
                    {"identified", ordinals(c.pose_rms_after.size()), mm(c.pose_rms_after), true}});
}

/// One identified number of the robot steps and what the report says about it.
struct Row {
  std::string key;  ///< the configuration key (a list's element: key[i])
  double before = 0.0, after = 0.0, ci95 = 0.0;
  double truth = 0.0;      ///< the world's value (simulation; the report only)
  double tolerance = 0.0;  ///< |after − truth| allowed, in the key's unit
  std::string unit;
};

/// The rows of report.json; a row's truth only in simulation (a robot's truth is NaN).
Json rows_json(const std::vector<Row>& rows) {
  Json params = Json::array();
  for (const Row& r : rows) {
    Json j = {{"key", r.key},
              {"unit", r.unit},
              {"before", num(r.before)},
              {"after", num(r.after)},
              {"ci95", num(r.ci95)}};
    if (!std::isnan(r.truth)) {
      const double err = r.after - r.truth;
      j["truth"] = {{"world", num(r.truth)},
                    {"error", num(err)},
                    {"tolerance", num(r.tolerance)},
                    {"within_tolerance", std::abs(err) <= r.tolerance}};
    }
    params.push_back(std::move(j));
  }
  return params;
}

void print_rows(const std::vector<Row>& rows) {
  const bool truth = !rows.empty() && !std::isnan(rows.front().truth);
  std::printf("  %-34s %11s %11s %10s", "key", "before", "after", "ci95");
  std::printf(truth ? " %11s %10s %10s\n" : "\n", "truth", "error", "tolerance");
  for (const Row& r : rows) {
    std::printf("  %-34s %11.5g %11.5g %10.3g", r.key.c_str(), r.before, r.after, r.ci95);
    if (!truth) {
      std::printf("\n");
      continue;
    }
    std::printf(" %11.5g %+10.3g %10.3g%s\n", r.truth, r.after - r.truth, r.tolerance,
                std::abs(r.after - r.truth) <= r.tolerance ? "" : "  (outside)");
  }
}

/// What a robot step's rig ran on, for its report.
struct RigRun {
  bool robot = false;
  std::string link;    ///< calibration::RigLink::describe()
  int recoveries = 0;  ///< drive-bus stalls the rig recovered from (a robot)
  /// A robot homed at home without runtime.yaml homing.motor_angles: what its encoders read
  /// there, which the step writes so that the next master homes the same way.
  std::optional<CableVector> home_reference;
  calibration::RigTiming timing;  ///< a robot's control cycles
  /// The world's value in simulation; NaN on a robot (nobody knows its truth).
  [[nodiscard]] double truth(double world_value) const { return robot ? kNaN : world_value; }
};

Json source_json(const StepOptions& o, const sim::World& world, const RigRun* run = nullptr) {
  if (run != nullptr && run->robot) {
    const calibration::RigTiming& t = run->timing;
    return {{"kind", "robot"},
            {"link", run->link},
            {"drive_fault_recoveries", run->recoveries},
            {"control_cycles",
             {{"cycles", t.cycles},
              {"overruns", t.overruns},
              {"skipped", t.skipped},
              {"longest_gap_ms", num(1e3 * t.longest_gap)},
              {"longest_gap_end_s", num(t.longest_gap_at)}}}};
  }
  return {{"kind", "simulation"}, {"world", o.world}, {"world_seed", world.seed}, {"seed", o.seed}};
}

/// A robot step that homed at home records the encoders' reading there (runtime.yaml
/// homing.motor_angles) with what it identified: a master that starts later — the next step, the
/// engine — homes where this one did, wherever the board then stands (a robot's standstill is
/// never exactly home: homing at home again at every start would add up its errors).
void record_homing(StepResult& r, const RigRun& run) {
  if (!r.ok || !run.home_reference) return;
  const CableVector& xi = *run.home_reference;
  r.assignments.push_back({"runtime.homing.motor_angles", 0.0, {xi.begin(), xi.end()}});
  Json angles = Json::array();
  for (double v : xi) angles.push_back(num(v));
  r.report["homing"] = {
      {"key", "runtime.homing.motor_angles"},
      {"motor_angles", angles},
      {"why", "the encoders' reading with the board at home, where this step homed"}};
  std::printf(
      "  runtime.homing.motor_angles recorded: the encoders at home, for every later start\n");
}

/// Runs `record` (CommissioningRig& → the recording) on this step's rig: the simulated world with
/// `seed`, or the robot (on_robot). The rig is gone (a robot's drives disabled) when it returns.
/// A robot that cannot be reached or a fault that stops the step: exit 4 with the reason.
template <typename Record>
auto on_rig(const char* step, const config::Config& cfg, const sim::World& world,
            const StepOptions& o, std::uint64_t seed, RigRun& run, Record record) {
  run.robot = on_robot(o, cfg);
  try {
    std::unique_ptr<calibration::RigLink> link;
    if (run.robot) {
      runtime::RobotEngineOptions ro;
      ro.camera_server = o.camera;
      ro.camera_multicast = o.multicast;
      ro.drive_peer = o.drives;
      link = calibration::make_robot_link(cfg, ro);
    } else {
      link = calibration::make_simulated_link(cfg, world, seed);
    }
    calibration::CommissioningRig rig(cfg, std::move(link));
    run.link = rig.link().describe();
    if (run.robot) std::printf("calibrate %s: on the robot (%s)\n", step, run.link.c_str());
    auto recorded = record(rig);
    run.recoveries = rig.recoveries();
    run.timing = rig.link().timing();
    if (run.robot && !cfg.runtime.homing_motor_angles) run.home_reference = rig.home_reference();
    return recorded;
  } catch (const CLI::Error&) {
    throw;
  } catch (const std::invalid_argument& e) {
    fail(step, e.what());
  } catch (const std::runtime_error& e) {
    fail(step, std::string(run.robot ? "the robot: " : "") + e.what(), 4);
  }
}

/// The report of a robot step; `rows` empty when refused.
StepResult robot_result(const char* step, bool ok, const std::string& refusal, Json source,
                        Json fit, const std::vector<Row>& rows, double wall) {
  StepResult r;
  r.ok = ok;
  r.refusal = refusal;
  r.report["step"] = step;
  r.report["status"] = ok ? "identified" : "refused";
  if (!ok) r.report["refusal"] = refusal;
  r.report["source"] = std::move(source);
  r.report["fit"] = std::move(fit);
  r.report["parameters"] = rows_json(rows);
  r.report["wall_seconds"] = num(wall);
  return r;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const char* kAxis[3] = {"[0]", "[1]", "[2]"};

/// The fit section of the cameras and board steps.
Json registration_fit_json(const char* method, const calibration::CameraCalibration& c) {
  return {{"method", method},
          {"poses", c.poses},
          {"markers_used", c.fit.used},
          {"markers_rejected", c.fit.rejected},
          {"iterations", c.iterations},
          {"residual_rms_mm_before", num(1e3 * c.rms_before)},
          {"residual_rms_mm_after", num(1e3 * c.fit.rms)}};
}

// ---------------------------------------------------------------------------------------------
// cameras: camera.yaml extrinsic

/// Documented tolerances (docs/commissioning.md "calibrate cameras"): per axis.
constexpr double kExtrinsicTranslationTolerance = 3e-4;  ///< [m]
constexpr double kExtrinsicRotationTolerance = 5e-4;     ///< [rad]

struct CamerasOptions {
  StepOptions common;
  int poses = 12;
  double radius = 0.15;  ///< [m]
  double phi = 0.5;      ///< [rad]
  double hold = 0.5;     ///< [s]
  double window = 0.3;   ///< [s]
  calibration::RegistrationOptions fit;
};

StepResult cameras_step(const config::Config& cfg, const sim::World& world,
                        const CamerasOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.poses <= 0)
    fail("cameras", "--poses must be positive (got " + std::to_string(o.poses) + ")");
  // The frames as the cameras report them: the registration is what this step identifies.
  RigRun run;
  const std::vector<calibration::Standstill> stills =
      on_rig("cameras", cfg, world, o.common, o.common.seed, run, [&](auto& rig) {
        return calibration::record_standstills(
            rig, cfg, calibration::registration_poses(cfg.runtime.home, o.poses, o.radius, o.phi),
            o.hold, o.window, CameraRegistration{});
      });
  const CameraRegistration& before = cfg.camera.registration;
  const calibration::CameraCalibration c =
      calibration::identify_cameras(cfg, stills, before, o.fit);
  std::vector<Row> rows;
  if (c.ok) {
    for (int i = 0; i < 2; ++i) {
      rows.push_back({std::string("camera.extrinsic.translation") + kAxis[i], before.translation[i],
                      c.registration.translation[i], c.translation_ci95[i],
                      run.truth(world.cameras.translation[i]), kExtrinsicTranslationTolerance,
                      "m"});
    }
    for (int i = 0; i < 3; ++i) {
      rows.push_back({std::string("camera.extrinsic.rotation") + kAxis[i], before.rotation[i],
                      c.registration.rotation[i], c.rotation_ci95[i],
                      run.truth(world.cameras.rotation[i]), kExtrinsicRotationTolerance, "rad"});
    }
  }
  Json fit = registration_fit_json(
      "Kabsch (JacobiSVD) start, then Levenberg-Marquardt of the rotation, t_x, t_y, the "
      "mounting and the face plane, robust outlier rejection",
      c);
  fit.update(
      Json{{"translation_z", "not observable from a planar motion: kept as configured (" +
                                 calibration::yaml_number(before.translation.z()) + " m)"},
           {"mount_offset_mm", {num(1e3 * c.mount_offset.x()), num(1e3 * c.mount_offset.y())}},
           {"mount_angle_mrad", num(1e3 * c.mount_angle)},
           {"face_z_mm", num(1e3 * c.face_z)}});
  StepResult r = robot_result("cameras", c.ok, c.message, source_json(o.common, world, &run), fit,
                              rows, seconds_since(t0));
  record_homing(r, run);
  r.report["source"]["poses"] = o.poses;
  r.report["plot"] = pose_residual_plot(c);
  if (!c.ok) return r;
  const Vec3 t(c.registration.translation.x(), c.registration.translation.y(),
               before.translation.z());
  r.assignments.push_back({"camera.extrinsic.translation", 0.0, {t.x(), t.y(), t.z()}});
  r.assignments.push_back(
      {"camera.extrinsic.rotation",
       0.0,
       {c.registration.rotation.x(), c.registration.rotation.y(), c.registration.rotation.z()}});
  std::printf(
      "calibrate cameras: %d poses, residual RMS %.3f mm -> %.3f mm (%d markers, %d "
      "rejected); t_z kept (not observable)\n",
      c.poses, 1e3 * c.rms_before, 1e3 * c.fit.rms, c.fit.used, c.fit.rejected);
  print_rows(rows);
  return r;
}

// ---------------------------------------------------------------------------------------------
// board: board.yaml mount, surface_z

constexpr double kMountOffsetTolerance = 3e-4;  ///< [m] per axis
constexpr double kMountAngleTolerance = 1e-3;   ///< [rad]
constexpr double kFaceTolerance = 3e-4;         ///< [m]

StepResult board_step(const config::Config& cfg, const sim::World& world, const CamerasOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.poses <= 0) fail("board", "--poses must be positive (got " + std::to_string(o.poses) + ")");
  // The frames through camera.yaml's registration, as the engine takes them.
  RigRun run;
  const std::vector<calibration::Standstill> stills =
      on_rig("board", cfg, world, o.common, o.common.seed + 1, run, [&](auto& rig) {
        return calibration::record_standstills(
            rig, cfg, calibration::registration_poses(cfg.runtime.home, o.poses, o.radius, o.phi),
            o.hold, o.window, cfg.camera.registration);
      });
  calibration::RegistrationOptions fo = o.fit;
  fo.board_only = true;
  const calibration::CameraCalibration c =
      calibration::identify_cameras(cfg, stills, CameraRegistration{}, fo);
  // The truth in the engine's frame: the world's mounting; its face plane seen through the
  // cameras' true height and the configured one (only their difference shows: t_z).
  const double true_face = cfg.board.surface_z + world.board.face_offset -
                           world.cameras.translation.z() + cfg.camera.registration.translation.z();
  std::vector<Row> rows;
  if (c.ok) {
    for (int i = 0; i < 2; ++i) {
      rows.push_back({std::string("board.mount.offset") + kAxis[i], cfg.board.mount_offset[i],
                      c.mount_offset[i], c.mount_offset_ci95[i],
                      run.truth(world.board.mount_offset[i]), kMountOffsetTolerance, "m"});
    }
    rows.push_back({"board.mount.angle", cfg.board.mount_angle, c.mount_angle, c.mount_angle_ci95,
                    run.truth(world.board.mount_angle), kMountAngleTolerance, "rad"});
    rows.push_back({"board.surface_z", cfg.board.surface_z, c.face_z, c.face_z_ci95,
                    run.truth(true_face), kFaceTolerance, "m"});
  }
  Json fit = registration_fit_json(
      "Levenberg-Marquardt of the mounting and the face plane, the registration as configured, "
      "robust outlier rejection",
      c);
  fit["surface_z_truth"] =
      "the world's face plane in the robot frame the cameras' configured t_z defines: "
      "surface_z + face_offset - true t_z + configured t_z";
  StepResult r = robot_result("board", c.ok, c.message, source_json(o.common, world, &run), fit,
                              rows, seconds_since(t0));
  record_homing(r, run);
  r.report["source"]["poses"] = o.poses;
  r.report["plot"] = pose_residual_plot(c);
  if (!c.ok) return r;
  r.assignments.push_back({"board.mount.offset", 0.0, {c.mount_offset.x(), c.mount_offset.y()}});
  r.assignments.push_back({"board.mount.angle", c.mount_angle});
  r.assignments.push_back({"board.surface_z", c.face_z});
  std::printf(
      "calibrate board: %d poses, residual RMS %.3f mm -> %.3f mm (%d markers, %d "
      "rejected)\n",
      c.poses, 1e3 * c.rms_before, 1e3 * c.fit.rms, c.fit.used, c.fit.rejected);
  print_rows(rows);
  return r;
}

// ---------------------------------------------------------------------------------------------
// frame: shaper.yaml frequency, damping (Sect. 7.3)

/// Relative tolerances (docs/commissioning.md "calibrate frame").
constexpr double kFrequencyTolerance = 0.03;
constexpr double kDampingTolerance = 0.25;

struct FrameOptions {
  StepOptions common;
  calibration::FrameModeOptions mode;
};

StepResult frame_step(const config::Config& cfg, const sim::World& world, const FrameOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  double rest = 0.0;
  RigRun run;
  const calibration::Recording rec = on_rig(
      "frame", cfg, world, o.common, o.common.seed, run,
      [&](auto& rig) { return calibration::record_frame_test_move(rig, cfg, o.mode, rest); });
  const calibration::FrameModeResult m = calibration::identify_frame_mode(cfg, rec, rest, o.mode);
  const sim::Truth truth = runtime::make_truth(cfg, world);
  const double f0 = truth.simulator.frame.frequency, zeta = truth.simulator.frame.damping;
  std::vector<Row> rows;
  if (m.ok) {
    rows.push_back({"shaper.frequency", cfg.shaper.frequency, m.fit.frequency, m.fit.frequency_ci95,
                    run.truth(f0), kFrequencyTolerance * f0, "Hz"});
    rows.push_back({"shaper.damping", cfg.shaper.damping, m.fit.damping, m.fit.damping_ci95,
                    run.truth(zeta), kDampingTolerance * zeta, "1"});
  }
  Json fit = {
      {"method",
       "DFT (Fig. 7.10) then Levenberg-Marquardt of Eq. 5.5 on the seen board "
       "minus the forward kinematics after an unshaped test move (Eq. 7.4)"},
      {"move", {num(o.mode.excursion.x()), num(o.mode.excursion.y()), num(o.mode.excursion.z())}},
      {"record_seconds", num(static_cast<double>(m.deviation.size()) / m.rate)},
      {"frames", m.frames},
      {"board_fits", m.board_fits},
      {"dft_peak_hz", num(m.fit.spectrum.peak_frequency)},
      {"amplitude_mm", num(1e3 * m.fit.amplitude)},
      {"residual_rms_mm", num(1e3 * m.fit.residual_rms)},
      {"iterations", m.fit.iterations}};
  StepResult r = robot_result("frame", m.ok, m.message, source_json(o.common, world, &run), fit,
                              rows, seconds_since(t0));
  record_homing(r, run);
  {  // the free oscillation and Eq. 5.5 with the fitted parameters
    PlotSeries seen{"seen - forward kinematics, x", {}, mm(m.deviation)};
    PlotSeries model{"Eq. 5.5 fit", {}, {}};
    for (std::size_t k = 0; k < m.deviation.size(); ++k) {
      const double t = static_cast<double>(k) / m.rate;
      seen.x.push_back(t);
      if (!m.ok) continue;
      model.x.push_back(t);
      model.y.push_back(1e3 * calibration::damped_oscillation(t, m.fit.amplitude, m.fit.damping,
                                                              m.fit.frequency, m.fit.phase,
                                                              m.fit.offset));
    }
    r.report["plot"] = plot_json("the frame's free oscillation after the test move",
                                 "time after the move [s]", "deviation [mm]", {seen, model});
  }
  if (!m.ok) return r;
  r.assignments.push_back({"shaper.frequency", m.fit.frequency});
  r.assignments.push_back({"shaper.damping", m.fit.damping});
  std::printf(
      "calibrate frame: 0.1 m unshaped test move, %.2f s of free oscillation, DFT peak "
      "%.3f Hz, amplitude %.2f mm, residual RMS %.3f mm\n",
      static_cast<double>(m.deviation.size()) / m.rate, m.fit.spectrum.peak_frequency,
      1e3 * m.fit.amplitude, 1e3 * m.fit.residual_rms);
  print_rows(rows);
  return r;
}

// ---------------------------------------------------------------------------------------------
// latency: camera.yaml clock_offset

constexpr double kClockTolerance = 2e-4;  ///< [s]

struct LatencyOptions {
  StepOptions common;
  calibration::ClockOffsetOptions clock;
};

StepResult latency_step(const config::Config& cfg, const sim::World& world,
                        const LatencyOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  RigRun run;
  const calibration::Recording rec =
      on_rig("latency", cfg, world, o.common, o.common.seed, run,
             [&](auto& rig) { return calibration::record_clock_test_moves(rig, cfg, o.clock); });
  const calibration::ClockOffsetResult c = calibration::identify_clock_offset(cfg, rec, o.clock);
  const double before = cfg.camera.registration.clock_offset;
  std::vector<Row> rows;
  if (c.ok) {
    rows.push_back({"camera.clock_offset", before, before + c.offset, c.offset_ci95,
                    run.truth(world.cameras.clock_offset), kClockTolerance, "s"});
  }
  Json fit = {{"method",
               "least squares of the seen board's y against the forward kinematics "
               "shifted by tau (scan, parabola), shaped moves in y"},
              {"frames", c.frames},
              {"speed_rms", num(c.speed_rms)},
              {"residual_rms_mm_before", num(1e3 * c.rms_at_zero)},
              {"residual_rms_mm_after", num(1e3 * c.rms)}};
  StepResult r = robot_result("latency", c.ok, c.message, source_json(o.common, world, &run), fit,
                              rows, seconds_since(t0));
  record_homing(r, run);
  {
    std::vector<double> tau_ms(c.scan_offset.size());
    for (std::size_t i = 0; i < tau_ms.size(); ++i) tau_ms[i] = 1e3 * c.scan_offset[i];
    r.report["plot"] = plot_json("seen board y against the shifted forward kinematics",
                                 "clock offset tau [ms]", "residual RMS [mm]",
                                 {{"residual", tau_ms, mm(c.scan_rms)},
                                  {"identified", {1e3 * c.offset}, {1e3 * c.rms}, true}});
  }
  if (!c.ok) return r;
  r.assignments.push_back({"camera.clock_offset", before + c.offset});
  std::printf("calibrate latency: %d frames of moves in y, residual RMS %.3f mm -> %.3f mm\n",
              c.frames, 1e3 * c.rms_at_zero, 1e3 * c.rms);
  print_rows(rows);
  return r;
}

// ---------------------------------------------------------------------------------------------
// dart

struct DartOptions {
  StepOptions common;
  int throws = 40;
  std::string profile = "amateur";
  std::string logs;  ///< a folder of throw logs instead of the simulation
  /// l_D as the lab measured it, the dart balanced on a knife edge [m]; NaN: dart.yaml's.
  double centre_of_gravity = std::numeric_limits<double>::quiet_NaN();
  calibration::DartFitOptions fit;
};

/// Documented tolerances of the dart step (docs/commissioning.md "calibrate dart"):
/// |identified − true| of the world's dart relative to the true value [1]; the constants'
/// (lift, damping, lever) and the marker spacing's.
constexpr double kDartTolerance[3] = {0.10, 0.15, 0.10};
constexpr double kSpacingTolerance = 0.005;
/// … and of a measured centre of gravity (--centre-of-gravity): what a knife-edge balance
/// reads, ±0.5 mm on l_D's 27 mm [1].
constexpr double kBalanceTolerance = 0.02;
/// A flight ends this close to board.yaml's plane (calibration::FlightCollector) [m].
constexpr double kBoardMargin = 0.02;

/// One identified key of the dart step and what the report says about it.
struct DartRow {
  std::string key;
  double before, after, ci95, ci95_noise, ci95_flights;  ///< [unit of the key]
  double truth;            ///< the world's dart (simulation: the report only)
  double mean_of_flights;  ///< mean of the flights' drawn values (NaN: not drawn per flight)
  double tolerance;        ///< relative [1]
};

/// A row of report.json; `truth` only in simulation (NaN truth: from logs).
Json row_json(const DartRow& r) {
  Json j = {{"key", r.key},
            {"before", num(r.before)},
            {"after", num(r.after)},
            {"ci95", num(r.ci95)},
            {"ci95_noise", num(r.ci95_noise)},
            {"ci95_flights", num(r.ci95_flights)}};
  if (std::isnan(r.truth)) return j;
  const double err = (r.after - r.truth) / r.truth;
  j["truth"] = {{"world", num(r.truth)},
                {"mean_of_flights", num(r.mean_of_flights)},
                {"error_relative", num(err)},
                {"tolerance_relative", r.tolerance},
                {"within_tolerance", std::abs(err) <= r.tolerance}};
  return j;
}

StepResult dart_step(const config::Config& cfg, const DartOptions& o) {
  const char* step = "dart";
  if (o.throws <= 0) fail(step, "--throws must be positive (got " + std::to_string(o.throws) + ")");
  std::string error = profile_error(o.profile, cfg);
  if (!error.empty()) fail(step, error);
  const bool from_logs = !o.logs.empty();
  const bool balanced = !std::isnan(o.centre_of_gravity);
  // The centre of gravity lies on the dart between its front and back markers (Eq. 6.10).
  const double span = cfg.dart.l_B + cfg.dart.l_S;
  if (balanced && !(o.centre_of_gravity > 0.0 && o.centre_of_gravity < span)) {
    fail(step, "--centre-of-gravity " + std::to_string(o.centre_of_gravity) +
                   ": l_D is the distance from the front marker F back to the balance point, "
                   "which lies between markers F and B (0 … " +
                   std::to_string(span) + " m by dart.yaml)");
  }
  const sim::World world = from_logs ? sim::World{} : load_world_or_fail(step, o.common);
  const auto t0 = std::chrono::steady_clock::now();

  // The flights: a lab's throw logs, or recorded in the simulated world (with its truth).
  calibration::RecordedFlights recorded;
  std::vector<std::string> names;
  if (from_logs) {
    try {
      recorded.flights =
          calibration::flights_from_logs(o.logs, cfg.board.surface_z, kBoardMargin, &names);
    } catch (const std::exception& e) {
      fail(step, std::string("--logs: ") + e.what());
    }
  } else {
    calibration::FlightRecordingOptions ro;
    ro.throws = o.throws;
    ro.seed = o.common.seed;
    ro.profile = o.profile;
    ro.world = world;
    ro.board_margin = kBoardMargin;
    recorded = calibration::record_simulated_flights(cfg, ro);
    for (std::size_t i = 0; i < recorded.flights.size(); ++i)
      names.push_back("throw " + std::to_string(i));
  }
  // Flights too short for the fit (the tracker lost the dart, a throw that missed the board's
  // cameras) are left out and named; the fit refuses if too few remain.
  std::vector<calibration::Flight> flights;
  std::vector<std::size_t> used;
  Json excluded = Json::array();
  for (std::size_t i = 0; i < recorded.flights.size(); ++i) {
    const int v = calibration::valid_frames(recorded.flights[i]);
    if (v >= o.fit.min_frames) {
      flights.push_back(recorded.flights[i]);
      used.push_back(i);
    } else {
      excluded.push_back(
          {{"flight", names[i]},
           {"valid_frames", v},
           {"reason", "too short: " + std::to_string(v) + " valid frames, at least " +
                          std::to_string(o.fit.min_frames) + " needed"}});
    }
  }
  // The marker spacing is measured directly (Eq. 6.10); the fit's model uses it, since a
  // millimetre of spacing error biases the constants by several per cent.
  const calibration::MarkerSpacing spacing = calibration::measure_marker_spacing(flights);
  model::DartParams start = cfg.dart;
  if (spacing.pairs_fm > 0) start.l_B = spacing.l_B;
  if (spacing.pairs_mb > 0) start.l_S = spacing.l_S;
  // l_D, which the cameras cannot see, enters the fit as measured on the dart itself (1 mm of
  // it moves the lift constant by about 10 %: docs/commissioning.md "calibrate dart").
  if (balanced) start.l_D = o.centre_of_gravity;
  const calibration::DartFitResult fit = calibration::fit_dart_aerodynamics(start, flights, o.fit);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // In simulation the world's dart and the mean of the constants drawn for the flights used
  // (what the fit estimates), for the report only; NaN from logs.
  model::DartParams true_dart = cfg.dart;
  Vec3 drawn = Vec3::Constant(kNaN);
  if (from_logs) {
    true_dart.C_f = true_dart.C_d = true_dart.C_l = true_dart.l_B = true_dart.l_S = true_dart.l_D =
        kNaN;
  } else {
    true_dart = runtime::make_truth(cfg, world).dart;
    drawn.setZero();
    for (std::size_t i : used) {
      const calibration::FlightTruth& t = recorded.truth[i];
      drawn += Vec3(t.C_f, t.C_d, t.C_l) / static_cast<double>(used.size());
    }
  }
  std::vector<DartRow> rows = {
      {"dart.aerodynamics.lift", cfg.dart.C_f, fit.value[0], fit.ci95[0], fit.ci95_noise[0],
       fit.ci95_flights[0], true_dart.C_f, drawn[0], kDartTolerance[0]},
      {"dart.aerodynamics.damping", cfg.dart.C_d, fit.value[1], fit.ci95[1], fit.ci95_noise[1],
       fit.ci95_flights[1], true_dart.C_d, drawn[1], kDartTolerance[1]},
      {"dart.aerodynamics.lever", cfg.dart.C_l, fit.value[2], fit.ci95[2], fit.ci95_noise[2],
       fit.ci95_flights[2], true_dart.C_l, drawn[2], kDartTolerance[2]},
      {"dart.geometry.marker_fm_distance", cfg.dart.l_B, spacing.l_B, spacing.l_B_ci95,
       spacing.l_B_ci95, kNaN, true_dart.l_B, kNaN, kSpacingTolerance},
      {"dart.geometry.marker_mb_distance", cfg.dart.l_S, spacing.l_S, spacing.l_S_ci95,
       spacing.l_S_ci95, kNaN, true_dart.l_S, kNaN, kSpacingTolerance},
  };
  if (balanced) {  // measured, not identified: no interval of the step's own
    rows.push_back({"dart.geometry.marker_f_offset", cfg.dart.l_D, o.centre_of_gravity, kNaN, kNaN,
                    kNaN, true_dart.l_D, kNaN, kBalanceTolerance});
  }

  Json report;
  report["step"] = step;
  report["status"] = fit.status == calibration::DartFitStatus::kOk ? "identified" : "refused";
  if (fit.status != calibration::DartFitStatus::kOk) report["refusal"] = fit.message;
  if (from_logs) {
    report["source"] = {{"kind", "logs"},
                        {"folder", o.logs},
                        {"files", names.size()},
                        {"flights_used", flights.size()},
                        {"flights_excluded", excluded}};
  } else {
    report["source"] = {{"kind", "simulation"},           {"world", o.common.world},
                        {"world_seed", world.seed},       {"seed", o.common.seed},
                        {"profile", o.profile},           {"throws", o.throws},
                        {"flights_used", flights.size()}, {"flights_excluded", excluded}};
  }
  report["fit"] = {
      {"method", "Levenberg-Marquardt, block-arrow (Schur complement), Eq. 6.21"},
      {"iterations", fit.iterations},
      {"markers_used", fit.markers_used},
      {"markers_rejected", fit.markers_rejected},
      {"marker_pairs_measured", spacing.pairs_fm + spacing.pairs_mb},
      {"centre_of_gravity",
       {{"l_D", num(start.l_D)},
        {"source", balanced ? "measured (--centre-of-gravity)" : "dart.yaml (not measured)"}}},
      {"residual_rms_mm_before", num(1e3 * fit.initial_residual_rms)},
      {"residual_rms_mm_after", num(1e3 * fit.residual_rms)}};
  Json params = Json::array();  // a refused fit identified nothing (as the robot steps)
  if (fit.status == calibration::DartFitStatus::kOk) {
    for (const DartRow& r : rows) params.push_back(row_json(r));
  }
  report["parameters"] = params;
  report["plot"] = plot_json(
      "each flight's markers against Eq. 6.21 with the fitted constants", "flight",
      "residual RMS [mm]", {{"flight", ordinals(fit.flight_rms.size()), mm(fit.flight_rms), true}});
  report["wall_seconds"] = num(wall);

  StepResult result;
  result.ok = fit.status == calibration::DartFitStatus::kOk;
  result.refusal = fit.message;
  result.report = report;
  for (const DartRow& r : rows) result.assignments.push_back({r.key, r.after});
  if (!result.ok) return result;

  const std::string source = from_logs
                                 ? std::to_string(names.size()) + " throw logs in " + o.logs
                                 : std::to_string(o.throws) + " throws, world " + o.common.world;
  std::printf("calibrate dart: %zu flights of %s (%.1f s wall)\n", flights.size(), source.c_str(),
              wall);
  std::printf("  residual RMS %.3f mm -> %.3f mm, %d markers (%d rejected), %d iterations\n",
              1e3 * fit.initial_residual_rms, 1e3 * fit.residual_rms, fit.markers_used,
              fit.markers_rejected, fit.iterations);
  if (!balanced) {
    std::printf(
        "  l_D %.1f mm as in dart.yaml (not measured: balance the dart and give "
        "--centre-of-gravity; 1 mm of it moves the lift constant by about 10 %%)\n",
        1e3 * start.l_D);
  }
  // The truth columns only in simulation (a lab's logs have none).
  std::printf("  %-33s %10s %10s %10s", "key", "before", "after", "ci95");
  std::printf(from_logs ? "\n" : " %10s %8s\n", "truth", "error");
  for (const DartRow& r : rows) {
    std::printf("  %-33s %10.5g %10.5g", r.key.c_str(), r.before, r.after);
    if (std::isnan(r.ci95)) {
      std::printf(" %10s", "measured");
    } else {
      std::printf(" %10.3g", r.ci95);
    }
    if (from_logs) {
      std::printf("\n");
    } else {
      std::printf(" %10.5g %+7.1f%%\n", r.truth, 100.0 * (r.after - r.truth) / r.truth);
    }
  }
  return result;
}

// ---------------------------------------------------------------------------------------------
// The commands

/// The configuration of --config with its texts (for the folder a step writes).
config::LoadedConfig load_or_fail(const GlobalOptions& global) {
  return config::load_config_with_texts(global.config_dir);
}

void run_dart(const GlobalOptions& global, const DartOptions& o) {
  const config::LoadedConfig loaded = load_or_fail(global);
  write_step("dart", loaded, dart_step(loaded.config, o), o.common.out);
}

template <typename Options, typename Step>
void run_robot_step(const char* step, const GlobalOptions& global, const Options& o, Step f) {
  const config::LoadedConfig loaded = load_or_fail(global);
  const sim::World world = load_world_or_fail(step, o.common);
  write_step(step, loaded, f(loaded.config, world, o), o.common.out);
}

struct AllOptions {
  StepOptions common;
  CamerasOptions cameras;
  LatencyOptions latency;
  FrameOptions frame;
  DartOptions dart;
};

/// Every step in order, each on the configuration the steps before it identified; one folder.
void run_all(const GlobalOptions& global, AllOptions o) {
  const char* step = "all";
  const config::LoadedConfig loaded = load_or_fail(global);
  const sim::World world = load_world_or_fail(step, o.common);
  o.cameras.common = o.latency.common = o.frame.common = o.dart.common = o.common;
  RigRun lab;
  lab.robot = on_robot(o.common, loaded.config);
  if (lab.robot && o.dart.logs.empty()) {
    fail(step,
         "on a robot the dart step fits the robot's own flights: give its throw logs with --logs "
         "DIR (or run the other steps one by one)");
  }
  const auto t0 = std::chrono::steady_clock::now();
  config::ConfigTexts texts = loaded.texts;
  config::Config cfg = loaded.config;
  std::vector<calibration::Assignment> all;
  Json report;
  report["step"] = step;
  report["source"] = source_json(o.common, world, &lab);
  report["steps"] = Json::array();
  const std::filesystem::path dir = o.common.out;
  const std::vector<std::pair<const char*, std::function<StepResult(const config::Config&)>>>
      steps = {
          {"cameras", [&](const config::Config& c) { return cameras_step(c, world, o.cameras); }},
          {"board", [&](const config::Config& c) { return board_step(c, world, o.cameras); }},
          {"frame", [&](const config::Config& c) { return frame_step(c, world, o.frame); }},
          {"latency", [&](const config::Config& c) { return latency_step(c, world, o.latency); }},
          {"dart", [&](const config::Config& c) { return dart_step(c, o.dart); }},
      };
  for (const auto& [name, run] : steps) {
    StepResult r = run(cfg);
    report[name] = r.report;
    report["steps"].push_back(name);
    if (!r.ok) {
      report["status"] = "refused";
      report["refusal"] = std::string(name) + ": " + r.refusal;
      write_report(dir, report);
      fail(step,
           report["refusal"].get<std::string>() + " (report: " + (dir / "report.json").string() +
               ")",
           3);
    }
    // The next step runs on what this one identified.
    for (const calibration::Assignment& a : r.assignments) {
      config::apply_override(texts, a.key + "=" + calibration::yaml_value(a));
      all.push_back(a);
    }
    cfg = config::load_config_from_texts(texts, std::string("calibrate all, after ") + name);
  }
  const config::Config written = calibration::write_calibrated_config(loaded.texts, all, dir);
  check_read_back(step, written, all);
  report["status"] = "identified";
  report["wall_seconds"] = num(seconds_since(t0));
  report["written"] = {{"config_dir", dir.string()}, {"overlay", (dir / "overlay.yaml").string()}};
  write_report(dir, report);
  std::printf(
      "calibrate all: cameras, board, frame, latency, dart identified (%.1f s wall)\n"
      "  written: %s (use --config %s)\n",
      seconds_since(t0), dir.string().c_str(), dir.string().c_str());
}

/// A robot step's subcommand: the shared options, its callback.
template <typename Options, typename Step>
CLI::App* add_robot_step(CLI::App* group, const GlobalOptions& global, const char* name,
                         const char* help, std::shared_ptr<Options> o, Step step) {
  CLI::App* cmd = group->add_subcommand(name, help);
  add_step_options(cmd, o->common);
  cmd->callback([o, &global, name, step] { run_robot_step(name, global, *o, step); });
  return cmd;
}

void add_pose_options(CLI::App* cmd, CamerasOptions& o) {
  cmd->add_option("--poses", o.poses, "standstills over the workspace (> 0)")
      ->capture_default_str();
  cmd->add_option("--min-poses", o.fit.min_poses, "fewer poses: refused")->capture_default_str();
}

}  // namespace

/// l_D is not seen by the cameras: the lab balances the dart (docs/commissioning.md).
void add_centre_of_gravity_option(CLI::App* cmd, DartOptions& o) {
  cmd->add_option("--centre-of-gravity", o.centre_of_gravity,
                  "l_D of the dart step [m]: from the front marker F back to the dart's balance "
                  "point, measured on a knife edge (dart.yaml geometry.marker_f_offset; default: "
                  "dart.yaml's, not measured)");
}

void register_calibrate_commands(CLI::App& app, const GlobalOptions& global) {
  CLI::App* group = app.add_subcommand(
      "calibrate",
      "Commissioning (docs/commissioning.md): identify what the configuration lacks from camera "
      "data and write a validated configuration folder, overlay.yaml and report.json into "
      "--out DIR. Steps: cameras (camera.yaml extrinsic), board (board.yaml mount, surface_z), "
      "frame (shaper.yaml frequency, damping), latency (camera.yaml clock_offset), dart (C_f, "
      "C_d, C_l of dart.yaml from N flights), all (every step in order, one folder)");
  group->require_subcommand(1);

  auto cameras = std::make_shared<CamerasOptions>();
  add_pose_options(
      add_robot_step(
          group, global, "cameras",
          "Register the cameras to the robot (camera.yaml extrinsic): the robot commanded "
          "through N poses, at each standstill the board markers seen against the forward "
          "kinematics; a rigid-transform fit (Kabsch, then Levenberg-Marquardt with the board's "
          "mounting; outliers rejected); residual RMS and 95 % intervals",
          cameras, cameras_step),
      *cameras);
  auto board = std::make_shared<CamerasOptions>();
  add_pose_options(
      add_robot_step(group, global, "board",
                     "Measure the board's mounting on the end effector (board.yaml mount.offset, "
                     "mount.angle) and its face plane (surface_z) from the board markers over N "
                     "standstills, the frames through camera.yaml's registration",
                     board, board_step),
      *board);
  auto frame = std::make_shared<FrameOptions>();
  CLI::App* fc = add_robot_step(
      group, global, "frame",
      "Identify the frame mode (shaper.yaml frequency, damping; thesis Sect. 7.3): an unshaped "
      "0.1 m test move (Eq. 7.4), the seen board minus the forward kinematics, DFT and the "
      "Levenberg-Marquardt fit of Eq. 5.5, with 95 % intervals",
      frame, frame_step);
  fc->add_option("--move", frame->mode.excursion[0], "the test move in x [m]")
      ->capture_default_str();
  fc->add_option("--record", frame->mode.duration, "seconds of free oscillation fitted")
      ->capture_default_str();
  auto latency = std::make_shared<LatencyOptions>();
  add_robot_step(group, global, "latency",
                 "Measure the cameras' clock offset (camera.yaml clock_offset): shaped moves in "
                 "y, the seen board against the forward kinematics shifted in time",
                 latency, latency_step)
      ->add_option("--distance", latency->clock.distance, "the moves: home +- this in y [m]")
      ->capture_default_str();

  auto all = std::make_shared<AllOptions>();
  CLI::App* ac = group->add_subcommand(
      "all",
      "Every step in order (cameras, board, frame, latency, dart), each on the configuration "
      "the steps before it identified; one configuration folder, overlay.yaml and a report.json "
      "with a section per step");
  add_step_options(ac, all->common);
  ac->add_option("--poses", all->cameras.poses, "standstills of cameras and board (> 0)")
      ->capture_default_str();
  CLI::Option* all_throws =
      ac->add_option("--throws", all->dart.throws, "flights of the dart step (> 0)")
          ->capture_default_str();
  CLI::Option* all_profile =
      ac->add_option("--profile", all->dart.profile, "thrower profile of the dart step")
          ->capture_default_str();
  ac->add_option("--logs", all->dart.logs,
                 "the dart step fits the flights of these throw logs (throw_*.h5; needed on a "
                 "robot)")
      ->excludes(all_throws)
      ->excludes(all_profile);
  add_centre_of_gravity_option(ac, all->dart);
  ac->callback([all, &global] { run_all(global, *all); });

  auto dart = std::make_shared<DartOptions>();
  CLI::App* cmd = group->add_subcommand(
      "dart",
      "Fit the dart's aerodynamic constants C_f, C_d, C_l (dart.yaml aerodynamics, thesis Eq. "
      "6.20) and measure the marker spacing (Eq. 6.10) on N flights as the tracker saw them "
      "(simulated, or from throw logs with --logs), with 95 % confidence intervals");
  add_step_options(cmd, dart->common, false);
  cmd->add_option("--throws", dart->throws, "flights to record (> 0)")->capture_default_str();
  CLI::Option* logs =
      cmd->add_option("--logs", dart->logs,
                      "fit the flights of these throw logs (throw_*.h5, e.g. from the robot or "
                      "'simulate --log') instead of simulating; the report then has no truth");
  cmd->add_option("--profile", dart->profile, "thrower profile (thrower.yaml)")
      ->capture_default_str();
  add_centre_of_gravity_option(cmd, *dart);
  cmd->add_option("--min-flights", dart->fit.min_flights, "fewer usable flights: refused")
      ->capture_default_str();
  cmd->add_option("--min-frames", dart->fit.min_frames,
                  "valid frames (two or more markers) a flight needs to be used")
      ->capture_default_str();
  for (const char* simulation_only : {"--world", "--world-seed", "--seed", "--throws", "--profile"})
    logs->excludes(cmd->get_option(simulation_only));
  cmd->callback([dart, &global] { run_dart(global, *dart); });
}

}  // namespace dartcatch::cli

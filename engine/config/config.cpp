#include "config/config.hpp"

#include <fstream>
#include <limits>
#include <sstream>

namespace dartcatch::config {
namespace {

/// Where the YAML files come from: a folder, or texts by file name (a log, `--set` overrides);
/// optionally keeping every text read (load_config_with_texts).
struct ConfigSource {
  std::filesystem::path folder;
  const ConfigTexts* texts = nullptr;
  std::string origin;
  ConfigTexts* record = nullptr;
};

ConfigNode open(const ConfigSource& src, const char* name) {
  if (src.texts != nullptr) {
    const auto it = src.texts->find(name);
    if (it == src.texts->end()) throw ConfigError(src.origin + name + ": missing");
    return ConfigNode::from_string(it->second, src.origin + name);
  }
  const std::string file = (src.folder / name).string();
  if (src.record == nullptr) return ConfigNode::load_file(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  (*src.record)[name] = text.str();
  return ConfigNode::from_string(text.str(), file);
}

/// How messages name a file of `src` (as ConfigNode does).
std::string name_of(const ConfigSource& src, const char* name) {
  if (src.texts != nullptr) return src.origin + name;
  return (src.folder / name).string();
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

}  // namespace

double shortest_flight(const Config& c, std::string* profile) {
  double shortest = std::numeric_limits<double>::infinity();
  for (const sim::ThrowerProfile& p : c.thrower_sim.profiles) {
    // |ż| ≤ |v| and drag only slows the dart: the flight lasts at least the release height
    // above the board plane over the release speed.
    const double t = (p.throws.release_z[0] - c.board.surface_z) / p.throws.speed[1];
    if (t < shortest) {
      shortest = t;
      if (profile != nullptr) *profile = p.name;
    }
  }
  return shortest;
}

void check_config_consistency(const Config& c, const std::string& runtime_file,
                              const std::string& drives_file, const std::string& thrower_file,
                              const std::string& board_file) {
  const runtime::WatchdogParams& w = c.runtime.watchdog;
  if (!(w.drive_timeout_cycles < c.drives.watchdog_cycles)) {
    throw ConfigError(
        runtime_file + ": key 'watchdog.drive_timeout_cycles' = " +
        std::to_string(w.drive_timeout_cycles) + " must be shorter than " + drives_file +
        ": key 'drive.watchdog_cycles' = " + std::to_string(c.drives.watchdog_cycles) +
        " (the engine must notice a silent drive bus and stop the robot before the drives' own "
        "watchdog switches the torque off)");
  }
  std::string profile;
  const double flight = shortest_flight(c, &profile);
  if (!(w.camera_timeout < flight)) {
    const sim::ThrowerProfile* p = c.thrower_sim.find(profile);
    throw ConfigError(
        runtime_file + ": key 'watchdog.camera_timeout' = " + num(w.camera_timeout) +
        " s must be shorter than the shortest flight, " + num(flight) + " s: " + thrower_file +
        ": profile '" + profile + "' key 'release.z' min = " + num(p->throws.release_z[0]) +
        " m, 'release.speed' max = " + num(p->throws.speed[1]) + " m/s, " + board_file +
        ": key 'surface_z' = " + num(c.board.surface_z) +
        " m (a camera gone silent in flight must be noticed before the dart arrives)");
  }
}

std::filesystem::path default_config_dir() { return DARTCATCH_CONFIG_DIR; }

Config build_config(const ConfigSource& dir) {
  Config c;
  c.robot = model::parse_robot_params(open(dir, "robot.yaml"));
  c.controller = control::parse_controller_params(open(dir, "controller.yaml"));
  c.simulator = sim::parse_sim_params(open(dir, "simulator.yaml"), 1.0 / c.controller.sample_time);
  c.shaper = motion::parse_shaper_params(open(dir, "shaper.yaml"), c.controller.sample_time);
  c.motion = motion::parse_motion_params(open(dir, "motion.yaml"), c.controller.sample_time);
  c.force_distribution =
      control::parse_force_distribution_params(open(dir, "force_distribution.yaml"));
  c.dart = model::parse_dart_params(open(dir, "dart.yaml"));
  c.board = model::parse_board_params(open(dir, "board.yaml"));
  c.observer = tracking::parse_observer_params(open(dir, "observer.yaml"));
  c.camera = sim::parse_camera_params(open(dir, "camera.yaml"));
  c.thrower_sim = sim::parse_thrower_sim_params(open(dir, "thrower.yaml"));
  c.thrower = c.thrower_sim.find("amateur")->throws;
  {
    const ConfigNode prediction = open(dir, "prediction.yaml");
    const tracking::ThrowDetectorParams& gates = c.observer.throw_detection;
    c.impact = tracking::parse_impact_predictor_params(prediction.child("impact"),
                                                       {gates.valid_z, gates.valid_travel});
    c.rotation = tracking::parse_rotation_planner_params(prediction.child("rotation"));
    prediction.reject_unknown_keys();
  }
  c.natnet = io::natnet::parse_natnet_params(open(dir, "natnet.yaml"));
  c.natnet_server = io::natnet::parse_natnet_server_params(open(dir, "natnet_server.yaml"));
  c.realtime = runtime::parse_realtime_params(open(dir, "realtime.yaml"));
  {
    const ConfigNode drives = open(dir, "drives.yaml");
    c.drives = sim::parse_drive_params(drives.child("drive"), c.robot,
                                       1.0 / c.controller.sample_time, c.simulator.plant_rate);
    c.drive_bus = io::parse_drive_bus_params(drives.child("bus"));
    drives.reject_unknown_keys();
  }
  c.recorder = io::parse_recorder_params(open(dir, "recorder.yaml"));
  c.runtime = runtime::parse_catch_params(open(dir, "runtime.yaml"));
  check_config_consistency(c, name_of(dir, "runtime.yaml"), name_of(dir, "drives.yaml"),
                           name_of(dir, "thrower.yaml"), name_of(dir, "board.yaml"));
  return c;
}

Config load_config(const std::filesystem::path& dir) {
  ConfigSource src;
  src.folder = dir;
  return build_config(src);
}

LoadedConfig load_config_with_texts(const std::filesystem::path& dir) {
  LoadedConfig out;
  ConfigSource src;
  src.folder = dir;
  src.record = &out.texts;
  out.config = build_config(src);
  return out;
}

Config load_config_from_texts(const ConfigTexts& texts, const std::string& origin) {
  ConfigSource src;
  src.texts = &texts;
  src.origin = origin;
  return build_config(src);
}

}  // namespace dartcatch::config

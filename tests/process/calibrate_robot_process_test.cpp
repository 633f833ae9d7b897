// `dartcatch-cli calibrate STEP --camera … --drives …` against dartcatch-sim over its real
// sockets (issue 18: "a procedure run … against dartcatch-sim over the real sockets works as on a
// robot"): the camera frames over NatNet, the drives' process data over the UDP drive bus,
// nothing shared in memory, each step its own process as the calibration wizard runs it, each on
// the configuration folder the step before it wrote. The simulator's world is typical_lab; the
// test knows its truth (the CLI does not: its report has none) and checks every identified key
// against it with the tolerances of docs/commissioning.md.

#include <gtest/gtest.h>

#ifdef DARTCATCH_CLI_EXE  // the build has dartcatch-cli (not the tsan preset's)

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "app/cli_run.hpp"
#include "child_process.hpp"
#include "config/config.hpp"
#include "engine/io/log_test_util.hpp"
#include "runtime/sim_world.hpp"
#include "sim/world.hpp"

namespace dartcatch {
namespace {

using Json = nlohmann::json;

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  ///< two processes in real time: a sanitized build stalls
#else
constexpr bool kSanitized = false;
#endif

/// The shipped configuration in `dir` with an ephemeral local drive-bus port (drives.yaml
/// bus.local_port 0; dartcatch-sim --engine-port 0 accepts any): the tests beside this one may
/// hold the shipped port 3403.
std::string ephemeral_port_config(const std::filesystem::path& dir) {
  config::ConfigTexts texts = config::load_config_with_texts(config::default_config_dir()).texts;
  config::apply_override(texts, "drives.bus.local_port=0");
  std::filesystem::create_directories(dir);
  for (const auto& [name, text] : texts) std::ofstream(dir / name) << text;
  return dir.string();
}

/// "key[i]" → identified value, from a step's report.json.
std::map<std::string, double> identified(const Json& report) {
  std::map<std::string, double> out;
  for (const Json& p : report["parameters"]) {
    EXPECT_FALSE(p.contains("truth")) << "a robot's report claims a truth: " << p.dump();
    out[p["key"].get<std::string>()] = p["after"].get<double>();
  }
  return out;
}

/// Runs `calibrate STEP` on the robot with the configuration `config` ("" = shipped) into `out`
/// and returns its report; the drive-bus stalls it recovered from are printed.
Json run_step(const std::filesystem::path& dir, const std::string& endpoints,
              const std::string& config, const std::string& step,
              const std::filesystem::path& out) {
  const std::string args = (config.empty() ? "" : "--config " + config + " ") + "calibrate " +
                           step + " " + endpoints + " --out " + out.string();
  const test_cli::CliRun r = test_cli::cli(dir, args);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err << r.out;
  if (r.status != 0) return Json::object();
  EXPECT_NE(r.out.find("on the robot"), std::string::npos) << r.out;
  const Json report = Json::parse(test_cli::slurp(out / "report.json"));
  EXPECT_EQ(report["status"], "identified") << report.dump(2);
  EXPECT_EQ(report["source"]["kind"], "robot") << report["source"].dump();
  std::printf("%s: %d drive-bus stall(s) recovered\n", step.c_str(),
              report["source"]["drive_fault_recoveries"].get<int>());
  if (!r.err.empty()) std::printf("%s", r.err.c_str());
  return report;
}

TEST(CliCalibrateRobot, EveryRobotStepOverTheSocketsOfDartcatchSim) {
  if (kSanitized) GTEST_SKIP() << "needs real-time speed in both processes";
  const test_log::TempDir dir("cli_calibrate_robot");
  test::Child sim(test::realtime_sim_args(
      {"--throw-every", "0", "--world", "typical_lab", "--seed", "2", "--duration", "300"}));
  ASSERT_TRUE(sim.started());
  const test::SimPorts ports = test::read_ports(sim);
  ASSERT_TRUE(ports.ok()) << ports.banner;
  const std::string endpoints = "--camera 127.0.0.1:" + std::to_string(ports.natnet) +
                                " --drives 127.0.0.1:" + std::to_string(ports.drives);

  const sim::World world = sim::load_world("typical_lab");
  const config::Config shipped = config::load_config();

  // cameras: the registration, and the encoders' reading at home recorded for later starts.
  const std::filesystem::path cams = dir.path / "1_cameras";
  const Json rc =
      run_step(dir.path, endpoints, ephemeral_port_config(dir.path / "0_start"), "cameras", cams);
  ASSERT_FALSE(rc.empty());
  std::map<std::string, double> v = identified(rc);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(v["camera.extrinsic.translation[" + std::to_string(i) + "]"],
                world.cameras.translation[i], 3e-4);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(v["camera.extrinsic.rotation[" + std::to_string(i) + "]"],
                world.cameras.rotation[i], 5e-4);
  }
  ASSERT_TRUE(rc.contains("homing")) << rc.dump(2);
  const config::Config after_cams = config::load_config(cams);
  ASSERT_TRUE(after_cams.runtime.homing_motor_angles.has_value());
  EXPECT_NE(test_cli::slurp(cams / "overlay.yaml").find("motor_angles"), std::string::npos);

  // board: through the registration just identified; it homes from the recorded reference.
  const std::filesystem::path board = dir.path / "2_board";
  const Json rb = run_step(dir.path, endpoints, cams.string(), "board", board);
  ASSERT_FALSE(rb.empty());
  EXPECT_FALSE(rb.contains("homing")) << "the reference was configured: not recorded again";
  v = identified(rb);
  EXPECT_NEAR(v["board.mount.offset[0]"], world.board.mount_offset.x(), 3e-4);
  EXPECT_NEAR(v["board.mount.offset[1]"], world.board.mount_offset.y(), 3e-4);
  EXPECT_NEAR(v["board.mount.angle"], world.board.mount_angle, 1e-3);
  const double true_face = shipped.board.surface_z + world.board.face_offset -
                           world.cameras.translation.z() +
                           after_cams.camera.registration.translation.z();
  EXPECT_NEAR(v["board.surface_z"], true_face, 3e-4);

  // frame: the test move and the free oscillation (thesis Sect. 7.3).
  const std::filesystem::path frame = dir.path / "3_frame";
  const Json rf = run_step(dir.path, endpoints, board.string(), "frame", frame);
  ASSERT_FALSE(rf.empty());
  v = identified(rf);
  const sim::Truth truth = runtime::make_truth(shipped, world);
  EXPECT_NEAR(v["shaper.frequency"], truth.simulator.frame.frequency,
              0.03 * truth.simulator.frame.frequency);
  EXPECT_NEAR(v["shaper.damping"], truth.simulator.frame.damping,
              0.25 * truth.simulator.frame.damping);

  // latency: the cameras' clock offset, through NatNet's clock synchronisation as on a robot.
  const std::filesystem::path latency = dir.path / "4_latency";
  const Json rl = run_step(dir.path, endpoints, frame.string(), "latency", latency);
  ASSERT_FALSE(rl.empty());
  v = identified(rl);
  EXPECT_NEAR(v["camera.clock_offset"], world.cameras.clock_offset, 2e-4);

  // The last folder carries every step's keys: what `--config` then runs the engine on.
  const config::Config final_config = config::load_config(latency);
  EXPECT_NEAR(final_config.board.mount_angle, world.board.mount_angle, 1e-3);
  EXPECT_NEAR(final_config.camera.registration.rotation.z(), world.cameras.rotation.z(), 5e-4);
  EXPECT_TRUE(final_config.runtime.homing_motor_angles == after_cams.runtime.homing_motor_angles);

  // A robot that does not answer: exit 4, the reason names the camera server.
  const test_cli::CliRun none = test_cli::cli(
      dir.path, "--config " + (dir.path / "0_start").string() +
                    " calibrate frame --camera 127.0.0.1:9 --drives 127.0.0.1:9 --out " +
                    (dir.path / "none").string());
  EXPECT_EQ(none.status, 4) << none.err;
  EXPECT_NE(none.err.find("127.0.0.1:9"), std::string::npos) << none.err;
  EXPECT_EQ(sim.wait(SIGTERM, 10.0), 0);
}

TEST(CliCalibrateRobot, ALostWatchdogIsRecoveredAnOverTorqueStopsTheStep) {
  if (kSanitized) GTEST_SKIP() << "needs real-time speed in both processes";
  const test_log::TempDir dir("cli_calibrate_robot");
  test::Child sim(test::realtime_sim_args({"--throw-every", "0", "--world", "typical_lab", "--seed",
                                           "3", "--duration", "300", "--stdin"}));
  ASSERT_TRUE(sim.started());
  const test::SimPorts ports = test::read_ports(sim);
  ASSERT_TRUE(ports.ok()) << ports.banner;
  const std::string endpoints = "--camera 127.0.0.1:" + std::to_string(ports.natnet) +
                                " --drives 127.0.0.1:" + std::to_string(ports.drives);
  // A drive's watchdog fault in the middle of the cameras step (as a stalled bus gives it): the
  // rig resets it, enables where the brakes hold the board and runs the interrupted move again;
  // the standstills are recorded as if nothing had happened.
  const std::filesystem::path cams = dir.path / "cameras";
  const std::string start = ephemeral_port_config(dir.path / "start");
  auto step = std::async(std::launch::async, [&] {
    return test_cli::cli(dir.path, "--config " + start + " calibrate cameras " + endpoints +
                                       " --out " + cams.string());
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(5000));  // 1.5 s sync, then the poses
  sim.write_line("axis 2 communication");
  const test_cli::CliRun r = step.get();
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.err.find("error code 0x8130"), std::string::npos) << r.err;
  const Json report = Json::parse(test_cli::slurp(cams / "report.json"));
  EXPECT_GE(report["source"]["drive_fault_recoveries"].get<int>(), 1) << report["source"].dump();
  const sim::World world = sim::load_world("typical_lab");
  std::map<std::string, double> v = identified(report);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(v["camera.extrinsic.rotation[" + std::to_string(i) + "]"],
                world.cameras.rotation[i], 5e-4);
  }
  // An excess torque is the drive's own finding: the step stops (exit 4) and names it.
  auto stopped = std::async(std::launch::async, [&] {
    return test_cli::cli(dir.path, "--config " + cams.string() + " calibrate latency " + endpoints +
                                       " --out " + (dir.path / "latency").string());
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  sim.write_line("axis 3 overtorque");
  const test_cli::CliRun s = stopped.get();
  EXPECT_EQ(s.status, 4) << s.err << s.out;
  EXPECT_NE(s.err.find("drive 3 faulted"), std::string::npos) << s.err;
  EXPECT_NE(s.err.find("0x8311"), std::string::npos) << s.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path / "latency" / "overlay.yaml"));
  sim.write_line("quit");
  EXPECT_EQ(sim.wait(0, 10.0), 0);
  // The stopped step left nothing energised: dartcatch-sim's closing report of its six axes
  // ("axis N: STATE, fault F, torque T N·m") has no drive enabled and no torque.
  const std::string out = sim.read_until("axis 6:", 1.0);
  for (int i = 1; i <= 6; ++i) {
    const std::string tag = "axis " + std::to_string(i) + ": ";
    const std::size_t at = out.rfind(tag);
    ASSERT_NE(at, std::string::npos) << out;
    const std::string line = out.substr(at, out.find('\n', at) - at);
    EXPECT_EQ(line.find("operation enabled"), std::string::npos) << line;
    EXPECT_NE(line.find("torque 0.000 N"), std::string::npos) << line;
  }
}

TEST(CliCalibrateRobot, ARobotsEndpointsAndASimulatedWorldAreExclusive) {
  const test_log::TempDir dir("cli_calibrate_robot");
  const test_cli::CliRun r =
      test_cli::cli(dir.path,
                    "calibrate cameras --camera 127.0.0.1:1510 --world typical_lab "
                    "--out " +
                        (dir.path / "x").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("excludes"), std::string::npos) << r.err;
  // On a robot the dart's flights are the robot's throw logs: `all` refuses to start without.
  const test_cli::CliRun all =
      test_cli::cli(dir.path, "calibrate all --camera 127.0.0.1:9 --drives 127.0.0.1:9 --out " +
                                  (dir.path / "y").string());
  EXPECT_EQ(all.status, 2) << all.err;
  EXPECT_NE(all.err.find("--logs"), std::string::npos) << all.err;
}

}  // namespace
}  // namespace dartcatch

#endif  // DARTCATCH_CLI_EXE

// `dartcatch-cli move`: positioning tasks in closed loop on the simulated robot (lockstep):
// trajectory generator → PD+ controller with force distribution → rigid plant of Eq. 2.17.
// Without --to it runs the thesis's tasks of Sect. 7.2/7.3 (Eq. 7.1, 7.3, 7.4).

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>
#include <vector>

#include "cli/commands.hpp"
#include "cli/json_output.hpp"
#include "config/config.hpp"
#include "runtime/lockstep_loop.hpp"

namespace dartcatch::cli {
namespace {

struct MoveTask {
  std::string name;
  Pose target;
};

struct MoveResult {
  std::string name;
  Pose target;
  double duration_s = 0;          ///< until the board stays within 0.1 mm / 1 mrad of where it ends
  double max_position_error = 0;  ///< ‖(e_x, e_y)‖ of the true pose relative to the frame [m]
  double max_angle_error = 0;     ///< [rad]
  double final_position_error = 0;  ///< ‖(x, y) of the true pose − target‖ at the end [m]
  double final_angle_error = 0;     ///< |φ of the true pose − target| at the end [rad]
  double min_force = 1e9, max_force = -1e9, max_torque = 0;
  int fallbacks = 0, faults = 0;
  double slack_s = 0;         ///< time in which some cable of the plant carried no tension [s]
  double residual_frame = 0;  ///< largest |x_f| once the board has settled [m]
  std::string fault;
};

MoveResult run_task(runtime::LockstepLoop& loop, const MoveTask& task, double max_time,
                    std::ofstream* csv) {
  MoveResult r;
  r.name = task.name;
  r.target = task.target;
  loop.reset();
  const int cycles = static_cast<int>(max_time / loop.sample_time());
  std::vector<Pose> board;  // inertial pose per cycle (what a camera sees)
  std::vector<double> frame;
  board.reserve(static_cast<std::size_t>(cycles));
  frame.reserve(static_cast<std::size_t>(cycles));
  for (int k = 0; k < cycles; ++k) {
    const runtime::CycleRecord& c = loop.step(task.target);
    board.push_back(c.true_pose);
    frame.push_back(c.frame_displacement);
    // Tracking error as the thesis measures it (Fig. 7.3): relative to the robot's frame.
    const Pose e = c.true_pose - Pose(c.frame_displacement, 0, 0) - c.control.setpoint.position;
    r.max_position_error = std::max(r.max_position_error, e.head<2>().norm());
    r.max_angle_error = std::max(r.max_angle_error, std::abs(e.z()));
    r.min_force = std::min(r.min_force, c.control.cable_force.minCoeff());
    r.max_force = std::max(r.max_force, c.control.cable_force.maxCoeff());
    r.max_torque = std::max(r.max_torque, c.control.torque.cwiseAbs().maxCoeff());
    r.fallbacks += c.status == control::ControlStatus::kFallback;
    if (c.plant_force.minCoeff() <= 0.0) r.slack_s += loop.sample_time();
    r.faults += c.status == control::ControlStatus::kFault;
    if (csv != nullptr) {
      *csv << c.time;
      for (int i = 0; i < 3; ++i) *csv << ',' << c.control.setpoint.position[i];
      for (int i = 0; i < 3; ++i) *csv << ',' << c.control.pose[i];
      for (int i = 0; i < 3; ++i) *csv << ',' << c.true_pose[i];
      for (int i = 0; i < 6; ++i) *csv << ',' << c.control.cable_force[i];
      for (int i = 0; i < 6; ++i) *csv << ',' << c.control.torque[i];
      *csv << '\n';
    }
  }
  // Settled: from then on the board stays within 0.1 mm / 1 mrad of where it ends (friction may
  // leave it short of the target: that is the final error).
  constexpr double kSettledPosition = 0.1e-3, kSettledAngle = 1e-3;  // [m], [rad]
  if (board.empty()) return r;
  const Pose end = board.back();
  std::size_t settled = board.size();
  while (settled > 0) {
    const Pose off = board[settled - 1] - end;
    if (off.head<2>().norm() > kSettledPosition || std::abs(off.z()) > kSettledAngle) break;
    --settled;
  }
  r.duration_s = static_cast<double>(settled) * loop.sample_time();
  for (std::size_t k = settled; k < frame.size(); ++k) {
    r.residual_frame = std::max(r.residual_frame, std::abs(frame[k]));
  }
  const Pose final_offset = loop.plant().pose() - task.target;
  r.final_position_error = final_offset.head<2>().norm();
  r.final_angle_error = std::abs(final_offset.z());
  r.fault = control::to_string(loop.controller().fault());
  return r;
}

Pose parse_pose(const std::string& text) {
  std::stringstream ss(text);
  Pose p;
  char sep = 0;
  if (!(ss >> p.x() >> sep >> p.y() >> sep >> p.z()) || sep != ',') {
    throw CLI::ValidationError("--to", "expects x,y,phi in m, m, rad, e.g. 0.1,0,0");
  }
  return p;
}

void print_table(const std::vector<MoveResult>& results) {
  std::cout << std::left << std::setw(26) << "move" << std::right << std::setw(10) << "settled"
            << std::setw(12) << "max |e_xy|" << std::setw(12) << "max |e_phi|" << std::setw(11)
            << "final xy" << std::setw(11) << "final phi" << std::setw(16) << "cable force"
            << std::setw(11) << "max |T|" << std::setw(11) << "fallbacks" << std::setw(8) << "slack"
            << std::setw(9) << "frame"
            << "  fault\n";
  std::cout << std::left << std::setw(26) << "" << std::right << std::setw(10) << "[ms]"
            << std::setw(12) << "[mm]" << std::setw(12) << "[mrad]" << std::setw(11) << "[mm]"
            << std::setw(11) << "[mrad]" << std::setw(16) << "[N]" << std::setw(11) << "[N·m]"
            << std::setw(11) << "" << std::setw(8) << "[ms]" << std::setw(9) << "[mm]" << '\n';
  for (const MoveResult& r : results) {
    std::ostringstream force;
    force << std::fixed << std::setprecision(0) << r.min_force << ".." << r.max_force;
    std::cout << std::left << std::setw(26) << r.name << std::right << std::fixed
              << std::setprecision(1) << std::setw(10) << r.duration_s * 1e3 << std::setw(12)
              << std::setprecision(3) << r.max_position_error * 1e3 << std::setw(12)
              << r.max_angle_error * 1e3 << std::setw(11) << r.final_position_error * 1e3
              << std::setw(11) << r.final_angle_error * 1e3 << std::setw(16) << force.str()
              << std::setw(11) << std::setprecision(2) << r.max_torque << std::setw(11)
              << r.fallbacks << std::setw(8) << std::setprecision(1) << r.slack_s * 1e3
              << std::setw(9) << std::setprecision(3) << r.residual_frame * 1e3 << "  " << r.fault
              << '\n';
  }
}

void print_json(const std::vector<MoveResult>& results) {
  Json moves = Json::array();
  for (const MoveResult& r : results) {
    Json m;
    m["name"] = r.name;
    m["target"] = {json_number(r.target.x()), json_number(r.target.y()), json_number(r.target.z())};
    m["duration_ms"] = json_number(r.duration_s * 1e3);
    m["max_position_error_mm"] = json_number(r.max_position_error * 1e3);
    m["max_angle_error_mrad"] = json_number(r.max_angle_error * 1e3);
    m["final_position_error_mm"] = json_number(r.final_position_error * 1e3);
    m["final_angle_error_mrad"] = json_number(r.final_angle_error * 1e3);
    m["min_cable_force_n"] = json_number(r.min_force);
    m["max_cable_force_n"] = json_number(r.max_force);
    m["max_torque_nm"] = json_number(r.max_torque);
    m["fallbacks"] = r.fallbacks;
    m["faults"] = r.faults;
    m["slack_ms"] = json_number(r.slack_s * 1e3);
    m["residual_frame_mm"] = json_number(r.residual_frame * 1e3);
    m["fault"] = r.fault;
    moves.push_back(std::move(m));
  }
  print_json_line(std::cout, Json{{"moves", std::move(moves)}});
}

}  // namespace

void register_move_commands(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::string to;
    std::string csv;
    std::string json;
    std::string shaper;
    std::string plant = "elastic";
    double time = 1.0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "move",
      "Run positioning tasks in closed loop on the simulated robot (default: the thesis's "
      "moves of Eq. 7.1, 7.3 and 7.4) and report tracking errors, cable forces and torques");
  cmd->add_option("--to", opt->to, "one target pose x,y,phi [m, m, rad] instead of the thesis's");
  cmd->add_option("--time", opt->time, "simulated time per move [s]")
      ->check(CLI::Range(0.01, 60.0))
      ->capture_default_str();
  cmd->add_option("--csv", opt->csv,
                  "write the trace of the last move: t, x_d(3), x_hat(3), x_true(3), tau(6), T(6)");
  cmd->add_option("--json", opt->json, "print the results as JSON to '-' (stdout)");
  cmd->add_option("--shaper", opt->shaper,
                  "input shaper instead of shaper.yaml's: none, notch, zv, zvd, ei, robust")
      ->check(CLI::IsMember({"none", "notch", "zv", "zvd", "ei", "robust"}));
  cmd->add_option("--plant", opt->plant,
                  "simulated robot: elastic (full fidelity: elastic cables, friction, frame mode) "
                  "or rigid (the model of Eq. 2.17)")
      ->check(CLI::IsMember({"elastic", "rigid"}))
      ->capture_default_str();
  cmd->callback([opt, &global] {
    config::Config cfg = config::load_config(global.config_dir);
    if (!opt->shaper.empty()) {
      for (motion::ShaperType t :
           {motion::ShaperType::kNone, motion::ShaperType::kNotch, motion::ShaperType::kZv,
            motion::ShaperType::kZvd, motion::ShaperType::kEi, motion::ShaperType::kRobust}) {
        if (motion::to_string(t) == opt->shaper) cfg.shaper.type = t;
      }
    }
    std::vector<MoveTask> tasks;
    if (!opt->to.empty()) {
      tasks.push_back({"to " + opt->to, parse_pose(opt->to)});
    } else {
      tasks = {{"Eq. 7.1 translation", Pose(0.2, 0.2, 0.0)},
               {"Eq. 7.3 rotation", Pose(0.0, 0.0, std::numbers::pi / 2)},
               {"Eq. 7.4 0.1 m in x", Pose(0.1, 0.0, 0.0)}};
    }
    runtime::LockstepLoop loop(
        cfg, opt->plant == "rigid" ? sim::PlantKind::kRigid : sim::PlantKind::kElastic);
    std::ofstream csv;
    if (!opt->csv.empty()) {
      csv.open(opt->csv);
      if (!csv) throw std::runtime_error("cannot write " + opt->csv);
      csv << "t,xd,yd,phid,x_hat,y_hat,phi_hat,x_true,y_true,phi_true,tau1,tau2,tau3,tau4,tau5,"
             "tau6,T1,T2,T3,T4,T5,T6\n";
    }
    std::vector<MoveResult> results;
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const bool last = i + 1 == tasks.size();
      results.push_back(run_task(loop, tasks[i], opt->time, last && csv ? &csv : nullptr));
    }
    if (opt->json == "-") {
      print_json(results);
    } else {
      print_table(results);
    }
    for (const MoveResult& r : results) {
      if (r.faults > 0) throw CLI::RuntimeError("a move ended in a controlled stop", 3);
    }
  });
}

}  // namespace dartcatch::cli

// `dartcatch-cli trajectory-reference --out DIR`: the OTG (Algorithm 4.1, no jerk filter as in
// thesis Sect. 4.4.1/4.4.2) against the time-optimal solution of Eq. 4.39 (IPOPT, exact ZOH
// transcription, engine/reference/otg_reference). Reproduces
//   Fig. 4.4  paths for start angles α₀ (Eq. 4.40/4.41: r₀ = 0, r_set = [1, 0] m, ‖v₀‖ = 1 m/s,
//             v_max = 1 m/s, a_max = 1 m/s²),
//   Fig. 4.5  the relative excess time Δt_rel = (t_OTG − t_opt)/t_opt (Eq. 4.42) over α₀,
//   Fig. 4.6  α₀ = 45° with a_max = 1 m/s² (acceleration-dominated) and 2 m/s² (velocity-
//             dominated).
// Writes excess.csv, paths.csv, fig4_4_paths.png, fig4_5_excess.png, fig4_6_limits.png and
// prints the table. The sample time is the controller's (controller.yaml `rate`).

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "config/config.hpp"
#include "report/plot.hpp"

#ifdef DARTCATCH_HAVE_REFERENCE
#include "reference/otg_reference.hpp"
#endif

namespace dartcatch::cli {
namespace {

struct ReferenceOptions {
  std::string out;
  double step_deg = 10.0;   ///< α₀ grid [deg]
  int intervals = 300;      ///< N of the transcription (the thesis used a 200-point grid)
  double speed = 1.0;       ///< ‖v₀‖ [m/s] (Eq. 4.40)
  double v_max = 1.0;       ///< [m/s] (Eq. 4.41)
  double a_max = 1.0;       ///< [m/s²] (Eq. 4.41)
  double a_max_fast = 2.0;  ///< Fig. 4.6(b) [m/s²]
};

#ifdef DARTCATCH_HAVE_REFERENCE
report::Series path_series(const std::vector<Vec2>& p, const std::string& name,
                           const std::string& color, bool dashed) {
  report::Series s;
  s.name = name;
  s.color = color;
  s.dashed = dashed;
  for (const Vec2& x : p) {
    s.x.push_back(x.x());
    s.y.push_back(x.y());
  }
  return s;
}

const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                          "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

void run_reference(const ReferenceOptions& opt, const config::Config& config) {
  std::filesystem::create_directories(opt.out);
  const double ts = config.motion.sample_time;
  const Vec2 r_set(1.0, 0.0);
  std::vector<reference::ExcessTimeCase> cases;
  std::cout << "OTG vs time-optimal (Eq. 4.39), r_set = [1, 0] m, |v0| = " << opt.speed
            << " m/s, v_max = " << opt.v_max << " m/s, a_max = " << opt.a_max
            << " m/s^2, f_s = " << 1.0 / ts << " Hz, N = " << opt.intervals << "\n";
  std::cout << " alpha0 [deg]   t_OTG [s]   t_opt [s]   dt_rel [%]   max|v_OTG| [m/s]\n";
  std::ofstream csv(opt.out + "/excess.csv");
  csv << "alpha0_deg,t_otg_s,t_opt_s,dt_rel,solved,otg_max_speed\n";
  bool all_solved = true;
  for (double deg = 0.0; deg <= 180.0 + 1e-9; deg += opt.step_deg) {
    const auto c = reference::compare_with_optimum(deg * std::numbers::pi / 180.0, opt.speed, r_set,
                                                   opt.v_max, opt.a_max, ts, opt.intervals);
    all_solved = all_solved && c.solved;
    std::cout << std::fixed << std::setprecision(1) << std::setw(12) << deg << std::setprecision(4)
              << std::setw(12) << c.t_otg << std::setw(12) << c.t_opt << std::setprecision(2)
              << std::setw(13) << 100.0 * c.excess << std::setprecision(4) << std::setw(18)
              << c.otg_max_speed << (c.solved ? "" : "   (IPOPT failed)") << "\n";
    csv << deg << "," << std::setprecision(9) << c.t_otg << "," << c.t_opt << "," << c.excess << ","
        << (c.solved ? 1 : 0) << "," << c.otg_max_speed << "\n";
    cases.push_back(c);
  }

  // Fig. 4.4: paths for every third angle (0°, 30°, ... with the default 10° step).
  report::LinePlot paths{
      "Fig. 4.4: OTG (solid) vs time-optimal (dashed)", "x [m]", "y [m]", {}, true};
  std::ofstream pcsv(opt.out + "/paths.csv");
  pcsv << "alpha0_deg,kind,x_m,y_m\n";
  int colour = 0;
  for (std::size_t i = 0; i < cases.size(); i += 3) {
    const auto& c = cases[i];
    const double deg = c.alpha0 * 180.0 / std::numbers::pi;
    const std::string col = kPalette[colour++ % 10];
    std::ostringstream name;
    name << std::setprecision(0) << std::fixed << deg << " deg";
    paths.series.push_back(path_series(c.otg_path, name.str(), col, false));
    paths.series.push_back(path_series(c.opt_path, "", col, true));
    for (const Vec2& x : c.otg_path) pcsv << deg << ",otg," << x.x() << "," << x.y() << "\n";
    for (const Vec2& x : c.opt_path) pcsv << deg << ",opt," << x.x() << "," << x.y() << "\n";
  }
  report::save_plots(opt.out + "/fig4_4_paths.png", {paths});

  // Fig. 4.5: excess time over α₀.
  report::LinePlot excess{
      "Fig. 4.5: relative excess time of the OTG", "alpha0 [deg]", "dt_rel [%]", {}, false};
  report::Series ex;
  ex.name = "(t_OTG - t_opt) / t_opt";
  for (const auto& c : cases) {
    ex.x.push_back(c.alpha0 * 180.0 / std::numbers::pi);
    ex.y.push_back(100.0 * c.excess);
  }
  excess.series.push_back(ex);
  report::Series pts = ex;
  pts.name.clear();
  pts.points = true;
  excess.series.push_back(pts);
  report::save_plots(opt.out + "/fig4_5_excess.png", {excess});

  // Fig. 4.6: α₀ = 45°, a_max = 1 (acceleration-dominated) and a_max_fast (velocity-dominated).
  std::vector<report::LinePlot> limits;
  std::cout << "Fig. 4.6, alpha0 = 45 deg:\n";
  for (const double a : {opt.a_max, opt.a_max_fast}) {
    const auto c = reference::compare_with_optimum(45.0 * std::numbers::pi / 180.0, opt.speed,
                                                   r_set, opt.v_max, a, ts, opt.intervals);
    all_solved = all_solved && c.solved;
    std::ostringstream title;
    title << "Fig. 4.6: a_max = " << a << " m/s^2, dt_rel = " << std::setprecision(2) << std::fixed
          << 100.0 * c.excess << " %";
    report::LinePlot lp{title.str(), "x [m]", "y [m]", {}, true};
    lp.series.push_back(path_series(c.otg_path, "OTG", "#1f77b4", false));
    lp.series.push_back(path_series(c.opt_path, "time-optimal", "#d62728", true));
    limits.push_back(lp);
    std::cout << "  a_max " << a << " m/s^2: t_OTG " << std::setprecision(4) << c.t_otg
              << " s, t_opt " << c.t_opt << " s, dt_rel " << std::setprecision(2)
              << 100.0 * c.excess << " %, max|v_OTG| " << std::setprecision(4) << c.otg_max_speed
              << " m/s\n";
  }
  report::save_plots(opt.out + "/fig4_6_limits.png", limits, 2);
  std::cout << "wrote " << opt.out << "/{excess.csv, paths.csv, fig4_4_paths.png, "
            << "fig4_5_excess.png, fig4_6_limits.png}\n";
  if (!all_solved) {
    std::cerr << "error: IPOPT did not solve every case (see the table)\n";
    throw CLI::RuntimeError(1);
  }
}

/// Rest-to-rest time-optimal time of one axis under |q̇| ≤ v_max, |q̈| ≤ a_max (bang-bang, with
/// a cruise phase once the distance exceeds v_max²/a_max) [s].
double rest_to_rest_time(double distance, double v_max, double a_max) {
  distance = std::abs(distance);
  if (distance <= v_max * v_max / a_max) return 2.0 * std::sqrt(distance / a_max);
  return distance / v_max + v_max / a_max;
}

/// `move-optimum`: a catch's move from rest to rest against Eq. 4.39 with motion.yaml's limits:
/// the translation by IPOPT (started from the OTG's path), the rotation (its own limits ω_max,
/// ω̇_max, Eq. 4.3) in closed form; the move's optimum is the longer of the two.
void run_move_optimum(const std::vector<double>& from, const std::vector<double>& to, int intervals,
                      const config::Config& config) {
  const motion::MotionLimits& lim = config.motion.limits;
  reference::TimeOptimalProblem problem;
  problem.r0 = Vec2(from[0], from[1]);
  problem.r_set = Vec2(to[0], to[1]);
  problem.v_max = lim.v_max;
  problem.a_max = lim.a_max;
  problem.intervals = intervals;
  double t_otg = 0.0;
  const reference::TimeOptimalGuess guess =
      reference::otg_guess(problem, config.motion.sample_time, &t_otg);
  const reference::TimeOptimalSolution opt = reference::solve_time_optimal(problem, guess);
  const double t_rot = rest_to_rest_time(to[2] - from[2], lim.omega_max, lim.omega_dot_max);
  std::cout << std::setprecision(4) << std::fixed
            << "move |dr| = " << (problem.r_set - problem.r0).norm()
            << " m, dphi = " << to[2] - from[2] << " rad; v_max " << lim.v_max << " m/s, a_max "
            << lim.a_max << " m/s^2, omega_max " << lim.omega_max << " rad/s, omega_dot_max "
            << lim.omega_dot_max << " rad/s^2\n"
            << "  translation: OTG (no jerk filter) " << t_otg
            << " s, time-optimal (IPOPT, N = " << intervals << ") " << opt.duration << " s"
            << (opt.solved ? "" : " (IPOPT failed)") << "\n  rotation: time-optimal (bang-bang) "
            << t_rot << " s\n"
            << "  move time-optimal: " << std::max(opt.duration, t_rot) << " s\n";
  if (!opt.solved) throw CLI::RuntimeError(1);
}
#else
[[noreturn]] void no_reference() {
  std::cerr << "error: built without IPOPT (engine/reference); install coinor-libipopt-dev\n";
  throw CLI::RuntimeError(1);
}
#endif

}  // namespace

void register_trajectory_commands(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<ReferenceOptions>();
  CLI::App* cmd = app.add_subcommand(
      "trajectory-reference",
      "OTG vs time-optimal trajectories (IPOPT): Fig. 4.4-4.6, excess time over the start angle");
  cmd->add_option("--out", opt->out, "output folder")->required();
  cmd->add_option("--step", opt->step_deg, "start-angle step [deg]")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 90.0));
  cmd->add_option("--intervals", opt->intervals, "intervals N of the transcription")
      ->capture_default_str()
      ->check(CLI::Range(20, 2000));
  cmd->callback([opt, &global] {
#ifdef DARTCATCH_HAVE_REFERENCE
    run_reference(*opt, config::load_config(global.config_dir));
#else
    (void)global;
    no_reference();
#endif
  });

  struct MoveOptions {
    std::vector<double> from, to;
    int intervals = 300;
  };
  auto mo = std::make_shared<MoveOptions>();
  CLI::App* move = app.add_subcommand(
      "move-optimum",
      "A rest-to-rest move of the board against the time-optimal one (Eq. 4.39, IPOPT) under "
      "motion.yaml's limits: translation and rotation");
  move->add_option("--from", mo->from, "start pose x,y,phi [m, m, rad]")
      ->delimiter(',')
      ->expected(3)
      ->required();
  move->add_option("--to", mo->to, "end pose x,y,phi [m, m, rad]")
      ->delimiter(',')
      ->expected(3)
      ->required();
  move->add_option("--intervals", mo->intervals, "intervals N of the transcription")
      ->capture_default_str()
      ->check(CLI::Range(20, 2000));
  move->callback([mo, &global] {
#ifdef DARTCATCH_HAVE_REFERENCE
    run_move_optimum(mo->from, mo->to, mo->intervals, config::load_config(global.config_dir));
#else
    (void)global;
    no_reference();
#endif
  });
}

}  // namespace dartcatch::cli

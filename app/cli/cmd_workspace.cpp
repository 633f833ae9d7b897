// `dartcatch-cli workspace-map`: the wrench-feasible workspace and the behaviour of the improved
// closed-form method (thesis Sect. 3.1.3, Fig. 3.2/3.3). For wrench families f_d = f·d (Eq. 3.8)
// with d = e_r or e_φ (Eq. 3.9), several magnitudes f and desired tensions τ_d, every grid point
// (x_C, y_C) at φ = const is classified: the closed form returns the optimum / the closed form
// returns a feasible but sub-optimal τ / the closed form fails but a solution exists (exact
// solver) / infeasible. As in the thesis, f_d is the total wrench: gravity is not added unless
// --with-gravity is given. Writes workspace_map.csv and one PNG per τ_d into --out.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <vector>

#include "cli/commands.hpp"
#include "config/config.hpp"
#include "control/force_distribution.hpp"
#include "model/cable_robot.hpp"
#include "model/wrench_feasibility.hpp"
#include "report/plot.hpp"

namespace dartcatch::cli {
namespace {

enum Category : int {
  kClosedFormOptimal = 0,
  kClosedFormSuboptimal = 1,
  kClosedFormFails = 2,
  kInfeasible = 3,
};
constexpr int kNumCategories = 4;

const std::vector<std::pair<std::string, std::string>>& legend() {
  static const std::vector<std::pair<std::string, std::string>> l = {
      {"closed form optimal", "#2e9e44"},
      {"closed form sub-optimal", "#f0a020"},
      {"closed form fails, solution exists", "#d62728"},
      {"infeasible", "#e8e8e8"}};
  return l;
}

struct MapOptions {
  std::string out;
  std::vector<double> tau_d;
  std::vector<double> magnitudes;
  double extent = 0;
  double resolution = 0;
  double phi = 0;
  bool with_gravity = false;
};

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void run_map(const config::Config& cfg, const MapOptions& o) {
  const model::CableRobot robot(cfg.robot);
  const auto& lim = cfg.controller.forces;
  std::filesystem::create_directories(o.out);
  const std::string csv_path = (std::filesystem::path(o.out) / "workspace_map.csv").string();
  std::ofstream csv(csv_path);
  if (!csv) throw std::runtime_error("cannot write " + csv_path);
  csv << "tau_d_N,direction,magnitude_N,x_m,y_m,phi_rad,category,closed_form_status,"
         "closed_form_iterations,closed_form_optimal,exact_status,exact_steps,margin\n";
  csv << std::setprecision(10);
  const int n = static_cast<int>(std::floor(o.extent / o.resolution + 1e-9));
  const int side = 2 * n + 1;
  const char* dir_names[2] = {"e_r", "e_phi"};
  for (const double tau_d : o.tau_d) {
    if (tau_d < lim.tau_min || tau_d > lim.tau_max) {
      throw CLI::ValidationError("--tau-d", "must lie within the cable force limits");
    }
    const control::ForceDistributor dist(
        control::CableForceBounds::uniform(lim.tau_min, lim.tau_max, tau_d),
        cfg.force_distribution.exact);
    std::vector<report::CategoryMap> panels;
    std::printf("tau_d = %g N (limits %g..%g N), phi = %g rad%s\n", tau_d, lim.tau_min, lim.tau_max,
                o.phi, o.with_gravity ? ", gravity added" : "");
    for (int dir = 0; dir < 2; ++dir) {
      for (const double f : o.magnitudes) {
        report::CategoryMap m;
        m.title = "τ_d = " + number_text(tau_d) + " N, f_d = " + number_text(f) + " N · " +
                  (dir == 0 ? "e_r" : "e_φ");
        m.x_label = "x_C [m]";
        m.y_label = "y_C [m]";
        m.x_min = m.y_min = -(n + 0.5) * o.resolution;
        m.x_max = m.y_max = (n + 0.5) * o.resolution;
        m.nx = m.ny = side;
        m.cells.assign(static_cast<std::size_t>(side * side), -1);
        m.legend = legend();
        int count[kNumCategories] = {0, 0, 0, 0};
        for (int iy = -n; iy <= n; ++iy) {
          for (int ix = -n; ix <= n; ++ix) {
            const Pose x(ix * o.resolution, iy * o.resolution, o.phi);
            const double r = x.head<2>().norm();
            CableVector q;
            Jacobian J;
            if (r < 1e-12 || robot.inverse_kinematics(x, q, &J) != model::PoseStatus::kOk) {
              continue;  // e_r undefined at the centre (Eq. 3.9) / pose not realisable
            }
            const Vec3 d = dir == 0 ? Vec3(x.x() / r, x.y() / r, 0.0)    // e_r, Eq. 3.9
                                    : Vec3(-x.y() / r, x.x() / r, 0.0);  // e_φ
            Wrench fd = f * d;                                           // Eq. 3.8
            if (o.with_gravity) fd += robot.gravity_wrench();
            CableVector t_cf, t_ex;
            const control::ForceResult cf = dist.closed_form(J, fd, t_cf);
            control::ExactInfo info;
            const control::ForceResult ex = dist.exact(J, fd, t_ex, &info);
            int cat = kInfeasible;
            if (cf.status == control::ForceStatus::kOk) {
              cat = cf.optimal ? kClosedFormOptimal : kClosedFormSuboptimal;
            } else if (ex.status == control::ForceStatus::kOk) {
              cat = kClosedFormFails;
            }
            ++count[cat];
            m.cells[static_cast<std::size_t>((iy + n) * side + (ix + n))] = cat;
            csv << tau_d << ',' << dir_names[dir] << ',' << f << ',' << x.x() << ',' << x.y() << ','
                << x.z() << ',' << cat << ',' << control::to_string(cf.status) << ','
                << cf.iterations << ',' << (cf.optimal ? 1 : 0) << ','
                << control::to_string(ex.status) << ',' << info.active_set_steps << ','
                << info.margin << '\n';
          }
        }
        std::printf(
            "  %-5s f = %6g N: optimal %5d, sub-optimal %4d, closed form fails %4d, "
            "infeasible %5d\n",
            dir_names[dir], f, count[0], count[1], count[2], count[3]);
        panels.push_back(std::move(m));
      }
    }
    const std::string png =
        (std::filesystem::path(o.out) / ("workspace_map_tau_d_" + number_text(tau_d) + "N.png"))
            .string();
    report::save_maps(png, panels, static_cast<int>(o.magnitudes.size()));
    std::printf("  wrote %s\n", png.c_str());
  }
  std::printf("wrote %s\n", csv_path.c_str());
}

}  // namespace

void register_workspace_commands(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<MapOptions>();
  CLI::App* cmd = app.add_subcommand(
      "workspace-map",
      "wrench-feasible workspace and closed-form behaviour (thesis Fig. 3.2/3.3): CSV + PNG");
  cmd->add_option("--out", opt->out, "output folder")->required();
  cmd->add_option("--tau-d", opt->tau_d, "desired tensions τ_d [N] (default: config)");
  cmd->add_option("--magnitudes", opt->magnitudes, "wrench magnitudes f_d [N] (default: config)");
  cmd->add_option("--extent", opt->extent, "grid half-width [m] (default: config)");
  cmd->add_option("--resolution", opt->resolution, "grid step [m] (default: config)");
  cmd->add_option("--phi", opt->phi, "EE angle φ of every grid pose [rad]")->capture_default_str();
  cmd->add_flag("--with-gravity", opt->with_gravity,
                "add the gravity wrench g to f_d (the thesis's maps do not)");
  cmd->callback([opt, &global] {
    const config::Config cfg = config::load_config(global.config_dir);
    MapOptions o = *opt;
    const auto& m = cfg.force_distribution.map;
    if (o.tau_d.empty()) o.tau_d = m.desired_tensions;
    if (o.magnitudes.empty()) o.magnitudes = m.magnitudes;
    if (o.extent <= 0) o.extent = m.extent;
    if (o.resolution <= 0) o.resolution = m.resolution;
    if (o.resolution > o.extent || o.extent / o.resolution > 2000) {
      throw CLI::ValidationError("--resolution", "needs 0 < resolution ≤ extent, ≤ 2000 steps");
    }
    run_map(cfg, o);
  });
}

}  // namespace dartcatch::cli

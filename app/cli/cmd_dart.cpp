// `dartcatch-cli dart-flight`: one throw of the dart model (thesis Eq. 6.21) integrated with RK4
// (25 µs) to the board plane, next to the real-time impact prediction (Heun, N_p steps, Eq. 6.44)
// from the release state; prints flight time, angle-of-attack range, pitch at impact, impact
// point and the area it hits on the board at rest; with --out writes dart_flight.csv and
// dart_flight.png (height and pitch/angle of attack over the flight).
// `dartcatch-cli board-targets`: the 82 target areas with score and target point (Sect. 6.6).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <vector>

#include "cli/commands.hpp"
#include "config/config.hpp"
#include "model/dart_model.hpp"
#include "model/dartboard.hpp"
#include "report/plot.hpp"
#include "tracking/impact_predictor.hpp"

namespace dartcatch::cli {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct ThrowOptions {
  double speed = 5.5, elevation = 20, heading = 0, x0 = 0, y0 = 0, z0 = 2.0;
  double aoa = 0, aoa_yaw = 0, pitch_rate = 0, yaw_rate = 0;
  std::string out;
};

void run_flight(const config::Config& cfg, const ThrowOptions& o) {
  const model::DartModel dart(cfg.dart);
  tracking::ImpactPredictorParams ip = cfg.impact;
  ip.gating = {1e9, 0.0};  // predict from the release state: no Sect. 7.4 gates here
  const tracking::ImpactPredictor predictor(cfg.dart, cfg.board, ip);
  const model::Dartboard board(cfg.board);

  const double el = o.elevation * kDeg, hd = o.heading * kDeg;
  const double vh = o.speed * std::cos(el);
  model::DartState z;
  const double vx = vh * std::sin(hd), vy = o.speed * std::sin(el), vz = -vh * std::cos(hd);
  const double theta = std::atan2(vy, -vz) + o.aoa * kDeg;
  z << o.x0, o.y0, o.z0, vx, vy, vz, theta, std::atan2(-vx, -vz) + o.aoa_yaw * kDeg, o.pitch_rate,
      o.yaw_rate * std::cos(theta);

  tracking::ImpactInput in;
  in.current_state = z;
  tracking::ImpactOutput pred;
  const tracking::ImpactStatus st = predictor.predict(in, pred);

  const double h = 25e-6;
  auto f = [&](const model::DartState& s) {
    return dart.derivative(s, model::FlightStage::kAirborne);
  };
  std::vector<double> ts, ys, zs, pitch, aoa;
  double t = 0, e = predictor.event(z), a_min = 1e9, a_max = -1e9;
  model::DartState hit = z;
  bool reached = e <= 0.0;
  for (int n = 0; n < 400000 && !reached; ++n) {
    const double a = model::DartModel::angles_of_attack(z)[0];
    a_min = std::min(a_min, a);
    a_max = std::max(a_max, a);
    if (n % 40 == 0) {
      ts.push_back(t);
      ys.push_back(z[model::kPosY]);
      zs.push_back(z[model::kPosZ]);
      pitch.push_back(z[model::kPitch] / kDeg);
      aoa.push_back(a / kDeg);
    }
    const model::DartState k1 = f(z), k2 = f(z + 0.5 * h * k1), k3 = f(z + 0.5 * h * k2),
                           k4 = f(z + h * k3);
    const model::DartState zn = z + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    const double en = predictor.event(zn);
    if (en <= 0.0) {
      const double s = en / (en - e);
      hit = zn - (zn - z) * s;
      t += h * (1.0 - s);
      reached = true;
    } else {
      z = zn;
      e = en;
      t += h;
    }
  }
  if (!reached) throw std::runtime_error("the dart never reaches the board plane");
  const Vec2 impact = dart.tip(hit).head<2>();
  const model::TargetArea area = board.area_at(impact);
  std::printf("flight time        %.4f s (RK4 25 us)\n", t);
  std::printf("angle of attack    alpha_x in [%.2f, %.2f] deg\n", a_min / kDeg, a_max / kDeg);
  std::printf("pitch at impact    %.2f deg (flight path %.2f deg)\n", hit[model::kPitch] / kDeg,
              std::atan2(hit[model::kVelY], -hit[model::kVelZ]) / kDeg);
  std::printf("impact point       (%.2f, %.2f) mm -> %s on the board at rest\n", impact.x() * 1e3,
              impact.y() * 1e3, model::to_string(area).c_str());
  std::printf("prediction         %s: (%.2f, %.2f) mm, %.4f s, %d Heun steps, error %.4f mm\n",
              tracking::to_string(st), pred.new_impact.x() * 1e3, pred.new_impact.y() * 1e3,
              pred.new_time_to_impact, pred.steps, (pred.new_impact - impact).norm() * 1e3);

  if (o.out.empty()) return;
  std::filesystem::create_directories(o.out);
  const std::string csv_path = (std::filesystem::path(o.out) / "dart_flight.csv").string();
  std::ofstream csv(csv_path);
  if (!csv) throw std::runtime_error("cannot write " + csv_path);
  csv << "t_s,y_m,z_m,pitch_deg,alpha_x_deg\n";
  for (std::size_t i = 0; i < ts.size(); ++i) {
    csv << ts[i] << ',' << ys[i] << ',' << zs[i] << ',' << pitch[i] << ',' << aoa[i] << '\n';
  }
  report::LinePlot path{"flight path (side view)", "z [m]", "y [m]", {{"dart centre", zs, ys}}};
  report::LinePlot angles{"pitch and angle of attack",
                          "t [s]",
                          "[deg]",
                          {{"pitch theta", ts, pitch}, {"alpha_x", ts, aoa}}};
  const std::string png = (std::filesystem::path(o.out) / "dart_flight.png").string();
  report::save_plots(png, {path, angles}, 2);
  std::printf("wrote %s and %s\n", csv_path.c_str(), png.c_str());
}

void run_targets(const config::Config& cfg) {
  const model::Dartboard board(cfg.board);
  std::printf("%-5s %5s %9s %9s %9s %9s\n", "area", "score", "r_t [mm]", "phi_t[deg]", "x [mm]",
              "y [mm]");
  for (const model::TargetArea& a : model::all_target_areas()) {
    const model::TargetPoint tp = board.target_point(a);
    const Vec2 p = board.target_position(a);
    std::printf("%-5s %5d %9.3f %9.1f %9.3f %9.3f\n", model::to_string(a).c_str(), model::score(a),
                tp.r * 1e3, tp.phi / kDeg, p.x() * 1e3, p.y() * 1e3);
  }
}

}  // namespace

void register_dart_commands(CLI::App& app, const GlobalOptions& global) {
  auto opts = std::make_shared<ThrowOptions>();
  CLI::App* flight = app.add_subcommand(
      "dart-flight",
      "Integrate one throw of the dart model to the board and predict it (Sect. 6.5)");
  flight->add_option("--speed", opts->speed, "release speed [m/s]")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 30.0));
  flight->add_option("--elevation", opts->elevation, "launch angle above horizontal [deg]")
      ->capture_default_str()
      ->check(CLI::Range(-60.0, 80.0));
  flight->add_option("--heading", opts->heading, "launch angle to the right [deg]")
      ->capture_default_str()
      ->check(CLI::Range(-45.0, 45.0));
  flight->add_option("--x0", opts->x0, "release x [m]")->capture_default_str();
  flight->add_option("--y0", opts->y0, "release y [m]")->capture_default_str();
  flight->add_option("--z0", opts->z0, "release z [m] (board plane: board.yaml surface_z)")
      ->capture_default_str();
  flight->add_option("--aoa", opts->aoa, "pitch angle of attack at release [deg]")
      ->capture_default_str()
      ->check(CLI::Range(-45.0, 45.0));
  flight->add_option("--aoa-yaw", opts->aoa_yaw, "yaw angle of attack at release [deg]")
      ->capture_default_str()
      ->check(CLI::Range(-45.0, 45.0));
  flight->add_option("--pitch-rate", opts->pitch_rate, "omega_1 at release [rad/s]")
      ->capture_default_str()
      ->check(CLI::Range(-100.0, 100.0));
  flight->add_option("--yaw-rate", opts->yaw_rate, "psi rate at release [rad/s]")
      ->capture_default_str()
      ->check(CLI::Range(-100.0, 100.0));
  flight->add_option("--out", opts->out, "folder for dart_flight.csv/.png (optional)");
  flight->callback([opts, &global] { run_flight(config::load_config(global.config_dir), *opts); });

  CLI::App* targets =
      app.add_subcommand("board-targets", "List the 82 target areas and their target points");
  targets->callback([&global] { run_targets(config::load_config(global.config_dir)); });
}

}  // namespace dartcatch::cli

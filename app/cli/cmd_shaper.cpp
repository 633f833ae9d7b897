// `dartcatch-cli shaper-robustness --out DIR`: residual vibration study of the input shapers
// (thesis ch. 5 and Sect. 7.3). The 0.1 m move of Eq. 5.1/7.4 from the trajectory generator
// (OTG with its FIR jerk filter) is shaped by each shaper type designed for f_0 = 6 Hz,
// ζ = 0.03 (Eq. 7.7) and drives the frame's x-mode (Eq. 5.5) through the reaction force
// −m_EE a_x. The true mode has ζ = 0.037 (Eq. 7.5) and a frequency off the design value by
// −30 … +30 %. Writes robustness.csv, summary.csv and robustness.png; prints a table.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "config/config.hpp"
#include "motion/input_shaper.hpp"
#include "motion/shaper_oscillator.hpp"
#include "motion/trajectory_generator.hpp"
#include "report/plot.hpp"

namespace dartcatch::cli {
namespace {

struct RobustnessOptions {
  std::string out;
  double distance = 0.1;                ///< move length along x [m] (Eq. 7.4)
  double true_damping = 0.037;          ///< ζ of the frame (Eq. 7.5: 0.0373)
  double true_frequency = 6.0;          ///< f_0 of the frame [Hz] (ω₀ = 2π·6 Hz)
  double unshaped_amplitude = 1.58e-3;  ///< residual of the unshaped move to calibrate m_f [m]
  double error_range = 0.3;             ///< ± relative error of the assumed frequency
  int points = 121;
  double settle_tolerance = 1e-4;  ///< "within 0.1 mm" [m]
};

struct ShapedMove {
  motion::ShaperType type;
  std::vector<motion::TrajectoryPoint> points;
  double shaper_duration = 0;  ///< [s]
  double settle_time = 0;      ///< last time |x − x_set| > tolerance, or |v| > 1 mm/s [s]
  double rest_time = 0;        ///< first time the shaper reports at rest (exact) [s]
  double reach_time = 0;       ///< first time within 1 mm of the set-point [s]
  double overshoot = 0;        ///< max(x − x_set) [m]
};

const motion::ShaperType kTypes[] = {motion::ShaperType::kNone, motion::ShaperType::kNotch,
                                     motion::ShaperType::kZv,   motion::ShaperType::kZvd,
                                     motion::ShaperType::kEi,   motion::ShaperType::kRobust};
const char* kColors[] = {"#000000", "#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e"};

/// Residual amplitude envelope [m] of the frame after the whole input, read at `t_eval` [s].
double residual(const std::vector<motion::TrajectoryPoint>& move, const motion::FrameMode& mode,
                double ts, int eval_samples, std::vector<double>* trace = nullptr) {
  motion::FrameOscillator osc(mode);
  const int n = static_cast<int>(move.size());
  for (int k = 0; k < eval_samples; ++k) {
    const double a = move[static_cast<std::size_t>(std::min(k, n - 1))].acceleration.x();
    osc.step(a, ts);
    if (trace != nullptr) trace->push_back(osc.position());
  }
  return osc.amplitude();
}

void run_robustness(const RobustnessOptions& opt, const config::Config& config) {
  const double ts = config.controller.sample_time;
  const double m_ee = config.robot.ee_mass;
  std::filesystem::create_directories(opt.out);

  // 1. The move from the OTG (Algorithm 4.1 + FIR jerk filter, motion.yaml).
  motion::TrajectoryGenerator otg(config.motion);
  otg.reset(motion::TrajectoryPoint{});
  const Pose target(opt.distance, 0.0, 0.0);
  std::vector<motion::TrajectoryPoint> move;
  motion::TrajectoryPoint p;
  for (int k = 0; k < static_cast<int>(2.0 / ts); ++k) {
    const motion::OtgStatus st = otg.step(target, p);
    move.push_back(p);
    if (st == motion::OtgStatus::kFinished) break;
  }
  const double otg_time = static_cast<double>(move.size()) * ts;
  // Cross-check with the analytic bang-bang + FIR reference (same signal for a straight move).
  const auto ref =
      motion::straight_move(opt.distance, config.motion.limits.v_max, config.motion.limits.a_max,
                            motion::fir_length(config.motion), ts, 0.0);
  double ref_diff = 0.0;
  for (std::size_t k = 0; k < std::min(ref.size(), move.size()); ++k) {
    ref_diff = std::max(ref_diff, std::abs(ref[k].position.x() - move[k].position.x()));
  }

  // 2. Shape it with every type; append rest long enough for the slowest shaper to settle.
  const int total = static_cast<int>(move.size()) + static_cast<int>(2.5 / ts);
  std::vector<ShapedMove> shaped;
  for (motion::ShaperType type : kTypes) {
    motion::ShaperParams sp = config.shaper;
    sp.type = type;
    motion::InputShaper shaper(sp);
    shaper.reset(motion::TrajectoryPoint{});
    ShapedMove s;
    s.type = type;
    s.shaper_duration = shaper.duration();
    s.rest_time = -1;
    for (int k = 0; k < total; ++k) {
      const motion::TrajectoryPoint& in = move[std::min<std::size_t>(k, move.size() - 1)];
      s.points.push_back(shaper.step(in));
      if (s.rest_time < 0 && k >= static_cast<int>(move.size()) && shaper.at_rest()) {
        s.rest_time = (k + 1) * ts;
      }
    }
    s.reach_time = -1;
    for (int k = 0; k < total; ++k) {
      const double x = s.points[static_cast<std::size_t>(k)].position.x();
      s.overshoot = std::max(s.overshoot, x - opt.distance);
      if (s.reach_time < 0 && std::abs(x - opt.distance) <= 1e-3) s.reach_time = (k + 1) * ts;
    }
    for (int k = total - 1; k >= 0; --k) {
      const auto& q = s.points[static_cast<std::size_t>(k)];
      if (std::abs(q.position.x() - opt.distance) > opt.settle_tolerance ||
          std::abs(q.velocity.x()) > 1e-3) {
        s.settle_time = (k + 1) * ts;
        break;
      }
    }
    shaped.push_back(std::move(s));
  }

  // 3. Modal mass: the unshaped move leaves `unshaped_amplitude` at the end of the move.
  motion::FrameMode mode{opt.true_frequency, opt.true_damping, 1.0};
  // Read the residual once the input has ended (the OTG's move, or the shaped one if later).
  auto end_of = [&](const ShapedMove& s) {
    return std::max(static_cast<int>(std::lround(s.settle_time / ts)),
                    static_cast<int>(move.size()));
  };
  const int end_none = end_of(shaped[0]);
  const double unit = residual(shaped[0].points, mode, ts, end_none);
  const double modal_mass = m_ee * unit / opt.unshaped_amplitude;
  mode.mass_ratio = m_ee / modal_mass;

  // 4. Robustness: ratio shaped / unshaped, both read at the same instant after every input.
  const int eval = total;
  std::ofstream csv(opt.out + "/robustness.csv");
  csv << "frequency_error,true_frequency_hz";
  for (const auto& s : shaped) csv << ',' << motion::to_string(s.type);
  csv << '\n';
  std::vector<report::Series> ratio_series(shaped.size()), zoom_series(shaped.size());
  std::vector<double> worst10(shaped.size(), 0), worst20(shaped.size(), 0),
      worst30(shaped.size(), 0);
  for (int i = 0; i < opt.points; ++i) {
    const double e = -opt.error_range + 2.0 * opt.error_range * i / (opt.points - 1);
    motion::FrameMode m = mode;
    m.frequency = opt.true_frequency * (1.0 + e);
    const double plain = residual(shaped[0].points, m, ts, eval);
    csv << e << ',' << m.frequency;
    for (std::size_t j = 0; j < shaped.size(); ++j) {
      const double r = residual(shaped[j].points, m, ts, eval) / plain;
      csv << ',' << r;
      ratio_series[j].x.push_back(100 * e);
      ratio_series[j].y.push_back(100 * r);
      zoom_series[j].x.push_back(100 * e);
      zoom_series[j].y.push_back(std::min(100 * r, 25.0));
      if (std::abs(e) <= 0.1 + 1e-9) worst10[j] = std::max(worst10[j], r);
      if (std::abs(e) <= 0.2 + 1e-9) worst20[j] = std::max(worst20[j], r);
      worst30[j] = std::max(worst30[j], r);
    }
    csv << '\n';
  }

  // 5. Summary at the nominal frequency: absolute residual at the end of each move.
  std::ofstream sum(opt.out + "/summary.csv");
  sum << "shaper,shaper_duration_ms,reach_1mm_ms,motion_time_ms,exact_rest_ms,overshoot_mm,"
         "residual_at_end_mm,ratio_nominal,worst_ratio_10pct,worst_ratio_20pct,"
         "worst_ratio_30pct\n";
  std::cout << "0.1 m move (Eq. 7.4): OTG " << std::fixed << std::setprecision(1) << 1000 * otg_time
            << " ms; |OTG - analytic bang-bang+FIR| = " << std::scientific << std::setprecision(2)
            << ref_diff << " m\n"
            << std::fixed << "frame mode: f0 " << opt.true_frequency << " Hz, zeta "
            << std::setprecision(3) << opt.true_damping << ", m_EE " << m_ee
            << " kg; modal mass for " << 1000 * opt.unshaped_amplitude
            << " mm unshaped residual: " << std::setprecision(1) << modal_mass << " kg\n"
            << "shapers designed for f0 " << config.shaper.frequency << " Hz, zeta "
            << std::setprecision(3) << config.shaper.damping;
  {
    motion::ShaperParams rp = config.shaper;
    rp.type = motion::ShaperType::kRobust;
    const motion::ShaperDesign rd = motion::design_shaper(rp);
    std::cout << "; robust: " << rd.stages << " ZV stages with zeros at";
    for (double f : rd.stage_frequencies) std::cout << ' ' << std::setprecision(2) << f;
    std::cout << " Hz";
  }
  std::cout << "\n\n"
            << "shaper   length  reach 1mm  settle 0.1mm  exact rest  overshoot  residual  "
               "ratio   worst ratio over\n"
            << "           [ms]       [ms]          [ms]        [ms]       [mm]      [mm]  "
               "nominal  +-10%  +-20%  +-30%\n";
  std::vector<report::Series> x_series, frame_series;
  for (std::size_t j = 0; j < shaped.size(); ++j) {
    const ShapedMove& s = shaped[j];
    std::vector<double> trace;
    const double at_end = residual(s.points, mode, ts, end_of(s));
    (void)residual(s.points, mode, ts, static_cast<int>(0.8 / ts), &trace);
    const double nominal =
        residual(s.points, mode, ts, eval) / residual(shaped[0].points, mode, ts, eval);
    const std::string name(motion::to_string(s.type));
    sum << name << ',' << 1000 * s.shaper_duration << ',' << 1000 * s.reach_time << ','
        << 1000 * s.settle_time << ',' << 1000 * s.rest_time << ',' << 1000 * s.overshoot << ','
        << 1000 * at_end << ',' << nominal << ',' << worst10[j] << ',' << worst20[j] << ','
        << worst30[j] << '\n';
    std::cout << std::left << std::setw(7) << name << std::right << std::fixed
              << std::setprecision(1) << std::setw(8) << 1000 * s.shaper_duration << std::setw(11)
              << 1000 * s.reach_time << std::setw(14) << 1000 * s.settle_time << std::setw(12)
              << 1000 * s.rest_time << std::setprecision(3) << std::setw(11) << 1000 * s.overshoot
              << std::setw(10) << 1000 * at_end << std::setw(9) << nominal << std::setw(7)
              << worst10[j] << std::setw(7) << worst20[j] << std::setw(7) << worst30[j] << '\n';
    ratio_series[j].name = zoom_series[j].name = name;
    ratio_series[j].color = zoom_series[j].color = kColors[j];
    report::Series xs{name, {}, {}, kColors[j]};
    report::Series fs{name, {}, {}, kColors[j]};
    for (int k = 0; k < static_cast<int>(0.8 / ts); k += 8) {
      xs.x.push_back(1000 * k * ts);
      xs.y.push_back(1000 * s.points[static_cast<std::size_t>(k)].position.x());
      fs.x.push_back(1000 * k * ts);
      fs.y.push_back(1000 * trace[static_cast<std::size_t>(k)]);
    }
    x_series.push_back(xs);
    frame_series.push_back(fs);
  }
  std::vector<report::LinePlot> panels;
  panels.push_back({"Residual vibration relative to no shaping (frame zeta 0.037)",
                    "error of the design frequency: f_true / 6 Hz - 1 [%]", "residual [%]",
                    ratio_series});
  panels.push_back({"Same, clipped at 25 %", "f_true / 6 Hz - 1 [%]", "residual [%]", zoom_series});
  panels.push_back({"Shaped set-point x of the 0.1 m move", "t [ms]", "x [mm]", x_series});
  panels.push_back(
      {"Frame x-mode displacement at f_true = 6 Hz", "t [ms]", "x_f [mm]", frame_series});
  report::save_plots(opt.out + "/robustness.png", panels, 2);
  std::cout << "\nwrote " << opt.out << "/robustness.csv, summary.csv, robustness.png\n";
}

}  // namespace

void register_shaper_commands(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<RobustnessOptions>();
  CLI::App* cmd = app.add_subcommand(
      "shaper-robustness",
      "residual frame vibration of each input shaper over a +-30 % frequency error (Sect. 7.3)");
  cmd->add_option("--out", opt->out, "output folder")->required();
  cmd->add_option("--distance", opt->distance, "move length along x [m]")->capture_default_str();
  cmd->add_option("--true-damping", opt->true_damping, "damping ratio of the frame mode")
      ->capture_default_str();
  cmd->add_option("--true-frequency", opt->true_frequency, "nominal frame frequency [Hz]")
      ->capture_default_str();
  cmd->add_option("--unshaped-amplitude", opt->unshaped_amplitude,
                  "residual amplitude of the unshaped move that sets the modal mass [m]")
      ->capture_default_str();
  cmd->add_option("--error-range", opt->error_range, "relative frequency error range +-")
      ->capture_default_str();
  cmd->add_option("--points", opt->points, "frequency points")
      ->capture_default_str()
      ->check(CLI::Range(3, 10001));
  cmd->callback([opt, &global] { run_robustness(*opt, config::load_config(global.config_dir)); });
}

}  // namespace dartcatch::cli

#include "calibration/dart_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "calibration/least_squares.hpp"

namespace dartcatch::calibration {
namespace {

constexpr double kZ95 = 1.959964;  ///< two-sided 95 % quantile of the normal distribution
constexpr int kStates = model::kDartStateDim;
using Mat10 = Eigen::Matrix<double, kStates, kStates>;
using Mat10x3 = Eigen::Matrix<double, kStates, 3>;
using Vec10 = model::DartState;

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

const char* const kNames[3] = {"C_f (lift)", "C_d (damping)", "C_l (lever)"};

/// Central-difference steps of z (Eq. 6.8): positions [m], velocities [m/s], angles [rad],
/// rates [rad/s].
const Vec10& state_steps() {
  static const Vec10 h =
      (Vec10() << 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-7, 1e-7, 1e-5, 1e-5).finished();
  return h;
}
constexpr double kMultiplierStep = 1e-5;

/// The data and the current solution of one flight.
struct FlightBlock {
  const Flight* flight = nullptr;
  /// (frame, slot) of every marker used, and the residual rows 3k … 3k+2 it owns.
  std::vector<std::pair<int, int>> used;
  Vec10 z = Vec10::Zero();
  Eigen::VectorXd r;  ///< measured − model, 3 per used marker
  Eigen::Matrix<double, Eigen::Dynamic, kStates> Jz;
  Eigen::Matrix<double, Eigen::Dynamic, 3> Jc;
};

model::DartParams with_multipliers(model::DartParams p, const Vec3& scale, const Vec3& k) {
  p.C_f = scale[0] * k[0];
  p.C_d = scale[1] * k[1];
  p.C_l = scale[2] * k[2];
  return p;
}

/// r = y_measured − h(z(t)) for the used markers; false if the flight could not be integrated.
bool residuals(const model::DartModel& m, const FlightBlock& b, const Vec10& z, double step,
               std::vector<model::MarkerVector>& scratch, Eigen::VectorXd& r) {
  if (!predict_markers(m, z, b.flight->frames, step, scratch)) return false;
  r.resize(static_cast<Eigen::Index>(3 * b.used.size()));
  for (std::size_t k = 0; k < b.used.size(); ++k) {
    const auto [f, s] = b.used[k];
    const MarkerFrame& fr = b.flight->frames[static_cast<std::size_t>(f)];
    r.segment<3>(static_cast<Eigen::Index>(3 * k)) =
        fr.position[static_cast<std::size_t>(s)] -
        scratch[static_cast<std::size_t>(f)].segment<3>(3 * s);
  }
  return r.allFinite();
}

/// Jz, Jc of the residuals by central differences.
bool jacobians(const model::DartParams& base, const Vec3& scale, const Vec3& k, FlightBlock& b,
               double step, std::vector<model::MarkerVector>& scratch) {
  const Eigen::Index rows = b.r.size();
  b.Jz.resize(rows, kStates);
  b.Jc.resize(rows, 3);
  Eigen::VectorXd rp, rm;
  const model::DartModel m(with_multipliers(base, scale, k));
  for (int i = 0; i < kStates; ++i) {
    Vec10 zp = b.z, zm = b.z;
    zp[i] += state_steps()[i];
    zm[i] -= state_steps()[i];
    if (!residuals(m, b, zp, step, scratch, rp) || !residuals(m, b, zm, step, scratch, rm)) {
      return false;
    }
    b.Jz.col(i) = (rp - rm) / (2.0 * state_steps()[i]);
  }
  for (int j = 0; j < 3; ++j) {
    Vec3 kp = k, km = k;
    kp[j] += kMultiplierStep;
    km[j] -= kMultiplierStep;
    if (!residuals(model::DartModel(with_multipliers(base, scale, kp)), b, b.z, step, scratch,
                   rp) ||
        !residuals(model::DartModel(with_multipliers(base, scale, km)), b, b.z, step, scratch,
                   rm)) {
      return false;
    }
    b.Jc.col(j) = (rp - rm) / (2.0 * kMultiplierStep);
  }
  return true;
}

DartFitResult refuse(DartFitResult r, DartFitStatus s, std::string why) {
  r.status = s;
  r.message = std::move(why);
  return r;
}

/// The normal equations of the block-arrow problem at the current solution.
struct Normal {
  std::vector<Mat10> V;
  std::vector<Mat10x3> W;
  std::vector<Vec10> gz;
  Eigen::Matrix3d U = Eigen::Matrix3d::Zero();
  Vec3 gc = Vec3::Zero();
};

Normal normal_equations(const std::vector<FlightBlock>& blocks) {
  Normal n;
  for (const FlightBlock& b : blocks) {
    n.V.push_back(b.Jz.transpose() * b.Jz);
    n.W.push_back(b.Jz.transpose() * b.Jc);
    n.gz.push_back(b.Jz.transpose() * b.r);
    n.U += b.Jc.transpose() * b.Jc;
    n.gc += b.Jc.transpose() * b.r;
  }
  return n;
}

/// Solves (JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr through the Schur complement on the constants.
bool damped_step(const Normal& n, double lambda, std::vector<Vec10>& dz, Vec3& dc) {
  Eigen::Matrix3d S = n.U;
  S.diagonal() += lambda * n.U.diagonal();
  Vec3 rhs = -n.gc;
  std::vector<Eigen::LDLT<Mat10>> solvers;
  solvers.reserve(n.V.size());
  for (std::size_t i = 0; i < n.V.size(); ++i) {
    Mat10 Vd = n.V[i];
    Vd.diagonal() += lambda * n.V[i].diagonal().cwiseMax(1e-12);
    solvers.emplace_back(Vd);
    if (solvers.back().info() != Eigen::Success) return false;
    S -= n.W[i].transpose() * solvers.back().solve(n.W[i]);
    rhs += n.W[i].transpose() * solvers.back().solve(n.gz[i]);
  }
  const Eigen::LDLT<Eigen::Matrix3d> s(S);
  if (s.info() != Eigen::Success) return false;
  dc = s.solve(rhs);
  dz.resize(n.V.size());
  for (std::size_t i = 0; i < n.V.size(); ++i) dz[i] = solvers[i].solve(-n.gz[i] - n.W[i] * dc);
  return dc.allFinite();
}

double total_cost(const std::vector<FlightBlock>& blocks) {
  double c = 0.0;
  for (const FlightBlock& b : blocks) c += 0.5 * b.r.squaredNorm();
  return c;
}

std::size_t total_rows(const std::vector<FlightBlock>& blocks) {
  std::size_t m = 0;
  for (const FlightBlock& b : blocks) m += static_cast<std::size_t>(b.r.size());
  return m;
}

}  // namespace

int valid_frames(const Flight& flight) {
  return static_cast<int>(std::count_if(flight.frames.begin(), flight.frames.end(),
                                        [](const MarkerFrame& f) { return f.count() >= 2; }));
}

MarkerSpacing measure_marker_spacing(const std::vector<Flight>& flights) {
  const auto mean_ci = [](const std::vector<double>& d, double& mean, double& ci) {
    if (d.empty()) return;
    double sum = 0.0, sq = 0.0;
    for (double v : d) sum += v;
    mean = sum / static_cast<double>(d.size());
    for (double v : d) sq += (v - mean) * (v - mean);
    if (d.size() > 1) {
      ci = kZ95 * std::sqrt(sq / static_cast<double>(d.size() - 1) / static_cast<double>(d.size()));
    }
  };
  std::vector<double> fm, mb;
  for (const Flight& f : flights) {
    for (const MarkerFrame& fr : f.frames) {
      if (fr.present[0] && fr.present[1]) fm.push_back((fr.position[0] - fr.position[1]).norm());
      if (fr.present[1] && fr.present[2]) mb.push_back((fr.position[1] - fr.position[2]).norm());
    }
  }
  MarkerSpacing m;
  mean_ci(fm, m.l_B, m.l_B_ci95);
  mean_ci(mb, m.l_S, m.l_S_ci95);
  m.pairs_fm = static_cast<int>(fm.size());
  m.pairs_mb = static_cast<int>(mb.size());
  return m;
}

bool predict_markers(const model::DartModel& model, const model::DartState& z0,
                     const std::vector<MarkerFrame>& frames, double step,
                     std::vector<model::MarkerVector>& out) {
  out.resize(frames.size());
  const auto f = [&](const Vec10& z) { return model.derivative(z, model::FlightStage::kAirborne); };
  Vec10 z = z0;
  double t = 0.0;  // z0 is the state at t = 0
  for (std::size_t j = 0; j < frames.size(); ++j) {
    const double span = frames[j].time - t;
    const int n = span > 0.0 ? static_cast<int>(std::ceil(span / step - 1e-9)) : 0;
    const double h = n > 0 ? span / n : 0.0;
    for (int s = 0; s < n; ++s) {  // RK4 of Eq. 6.21
      const Vec10 k1 = f(z), k2 = f(z + 0.5 * h * k1), k3 = f(z + 0.5 * h * k2), k4 = f(z + h * k3);
      z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    t = frames[j].time;
    if (!z.allFinite()) return false;
    out[j] = model.markers(z);  // Eq. 6.10
  }
  return true;
}

namespace {

/// The whole problem: the flights' blocks, the multipliers k of the constants and their scale.
class BundleProblem {
 public:
  BundleProblem(const model::DartParams& start, const std::vector<Flight>& flights,
                const DartFitOptions& o)
      : start_(start),
        // The constants as multipliers k of `scale` (the start; Table A.1 where it is 0).
        scale_(start.C_f > 0.0 ? start.C_f : 0.065, start.C_d > 0.0 ? start.C_d : 0.008,
               start.C_l > 0.0 ? start.C_l : 115.0),
        k_(start.C_f / scale_[0], start.C_d / scale_[1], start.C_l / scale_[2]),
        o_(o),
        blocks_(flights.size()) {
    for (std::size_t i = 0; i < flights.size(); ++i) {
      FlightBlock& b = blocks_[i];
      b.flight = &flights[i];
      b.z = flights[i].initial_state;
      for (int f = 0; f < static_cast<int>(flights[i].frames.size()); ++f) {
        for (int s = 0; s < 3; ++s) {
          if (flights[i].frames[static_cast<std::size_t>(f)].present[static_cast<std::size_t>(s)])
            b.used.emplace_back(f, s);
        }
      }
    }
  }

  /// Residuals of `blocks` with multipliers `k`; false if a flight cannot be integrated.
  bool evaluate(const Vec3& k, std::vector<FlightBlock>& blocks) {
    const model::DartModel m(with_multipliers(start_, scale_, k));
    for (FlightBlock& b : blocks) {
      if (!residuals(m, b, b.z, o_.integration_step, scratch_, b.r)) return false;
    }
    return true;
  }
  bool evaluate() { return evaluate(k_, blocks_); }
  bool linearise() {
    for (FlightBlock& b : blocks_) {
      if (!jacobians(start_, scale_, k_, b, o_.integration_step, scratch_)) return false;
    }
    return true;
  }

  /// One Levenberg–Marquardt run from the current solution (residuals evaluated); true when
  /// converged. Counts its iterations into `iterations`.
  bool minimise(int& iterations) {
    if (!linearise()) return false;
    double cost = total_cost(blocks_);
    Normal n = normal_equations(blocks_);
    DampingState damping{1e-3};
    for (int it = 0; it < o_.max_iterations; ++it, ++iterations) {
      std::vector<Vec10> dz;
      Vec3 dc;
      if (!damped_step(n, damping.lambda, dz, dc)) {
        damping.reject();
        continue;
      }
      // Predicted decrease of the linearised cost: −(gᵀδ + ½‖Jδ‖²).
      double predicted = -n.gc.dot(dc);
      for (std::size_t i = 0; i < blocks_.size(); ++i) {
        predicted -=
            n.gz[i].dot(dz[i]) + 0.5 * (blocks_[i].Jz * dz[i] + blocks_[i].Jc * dc).squaredNorm();
      }
      std::vector<FlightBlock> trial = blocks_;
      for (std::size_t i = 0; i < trial.size(); ++i) trial[i].z += dz[i];
      const Vec3 k_trial = k_ + dc;
      const bool ok = (k_trial.array() > 0.0).all() && evaluate(k_trial, trial);
      const double cost_trial = ok ? total_cost(trial) : cost;
      const double rho = ok && predicted > 0.0 ? (cost - cost_trial) / predicted : -1.0;
      if (rho <= 0.0) {
        damping.reject();
        if (damping.lambda > 1e12) return false;
        continue;
      }
      const double decrease = (cost - cost_trial) / cost;
      blocks_ = std::move(trial);
      k_ = k_trial;
      cost = cost_trial;
      damping.accept(rho);
      if (!linearise()) return false;
      n = normal_equations(blocks_);
      if (decrease < 1e-9 || dc.lpNorm<Eigen::Infinity>() < 1e-9) {
        ++iterations;
        return true;
      }
    }
    return false;
  }

  /// σ̂ of one coordinate: ‖r‖² over the degrees of freedom [m].
  [[nodiscard]] double sigma() const {
    const double dof = static_cast<double>(total_rows(blocks_)) -
                       static_cast<double>(kStates * blocks_.size() + 3);
    return std::sqrt(2.0 * total_cost(blocks_) / std::max(dof, 1.0));
  }

  /// Drops the markers farther than outlier_sigma σ̂ from the model; returns how many.
  int reject_outliers() {
    const double limit = o_.outlier_sigma * sigma();
    int dropped = 0;
    for (FlightBlock& b : blocks_) {
      std::vector<std::pair<int, int>> keep;
      for (std::size_t q = 0; q < b.used.size(); ++q) {
        if (b.r.segment<3>(static_cast<Eigen::Index>(3 * q)).norm() > limit) {
          ++dropped;
        } else {
          keep.push_back(b.used[q]);
        }
      }
      b.used = std::move(keep);
    }
    return dropped;
  }

  /// Values, intervals and residuals into `res` (residuals and Jacobians current).
  void report(DartFitResult& res) const {
    const Normal n = normal_equations(blocks_);
    Eigen::Matrix3d S = n.U;  // Schur complement of JᵀJ on the constants
    std::vector<Vec3> scores;
    for (std::size_t i = 0; i < blocks_.size(); ++i) {
      const Eigen::LDLT<Mat10> V(n.V[i]);
      S -= n.W[i].transpose() * V.solve(n.W[i]);
      scores.push_back(blocks_[i].Jc.transpose() * blocks_[i].r -
                       n.W[i].transpose() * V.solve(n.gz[i]));
    }
    const Eigen::Matrix3d S_inv = S.inverse();
    Eigen::Matrix3d meat = Eigen::Matrix3d::Zero();
    for (const Vec3& g : scores) meat += g * g.transpose();
    const double nf = static_cast<double>(blocks_.size());
    const Eigen::Matrix3d cov_flights = S_inv * meat * S_inv * (nf / (nf - 1.0));
    const double s = sigma();
    const Eigen::Matrix3d cov_noise = s * s * S_inv;
    res.value = scale_.cwiseProduct(k_);
    for (int j = 0; j < 3; ++j) {
      res.ci95_noise[j] = kZ95 * scale_[j] * std::sqrt(std::max(cov_noise(j, j), 0.0));
      res.ci95_flights[j] = kZ95 * scale_[j] * std::sqrt(std::max(cov_flights(j, j), 0.0));
      res.ci95[j] = std::max(res.ci95_noise[j], res.ci95_flights[j]);
    }
    if (!S_inv.allFinite()) res.ci95.setConstant(std::numeric_limits<double>::infinity());
    const std::size_t m = total_rows(blocks_);
    res.residual_rms = std::sqrt(2.0 * total_cost(blocks_) / static_cast<double>(m));
    res.markers_used = static_cast<int>(m / 3);
    for (const FlightBlock& b : blocks_) {
      res.flight_rms.push_back(std::sqrt(
          b.r.squaredNorm() / static_cast<double>(std::max<Eigen::Index>(b.r.size(), 1))));
      res.states.push_back(b.z);
    }
  }

  [[nodiscard]] double residual_rms() const {
    return std::sqrt(2.0 * total_cost(blocks_) / static_cast<double>(total_rows(blocks_)));
  }

 private:
  model::DartParams start_;
  Vec3 scale_, k_;
  DartFitOptions o_;
  std::vector<FlightBlock> blocks_;
  std::vector<model::MarkerVector> scratch_;
};

/// The refusal of data that cannot support the fit, or an empty string.
std::string check_data(const std::vector<Flight>& flights, const DartFitOptions& o,
                       DartFitStatus* status) {
  const int n = static_cast<int>(flights.size());
  if (n < o.min_flights) {
    *status = DartFitStatus::kTooFewFlights;
    return "too few flights: " + std::to_string(n) + " given, at least " +
           std::to_string(o.min_flights) + " needed";
  }
  for (int i = 0; i < n; ++i) {
    const int v = valid_frames(flights[static_cast<std::size_t>(i)]);
    if (v < o.min_frames) {
      *status = DartFitStatus::kFlightTooShort;
      return "flight " + std::to_string(i) + " is too short: " + std::to_string(v) +
             " valid frames (two or more markers), at least " + std::to_string(o.min_frames) +
             " needed";
    }
  }
  return {};
}

}  // namespace

DartFitResult fit_dart_aerodynamics(const model::DartParams& start,
                                    const std::vector<Flight>& flights, const DartFitOptions& o) {
  DartFitResult res;
  DartFitStatus status = DartFitStatus::kOk;
  if (std::string why = check_data(flights, o, &status); !why.empty()) {
    return refuse(res, status, std::move(why));
  }
  BundleProblem problem(start, flights, o);
  if (!problem.evaluate()) {
    return refuse(res, DartFitStatus::kNotConverged,
                  "the flights cannot be integrated from their initial states");
  }
  res.initial_residual_rms = problem.residual_rms();
  // Fit, drop the outliers, fit again on the rest (at most max_outlier_passes times).
  for (int pass = 0;; ++pass) {
    if (!problem.minimise(res.iterations)) {
      return refuse(res, DartFitStatus::kNotConverged,
                    "the aerodynamic fit did not converge in " + std::to_string(res.iterations) +
                        " iterations");
    }
    if (pass == o.max_outlier_passes) break;
    const int dropped = problem.reject_outliers();
    res.markers_rejected += dropped;
    if (dropped == 0) break;
    if (!problem.evaluate()) {
      return refuse(res, DartFitStatus::kNotConverged, "the flights cannot be integrated");
    }
  }
  problem.report(res);
  for (int j = 0; j < 3; ++j) {
    if (!(res.ci95[j] < res.value[j])) {
      return refuse(res, DartFitStatus::kIntervalTooWide,
                    std::string("the flights cannot resolve ") + kNames[j] + ": " +
                        fmt(res.value[j]) + " ± " + fmt(res.ci95[j]) +
                        " (95 %), an interval wider than the value");
    }
  }
  res.status = DartFitStatus::kOk;
  return res;
}

}  // namespace dartcatch::calibration

#include "reference/otg_reference.hpp"

#include <algorithm>
#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include "motion/trajectory_generator.hpp"

namespace dartcatch::reference {
namespace {

/// IPOPT's sparse triplets: the structure pass (val == nullptr) writes (row, col), the value pass
/// the values, both in the same order; put(r, c, v) appends one entry.
struct Triplets {
  Ipopt::Index* row;
  Ipopt::Index* col;
  Ipopt::Number* val;
  Ipopt::Index k = 0;
  void operator()(Ipopt::Index r, Ipopt::Index c, double v) {
    if (val == nullptr) {
      row[k] = r;
      col[k] = c;
    } else {
      val[k] = v;
    }
    ++k;
  }
};

using Ipopt::Index;
using Ipopt::Number;

// Variable layout: x = [T, r_0..r_N (2 each), v_0..v_N (2 each), a_0..a_{N−1} (2 each)].
// Constraints:   g = [dynamics (4 per interval: r_x, r_y, v_x, v_y), ‖v_i‖² (N+1), ‖a_i‖² (N)].
class TimeOptimalNlp : public Ipopt::TNLP {
 public:
  TimeOptimalNlp(const TimeOptimalProblem& p, const TimeOptimalGuess& g, TimeOptimalSolution& out)
      : p_(p), guess_(g), out_(out), n_(p.intervals) {}

  Index iT() const { return 0; }
  Index ir(int i, int c) const { return 1 + 2 * i + c; }
  Index iv(int i, int c) const { return 1 + 2 * (n_ + 1) + 2 * i + c; }
  Index ia(int i, int c) const { return 1 + 4 * (n_ + 1) + 2 * i + c; }
  Index num_vars() const { return 1 + 4 * (n_ + 1) + 2 * n_; }
  Index num_cons() const { return 4 * n_ + (n_ + 1) + n_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& style) override {
    n = num_vars();
    m = num_cons();
    // Per interval: r-rows 5 entries (r_{i+1}, r_i, v_i, a_i, T) ×2, v-rows 4 entries ×2.
    nnz_jac_g = n_ * (2 * 5 + 2 * 4) + 2 * (n_ + 1) + 2 * n_;
    // Hessian (lower triangle): (T,T); per interval (v_i,c, T), (a_i,c, T) → 4; diagonal of
    // v (2 per node) and a (2 per interval).
    nnz_h_lag = 1 + 4 * n_ + 2 * (n_ + 1) + 2 * n_;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index k = 0; k < n; ++k) {
      x_l[k] = -1e19;
      x_u[k] = 1e19;
    }
    x_l[iT()] = 1e-3;
    x_u[iT()] = 1e3;
    for (int c = 0; c < 2; ++c) {
      x_l[ir(0, c)] = x_u[ir(0, c)] = p_.r0[c];
      x_l[iv(0, c)] = x_u[iv(0, c)] = p_.v0[c];
      x_l[ir(n_, c)] = x_u[ir(n_, c)] = p_.r_set[c];
      x_l[iv(n_, c)] = x_u[iv(n_, c)] = 0.0;
    }
    for (Index k = 0; k < 4 * n_; ++k) g_l[k] = g_u[k] = 0.0;
    for (int i = 0; i <= n_; ++i) {
      g_l[4 * n_ + i] = -1e19;
      g_u[4 * n_ + i] = p_.v_max * p_.v_max;
    }
    for (int i = 0; i < n_; ++i) {
      g_l[4 * n_ + n_ + 1 + i] = -1e19;
      g_u[4 * n_ + n_ + 1 + i] = p_.a_max * p_.a_max;
    }
    (void)m;
    return true;
  }

  bool get_starting_point(Index, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    double T = guess_.duration;
    const bool have =
        T > 0.0 && guess_.position.size() >= 2 && guess_.position.size() == guess_.velocity.size();
    if (!have) {
      const double d = (p_.r_set - p_.r0).norm();
      T = std::max(2.0 * std::sqrt(d / p_.a_max) + p_.v0.norm() / p_.a_max, 0.1);
    }
    x[iT()] = T;
    const double h = T / n_;
    auto sample = [&](const std::vector<Vec2>& s, double t) {
      const double u = std::clamp(t / T, 0.0, 1.0) * static_cast<double>(s.size() - 1);
      const auto k = std::min(static_cast<std::size_t>(u), s.size() - 2);
      const double w = u - static_cast<double>(k);
      return Vec2((1.0 - w) * s[k] + w * s[k + 1]);
    };
    for (int i = 0; i <= n_; ++i) {
      const double t = i * h;
      Vec2 r;
      Vec2 v;
      if (have) {
        r = sample(guess_.position, t);
        v = sample(guess_.velocity, t);
      } else {
        const double s = t / T;
        r = p_.r0 + (p_.r_set - p_.r0) * (3 * s * s - 2 * s * s * s);
        v = (p_.r_set - p_.r0) * (6 * s - 6 * s * s) / T;
      }
      for (int c = 0; c < 2; ++c) {
        x[ir(i, c)] = r[c];
        x[iv(i, c)] = v[c];
      }
    }
    for (int i = 0; i < n_; ++i) {
      for (int c = 0; c < 2; ++c) x[ia(i, c)] = (x[iv(i + 1, c)] - x[iv(i, c)]) / h;
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    obj = x[iT()];
    return true;
  }
  bool eval_grad_f(Index n, const Number*, bool, Number* g) override {
    std::fill(g, g + n, 0.0);
    g[iT()] = 1.0;
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    const double h = x[iT()] / n_;
    for (int i = 0; i < n_; ++i) {
      for (int c = 0; c < 2; ++c) {
        g[4 * i + c] = x[ir(i + 1, c)] - x[ir(i, c)] - x[iv(i, c)] * h - 0.5 * x[ia(i, c)] * h * h;
        g[4 * i + 2 + c] = x[iv(i + 1, c)] - x[iv(i, c)] - x[ia(i, c)] * h;
      }
    }
    for (int i = 0; i <= n_; ++i) {
      g[4 * n_ + i] = x[iv(i, 0)] * x[iv(i, 0)] + x[iv(i, 1)] * x[iv(i, 1)];
    }
    for (int i = 0; i < n_; ++i) {
      g[4 * n_ + n_ + 1 + i] = x[ia(i, 0)] * x[ia(i, 0)] + x[ia(i, 1)] * x[ia(i, 1)];
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* row, Index* col,
                  Number* val) override {
    Triplets put{row, col, val};
    const double h = x != nullptr ? x[iT()] / n_ : 0.0;
    for (int i = 0; i < n_; ++i) {
      for (int c = 0; c < 2; ++c) {
        const double v = x != nullptr ? x[iv(i, c)] : 0.0;
        const double a = x != nullptr ? x[ia(i, c)] : 0.0;
        const Index gr = 4 * i + c;
        put(gr, ir(i + 1, c), 1.0);
        put(gr, ir(i, c), -1.0);
        put(gr, iv(i, c), -h);
        put(gr, ia(i, c), -0.5 * h * h);
        put(gr, iT(), -(v + a * h) / n_);
        const Index gv = 4 * i + 2 + c;
        put(gv, iv(i + 1, c), 1.0);
        put(gv, iv(i, c), -1.0);
        put(gv, ia(i, c), -h);
        put(gv, iT(), -a / n_);
      }
    }
    for (int i = 0; i <= n_; ++i) {
      for (int c = 0; c < 2; ++c) put(4 * n_ + i, iv(i, c), x != nullptr ? 2 * x[iv(i, c)] : 0);
    }
    for (int i = 0; i < n_; ++i) {
      for (int c = 0; c < 2; ++c) {
        put(4 * n_ + n_ + 1 + i, ia(i, c), x != nullptr ? 2 * x[ia(i, c)] : 0);
      }
    }
    return true;
  }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index, Index* row, Index* col, Number* val) override {
    (void)obj_factor;  // the objective T is linear
    Triplets put{row, col, val};
    const bool values = val != nullptr;
    const double h = values ? x[iT()] / n_ : 0.0;
    // (T, T): Σ λ_r,i,c · (−a_i,c / N²)
    double tt = 0.0;
    if (values) {
      for (int i = 0; i < n_; ++i) {
        for (int c = 0; c < 2; ++c) tt += lambda[4 * i + c] * (-x[ia(i, c)] / (n_ * n_));
      }
    }
    put(iT(), iT(), tt);
    for (int i = 0; i < n_; ++i) {
      for (int c = 0; c < 2; ++c) {
        const double lr = values ? lambda[4 * i + c] : 0.0;
        const double lv = values ? lambda[4 * i + 2 + c] : 0.0;
        put(iv(i, c), iT(), -lr / n_);                // ∂²g_r/∂v∂T
        put(ia(i, c), iT(), -lr * h / n_ - lv / n_);  // ∂²g_r/∂a∂T + ∂²g_v/∂a∂T
      }
    }
    for (int i = 0; i <= n_; ++i) {
      for (int c = 0; c < 2; ++c) put(iv(i, c), iv(i, c), values ? 2 * lambda[4 * n_ + i] : 0);
    }
    for (int i = 0; i < n_; ++i) {
      for (int c = 0; c < 2; ++c) {
        put(ia(i, c), ia(i, c), values ? 2 * lambda[4 * n_ + n_ + 1 + i] : 0);
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*, const Number*,
                         Index, const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_.duration = x[iT()];
    out_.position.resize(static_cast<std::size_t>(n_ + 1));
    out_.velocity.resize(static_cast<std::size_t>(n_ + 1));
    out_.acceleration.resize(static_cast<std::size_t>(n_));
    for (int i = 0; i <= n_; ++i) {
      out_.position[static_cast<std::size_t>(i)] = Vec2(x[ir(i, 0)], x[ir(i, 1)]);
      out_.velocity[static_cast<std::size_t>(i)] = Vec2(x[iv(i, 0)], x[iv(i, 1)]);
    }
    for (int i = 0; i < n_; ++i) {
      out_.acceleration[static_cast<std::size_t>(i)] = Vec2(x[ia(i, 0)], x[ia(i, 1)]);
    }
  }

 private:
  TimeOptimalProblem p_;
  TimeOptimalGuess guess_;
  TimeOptimalSolution& out_;
  int n_;
};

}  // namespace

TimeOptimalSolution solve_time_optimal(const TimeOptimalProblem& problem,
                                       const TimeOptimalGuess& guess) {
  TimeOptimalSolution out;
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new TimeOptimalNlp(problem, guess, out);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-10);
  app->Options()->SetNumericValue("acceptable_tol", 1e-8);
  app->Options()->SetIntegerValue("max_iter", 3000);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (app->Initialize() != Ipopt::Solve_Succeeded) return out;
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
  out.ipopt_status = static_cast<int>(st);
  if (IsValid(app->Statistics())) out.iterations = app->Statistics()->IterationCount();
  if (out.position.empty()) return out;
  for (const Vec2& v : out.velocity) out.max_speed = std::max(out.max_speed, v.norm());
  for (const Vec2& a : out.acceleration) {
    out.max_acceleration = std::max(out.max_acceleration, a.norm());
  }
  const bool ok_status = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
  const bool ok_bounds = (out.position.back() - problem.r_set).norm() < 1e-7 &&
                         out.velocity.back().norm() < 1e-7 &&
                         out.max_speed <= problem.v_max * (1 + 1e-7) &&
                         out.max_acceleration <= problem.a_max * (1 + 1e-7);
  out.solved = ok_status && ok_bounds;
  return out;
}

TimeOptimalGuess otg_guess(const TimeOptimalProblem& problem, double sample_time, double* t_otg,
                           double* max_speed) {
  motion::MotionParams p;
  p.limits = {problem.v_max, problem.a_max, 1.0, 1.0};  // the rotation stays at rest
  p.filter.type = motion::JerkFilterType::kNone;
  p.sample_time = sample_time;
  motion::TrajectoryGenerator otg(p);
  motion::TrajectoryPoint start;
  start.position << problem.r0, 0.0;
  start.velocity << problem.v0, 0.0;
  otg.reset(start);
  TimeOptimalGuess guess;
  guess.position.push_back(problem.r0);
  guess.velocity.push_back(problem.v0);
  const Pose target(problem.r_set.x(), problem.r_set.y(), 0.0);
  motion::TrajectoryPoint s;
  double v_peak = problem.v0.norm();
  const int max_steps = static_cast<int>(120.0 / sample_time);
  for (int k = 1; k <= max_steps; ++k) {
    const motion::OtgStatus st = otg.step(target, s);
    guess.position.push_back(s.position.head<2>());
    guess.velocity.push_back(s.velocity.head<2>());
    v_peak = std::max(v_peak, s.velocity.head<2>().norm());
    if (st == motion::OtgStatus::kFinished) {
      // Step k returns the state at t = k T_s after the start state (t = 0); the first interval
      // still carries the start state's acceleration, so this includes one sample of latency.
      guess.duration = k * sample_time;
      break;
    }
  }
  if (t_otg != nullptr) *t_otg = guess.duration;
  if (max_speed != nullptr) *max_speed = v_peak;
  return guess;
}

ExcessTimeCase compare_with_optimum(double alpha0, double speed, const Vec2& r_set, double v_max,
                                    double a_max, double sample_time, int intervals,
                                    int path_stride) {
  ExcessTimeCase out;
  out.alpha0 = alpha0;
  TimeOptimalProblem problem;
  problem.v0 = Vec2(speed * std::cos(alpha0), speed * std::sin(alpha0));
  problem.r_set = r_set;
  problem.v_max = v_max;
  problem.a_max = a_max;
  problem.intervals = intervals;
  const TimeOptimalGuess guess = otg_guess(problem, sample_time, &out.t_otg, &out.otg_max_speed);
  for (std::size_t k = 0; k < guess.position.size(); k += static_cast<std::size_t>(path_stride)) {
    out.otg_path.push_back(guess.position[k]);
  }
  out.otg_path.push_back(guess.position.back());
  const TimeOptimalSolution opt = solve_time_optimal(problem, guess);
  out.solved = opt.solved;
  out.t_opt = opt.duration;
  out.opt_path = opt.position;
  out.excess = (out.t_otg - out.t_opt) / out.t_opt;
  return out;
}

}  // namespace dartcatch::reference

#pragma once
// Offline time-optimal reference for the trajectory generator (thesis Eq. 4.39), independent of
// motion/trajectory_generator.*: the thesis solved it with Rockit/CasADi/IPOPT on a 200-point
// grid; we transcribe it directly for IPOPT 3.11 (TNLP API). Not real-time code.
//
//   min T   s.t.  ṙ = v, v̇ = a,  r(0) = r₀, v(0) = v₀, r(T) = r_set, v(T) = 0,
//                 ‖v‖₂ ≤ v_max, ‖a‖₂ ≤ a_max,   r, v, a ∈ ℝ²
//
// Transcription: N intervals of length h = T/N with piecewise-constant acceleration a_i (the
// same zero-order hold as the OTG), so the dynamics are integrated exactly:
//   r_{i+1} = r_i + v_i h + ½ a_i h²,   v_{i+1} = v_i + a_i h.
// v(t) is linear on each interval, so ‖v_i‖ ≤ v_max at the nodes bounds it everywhere: every
// solution is a feasible continuous trajectory, and T_N ≥ T* decreases towards the continuous
// optimum T* as N grows (the switching instants fall between nodes). Exact first and second
// derivatives; started from a given guess (e.g. the OTG's own trajectory).

#include <vector>

#include "common/types.hpp"

namespace dartcatch::reference {

struct TimeOptimalProblem {
  Vec2 r0 = Vec2::Zero();     ///< [m]
  Vec2 v0 = Vec2::Zero();     ///< [m/s]
  Vec2 r_set = Vec2::Zero();  ///< [m]
  double v_max = 1.0;         ///< [m/s]
  double a_max = 1.0;         ///< [m/s²]
  int intervals = 400;        ///< N
};

/// Optional starting point: samples of a trajectory over [0, duration] (e.g. the OTG's), resampled
/// to the grid. Empty = straight-line guess.
struct TimeOptimalGuess {
  double duration = 0.0;       ///< [s]
  std::vector<Vec2> position;  ///< equidistant samples, first at t = 0, last at t = duration
  std::vector<Vec2> velocity;
};

struct TimeOptimalSolution {
  bool solved = false;
  int ipopt_status = 0;  ///< Ipopt::ApplicationReturnStatus
  int iterations = 0;
  double duration = 0.0;           ///< T [s]
  std::vector<Vec2> position;      ///< N + 1 nodes
  std::vector<Vec2> velocity;      ///< N + 1 nodes
  std::vector<Vec2> acceleration;  ///< N intervals
  double max_speed = 0.0;          ///< max ‖v_i‖ (check: ≤ v_max)
  double max_acceleration = 0.0;   ///< max ‖a_i‖ (check: ≤ a_max)
};

/// Solves the transcription with IPOPT (tol 1e-10, MUMPS). `solved` only if IPOPT reports success
/// and the result meets the boundary conditions and limits to 1e-7.
[[nodiscard]] TimeOptimalSolution solve_time_optimal(const TimeOptimalProblem& problem,
                                                     const TimeOptimalGuess& guess = {});

/// Runs the OTG (no jerk filter, rotation at rest) from (r₀, v₀) to r_set under the problem's
/// limits at `sample_time` until it is at rest on the set-point; its samples are the guess.
/// `t_otg` receives the OTG's time [s] (step k returns the state at k·T_s after the start state).
[[nodiscard]] TimeOptimalGuess otg_guess(const TimeOptimalProblem& problem, double sample_time,
                                         double* t_otg = nullptr, double* max_speed = nullptr);

/// One scenario of thesis Sect. 4.4.1/4.4.2: start at r₀ with v₀ = speed·[cos α₀, sin α₀]
/// (Eq. 4.40), set-point r_set, limits v_max/a_max (Eq. 4.41), OTG without jerk filter (as in the
/// thesis) at `sample_time`; compared with solve_time_optimal() started from the OTG's path.
struct ExcessTimeCase {
  double alpha0 = 0.0;  ///< α₀ [rad]
  double t_otg = 0.0;   ///< first sample at rest on the set-point [s]
  double t_opt = 0.0;   ///< T of Eq. 4.39 [s]
  double excess = 0.0;  ///< Δt_rel = (t_OTG − t_opt)/t_opt (Eq. 4.42)
  bool solved = false;
  std::vector<Vec2> otg_path;  ///< OTG positions, every `path_stride`-th sample
  std::vector<Vec2> opt_path;  ///< optimum's nodes
  double otg_max_speed = 0.0;  ///< max ‖v̂‖ of the OTG
};

[[nodiscard]] ExcessTimeCase compare_with_optimum(double alpha0, double speed, const Vec2& r_set,
                                                  double v_max, double a_max, double sample_time,
                                                  int intervals = 400, int path_stride = 40);

}  // namespace dartcatch::reference

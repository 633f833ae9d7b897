#pragma once
// Identification of the dart's lumped aerodynamic constants C_f, C_d, C_l (thesis Eq. 6.20,
// Table A.1; dart.yaml aerodynamics.lift / damping / lever) from camera-seen flights.
//
// The model is the estimator's own (model::DartModel, Eq. 6.21 with the readings of ERRATA.md):
// each flight i has its own initial state z_i (Eq. 6.8, dim 10) at its time 0; the three
// constants are shared by all flights. The residuals are the measured marker positions minus
// h(z(t_j)) (Eq. 6.10) for every marker the tracker assigned (Sect. 6.3), the trajectory
// integrated with RK4 on a fixed grid between the frames. The fit is a bundle-adjustment-shaped
// Levenberg–Marquardt: the normal equations are block-arrow (one 10 × 10 block per flight, one
// 3 × 3 block for the constants), solved through the Schur complement on the constants, so
// 40 flights cost 40 small solves per iteration instead of a dense 403 × 403 one. Jacobians by
// central differences of the integration (13 per flight).
//
// The constants are fitted as multipliers of `start` (the configured dart.yaml values), so that
// the three are equally scaled. After convergence markers farther than outlier_sigma residual
// standard deviations from the model are dropped (a ghost the assignment took, a marker merged
// with the board) and the fit is repeated.
//
// Confidence: two 95 % intervals from the Jacobian at the optimum, the larger is reported —
//  * noise: 1.96 √diag(σ̂² S⁻¹), S the Schur complement of JᵀJ on the constants — what i.i.d.
//    marker noise alone leaves;
//  * flights: the flight-clustered sandwich 1.96 √diag(S⁻¹ (Σ_i g_i g_iᵀ) S⁻¹ · N/(N − 1)),
//    g_i flight i's gradient on the constants with its own state eliminated — it also holds
//    what varies from throw to throw (a real dart's flights differ; the simulator draws each
//    throw's constants ±15 % around the true dart), so the identified value is the mean over
//    the flights and this interval is the uncertainty of that mean.
//
// Offline: allocates, not real-time safe.

#include <array>
#include <string>
#include <vector>

#include "common/types.hpp"
#include "model/dart_model.hpp"

namespace dartcatch::calibration {

/// One camera frame of a flight: the markers F, M, B the tracker assigned (missing ones absent).
struct MarkerFrame {
  double time = 0.0;  ///< capture time, relative to the flight's initial_state [s]
  std::array<Vec3, 3> position{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  ///< F, M, B [m]
  std::array<bool, 3> present{false, false, false};
  [[nodiscard]] int count() const { return int{present[0]} + present[1] + present[2]; }
};

/// One free flight as the engine saw it.
struct Flight {
  std::vector<MarkerFrame> frames;                            ///< in time order, times ≥ 0
  model::DartState initial_state = model::DartState::Zero();  ///< a start for z at t = 0
};

/// Frames with at least two markers (the dart's axis is seen) [1].
[[nodiscard]] int valid_frames(const Flight& flight);

/// The dart's marker spacing measured on its flights (Eq. 6.10): l_B = ‖r_F − r_M‖ and
/// l_S = ‖r_M − r_B‖, the mean over every frame where both markers of a pair were assigned, with
/// the 95 % half-width of the mean (1.96 s/√n). Marker noise biases a distance up by about
/// 2σ²/l (0.03–0.04 mm for σ = 0.6–0.8 mm, l = 30 mm), more than that half-width; not corrected.
struct MarkerSpacing {
  double l_B = 0.0, l_B_ci95 = 0.0;  ///< [m]
  double l_S = 0.0, l_S_ci95 = 0.0;  ///< [m]
  int pairs_fm = 0, pairs_mb = 0;    ///< pairs measured [1]
};
[[nodiscard]] MarkerSpacing measure_marker_spacing(const std::vector<Flight>& flights);

struct DartFitOptions {
  int min_flights = 10;            ///< fewer: kTooFewFlights [1]
  int min_frames = 40;             ///< valid frames per flight, fewer: kFlightTooShort [1]
  double integration_step = 5e-4;  ///< RK4 step, at most [s]
  double outlier_sigma = 5.0;      ///< markers beyond this many σ̂ are dropped [1]
  int max_iterations = 60;
  int max_outlier_passes = 3;
};

enum class DartFitStatus {
  kOk,
  kTooFewFlights,
  kFlightTooShort,
  kNotConverged,
  kIntervalTooWide,  ///< a constant's 95 % interval is wider than the constant itself
};

struct DartFitResult {
  DartFitStatus status = DartFitStatus::kNotConverged;
  std::string message;                ///< why, when not kOk
  Vec3 value = Vec3::Zero();          ///< [C_f [1/m], C_d [m], C_l [1/m]]
  Vec3 ci95 = Vec3::Zero();           ///< reported half-width: max of the two below
  Vec3 ci95_noise = Vec3::Zero();     ///< marker noise only
  Vec3 ci95_flights = Vec3::Zero();   ///< flight-clustered (throw-to-throw scatter)
  double residual_rms = 0.0;          ///< per coordinate, markers used [m]
  double initial_residual_rms = 0.0;  ///< … with `start` and the initial states [m]
  int iterations = 0;                 ///< LM iterations, all passes
  int markers_used = 0, markers_rejected = 0;
  std::vector<double> flight_rms;        ///< per flight [m]
  std::vector<model::DartState> states;  ///< fitted z_i at each flight's t = 0
};

/// Fits C_f, C_d, C_l to `flights`, starting from `start` (its geometry and gravity are used
/// as they are). Refuses (status, message) too few flights, a flight with too few valid frames,
/// a fit that does not converge and intervals wider than the values.
[[nodiscard]] DartFitResult fit_dart_aerodynamics(const model::DartParams& start,
                                                  const std::vector<Flight>& flights,
                                                  const DartFitOptions& options = {});

/// The markers h(z(t)) of a flight from z(0) = z0 at each frame's time, RK4 of Eq. 6.21 with a
/// step of at most `step` [s]; false if the integration left the finite numbers.
bool predict_markers(const model::DartModel& model, const model::DartState& z0,
                     const std::vector<MarkerFrame>& frames, double step,
                     std::vector<model::MarkerVector>& out);

}  // namespace dartcatch::calibration

#pragma once
// Parameters of the input shapers of thesis ch. 5 (notch Eq. 5.2, ZV Eq. 5.6/5.7, ZVD Eq. 5.8,
// with ERRATA.md) and of the two robust shapers beyond the thesis (EI, band-robust).
// Defaults in resources/config/shaper.yaml, documented in docs/configuration.md and
// docs/input-shaping.md.

#include <cstdint>
#include <string_view>

#include "common/config_node.hpp"

namespace dartcatch::motion {

enum class ShaperType : std::uint8_t {
  kNone,    ///< pass-through
  kNotch,   ///< 2nd-order IIR notch, Eq. 5.2 with β = 1/(1 + tan(πΔf/f_s)) (ERRATA)
  kZv,      ///< zero vibration, 2 impulses, Eq. 5.6/5.7 (ERRATA)
  kZvd,     ///< zero vibration derivative, 3 impulses, Eq. 5.8
  kEi,      ///< extra-insensitive, 3 impulses, V(f_0) = V_tol hump (Singhose/Seering/Singer)
  kRobust,  ///< cascade of ZV stages whose zeros are spread over a given band (see design)
};

[[nodiscard]] std::string_view to_string(ShaperType type);

struct ShaperParams {
  ShaperType type = ShaperType::kNone;
  double sample_time = 0.0;        ///< T_s [s], the controller's cycle (controller.yaml `rate`)
  double frequency = 6.0;          ///< design frequency f_0 [Hz] (Eq. 7.7); notch frequency f_n
  double damping = 0.03;           ///< design damping ratio ζ [1] (Eq. 7.7)
  double notch_bandwidth = 10.0;   ///< notch −3 dB bandwidth Δf [Hz] (Sect. 5.2)
  double ei_tolerance = 0.05;      ///< EI: tolerable residual vibration V_tol [1] (fraction)
  double robust_tolerance = 0.05;  ///< robust: residual vibration bound V_tol over the band [1]
  double robust_band = 0.30;  ///< robust: relative half-width δ of [f_0(1−δ), f_0(1+δ)] [1]
  int robust_max_stages = 6;  ///< robust: most ZV stages tried before giving up [1]
  double max_duration = 1.0;  ///< longest accepted shaper (FIR length / notch settling) [s]
  /// Deadline (issue 16): a catch whose shaped move would end later than this before the
  /// predicted impact is not shaped (the residual frame vibration of an unshaped move instead of
  /// a board that arrives too late) [s]; < 0: every move is shaped.
  double deadline_margin = -1.0;
  /// Late corrections of a catch: from this long plus the shaper's duration before the
  /// predicted impact, the shaper keeps the move it has and every later change of the target
  /// reaches the set-point unshaped (a shaped change would arrive a shaper's duration late,
  /// after the impact) [s]; < 0: every change is shaped.
  double correction_lead = -1.0;
};

/// Reads resources/config/shaper.yaml. `sample_time` [s] is the controller's cycle
/// (control::ControllerParams::sample_time): one source of truth for the rate. Throws
/// ConfigError naming file, key and range; checks cross-field constraints too (notch below
/// Nyquist, band-robust design feasible within max_stages / max_duration). Not real-time safe.
[[nodiscard]] ShaperParams parse_shaper_params(const ConfigNode& node, double sample_time);

/// The same checks for a set built in code (live tuning, tests). Throws std::invalid_argument
/// naming the field and its allowed range. Does not run the design (design_shaper does).
/// Not real-time safe.
void validate_shaper_params(const ShaperParams& params);

}  // namespace dartcatch::motion

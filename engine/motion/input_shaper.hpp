#pragma once
// Input shaper for the OTG output (thesis ch. 5): one LTI filter applied to all nine signals
// (x, y, φ of position, velocity and acceleration), so that the shaped velocity and acceleration
// remain the derivatives of the shaped position (filtering commutes with differentiation).
//
//   OTG ──(r, v, a)[k]──► InputShaper::step ──(r_s, v_s, a_s)[k]──► PD+ controller
//
// Types (shaper.yaml `type`): none, notch (IIR, Eq. 5.2), zv (Eq. 5.6), zvd (Eq. 5.8),
// ei (extra-insensitive), robust (ZV cascade over a band); see shaper_design.hpp and
// docs/input-shaping.md.
// Usage (one instance per control loop):
//   InputShaper shaper(params);     // designs, allocates the delay line; throws on bad params
//   shaper.reset(at_rest);
//   every T_s: const TrajectoryPoint& s = shaper.step(otg_out);

#include <Eigen/Core>
#include <string>
#include <vector>

#include "motion/shaper_design.hpp"
#include "motion/shaper_params.hpp"
#include "motion/trajectory.hpp"

namespace dartcatch::motion {

class InputShaper {
 public:
  /// Validates and designs (throws std::invalid_argument naming the field) and allocates the
  /// delay line: length()+1 samples of all nine signals (ZV: n_d + 1, ZVD/EI: 2 n_d + 1).
  /// Starts at rest at the origin. Not real-time safe.
  explicit InputShaper(const ShaperParams& params);

  /// Restarts at rest at `at_rest` (its velocity/acceleration are kept as given, normally 0):
  /// the delay line reads as if `at_rest` had been the input forever. O(1), real-time safe.
  void reset(const TrajectoryPoint& at_rest);

  /// One cycle T_s: shapes `in`, returns the shaped sample (valid until the next call).
  /// Applies staged parameters first if the shaper is at rest. Real-time safe: no allocation,
  /// no exceptions, bounded loop over at most 2^robust_max_stages impulses.
  [[nodiscard]] const TrajectoryPoint& step(const TrajectoryPoint& in);

  /// Live tuning: validates and designs `params` and allocates its delay line; on success
  /// stages them to be applied at the first step() at which the shaper is at rest (input
  /// constant over the whole delay line / notch ringing settled), so that the output does not
  /// jump. Returns false, and sets `error` to a message naming the field and its range, if
  /// invalid (or if the sample time differs); nothing is applied or staged then. A second call
  /// replaces a staged set. Not real-time safe; call from the thread that calls step().
  [[nodiscard]] bool request_params(const ShaperParams& params, std::string* error = nullptr);
  [[nodiscard]] bool has_pending_params() const { return pending_valid_; }

  using Sample = Eigen::Matrix<double, 9, 1>;  ///< [position; velocity; acceleration]
  /// A designed filter with its delay line (made by prepare(), staged by stage()).
  struct Filter {
    ShaperParams params;
    ShaperDesign design;
    std::vector<Sample> ring;    ///< delay line, length()+1 samples (FIR)
    std::vector<int> tap_delay;  ///< all impulses except the last (reference) one
    std::vector<double> tap_amp;
    int ref_delay = 0;  ///< delay of the last impulse
  };
  /// Live tuning in two halves, for a real-time thread: prepare() validates, designs and
  /// allocates (throws std::invalid_argument naming the field; not real-time safe, any thread);
  /// stage() stages the result as request_params() does, swapping it with whatever was staged
  /// before — that comes back in `filter`, to be freed by its owner off the real-time thread.
  /// stage() neither allocates nor frees; false (nothing staged) if the sample time differs.
  [[nodiscard]] static Filter prepare(const ShaperParams& params) { return make_filter(params); }
  [[nodiscard]] bool stage(Filter& filter);

  /// True if the input has been constant long enough that the output equals it exactly and
  /// will not change while the input stays constant.
  [[nodiscard]] bool at_rest() const;

  [[nodiscard]] const ShaperParams& params() const { return active_.params; }
  [[nodiscard]] const ShaperDesign& design() const { return active_.design; }
  /// Delay of the last impulse [samples] (FIR), 0 for the notch (see duration()).
  [[nodiscard]] int delay() const { return active_.design.length(); }
  /// Time the shaper adds to a move [s]: FIR length, or the notch's 2 % settling time.
  [[nodiscard]] double duration() const { return active_.design.duration(); }
  [[nodiscard]] const TrajectoryPoint& output() const { return out_; }

  /// Ringing of the notch below this magnitude [m or rad] is set to zero once the input is
  /// constant, so that the output settles exactly on the input (and no denormals appear).
  static constexpr double kNotchFlush = 1e-12;

 private:
  static Filter make_filter(const ShaperParams& params);
  void restart(const Sample& x);
  [[nodiscard]] const Sample& delayed(int n) const;

  Filter active_;
  Filter pending_;
  bool pending_valid_ = false;

  int head_ = 0;     ///< ring index of the newest sample
  int filled_ = 0;   ///< samples written since the last restart (saturates at ring size)
  long steady_ = 0;  ///< consecutive steps whose input equalled the previous input
  Sample rest_ = Sample::Zero();  ///< value of the delay line before the first write
  Sample last_in_ = Sample::Zero();
  // Notch state: x[k−1], x[k−2] and the band-pass output g[k−1], g[k−2] (see step()).
  Sample x1_ = Sample::Zero(), x2_ = Sample::Zero(), g1_ = Sample::Zero(), g2_ = Sample::Zero();
  TrajectoryPoint out_;
};

}  // namespace dartcatch::motion

# Online trajectory generator (thesis Sect. 4.3, Algorithm 4.1) and its jerk filter
# (Sect. 4.3.3). Defaults: thesis Table A.3 / Eq. 7.3 (see shared/spec/PARAMETERS.md).
# The sample time is the controller's (controller.yaml `rate`); it is not repeated here.
# Units: SI.

limits:                  # Eq. 4.2/4.3; translation limits bound the 2-norm of (x, y)
  v_max: 2.5             # ‖v‖ ≤ v_max [m/s]
  a_max: 30              # ‖a‖ ≤ a_max [m/s²]
  omega_max: 12          # |φ̇| ≤ ω_max [rad/s]
  omega_dot_max: 120     # |φ̈| ≤ ω̇_max [rad/s²]

jerk_filter:             # Step 3 of Algorithm 4.1, applied to (r̂, v̂, â) of all three DOF
  type: fir              # none | fir (moving average, Eq. 4.37; used in Sect. 7.2) | iir (Eq. 4.38)
  jerk_step: 3000        # j_step [m/s³]: FIR length N = ceil(a_max / (j_step T_s)) (Eq. 4.36) = 80
  iir_order: 3           # n of Eq. 4.38 [1]
  iir_pole: -400         # the n-fold real pole p [1/s] of Eq. 4.38/4.45 (must be negative)

# PD+ controller with winch-inertia compensation (thesis Eq. 3.15/3.17) and cable force limits.
# Gains: error dynamics M ë + K_D ė + K_P e = 0 (Eq. 3.16) tuned to ω_n = 2π·10 Hz, ζ ≈ 0.95 with
# the effective inertia M ≈ 9 kg (EE + reflected winches) and 0.37 kg·m² (rotation) — well below
# the 60–70 Hz cable mode. Units: SI.

rate: 8000               # controller rate f_s [Hz] (T_s = 125 µs)

gains:                   # Eq. 3.17
  kp: 35000              # K_P [N/m]
  kd: 1100               # K_D [N·s/m]
  kp_phi: 1450           # K_P,φ [N·m/rad]
  kd_phi: 45             # K_D,φ [N·m·s/rad]

cable_forces:            # Eq. 3.10/3.11 with ERRATA (τ_min = 10 N)
  min: 10                # τ_min [N]
  max: 280               # τ_max [N]
  desired: 50            # τ_d [N], the continuous pretension (Sect. 3.1.3)
  margin: 10             # Δ [N] and r [1]: the controller plans τ_i ≥ min + Δ + r·(I_w/ν²)·max(q̈_d,i, 0)
  winch_inertia_reserve: 1.0  # (the plain limits if that is infeasible), approached no faster than
  approach_time: 0.005  # exp(−t/λ), λ [s]. At plain τ_min cables ran slack in fast moves
                         # (issue 16; docs/control.md "Slack cables")

friction_compensation:   # beyond the thesis: c(e) against the guiding surface's Coulomb friction along the following
                         # error (docs/control.md "Friction compensation"); absent or 0 and 0: the thesis's PD+
  force: 11.0            # F_c [N]: ≈ 0.6 × the break-away force K_P × the standstill error (Sect. 7.2: 0.5 mm → 17.5 N)
  torque: 7.0            # T_c [N·m]: ≈ 0.6 × K_P,φ × 8 mrad (11.6 N·m)
  width: 3.0e-4          # w [m]: the push is tanh(1) = 76 % of F_c at |e| = w (slope F_c/w ≈ K_P near e = 0)
  angular_width: 4.0e-3  # w_φ [rad] (slope T_c/w_φ ≈ 1.2 K_P,φ)

safety:
  stop_deceleration: 20          # set-point deceleration of a controlled stop [m/s²]
  stop_angular_deceleration: 80  # [rad/s²]
  stop_jerk: 1000                # its jerk: the deceleration builds up in 20 ms [m/s³]
  stop_angular_jerk: 4000        # [rad/s³]
  max_position_error: 0.02       # tracking error that stops the robot [m]
  max_angle_error: 0.2           # [rad]

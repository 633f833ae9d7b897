# Throwers: named player profiles for the simulator's stochastic thrower (sim::SimulatedThrower)
# and the "true" dart it throws (shared/spec/PARAMETERS.md "Throws"; docs/simulator.md "The
# thrower"). The "amateur" profile is also what sim::ThrowGenerator uses for the seeded
# synthetic throws of the tests and the accuracy table (config::Config::thrower).
# Robot frame: x right, y up (0 = bull height), z towards the thrower; the board plane is
# board.yaml's surface_z. Units: SI. Documented in docs/configuration.md ("thrower.yaml").

after_impact: 0.05             # ThrowGenerator: frames continue this long after impact [s]

# Each profile: handheld + release (the release spread, sampled as a right-hander), hand (the
# asymmetric part a left-hander mirrors) and spin. The release direction is aimed so that the
# estimator's model would hit the sampled aim point. The first profile is the default.
profiles:
  - name: amateur              # PARAMETERS.md "Throws"
    handheld:
      duration: [0.5, 1.5]         # aiming phase [min, max] [s]
      sway: 0.01                   # amplitude of the slow aiming motion per axis [m]
      sway_angle: 0.03             # amplitude of the aiming motion of ϑ and ψ [rad]
      sway_frequency: [0.3, 1.5]   # frequency range of the aiming motion [Hz]
      launch_duration: 0.1         # acceleration to release [s]
    release:
      z: [1.9, 2.1]                # z at release [min, max] [m] (0.35–0.45 m in front of the oche)
      x: 0.05                      # x uniform in ±x around hand.release_x_offset [m]
      y: 0.1                       # y uniform in ±y around the bull height [m]
      speed: [5.0, 6.5]            # release speed [min, max] [m/s]
      aim_sigma: 0.06              # σ of the aimed board point around the bull [m]
      angle_of_attack: 0.1047      # |α_x|, |α_y| uniform within ±6° at release [rad]
      pitch_rate_mean: -5.0        # ω₁ at release: mean … [rad/s]
      pitch_rate_spread: 5.0       # … ± uniform spread [rad/s]
      yaw_rate_spread: 2.0         # ω₂ at release uniform in ± this around hand.yaw_rate_mean [rad/s]
    hand:
      left_handed: false           # true: every throw mirrored in x (x, ẋ, ψ, ω₂, spin → −) [1]
      release_x_offset: 0.0        # centre of the release x of a right-hander [m]
      launch_x_offset: 0.02        # the launch starts this far further in +x (arm outside) [m]
      yaw_rate_mean: 0.5           # mean ω₂ at release of a right-hander [rad/s]
    spin:
      roll_rate_mean: 20.0         # spin p about the dart axis at release, mean … [rad/s]
      roll_rate_spread: 15.0       # … ± uniform spread [rad/s]
  - name: fast                 # a hard thrower: 7–8 m/s, flatter arc (the aim lowers elevation)
    handheld:
      duration: [0.4, 1.0]         # [s]
      sway: 0.008                  # [m]
      sway_angle: 0.02             # [rad]
      sway_frequency: [0.3, 1.5]   # [Hz]
      launch_duration: 0.08        # [s]
    release:
      z: [1.9, 2.1]                # [m]
      x: 0.04                      # [m]
      y: 0.08                      # [m]
      speed: [7.0, 8.0]            # [m/s]
      aim_sigma: 0.05              # [m]
      angle_of_attack: 0.0873      # ±5° [rad]
      pitch_rate_mean: -4.0        # [rad/s]
      pitch_rate_spread: 4.0       # [rad/s]
      yaw_rate_spread: 2.0         # [rad/s]
    hand:
      left_handed: false           # [1]
      release_x_offset: 0.0        # [m]
      launch_x_offset: 0.02        # [m]
      yaw_rate_mean: 0.5           # [rad/s]
    spin:
      roll_rate_mean: 25.0         # [rad/s]
      roll_rate_spread: 15.0       # [rad/s]
  - name: pro                  # a good player (PARAMETERS.md "Additions"): 8–9.5 m/s, launched
    handheld:                  # 5–15° up (the aim sets it), flight ≈ 0.22–0.26 s
      duration: [0.5, 1.5]         # as the amateur's [s]
      sway: 0.01                   # [m]
      sway_angle: 0.03             # [rad]
      sway_frequency: [0.3, 1.5]   # [Hz]
      launch_duration: 0.07        # [s]
    release:
      z: [1.9, 2.1]                # as the amateur's [m]
      x: 0.05                      # [m]
      y: 0.1                       # [m]
      speed: [8.0, 9.5]            # [m/s]
      aim_sigma: 0.03              # [m]
      angle_of_attack: 0.0873      # ±5° [rad]
      pitch_rate_mean: -4.0        # [rad/s]
      pitch_rate_spread: 4.0       # [rad/s]
      yaw_rate_spread: 2.0         # [rad/s]
    hand:
      left_handed: false           # [1]
      release_x_offset: 0.0        # [m]
      launch_x_offset: 0.02        # [m]
      yaw_rate_mean: 0.5           # [rad/s]
    spin:
      roll_rate_mean: 25.0         # [rad/s]
      roll_rate_spread: 15.0       # [rad/s]
  - name: slow                 # a soft lob: 4.5–5.5 m/s, higher arc
    handheld:
      duration: [0.8, 2.0]         # [s]
      sway: 0.012                  # [m]
      sway_angle: 0.03             # [rad]
      sway_frequency: [0.3, 1.5]   # [Hz]
      launch_duration: 0.12        # [s]
    release:
      z: [1.75, 1.95]              # leans further in: 4.5 m/s barely carries 2.1 m (v²/g = 2.06 m) [m]
      x: 0.05                      # [m]
      y: 0.1                       # [m]
      speed: [4.5, 5.5]            # [m/s]
      aim_sigma: 0.07              # [m]
      angle_of_attack: 0.1047      # [rad]
      pitch_rate_mean: -6.0        # [rad/s]
      pitch_rate_spread: 5.0       # [rad/s]
      yaw_rate_spread: 2.0         # [rad/s]
    hand:
      left_handed: false           # [1]
      release_x_offset: 0.0        # [m]
      launch_x_offset: 0.02        # [m]
      yaw_rate_mean: 0.5           # [rad/s]
    spin:
      roll_rate_mean: 15.0         # [rad/s]
      roll_rate_spread: 10.0       # [rad/s]
  - name: left_handed          # the amateur, mirrored in x
    handheld:
      duration: [0.5, 1.5]         # [s]
      sway: 0.01                   # [m]
      sway_angle: 0.03             # [rad]
      sway_frequency: [0.3, 1.5]   # [Hz]
      launch_duration: 0.1         # [s]
    release:
      z: [1.9, 2.1]                # [m]
      x: 0.05                      # [m]
      y: 0.1                       # [m]
      speed: [5.0, 6.5]            # [m/s]
      aim_sigma: 0.06              # [m]
      angle_of_attack: 0.1047      # [rad]
      pitch_rate_mean: -5.0        # [rad/s]
      pitch_rate_spread: 5.0       # [rad/s]
      yaw_rate_spread: 2.0         # [rad/s]
    hand:
      left_handed: true            # [1]
      release_x_offset: 0.0        # [m] (before mirroring)
      launch_x_offset: 0.02        # [m] (before mirroring)
      yaw_rate_mean: 0.5           # [rad/s] (before mirroring)
    spin:
      roll_rate_mean: 20.0         # [rad/s] (before mirroring)
      roll_rate_spread: 15.0       # [rad/s]
  - name: wild                 # large aim spread, angle of attack and pitch-rate spread
    handheld:
      duration: [0.3, 1.2]         # [s]
      sway: 0.02                   # [m]
      sway_angle: 0.06             # [rad]
      sway_frequency: [0.3, 2.0]   # [Hz]
      launch_duration: 0.1         # [s]
    release:
      z: [1.85, 2.15]              # [m]
      x: 0.08                      # [m]
      y: 0.15                      # [m]
      speed: [4.5, 7.0]            # [m/s]
      aim_sigma: 0.12              # [m]
      angle_of_attack: 0.2094      # ±12° [rad]
      pitch_rate_mean: -5.0        # [rad/s]
      pitch_rate_spread: 10.0      # [rad/s]
      yaw_rate_spread: 4.0         # [rad/s]
    hand:
      left_handed: false           # [1]
      release_x_offset: 0.0        # [m]
      launch_x_offset: 0.03        # [m]
      yaw_rate_mean: 0.5           # [rad/s]
    spin:
      roll_rate_mean: 20.0         # [rad/s]
      roll_rate_spread: 20.0       # [rad/s]

# The true dart: what the estimator's model (Eq. 6.21 with dart.yaml's constants) leaves out.
true_dart:
  aero_perturbation: 0.15      # C_f, C_d, C_l each × (1 + u), u ~ U(−a, a) per throw [1]
  axial_drag: 0.003            # k_a: deceleration k_a (v·e_zD)² along the dart axis [1/m]
  inertia_ratio: 0.02          # κ = I_∥ / I_⊥ of the gyroscopic pitch–yaw coupling [1]
  integration_rate: 8000       # fixed RK4 rate of the true flight [Hz]
  wall_depth: 0.05             # a dart missing the face stops this far behind the surface [m]
  collision_restitution: 0.3   # a dart meeting a stuck dart keeps this share of its speed along the contact normal, reversed [1]

# A turn (PARAMETERS.md "Additions": a good player's rhythm is 2–4 s between darts).
turn:
  interval_min: 2.0            # the next dart starts U(interval_min, interval_max) after the previous one [s]
  interval_max: 4.0

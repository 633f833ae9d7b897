# Release spread of a proposed amateur thrower (shared/spec/PARAMETERS.md "Throws"), used to
# generate seeded synthetic throws from the dart model (tests, accuracy table in
# docs/benchmarks.md). Robot frame: x right, y up (0 = bull height), z towards the thrower;
# the board plane is board.yaml's surface_z. Units: SI. Documented in docs/configuration.md.

handheld:
  duration: [0.5, 1.5]         # aiming phase [min, max] [s]
  sway: 0.01                   # amplitude of the slow aiming motion per axis [m]
  sway_angle: 0.03             # amplitude of the aiming motion of ϑ and ψ [rad]
  sway_frequency: [0.3, 1.5]   # frequency range of the aiming motion [Hz]
  launch_duration: 0.1         # acceleration to release [s]
release:
  z: [1.9, 2.1]                # z at release [min, max] [m] (0.35–0.45 m in front of the oche)
  x: 0.05                      # x uniform in ±x [m]
  y: 0.1                       # y uniform in ±y around the bull height [m]
  speed: [5.0, 6.5]            # release speed [min, max] [m/s]
  aim_sigma: 0.06              # σ of the aimed board point around the bull [m]
  angle_of_attack: 0.1047      # |α_x|, |α_y| uniform within ±6° at release [rad]
  pitch_rate_mean: -5.0        # ω₁ at release: mean … [rad/s]
  pitch_rate_spread: 5.0       # … ± uniform spread [rad/s]
  yaw_rate_spread: 2.0         # ω₂ at release uniform in ± this [rad/s]
after_impact: 0.05             # frames continue this long after impact (dart stuck) [s]

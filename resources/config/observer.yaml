# Dart tracking (thesis Sect. 6.3 marker assignment, 6.4 EKF, 7.4 throw detection). Units: SI.
# Every key is documented in docs/configuration.md ("observer.yaml"). The EKF covariances were
# tuned on the seeded synthetic throws of tests/engine/tracking/accuracy_test.cpp (see
# docs/flight-prediction.md, "Observer tuning").

assignment:                    # Sect. 6.3
  distance_tolerance: 0.004    # allowed |d_measured − d_model| per marker pair (l_B, l_S, l_S+l_B) [m]
  acquisition_radius: 0.10     # without prior: neighbourhood searched around each marker [m]
  search_box: 0.15             # with prior: half edge of the box around the predicted r̂_D [m]
  max_prediction_error: 0.02   # with prior: largest distance of a marker from its prediction ŷ_i [m]
  lost_time: 0.05              # T_lost: no valid match for this long drops the track [s]

ekf:                           # Sect. 6.4
  nominal_rate: 360            # frame rate at which the Q diagonals below are per-step values [Hz]
  # diag Q₁ (hand-held, Eq. 6.29) per nominal step: [x,y,z m², ẋ,ẏ,ż m²/s², ϑ,ψ rad², ω₁,ω₂ rad²/s²]
  q_handheld: [1.0e-8, 1.0e-8, 1.0e-8, 0.05, 0.05, 0.05, 1.0e-5, 1.0e-5, 1.0, 1.0]
  # diag Q₂ (airborne, Eq. 6.29) per nominal step, same units
  q_airborne: [1.0e-10, 1.0e-10, 1.0e-10, 1.0e-6, 1.0e-6, 1.0e-6, 1.0e-8, 1.0e-8, 1.0e-3, 1.0e-3]
  r_mk: 1.33e-4                # R_mk of Eq. 6.28 [m]: marker variance = r_mk·ρ·axis_scale [m²]
  axis_scale: [6.25, 1.0, 1.0] # per-axis variance factor [1]: x is 2.5× noisier (Sect. 7.4)
  default_residual: 3.0e-4     # ρ when the source reports none [m]
  min_residual: 5.0e-5         # ρ is clamped from below to this [m]
  missing_residual: 1.0e9      # ρ of a missing marker (thesis: 10⁹ m)
  p_initial: 1.0e6             # P[0] = p_initial·I (Eq. 6.30) [units of z²]
  p_airborne: 1.0e8            # P[j_a] = p_airborne·I at the airborne switch (Eq. 6.39)
  max_dt: 0.1                  # a longer gap between frames drops the track [s]
  max_innovation: 0.05         # a marker farther than this from ŷ_i is treated as missing [m]
  complete_after_reset: 2      # after P[0] or the Eq. 6.39 reset, lone markers are ignored until this many updates with ≥ 2 markers [1]
  max_nis: 100                 # an update whose normalised innovation squared νᵀ(C P⁻ Cᵀ + R)⁻¹ν exceeds this is rejected (0: no gate) [1]

throw_detection:               # Sect. 6.4 state machine, thresholds of Sect. 7.4
  arm_z: 1.9                   # the dart must have been seen with ẑ_D above this first [m]
  airborne_z: 1.8              # airborne once ẑ_D drops below this … [m]
  min_speed: 2.0               # … while moving towards the board faster than this (−ż_D) [m/s]
  valid_z: 1.7                 # the impact prediction is used once ẑ_D is below this … [m]
  valid_travel: 0.1            # … and the dart travelled this far since the switch [m]
  impact_margin: 0.0           # impact once the tip is within this of the board plane z_p [m]

tracker:
  max_tracks: 3                # darts followed at once before a throw (1..4)
  restart_after_rejections: 3  # the airborne EKF restarts from the frame's triple after this many consecutive rejected updates (0: never) [1]

board:                         # the board seen by the cameras: its markers (board.yaml markers) fitted at the camera rate
  gate: 0.015                  # a seen marker this close to where a board marker is expected is the board's [m]
  outlier: 0.003               # a matched marker farther than this from the fit is dropped and the fit repeated [m]
  min_markers: 3               # fewer matched markers: no board pose in that frame [1]
  coast: 0.05                  # a fit older than this no longer predicts where the markers are [s]

stuck:                         # the darts in the board (issue 19, docs/flight-prediction.md "Darts in the board")
  gate: 0.005                  # a seen marker this close to where a stuck dart's marker is expected is that dart's [m]
  face_distance: 0.03          # a dart tracked at rest with its tip this close to the face … [m]
  max_speed: 0.5               # … slower than this (the hand-held EKF's velocity of a dart at rest scatters by ~0.1 m/s) … [m/s]
  settle_time: 0.5             # … for this long (or at the next throw's detection) is a dart in the board [s]
  lost_time: 0.3               # none of a stuck dart's markers seen this long: it was pulled [s]

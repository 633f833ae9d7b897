# Impact prediction (thesis Sect. 6.5) and rotation planning (Sect. 6.6). Units: SI.
# The validity gates of Sect. 7.4 (ẑ_D < 1.7 m, 0.1 m travelled) are the throw detector's
# (observer.yaml, throw_detection) and the board plane z_p is board.yaml's surface_z.
# Every key is documented in docs/configuration.md ("prediction.yaml").

impact:
  steps: 80                 # N_p [1]: Heun steps over the flight-time estimate (Table A.3, Eq. 6.48)
  max_steps: 160            # hard bound on Heun steps [1]: the crossing may need a few more than N_p
  min_approach_speed: 0.5   # no prediction while −v̂_z is below this [m/s] (Eq. 6.47 divides by it)
  max_flight_time: 2.0      # no prediction if the flight-time estimate T̂_tot exceeds this [s]

rotation:
  k_phi: 0.5                # K_φ [1] ∈ [0, 1] (Table A.3, Eq. 6.49a): 0 pure translation, 1 full turn
  r_min: 0.02               # r_min [m] (Eq. 6.49b): nearer the centre φ_p is held (proposed)
  phi_max: 0.52             # largest |φ_set| of a catch [rad] (≤ robot.yaml workspace.phi_max): the
                            # rotations every catch was measured with (30°)
  phi_reach: 1.05           # … and of a catch the workspace cannot reach within phi_max [rad] (≥ phi_max;
                            # optional, default phi_max): the board turns up to 60° instead of missing
  turn_phi: 1.57            # a turn of three darts: the board waits turned +90°, −90°, 0 for darts 1, 2, 3 [rad]
                            # (≤ robot.yaml workspace.phi_max; optional, default phi_max): their flights lean apart
  radius_margin: 0.005      # set-points stay this far inside robot.yaml's workspace radius [m], so
                            # the OTG's overshoot (≤ 2.4 mm) never leaves the workspace
  aim_offset: [0.0, 0.0]    # added to the target point, board coordinates [m] (|·| ≤ 0.01; optional):
                            # the window's "Apply" of the session's landing offset
  clearance:                # darts in the board (issue 19, docs/flight-prediction.md "Darts in the board")
    margin: 0.004           # the incoming dart's path keeps this gap from every stuck dart's body [m]
    edge_margin: 0.002      # target points stay this far inside the area's edges [m]
    arrival_pitch: 0.35     # before the throw the dart is taken to arrive this far nose-down [rad] (≈ 20°, PARAMETERS.md)
    rotation_cost: 0.1      # a board rotation away from Eq. 6.49a's counts like this distance of the point [m/rad]
    commit_time: 0.1        # this close to the impact the last choice is kept while it clears at all [s] (optional, default 0)

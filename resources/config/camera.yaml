# Noise model of the optical tracking system (shared/spec/PARAMETERS.md "Tracking cameras",
# modelled on the thesis's OptiTrack Prime 17W setup). Used by the synthetic throws of the tests
# and by the simulator's virtual cameras. Units: SI. Documented in docs/configuration.md
# ("camera.yaml").

rate: 360                      # frame rate [Hz]
noise_sigma: [0.0005, 0.0002, 0.0002]  # 3D marker noise σ per axis x, y, z [m] (x: shallow view)
residual_scale: 0.0003         # reported residual ρ = residual_scale·(0.5 + u), u ~ U(0, 1) [m]
missing:
  probability: 0.05            # fraction of frames in which a given marker is missing [1]
  mean_burst: 3.0              # mean length of a run of missing frames of one marker [frames]
ghosts:
  max_per_frame: 3             # 0..max ghost markers per frame, uniform [1]
  volume_min: [-1.2, -1.2, -0.2]  # ghosts appear uniformly in this box [m]
  volume_max: [1.2, 1.2, 3.0]     # [m]
latency:
  min: 0.003                   # arrival − mid-exposure, uniform in [min, max] … [s]
  max: 0.005                   # [s]
  jitter: 0.0002               # … plus Gaussian jitter of this σ, never below min [s]
static_markers:                # markers the simulator's cameras always see (default none)
  board: []                    # on the board: x, y in board coordinates, z in the robot frame, per marker [m]
  frame: []                    # on the frame: x, y, z in the robot frame, per marker [m]
# Where the cameras' frame meets the robot frame (engine side; identified by `dartcatch-cli
# calibrate cameras` and `calibrate latency`, docs/commissioning.md). A marker reported at p_c is
# at r = R(rotation) p_c + translation in the robot frame; a frame stamped t_c was exposed at
# t_c − clock_offset. The engine applies both to every frame before tracking.
extrinsic:
  translation: [0.0, 0.0, 0.0]  # the cameras' origin in the robot frame [m] (each in ±0.5)
  rotation: [0.0, 0.0, 0.0]     # rotation vector of the cameras' frame [rad] (each in ±0.5)
clock_offset: 0.0              # reported capture time − true mid-exposure [s] (±0.1)

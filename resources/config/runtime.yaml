# The catch state machine and its watchdogs (engine/runtime, docs/runtime.md). Units: SI.

home: [0.0, 0.0, 0.0]          # board home pose [x m, y m, φ rad]; must lie in robot.yaml's workspace
hold_time: 0.3                 # the board holds its pose this long after the impact [s]
impact_timeout: 0.15           # no impact this long after the predicted impact time: throw over [s]
lost_dart_timeout: 0.5         # tracking → armed when no dart has been tracked this long [s]
settle_tolerance: 0.001        # "board at rest" (timing reports): the shaped set-point stays within
                               # this of its value at the impact from then on [m]
settle_angle_tolerance: 0.005  # … and within this angle [rad]
home_tolerance: 0.002          # returning → ready once x̂ is within this of home [m]

watchdog:
  camera_timeout: 0.1          # no camera frame this long while armed, tracking or catching → fault [s]
  drive_timeout_cycles: 80     # control cycles without valid drive process data → fault [cycles] (10 ms)
  max_consecutive_overruns: 16 # control-cycle overruns in a row → fault [cycles] (real-time mode)
  enable_timeout: 0.5          # the drives must reach "operation enabled" within this [s]

snapshot_rate: 120             # snapshots published to the front end [Hz]
telemetry_rate: 1000           # decimated telemetry samples for the live plots [Hz]

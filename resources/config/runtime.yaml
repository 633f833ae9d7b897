# The catch state machine and its watchdogs (engine/runtime, docs/runtime.md). Units: SI.

home: [0.0, 0.0, 0.0]          # board home pose [x m, y m, φ rad]; must lie in robot.yaml's workspace
hold_time: 0.3                 # the board holds its pose this long after the impact [s]
impact_timeout: 0.15           # no impact this long after the predicted impact time: throw over [s]
lost_dart_timeout: 0.5         # tracking → armed when no dart has been tracked this long [s]
settle_tolerance: 0.001        # "board at rest" (timing reports): the shaped set-point stays within
                               # this of its value at the impact from then on [m]
settle_angle_tolerance: 0.005  # … and within this angle [rad]
home_tolerance: 0.002          # returning → ready once x̂ is within this of home [m]
homing:                        # how the encoders are related to the cable lengths when a master starts
  motor_angles: []             # [] = the board stands at `home` then, and the encoders are read there;
                               # six angles [rad] = what the encoders read with the board at home (absolute
                               # encoders: the board may stand anywhere; `calibrate` on a robot records them)

watchdog:
  camera_timeout: 0.1          # no camera frame this long while armed, tracking or catching → fault [s]
  drive_timeout_cycles: 40     # control cycles without valid drive process data → fault [cycles] (5 ms);
                               # shorter than drives.yaml watchdog_cycles: the engine reacts first
  max_consecutive_overruns: 16 # control-cycle overruns in a row → fault [cycles] (real-time mode)
  enable_timeout: 0.5          # the drives must reach "operation enabled" within this [s]
  operator_timeout: 0.5        # no heartbeat from the front end this long while armed, tracking
                               # or catching → controlled stop, fault "operator heartbeat lost" [s]

stop:                          # category-1 stop (IEC 60204-1): every fault, the emergency stop and
                               # the engine's shutdown decelerate the board with the cables
                               # tensioned, then disable the drives (their brakes hold the winches)
  max_time: 1.0                # drives disabled at the latest this long after the stop began [s]
  rest_speed: 0.005            # … or once the stop ramp is done and |ẋ̂| is below this [m/s]
  rest_angular_speed: 0.05     # … and |φ̂̇| below this [rad/s]

snapshot_rate: 120             # snapshots published to the front end [Hz]
telemetry_rate: 1000           # decimated telemetry samples for the live plots [Hz]

camera:                        # the real-time engine's hardware (docs/runtime.md "Hardware")
  source: simulated            # camera frames: simulated (the embedded simulator's cameras; needs
                               # drives.yaml bus.backend: in_process) | natnet (natnet.yaml: Motive
                               # or dartcatch-sim; needs bus.backend: udp)

outer_loop:                    # the board seen by the cameras moves the set-point (docs/runtime.md "The board seen by the cameras")
  enabled: true                # false: the set-points go to the controller as planned (the catch then relies on the
                               # camera↔robot registration, the board's mounting and the controller's standstill)
  gain: 0.3                    # per board fit while x_d rests, Δ moves this share of the way to the fit's estimate (Δ then + planned − seen) [1]
  still_time: 0.01             # a fit counts once the shaped set-point has been at rest this long (≥ the cameras' latency) [s]
  rest_distance: 0.001         # the shaped set-point x_d "rests" while within this of the generator's target: a catch's
                               # target creeps with each new prediction after its move [m]
  rest_angle: 0.005            # … and within this angle [rad]
  max_rate: 0.2                # the offset (x, y) the controller sees changes at most this fast [m/s]
  max_angular_rate: 2.0        # … (φ) [rad/s]
  max_offset: 0.015            # |offset x, y| is clamped here: more is no registration error but a fault to find [m]
  max_angle: 0.05              # |offset φ| is clamped here [rad]
  standstill_time_constant: 0.03   # τ of the integrator on the encoders that removes the controller's standstill error
                               # while x_d rests (restarted at each move) [s]; 0: off
  standstill_max: 0.002        # |I x, y| is clamped here [m]
  standstill_max_angle: 0.02   # |I φ| is clamped here [rad]

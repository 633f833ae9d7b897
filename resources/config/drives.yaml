# Servo drives and the drive bus (docs/drive-bus.md; docs/configuration.md "drives.yaml").
# `drive`: the simulated CiA 402 drives (engine/sim/cia402_drive.hpp), defaults from
# shared/spec/PARAMETERS.md. The motor's peak (6 N·m) and continuous (2 N·m) torque are
# robot.yaml's winch.peak_torque / winch.continuous_torque: the drive limits at the peak and
# warns (I²t) above the continuous torque. `bus`: the process-data link between engine and drives.

drive:
  torque_loop_rate: 32000     # servo torque loop [Hz] (thesis Sect. 7.1: 32 kHz); divides simulator.yaml's plant_rate
  time_constant: 1.5e-4       # first-order lag of the torque loop [s] (≈ 5 torque-loop periods)
  thermal_time_constant: 5.0  # filter of the I²t (mean-square torque) estimate [s]
  torque_constant: 0.8        # k_t [N·m/A]
  max_current: 10.0           # current limit [A] (k_t·I_max = 8 N·m: robot.yaml's peak torque limits first)
  encoder_counts: 131072      # encoder resolution [counts/rev] (2^17)
  velocity_filter_time: 2.5e-4  # first-order filter of the differentiated encoder [s]
  quick_stop_ramp: 200.0      # quick stop: torque ramps to 0 at this rate [N·m/s] (6 N·m in 30 ms)
  boot_time: 0.01             # "not ready to switch on" after power-up [s]
  fault_reaction_time: 1.0e-3 # "fault reaction active" (torque off) before "fault" [s]
  over_torque_time: 0.05      # target torque beyond peak_torque for longer than this → fault [s]
  max_speed: 300.0            # |motor speed| above this → over-speed fault [rad/s] (6 m/s of cable)
  watchdog_cycles: 80         # no new process data for this many control cycles → fault [1] (10 ms; tolerates a shared VM's stalls over UDP; longer than runtime.yaml's drive_timeout_cycles, checked at load)

bus:
  backend: in_process         # in_process (the simulated drives: lockstep, the embedded simulator; needs runtime.yaml camera.source: simulated) | udp (dartcatch-sim or a drive gateway, docs/drive-bus.md; needs camera.source: natnet)
  peer_host: 127.0.0.1        # IPv4 of the drive peer (dartcatch-sim); datagrams from other hosts are dropped
  peer_port: 3402             # the peer's UDP port (dartcatch-sim --drive-port) [1]
  local_host: 127.0.0.1       # IPv4 the engine's socket binds to (loopback by default)
  local_port: 3403            # the engine's UDP port; 0 = ephemeral (the peer then accepts any port of local_host) [1]
  timeout_cycles: 40          # no valid feedback for this many control cycles → timeout [1] (5 ms)
  reply_wait: 0.0             # wait up to this long for the reply to this cycle's datagram [s]; 0 = never wait (real time)
  session_timeout: 0.05       # the peer takes a new engine session once the bound one was silent this long [s] (5 drive watchdogs; >= watchdog_cycles)
  sequence_window: 4096       # a sequence number newer than the last by more than this is not believed [1] (0.5 s at 8 kHz; >= session_timeout)

# What a careful lab has before any calibration (issue 17): the truth's deviations from the
# engine's configuration. Format, keys and units: docs/simulator.md "Worlds". Every section and
# key is optional (absent: no deviation); rough_lab.yaml doubles each deviation.
description: a careful lab before calibration
seed: 17                         # places the reflection spots [1]

cameras:
  extrinsic:                     # the cameras' frame in the robot frame: r = R(rotation) p_c + translation
    translation: [0.002, -0.002, 0.001]   # |t| = 3.0 mm [m]
    rotation: [0.002, -0.002, 0.001]      # rotation vector, |ω| = 3.0 mrad [rad]
  clock_offset: 0.001            # reported capture time − true mid-exposure [s]
  extra_latency: 0.0             # added to camera.yaml latency.min and .max [s]
  noise_factor: 1.5              # true marker noise = camera.yaml noise_sigma × this [1]
  reflections:                   # fixed spots seen as markers
    board: {spots: 3, radius: 0.20, probability: 0.2}   # on the face wires, within radius of the centre [1, m, 1]
    hand: {spots: 2, radius: 0.08, probability: 0.2}    # watch / ring, within radius of the hand [1, m, 1]
  occlusion:                     # a dart marker this close is hidden with this probability per frame
    board: {distance: 0.03, probability: 0.5}           # [m, 1]
    hand: {distance: 0.05, probability: 0.2}            # [m, 1]

board:
  mount_offset: [0.0012, -0.0009]  # board centre in end-effector coordinates, |d| = 1.5 mm [m]
  mount_angle: 0.010               # board rotation on the end effector [rad]
  face_offset: 0.002               # true face plane − board.yaml surface_z (towards the thrower) [m]

plant_relative:                  # true = configured · (1 + value) [1]
  ee_mass: 0.05
  ee_inertia: -0.05
  winch_inertia: 0.05
  cable_stiffness: -0.15
  torque_constant: 0.03
  frame_frequency: -0.06
  frame_damping: -0.2
  surface_friction: 0.2          # its static, Coulomb and viscous parts (controller.yaml friction_compensation stays)

dart:
  aerodynamics_relative:         # dart.yaml aerodynamics × (1 + value) [1]
    lift: 0.10
    damping: -0.10
    lever: 0.10
  geometry_offset:               # added to dart.yaml geometry [m]
    tip_length: 0.001
    marker_f_offset: 0.0005
    marker_fm_distance: -0.0005
    marker_mb_distance: 0.0005

# typical_lab with every deviation doubled (issue 17): a lab that was set up in a hurry.
# Format, keys and units: docs/simulator.md "Worlds".
description: typical_lab with every deviation doubled
seed: 29                         # places the reflection spots [1]

cameras:
  extrinsic:
    translation: [0.004, -0.004, 0.002]   # |t| = 6.0 mm [m]
    rotation: [0.004, -0.004, 0.002]      # |ω| = 6.0 mrad [rad]
  clock_offset: 0.002            # [s]
  extra_latency: 0.0             # [s]
  noise_factor: 2.0              # 1 + 2 · 0.5 [1]
  reflections:
    board: {spots: 6, radius: 0.20, probability: 0.4}   # [1, m, 1]
    hand: {spots: 4, radius: 0.08, probability: 0.4}    # [1, m, 1]
  occlusion:
    board: {distance: 0.06, probability: 0.5}           # [m, 1]
    hand: {distance: 0.10, probability: 0.4}            # [m, 1]

board:
  mount_offset: [0.0024, -0.0018]  # |d| = 3.0 mm [m]
  mount_angle: 0.020               # [rad]
  face_offset: 0.004               # [m]

plant_relative:                  # true = configured · (1 + value) [1]
  ee_mass: 0.10
  ee_inertia: -0.10
  winch_inertia: 0.10
  cable_stiffness: -0.30
  torque_constant: 0.06
  frame_frequency: -0.12
  frame_damping: -0.4
  surface_friction: 0.4          # its static, Coulomb and viscous parts (controller.yaml friction_compensation stays)

dart:
  aerodynamics_relative:         # [1]
    lift: 0.20
    damping: -0.20
    lever: 0.20
  geometry_offset:               # [m]
    tip_length: 0.002
    marker_f_offset: 0.001
    marker_fm_distance: -0.001
    marker_mb_distance: 0.001

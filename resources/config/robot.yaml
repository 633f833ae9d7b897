# Cable robot geometry and inertia (thesis ch. 2). The thesis gives no geometry; these are the
# proposed defaults of shared/spec/PARAMETERS.md, checked by tests/engine/model (wrench-feasible
# workspace). Units: SI (m, kg, rad, N·m). Every key is documented in docs/configuration.md.

gravity: 9.81            # g [m/s²]

end_effector:
  groove_radius: 0.20    # r [m], radius of the cable grooves on the EE disk
  spare_length: 0.10     # l_s [m] (Eq. 2.6)
  wrap_at_home: 3.14159  # angle each cable is wound around the disk at the home pose [rad]
  mass: 7.5              # m_EE [kg]: tournament board ≈ 5 kg plus carrier
  inertia_z: 0.25        # I_EE,z [kg·m²]

winch:
  inertia: 2.0e-4          # I_w [kg·m²], rotor + drum
  transmission_ratio: 0.02 # ν_w [m/rad] = drum radius
  peak_torque: 6.0         # [N·m]
  continuous_torque: 2.0   # [N·m]

# Three anchor stations at radius 1.10 m (polar angles 90°, 210°, 330°), two winches each, ±0.30 m
# along the tangent, wound in opposite directions. groove_z steps by h_C = 10 mm per cable; each
# anchor sits h_A = −15 mm below its groove plane (thesis Fig. 2.1c).
cables:
  - {anchor: [-0.300000,  1.100000, -0.015], groove_z: 0.000, wrap: -1}  # station 90°
  - {anchor: [ 0.300000,  1.100000, -0.005], groove_z: 0.010, wrap: +1}  # station 90°
  - {anchor: [-0.802628, -0.809808,  0.005], groove_z: 0.020, wrap: -1}  # station 210°
  - {anchor: [-1.102628, -0.290192,  0.015], groove_z: 0.030, wrap: +1}  # station 210°
  - {anchor: [ 1.102628, -0.290192,  0.025], groove_z: 0.040, wrap: -1}  # station 330°
  - {anchor: [ 0.802628, -0.809808,  0.035], groove_z: 0.050, wrap: +1}  # station 330°

workspace:
  radius: 0.30           # reachable |(x_C, y_C)| [m]
  phi_max: 1.6           # reachable |φ| [rad] (the 90° move of Eq. 7.3 must fit)

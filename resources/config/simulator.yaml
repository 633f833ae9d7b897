# The simulated robot (engine/sim): the full-fidelity plant beyond the rigid model of Eq. 2.17.
# Defaults from shared/spec/PARAMETERS.md, calibrated against the thesis (docs/simulator.md).
# Units: SI.

plant_rate: 32000          # plant integration rate [Hz]; a whole multiple of controller.yaml's rate
initial_pretension: 50     # cable tension the plant starts from at rest [N] (≈ τ_d)

cables:
  axial_stiffness: 3.2e5   # EA [N]: the EE's rotational mode on its cables (winches held) at ≈ 65 Hz (Sect. 7.2.2)
  damping_time: 1.0e-3     # β [s]: axial damping c = β·k, ζ ≈ β·ω/2 ≈ 0.13 at the 42 Hz translational mode

winch_friction:
  viscous: 1.0e-4          # [N·m·s/rad]
  coulomb: 0.01            # [N·m]
  smoothing: 0.05          # Coulomb friction ramps over |ξ̇| < smoothing [rad/s]

surface_friction:          # EE on the guiding surface; static values chosen so that the PD+ gains
                           # leave ≈ 0.5 mm and ≈ 8 mrad of standstill error (thesis Sect. 7.2)
  static_force: 17.5       # break-away force [N] (= K_P · 0.5 mm)
  coulomb_force: 14.0      # sliding force [N]
  viscous: 5.0             # [N·s/m]
  static_torque: 11.6      # break-away torque [N·m] (= K_P,φ · 8 mrad)
  coulomb_torque: 9.0      # sliding torque [N·m]
  viscous_torque: 0.5      # [N·m·s/rad]
  bristle_stiffness: 2.0e6          # sticking stiffness [N/m]
  bristle_torsion_stiffness: 2.0e5  # [N·m/rad]
  stick_velocity: 1.0e-3   # re-stick below this sliding speed [m/s]

frame:                     # the dominant sideways mode (thesis Eq. 7.5)
  frequency: 5.873         # f_0 [Hz] (ω_0 = 36.9 s⁻¹)
  damping: 0.0373          # ζ [1]
  modal_mass: 280          # [kg], calibrated: the unshaped 0.1 m move leaves ≈ 1.58 mm (Eq. 7.5)

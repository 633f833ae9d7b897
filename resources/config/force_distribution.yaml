# Cable force distribution (thesis Sect. 3.1, docs/force-distribution.md). The force limits
# τ_min, τ_max, τ_d are in controller.yaml (cable_forces). Units: SI.

exact_solver:
  max_iterations: 16       # dual active-set steps before the finite enumeration fallback [1]
  tolerance: 1.0e-9        # bound tolerance, relative to the largest τ_max − τ_min [1]

# Requirement checked by tests/engine/model/wrench_feasibility_test.cpp (PARAMETERS.md): every
# pose in the disk/angle range below produces every wrench g + m_EE·a, ‖a‖ ≤ acceleration,
# together with any |M_z| ≤ moment, with τ_min ≤ τ ≤ τ_max.
wrench_feasible_workspace:
  acceleration: 30         # ‖a‖ [m/s²] (a_max of Table A.3)
  moment: 30               # |M_z| [N·m]
  radius: 0.25             # |(x_C, y_C)| [m]
  phi_max: 1.6             # |φ| [rad] (robot.yaml workspace.phi_max: a turn's ±90° and the reach's 60°)

# Defaults of `dartcatch-cli workspace-map` (Fig. 3.2/3.3, Eq. 3.8/3.9; φ = 0).
workspace_map:
  magnitudes: [50, 100, 200, 300]   # f_d [N], one panel each and per direction e_r, e_φ
  desired_tensions: [145, 50]       # τ_d [N], one figure each (145 N = τ_m, Eq. 3.7)
  extent: 0.45             # the grid covers [−extent, extent]² in (x_C, y_C) [m]
  resolution: 0.005        # grid step [m]

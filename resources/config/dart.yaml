# Dart model (thesis Sect. 6.2, Table A.1 with the units of shared/spec/ERRATA.md): Winmau
# Barbarian 20 g steel dart with three markers F (front), M (middle), B (back). Units: SI.
# Every key is documented in docs/configuration.md ("dart.yaml").

gravity: 9.81                 # g [m/s²]

geometry:                     # Eq. 6.10 and 6.40; all along the dart axis e_zD
  tip_length: 0.030           # l_T [m]: centre of mass D → tip T
  marker_f_offset: 0.027      # l_D [m]: D → front marker F (F sits towards the tip)
  marker_fm_distance: 0.0556  # l_B [m]: F → M
  marker_mb_distance: 0.0299  # l_S [m]: M → B

aerodynamics:                 # lumped constants of Eq. 6.20
  lift: 0.065                 # C_f = C_0f / m_D [1/m]   (flight lift, Eq. 6.13)
  damping: 0.008              # C_d = C_0d / m_D [m]     (rotational damping, Eq. 6.15)
  lever: 115                  # C_l = l_ac m_D / I_D⊥ [1/m] (Eq. 6.19)

body:                         # for collisions with darts in the board (PARAMETERS.md "Additions", docs/flight-prediction.md)
  length: 0.143               # tip → end of the flights [m] (tip 30 + shaft 29.9 + barrel 55.6 + flight 27 mm)
  barrel_diameter: 0.007      # [m]; the thinner tip and shaft are counted as barrel
  flight_span: 0.035          # a standard flight's span [m]: a cross of two fins, counted as its disc
  flight_length: 0.027        # the flights' extent along the axis [m]
  mass: 0.020                 # [kg] (20 g): each dart left in the board adds it to the board's mass (plant and controller)

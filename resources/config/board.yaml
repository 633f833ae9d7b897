# Regulation dartboard (shared/spec/PARAMETERS.md) and where its surface sits in the robot frame.
# Board coordinates: origin at the bull, x right, y up, metres. Every key is documented in
# docs/configuration.md ("board.yaml").

# z_p [m]: the board surface is the plane z = z_p of the robot frame (thesis Sect. 6.5). Proposed:
# with release at z ≈ 1.9–2.1 m, 0.35–0.45 m in front of the oche (2.37 m from the face), the face
# lies at z ≈ 0; a 5.5 m/s, 20° throw from z = 2.0 m then flies ≈ 0.38 s (PARAMETERS.md).
surface_z: 0.0

radii:                  # measured from the centre to the wire [m]; must increase
  inner_bull: 0.00635   # bull (50)
  outer_bull: 0.0159    # outer bull (25)
  triple_inner: 0.099   # triple ring, inner edge
  triple_outer: 0.107   # triple ring, outer edge
  double_inner: 0.162   # double ring, inner edge
  double_outer: 0.170   # double ring, outer edge (end of the scoring area)
  face: 0.2255          # board face (451 mm diameter); beyond: off the board

# Segment numbers clockwise from 12 o'clock, 18° each, the first centred on 12 o'clock [1].
segments: [20, 1, 18, 4, 13, 6, 10, 15, 2, 17, 3, 19, 7, 16, 8, 11, 14, 9, 12, 5]

# Markers on the board's surround, in the face plane, seen by the cameras (board coordinates [m];
# none, or 3 to 8, outside the scoring area, ≥ 20 mm apart). The engine fits the board's pose in
# the cameras' frame to them at the camera rate (docs/flight-prediction.md "The board seen by the
# cameras"). Proposed (PARAMETERS.md "Board markers"): five 9.5 mm markers at radius 0.215 m,
# at 45°, 135°, 225°, 315° and 80° clockwise from 12 o'clock — the fifth makes the pose unique.
markers:
  - {x: 0.1520, y: 0.1520}   # 45°
  - {x: 0.1520, y: -0.1520}   # 135°
  - {x: -0.1520, y: -0.1520}   # 225°
  - {x: -0.1520, y: 0.1520}   # 315°
  - {x: 0.2117, y: 0.0373}   # 80°

# Where the board sits on the end effector (identified by `dartcatch-cli calibrate board`,
# docs/commissioning.md): board pose = (x + R(φ) offset, φ + angle) of the end-effector pose.
mount:
  offset: [0.0, 0.0]   # the board's centre in end-effector coordinates [m] (each in ±0.05)
  angle: 0.0           # the board's rotation on the end effector [rad] (±0.1)

# Universal Robots UR5 (CB-series, 6R).
#
# Sources:
#  - D-H parameters: Universal Robots' published standard D-H table for the UR5
#    (UR support article "DH parameters for calculations of kinematics and dynamics"):
#    d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465,
#    d6 = 0.0823 m; alpha = 90, 0, 0, 90, -90, 0 deg; all theta offsets 0.
#    With these, FK at q = 0 puts the flange at (a2+a3, -(d4+d6), d1-d5)
#    = (-0.81725, -0.19145, -0.005491) m.
#  - Joint limits: UR spec, every joint +-360 deg (two full turns of travel).
#  - Units m / deg, so that the catalog exercises the metre length unit.
#  - home: zeros (inside limits; note q = 0 is a wrist-aligned singular pose).
name: ur5
convention: standard
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0,        alpha: 90,  d: 0.089159, theta: 0, min: -360, max: 360}
  - {type: revolute, a: -0.425,   alpha: 0,   d: 0,        theta: 0, min: -360, max: 360}
  - {type: revolute, a: -0.39225, alpha: 0,   d: 0,        theta: 0, min: -360, max: 360}
  - {type: revolute, a: 0,        alpha: 90,  d: 0.10915,  theta: 0, min: -360, max: 360}
  - {type: revolute, a: 0,        alpha: -90, d: 0.09465,  theta: 0, min: -360, max: 360}
  - {type: revolute, a: 0,        alpha: 0,   d: 0.0823,   theta: 0, min: -360, max: 360}
home: [0, 0, 0, 0, 0, 0]

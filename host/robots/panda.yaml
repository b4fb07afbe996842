# Franka Emika Panda (7R), modified (Craig) D-H.
#
# Sources:
#  - D-H parameters: Franka Control Interface documentation, "Robot and interface
#    specifications" -> Denavit-Hartenberg parameters (Craig convention):
#    a = 0, 0, 0, 0.0825, -0.0825, 0, 0.088 m; d = 0.333, 0, 0.316, 0, 0.384, 0, 0 m;
#    alpha = 0, -90, 90, 90, -90, 90, 90 deg (written here in rad); theta offsets 0.
#    The documented "Flange" row (d = 0.107 m, no rotation) is expressed as the tool
#    transform below.
#  - Joint limits: same Franka documentation page, joint-space limits (rad):
#    q1 +-2.8973, q2 +-1.7628, q3 +-2.8973, q4 -3.0718..-0.0698, q5 +-2.8973,
#    q6 -0.0175..3.7525, q7 +-2.8973.
#  - home: Franka's "ready" pose [0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4]
#    (q4 and q6 exclude 0, so zeros are not a valid home). Flange then sits at
#    about (0.307, 0, 0.590) m.
name: panda
convention: modified
units: {length: m, angle: rad}
joints:   # alpha +-pi/2 written as +-1.5707963267948966
  - {type: revolute, a: 0,       alpha: 0,                   d: 0.333, theta: 0, min: -2.8973, max: 2.8973}
  - {type: revolute, a: 0,       alpha: -1.5707963267948966, d: 0,     theta: 0, min: -1.7628, max: 1.7628}
  - {type: revolute, a: 0,       alpha: 1.5707963267948966,  d: 0.316, theta: 0, min: -2.8973, max: 2.8973}
  - {type: revolute, a: 0.0825,  alpha: 1.5707963267948966,  d: 0,     theta: 0, min: -3.0718, max: -0.0698}
  - {type: revolute, a: -0.0825, alpha: -1.5707963267948966, d: 0.384, theta: 0, min: -2.8973, max: 2.8973}
  - {type: revolute, a: 0,       alpha: 1.5707963267948966,  d: 0,     theta: 0, min: -0.0175, max: 3.7525}
  - {type: revolute, a: 0.088,   alpha: 1.5707963267948966,  d: 0,     theta: 0, min: -2.8973, max: 2.8973}
home: [0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398]
tool: {xyz: [0, 0, 0.107], zyx: [0, 0, 0]}

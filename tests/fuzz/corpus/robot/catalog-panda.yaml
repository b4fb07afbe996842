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

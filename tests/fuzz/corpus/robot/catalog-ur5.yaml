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

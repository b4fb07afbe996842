name: puma560
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 0,     alpha: -90, d: 0,      theta: 0, min: -160, max: 160}
  - {type: revolute, a: 431.8, alpha: 0,   d: 149.09, theta: 0, min: -225, max: 45}
  - {type: revolute, a: -20.3, alpha: 90,  d: 0,      theta: 0, min: -45,  max: 225}
  - {type: revolute, a: 0,     alpha: -90, d: 433.07, theta: 0, min: -180, max: 180}
  - {type: revolute, a: 0,     alpha: 90,  d: 0,      theta: 0, min: -125, max: 125}
  - {type: revolute, a: 0,     alpha: 0,   d: 56.25,  theta: 0, min: -266, max: 266}
home: [0, 0, 0, 0, 0, 0]

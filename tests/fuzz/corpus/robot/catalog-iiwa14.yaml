name: iiwa14
convention: standard
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: -90, d: 0.36,  theta: 0, min: -170, max: 170}
  - {type: revolute, a: 0, alpha: 90,  d: 0,     theta: 0, min: -120, max: 120}
  - {type: revolute, a: 0, alpha: 90,  d: 0.42,  theta: 0, min: -170, max: 170}
  - {type: revolute, a: 0, alpha: -90, d: 0,     theta: 0, min: -120, max: 120}
  - {type: revolute, a: 0, alpha: -90, d: 0.4,   theta: 0, min: -170, max: 170}
  - {type: revolute, a: 0, alpha: 90,  d: 0,     theta: 0, min: -120, max: 120}
  - {type: revolute, a: 0, alpha: 0,   d: 0.126, theta: 0, min: -175, max: 175}
home: [0, 0, 0, 0, 0, 0, 0]

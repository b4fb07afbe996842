name: kuka
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 750,  alpha: -90, d: 700,  theta: 0, min: -185, max: 185}
  - {type: revolute, a: 1250, alpha: 0,   d: 0,    theta: 0, min: -180, max: 180}
  - {type: revolute, a: -55,  alpha: -90, d: 0,    theta: 0, min: -120, max: 168}
  - {type: revolute, a: 0,    alpha: 90,  d: 1500, theta: 0, min: -350, max: 350}
  - {type: revolute, a: 0,    alpha: 90,  d: 0,    theta: 0, min: -125, max: 125}
  - {type: revolute, a: 0,    alpha: 180, d: -230, theta: 0, min: -350, max: 350}
home: [0, 0, 0, 0, 0, 0]

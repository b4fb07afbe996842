name: pa10-7c
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: -90, d: 317, theta: 0, min: -177, max: 177}
  - {type: revolute, a: 0, alpha: 90,  d: 0,   theta: 0, min: -180, max: 180}
  - {type: revolute, a: 0, alpha: -90, d: 450, theta: 0, min: -174, max: 174}
  - {type: revolute, a: 0, alpha: 90,  d: 0,   theta: 0, min: -150, max: 150}
  - {type: revolute, a: 0, alpha: -90, d: 480, theta: 0, min: -255, max: 255}
  - {type: revolute, a: 0, alpha: 90,  d: 0,   theta: 0, min: -165, max: 165}
  - {type: revolute, a: 0, alpha: 0,   d: 70,  theta: 0, min: -255, max: 255}
home: [0, 0, 0, 0, 0, 0, 0]

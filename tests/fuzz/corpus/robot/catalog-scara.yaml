name: scara
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute,  a: 250, alpha: 0,   d: 0,     theta: 0, min: -160, max: 160}
  - {type: revolute,  a: 350, alpha: 180, d: 0,     theta: 0, min: -150, max: 150}
  - {type: prismatic, a: 0,   alpha: 0,   d: 0,     theta: 0, min: -550, max: 100}
  - {type: revolute,  a: 0,   alpha: 0,   d: 114.5, theta: 0, min: -360, max: 360}
home: [0, 0, 0, 0]

# A valid custom robot (RRP, standard D-H, mm/deg), used by the robot-file and CLI tests.
name: good-rrp
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute,  a: 300, alpha: 0,   d: 200, theta: 0, min: -170, max: 170}
  - {type: revolute,  a: 250, alpha: 180, d: 0,   theta: 0, min: -150, max: 150}
  - {type: prismatic, a: 0,   alpha: 0,   d: 0,   theta: 0, min: 0, max: 150}
home: [0, 0, 50]

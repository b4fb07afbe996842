name: rail
convention: modified
units: {length: m, angle: rad}
joints:
  - {type: revolute, a: 0.5, alpha: 0, d: 0, theta: 0}
  - {type: prismatic, a: 0, alpha: 1.5, d: 0, theta: 0}
base: {xyz: [1, 2, 3], zyx: [1, 0, 0]}
tool: {xyz: [0, 0, 0.1], zyx: [0, 0.5, 0]}
home: [0.1, 0.2]

# A five-joint arm for the z-axis orientation tests: the PUMA 560 of
# host/robots/puma560.yaml without its last joint (J6, which turns about the
# tool's z axis), the flange's 56.25 mm as the tool. Five joints reach a
# position and a tool axis (five constraints), not a whole pose.
name: puma5
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 0,     alpha: -90, d: 0,      theta: 0, min: -160, max: 160}
  - {type: revolute, a: 431.8, alpha: 0,   d: 149.09, theta: 0, min: -225, max: 45}
  - {type: revolute, a: -20.3, alpha: 90,  d: 0,      theta: 0, min: -45,  max: 225}
  - {type: revolute, a: 0,     alpha: -90, d: 433.07, theta: 0, min: -180, max: 180}
  - {type: revolute, a: 0,     alpha: 90,  d: 0,      theta: 0, min: -125, max: 125}
tool: {xyz: [0, 0, 56.25], zyx: [0, 0, 0]}
home: [0, 0, 0, 0, 0]

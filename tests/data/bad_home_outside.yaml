# Bad robot file: home[1] (line 10) is outside joint 2's limits.
name: home
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 100, alpha: 0, d: 0, theta: 0, min: -90, max: 90}
  - {type: revolute, a: 100, alpha: 0, d: 0, theta: 0, min: -90, max: 90}
home:
  - 0
  - 95

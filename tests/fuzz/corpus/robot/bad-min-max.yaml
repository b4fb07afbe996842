# Bad robot file: joint 3 (line 8) has min >= max.
name: minmax
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 100, alpha: 0, d: 0, theta: 0, min: -90, max: 90}
  - {type: revolute, a: 100, alpha: 0, d: 0, theta: 0, min: -90, max: 90}
  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, min: 300, max: -300}

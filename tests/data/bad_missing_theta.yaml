# Bad robot file: joint 1 (line 6) has no theta.
name: notheta
convention: modified
units: {length: m, angle: rad}
joints:
  - {type: revolute, a: 0, alpha: 0, d: 0.3}

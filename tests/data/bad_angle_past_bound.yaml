# Bad robot file: joint 1's alpha (line 6), in degrees, is a hair past 1e6 rad.
name: edge
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: 57295779.513082325, d: 0, theta: 0}

name: e
convention: standard
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: 0, d: 0, theta: 0, min: -57295779.513082325, max: 1}
home: [57295779.513082325]

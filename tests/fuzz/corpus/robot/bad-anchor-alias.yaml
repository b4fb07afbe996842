name: &n x
convention: standard
units: &u {length: mm, angle: deg}
joints: &j
  - {type: revolute, a: *n, alpha: 0, d: 0, theta: 0}

# Bad robot file: joint 2 (line 7) spells alpha as "alpah".
name: typo
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: -90, d: 0, theta: 0}
  - {type: revolute, a: 300, alpah: 0, d: 0, theta: 0}

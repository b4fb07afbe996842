# KUKA LBR iiwa 14 R820 (7R redundant S-R-S arm).
#
# Sources:
#  - Link lengths: KUKA LBR iiwa 14 R820 datasheet / media-flange manual dimensions:
#    base to J2 axis 0.36 m, J2 to J4 0.42 m, J4 to J6 0.40 m, J6 to flange 0.126 m;
#    all a = 0, all theta offsets 0.
#  - alpha signs (-90, 90, 90, -90, -90, 90, 0): the standard-D-H sign set used in
#    several published iiwa models (e.g. the KUKA Sunrise Toolbox uses the same
#    pattern in modified form). Verified numerically (/tmp/fk_check.py) against a
#    product-of-exponentials model with the iiwa's joint axes at q = 0
#    (z, +y, z, -y, z, +y, z through heights 0, 0.36, -, 0.78, -, 1.18 m; flange at
#    1.306 m), i.e. the same joint directions as KUKA's own model: identical FK.
#  - Joint limits: datasheet axis ranges A1 +-170, A2 +-120, A3 +-170, A4 +-120,
#    A5 +-170, A6 +-120, A7 +-175 deg.
#  - home: zeros (arm straight up; inside limits; singular, as on the real robot).
name: iiwa14
convention: standard
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: -90, d: 0.36,  theta: 0, min: -170, max: 170}
  - {type: revolute, a: 0, alpha: 90,  d: 0,     theta: 0, min: -120, max: 120}
  - {type: revolute, a: 0, alpha: 90,  d: 0.42,  theta: 0, min: -170, max: 170}
  - {type: revolute, a: 0, alpha: -90, d: 0,     theta: 0, min: -120, max: 120}
  - {type: revolute, a: 0, alpha: -90, d: 0.4,   theta: 0, min: -170, max: 170}
  - {type: revolute, a: 0, alpha: 90,  d: 0,     theta: 0, min: -120, max: 120}
  - {type: revolute, a: 0, alpha: 0,   d: 0.126, theta: 0, min: -175, max: 175}
home: [0, 0, 0, 0, 0, 0, 0]

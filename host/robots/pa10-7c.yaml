# Mitsubishi PA10-7C (7R redundant S-R-S arm).
#
# Sources:
#  - D-H parameters: Table I(c) of the reference paper
#    (/work/shared/paper/parallel-evolutionary-ik.txt), copied exactly:
#    standard D-H, lengths in mm, angles in deg, all theta offsets 0
#    (d1 = 317 base to shoulder, d3 = 450 upper arm, d5 = 480 forearm, d7 = 70 flange).
#  - Joint limits: PA10 operating ranges as given in the Mitsubishi PA10 manual /
#    spec sheet (also used by the ARTE toolbox PA-10 model): S1 +-177, S2 +-91,
#    S3 +-174, E1 +-137, E2 +-255, W1 +-165, W2 +-255 (W2 is "unlimited" in some
#    documents; +-255 kept).
#    WIDENED so that every Table II(c) joint solution lies inside:
#      S2 (joint 2): Table II(c) has -177.72 and -116.41 -> [-180,180];
#      E1 (joint 4): Table II(c) has -148.13 -> [-150,150].
#  - home: zeros (arm straight up; inside all limits).
name: pa10-7c
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: -90, d: 317, theta: 0, min: -177, max: 177}
  - {type: revolute, a: 0, alpha: 90,  d: 0,   theta: 0, min: -180, max: 180}
  - {type: revolute, a: 0, alpha: -90, d: 450, theta: 0, min: -174, max: 174}
  - {type: revolute, a: 0, alpha: 90,  d: 0,   theta: 0, min: -150, max: 150}
  - {type: revolute, a: 0, alpha: -90, d: 480, theta: 0, min: -255, max: 255}
  - {type: revolute, a: 0, alpha: 90,  d: 0,   theta: 0, min: -165, max: 165}
  - {type: revolute, a: 0, alpha: 0,   d: 70,  theta: 0, min: -255, max: 255}
home: [0, 0, 0, 0, 0, 0, 0]

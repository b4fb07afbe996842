# Unimation PUMA 560 (6R).
#
# Sources:
#  - D-H parameters: Table I(a) of the reference paper
#    (/work/shared/paper/parallel-evolutionary-ik.txt), copied exactly:
#    standard D-H, lengths in mm, angles in deg, all theta offsets 0.
#    Note this sign set (alpha = -90, 0, 90, -90, 90, 0; a3 = -20.3) differs from
#    Corke's Robotics Toolbox (mdl_puma560: alpha = 90, 0, -90, 90, -90, 0; a3 = +20.3),
#    d2 = 149.09 here vs d3 = 150.05 there, d4 = 433.07 vs 431.8; d6 = 56.25 is the flange.
#  - Joint limits: the manufacturer ranges as tabulated in Corke's Robotics Toolbox
#    for MATLAB, models/mdl_puma560.m (taken there from Wang & Chen, IEEE T-RA 7(4) 1991):
#    J1 [-160,160], J2 [-45,225], J3 [-225,45], J4 [-110,170], J5 [-100,100], J6 [-266,266].
#    Mapped onto this paper's convention (checked numerically: the paper's model is
#    Corke's with J1, J2, J3 shifted by 180 deg, i.e. base frame turned about z), so
#    J2 -> [-225,45] and J3 -> [-45,225] (mod 360). J1 is kept +-160 about the
#    paper's zero, since the paper does not say how its base frame sits on the arm.
#    WIDENED so that every Table II(a) joint solution lies inside:
#      J4: Table II(a) contains 122.12, -178.31 and 165.35, which no 280-deg
#          window of the manufacturer range covers together -> [-180,180];
#      J5: Table II(a) row 4 has 120.04 > 100 -> [-125,125].
#  - home: zeros (inside all limits; the paper only says "manufacturer home").
name: puma560
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 0,     alpha: -90, d: 0,      theta: 0, min: -160, max: 160}
  - {type: revolute, a: 431.8, alpha: 0,   d: 149.09, theta: 0, min: -225, max: 45}
  - {type: revolute, a: -20.3, alpha: 90,  d: 0,      theta: 0, min: -45,  max: 225}
  - {type: revolute, a: 0,     alpha: -90, d: 433.07, theta: 0, min: -180, max: 180}
  - {type: revolute, a: 0,     alpha: 90,  d: 0,      theta: 0, min: -125, max: 125}
  - {type: revolute, a: 0,     alpha: 0,   d: 56.25,  theta: 0, min: -266, max: 266}
home: [0, 0, 0, 0, 0, 0]

# Generic large KUKA KR-series 6R arm, exactly as given in the reference paper.
#
# Sources:
#  - D-H parameters: Table I(b) of the reference paper
#    (/work/shared/paper/parallel-evolutionary-ik.txt), copied exactly:
#    standard D-H, lengths in mm, angles in deg, all theta offsets 0.
#    The paper does not name the model; the geometry (a1 = 750 shoulder offset,
#    a2 = 1250, d4 = 1500, d6 = -230 flange with alpha6 = 180) is that of a large
#    KR-series heavy-payload arm.
#  - Joint limits: KR-series-like ranges (KUKA KR 210 / KR QUANTEC class datasheets:
#    A1 +-185, A3 about -120..+168, A4 +-350, A5 about +-125, A6 +-350).
#    A2 WIDENED to [-180,180]: KUKA's own A2 range (about -140..-5 in KUKA's
#    zero convention) is ~135 deg wide, but Table II(b) contains theta2 = -163.63,
#    174.40, -136.20 and 131.60, which only a (near) full turn contains. The
#    paper's D-H zero is not KUKA's controller zero, so the other ranges are used
#    as ranges of motion around the paper's zero; all Table II(b) values fit them.
#  - home: zeros (inside all limits).
name: kuka
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 750,  alpha: -90, d: 700,  theta: 0, min: -185, max: 185}
  - {type: revolute, a: 1250, alpha: 0,   d: 0,    theta: 0, min: -180, max: 180}
  - {type: revolute, a: -55,  alpha: -90, d: 0,    theta: 0, min: -120, max: 168}
  - {type: revolute, a: 0,    alpha: 90,  d: 1500, theta: 0, min: -350, max: 350}
  - {type: revolute, a: 0,    alpha: 90,  d: 0,    theta: 0, min: -125, max: 125}
  - {type: revolute, a: 0,    alpha: 180, d: -230, theta: 0, min: -350, max: 350}
home: [0, 0, 0, 0, 0, 0]
